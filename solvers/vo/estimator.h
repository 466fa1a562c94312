#pragma once
// Estimator: solves a frame's pose against the current map (a seam of
// solvers/vo/odometry.h). Built-in: "per_frame" (today's Tracker: one
// Ceres problem per frame, solvers/tracker.h) and "sliding_window" (the last
// K frames in one problem, solvers/window/sliding_window.h). A windowed
// estimator keeps its own window of recent frames.
//
// The odometry has already predicted the pose, built the images, sampled
// the points and chosen the representation (Frame::points_ref,
// T_cur_ref_init, kind, image()). Estimate() sets frame->T_world_cam
// (rectified left camera; the initial guess if lost), frame->tracked and the
// record's solver fields (iterations, costs, point counts, solve_ms,
// termination, lost, lost_reason).
//
// Adding an estimator: one class and one RegisterEstimator() line (built-ins:
// RegisterBuiltinEstimators in estimator.cc). Its options are the tracker
// config's `estimator:` block (`name:` plus its own keys).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/config.h"
#include "core/map.h"
#include "solvers/tracker.h"
#include "solvers/vo/frame.h"

namespace evtrack {

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual std::string name() const = 0;
  virtual void Estimate(const SemiDenseMap& map, const PinholeCamera& cam, Frame* frame) = 0;
  // The track was lost or restarted: forget any state from before.
  virtual void Reset() {}
  virtual YAML::Node ToYaml() const;  // effective options (name + keys)
};

// options: the `estimator:` block without `name` (may be empty; read every
// key, then Finish()). `tracker`: the config's tracker options (the
// per-frame solver every built-in estimator uses).
using EstimatorFactory =
    std::function<std::unique_ptr<Estimator>(YamlReader* options, const TrackerOptions& tracker)>;
void RegisterEstimator(const std::string& name, EstimatorFactory factory);
// Throws Error naming the file and key for an unknown name or bad options.
std::unique_ptr<Estimator> CreateEstimator(const std::string& name, YamlReader* options,
                                           const TrackerOptions& tracker);
std::vector<std::string> EstimatorNames();

// The built-in per-frame estimator.
class PerFrameEstimator : public Estimator {
 public:
  explicit PerFrameEstimator(const TrackerOptions& options) : tracker_(options) {}
  std::string name() const override { return "per_frame"; }
  void Estimate(const SemiDenseMap& map, const PinholeCamera& cam, Frame* frame) override;

 private:
  Tracker tracker_;
};

}  // namespace evtrack
