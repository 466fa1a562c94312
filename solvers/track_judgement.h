#pragma once
// TrackJudgement: the per-frame rules that declare a track lost, in one place
// for every estimator (the per-frame Tracker::Solve and the sliding window,
// solvers/window/). The thresholds are tracker options (solvers/tracker.h):
//
//  1. before solving: fewer than min_valid_points sampled (valid at the
//     initial pose) points -> "too few valid points (n < m)";
//  2. the solution: a non-finite pose or final cost -> "non-finite solution";
//     a jump from the initial guess (T * T_init^-1) larger than max_jump_m or
//     max_jump_deg -> "implausible jump (...)";
//  3. its support: fewer than min_valid_points points valid (inside the mask,
//     z > kMinDepth) at the solution, or fewer than min_inlier_fraction of the
//     sampled points inliers (residual <= inlier_residual) -> "too few valid
//     points at the solution (...)" / "too few inliers at the solution (...)".
//
// With tracker.reject: never (the original, which never rejects a frame) only
// the rules that make a solve impossible remain: (1) and the non-finite test
// of (2); the jump test and (3) pass every frame.
//
// Each check returns true when the frame passes, else false with the reason
// (the FrameRecord's lost_reason) in *why. They are separate so that a
// solver can skip counting inliers (3) when the pose already failed (2).
#include <string>

#include "core/geometry.h"

namespace evtrack {

struct TrackerOptions;

struct TrackJudgement {
  int min_valid_points = 100;
  double max_jump_m = 0.1;
  double max_jump_deg = 10.0;
  double min_inlier_fraction = 0.05;
  bool reject = true;  // false: tracker.reject never (see above)

  static TrackJudgement FromTracker(const TrackerOptions& options);

  bool EnoughSampled(int points_sampled, std::string* why) const;
  bool PlausibleSolution(const SE3& T_cur_ref_init, const SE3& T_cur_ref, double cost_final,
                         std::string* why) const;
  bool Supported(int points_sampled, int points_valid, int points_inlier, std::string* why) const;
};

}  // namespace evtrack
