#pragma once
// A time-sorted list of stamped poses T_world_cam (left camera).
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/status.h"

namespace evtrack {

struct StampedPose {
  int64_t t_ns = 0;
  SE3 T_world_cam;
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<StampedPose> poses) : poses_(std::move(poses)) {}

  void Append(int64_t t_ns, const SE3& T_world_cam) { poses_.push_back({t_ns, T_world_cam}); }
  size_t size() const { return poses_.size(); }
  bool empty() const { return poses_.empty(); }
  const StampedPose& operator[](size_t i) const { return poses_[i]; }
  const std::vector<StampedPose>& poses() const { return poses_; }
  std::vector<StampedPose>& mutable_poses() { return poses_; }

  bool IsSorted() const;  // strictly increasing stamps
  void SortByTime();
  int64_t t_begin_ns() const { return poses_.front().t_ns; }
  int64_t t_end_ns() const { return poses_.back().t_ns; }
  double DurationSec() const;
  double PathLengthM() const;

  // Pose at t (slerp + linear between the two neighbours). False outside
  // [t_begin, t_end] or if empty. Requires a sorted trajectory.
  bool Interpolate(int64_t t_ns, SE3* T_world_cam) const;

 private:
  std::vector<StampedPose> poses_;
};

}  // namespace evtrack
