#pragma once
// Camera trajectories of the simulator: smooth analytic functions of time,
// T_world_cam(t) of the (rectified) left camera, t in seconds from the start.
// World frame as in scene.h (camera starts at the origin looking along +z at
// the wall). Every kind stays in front of the wall and keeps it filling the view.
//
//   planar: translation parallel to the wall (x, y), ~0.3 m/s, rotations of a
//           couple of degrees.
//   6dof:   translation in x, y, z (~1 m/s peak, ~0.7-0.9 m/s mean) and
//           roll/pitch/yaw of +-15..20 degrees.
//   hover:  moves (a 6dof motion at ~80% amplitude) for hover_start_s, slows down over
//           0.3 s, hovers until hover_end_s (>= 1.5 s of hover), speeds up
//           again and moves; a drone-like jitter (~1.5 mm and ~0.1 degree per axis, 1.5-3 Hz)
//           is added throughout.
// The seed picks phases (and the jitter), amplitudes are fixed per kind.
#include <cstdint>
#include <memory>
#include <string>

#include "core/geometry.h"

namespace evtrack {
namespace sim {

enum class MotionKind { kPlanar, kSixDof, kHover };
bool ParseMotionKind(const std::string& name, MotionKind* kind);
const char* MotionKindName(MotionKind kind);

class Motion {
 public:
  virtual ~Motion() = default;
  virtual Eigen::Vector3d Position(double t_s) const = 0;
  virtual Eigen::Vector3d Rpy(double t_s) const = 0;  // roll, pitch, yaw (rad), RpyToRotation
  SE3 T_world_cam(double t_s) const { return SE3(RpyToRotation(Rpy(t_s)), Position(t_s)); }
};

struct HoverTiming {
  double hover_start_s = 1.5;  // end of the first motion phase (slow-down starts)
  double ramp_s = 0.3;         // slow-down / speed-up duration
  double hover_end_s = 3.8;    // end of the full stop (speed-up starts)
};

// The hover timeline used for a sequence of `duration_s`: the defaults above
// for >= 5 s; shorter sequences keep >= 0.4 s of motion on each side and a
// hover of min(2 s, duration - 2 ramps - 0.8 s) (>= 1.5 s from 2.9 s on).
HoverTiming HoverTimingForDuration(double duration_s);

std::unique_ptr<Motion> MakeMotion(MotionKind kind, uint64_t seed, double wall_z,
                                   const HoverTiming& hover = HoverTiming());

}  // namespace sim
}  // namespace evtrack
