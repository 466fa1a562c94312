#pragma once
// The stereo event-camera simulator: renders a Scene along a Motion for a
// rectified stereo pair and turns the images into events (ESIM model,
// event_generator.h), with exact ground truth.
//
// Rig: pre-rectified, no distortion (default the ESVO simulated calibration:
// 346 x 260, f = 200, cx = 173, cy = 130, baseline 0.15 m); the right camera is
// at x = +baseline in the left camera frame, so a point at depth z has disparity
// x_left - x_right = f * b / z.
// Time: sequences start at t_begin_ns (default 1600000000 s, an epoch-like
// stamp on a multiple of 5 ms) and last duration_s (rounded to a whole us).
// Rendering is at adaptive steps: the step is chosen so that no pixel moves by
// more than max_px_per_step (estimated from a grid of probe pixels over the
// next millisecond), clamped to [min_step_us, max_step_us]. Both cameras are
// rendered at the same instants. Event stamps are whole microseconds.
// Ground truth: T_world_leftcam at gt_rate_hz (stamps t_begin + k / rate);
// depth frames of the left camera at depth_rate_hz (stamps t_begin + k / rate),
// rounded to 16 mantissa bits (relative error <= 2^-17) so they compress well.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <string>

#include "core/camera.h"
#include "core/events.h"
#include "core/io/sequence.h"
#include "core/sim/event_generator.h"
#include "core/sim/motion.h"
#include "core/sim/renderer.h"
#include "core/sim/scene.h"
#include "core/status.h"
#include "core/trajectory.h"

namespace evtrack {
namespace sim {

struct SimulatorOptions {
  int width = 346;
  int height = 260;
  double focal_px = 200;
  double cx = 173;
  double cy = 130;
  double baseline_m = 0.15;
  bool stereo = true;
  EventGeneratorOptions events;  // events.seed is replaced per camera from `seed`
  double max_px_per_step = 0.5;
  int64_t min_step_us = 10;
  int64_t max_step_us = 4000;
  double depth_rate_hz = 20;
  double gt_rate_hz = 200;
  double duration_s = 10;
  int64_t t_begin_ns = 1600000000LL * 1000000000LL;
  uint64_t seed = 1;
  bool progress = true;  // progress bar on stderr (only drawn on a terminal)

  bool Check(std::string* why) const;
  StereoRig Rig() const;
  YAML::Node ToYaml() const;
};

struct SimulationSummary {
  EventCounts left, right;
  uint64_t noise_left = 0, noise_right = 0;
  double duration_s = 0;
  uint64_t steps = 0;  // rendered instants (per camera)
  uint64_t depth_frames = 0;
  double mean_speed_mps = 0;
  double max_rotation_deg = 0;  // largest rotation from the first pose
  double wall_time_s = 0;
};

using EventChunkFn = std::function<Status(CameraSide side, const EventStream& chunk)>;
using DepthFrameFn = std::function<Status(int64_t t_ns, const float* depth_m)>;

class Simulator {
 public:
  // scene and motion must outlive the simulator.
  Simulator(const Scene& scene, const Motion& motion, const SimulatorOptions& options);
  int64_t t_begin_ns() const { return t_begin_; }
  int64_t t_end_ns() const { return t_end_; }
  SE3 T_world_left(int64_t t_ns) const;
  Trajectory GroundTruth() const;
  // Generates everything in time order; event chunks are time-sorted and
  // consecutive per camera. on_depth may be empty (no depth rendered).
  Status Run(const EventChunkFn& on_events, const DepthFrameFn& on_depth, const std::string& label,
             SimulationSummary* summary);

 private:
  double MaxFlowPxPerS(int64_t t_ns) const;
  const Scene& scene_;
  const Motion& motion_;
  SimulatorOptions o_;
  StereoRig rig_;
  int64_t t_begin_, t_end_;
};

struct SimulationSpec {
  SceneKind scene = SceneKind::kOffice;
  MotionKind motion = MotionKind::kPlanar;
  HoverTiming hover;
};

// The scene and motion SimulateToFolder uses for `spec` and a seed.
Scene MakeSpecScene(const SimulationSpec& spec, uint64_t seed);
std::unique_ptr<Motion> MakeSpecMotion(const SimulationSpec& spec, uint64_t seed, const Scene& scene);

}  // namespace sim
}  // namespace evtrack
