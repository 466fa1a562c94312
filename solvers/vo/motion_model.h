#pragma once
// MotionModel: the initial guess of a frame's pose (a seam of
// solvers/vo/odometry.h). Built-ins:
//   none               the last pose (ESVO's choice);
//   constant_velocity  the last relative motion applied once more, scaled
//                      to the elapsed time: T_k = T_{k-1} Exp(s Log(T_{k-2}^-1 T_{k-1})),
//                      s = (t_k - t_{k-1}) / (t_{k-1} - t_{k-2}) (s = 1
//                      exactly on a uniform tick grid: no Exp/Log then);
//   secant_velocity    the same with the secant over the whole history:
//                      T_k = T_{k-1} Exp(s Log(T_{k-n}^-1 T_{k-1})),
//                      s = (t_k - t_{k-1}) / ((t_{k-1} - t_{k-n}) (N - 1) / (n - 1)),
//                      n the poses held, N = kCapacity = 8 (70 ms at 100 Hz):
//                      the velocity of the last 70 ms; right after a restart
//                      (n < N) the missing poses count as standing still, so
//                      the velocity builds up over the first N - 1 frames.
//                      evtrack's default (README "Lag", "The motion model").
// Why the secant: a frame's error e in the newest pose enters the next
// prediction as e (1 + s) with constant_velocity (the step is repeated), but
// as e (1 + s / (N - 1)) with the secant, for every n: also right after a
// restart, where a track is most fragile (the secant of the n poses held
// alone would be constant_velocity again at n = 2). Where the image barely
// constrains a direction (a flat cost after the camera slows, the weak ty /
// rx mode of a planar scene) the solve leaves the prediction almost as it is
// there, so with
// constant_velocity each frame's error is added to the velocity again and the
// track runs away at a constant or growing speed while every per-frame check
// passes (measured: README "Lag", "The motion model"); the secant damps it
// (N - 1)-fold.
// The history holds the poses (rectified left camera) of the frames tracked
// since the last restart, oldest first; it is empty right after a restart,
// so a model then returns the restart pose.
//
// Adding a model: one class and one RegisterMotionModel() line (built-ins:
// RegisterBuiltinMotionModels in motion_model.cc).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry.h"

namespace evtrack {

struct PoseHistory {
  // (t_ns, T_world_cam), oldest first; at most kCapacity entries.
  static constexpr size_t kCapacity = 8;
  std::vector<std::pair<int64_t, SE3>> poses;
  void Push(int64_t t_ns, const SE3& T_world_cam) {
    if (poses.size() == kCapacity) poses.erase(poses.begin());
    poses.emplace_back(t_ns, T_world_cam);
  }
  void Clear() { poses.clear(); }
  bool empty() const { return poses.empty(); }
};

class MotionModel {
 public:
  virtual ~MotionModel() = default;
  virtual std::string name() const = 0;
  // Pose at t_ns. `current` is the pose to start from when the history is
  // empty (restart / first frame).
  virtual SE3 Predict(const PoseHistory& history, const SE3& current, int64_t t_ns) const = 0;
};

using MotionModelFactory = std::function<std::unique_ptr<MotionModel>()>;
void RegisterMotionModel(const std::string& name, MotionModelFactory factory);
// Throws Error for an unknown name (listing the known ones).
std::unique_ptr<MotionModel> CreateMotionModel(const std::string& name);
std::vector<std::string> MotionModelNames();

}  // namespace evtrack
