#pragma once
// Absolute and relative trajectory error of an estimate against ground truth
// (both T_world_cam of the same camera, stamps in ns, strictly increasing).
//
// Pipeline (rpg_trajectory_evaluation's definitions):
//  1. associate stamps (core/eval/association.h) within max_dt_s;
//  2. align the matched estimated positions to the ground truth
//     (core/eval/alignment.h), over all matched poses;
//  3. ATE: per matched pose e_i = |p_gt_i - (s R p_est_i + t)| in metres;
//     rotation error = angle of R_est'_i * R_gt_i^T in degrees;
//  4. RPE: pairs (i, j > i) of matched poses whose separation — seconds of
//     ground-truth time (rpe_delta_s) or metres of ground-truth path length
//     (rpe_delta_m) — is nearest to delta, accepted if it differs from delta
//     by less than 20% of delta (rpg's compute_comparison_indices_length);
//     error E = (T_gt_i^-1 T_gt_j)^-1 (T_est_i^-1 T_est_j) with the estimate's
//     relative translation multiplied by the sim3 scale; reported as RMSE of
//     |t(E)| [m] and of angle(R(E)) [deg];
//  5. optionally (fit_time_offset) the time offset of the estimate that
//     minimises the aligned ATE (core/eval/time_offset.h): positive = the
//     estimate lags, its pose stamped t is the camera at t - offset.
#include <vector>

#include "core/eval/alignment.h"
#include "core/eval/association.h"
#include "core/eval/time_offset.h"
#include "core/status.h"
#include "core/trajectory.h"

namespace evtrack {

struct TrajectoryEvalOptions {
  AlignmentMethod align = AlignmentMethod::kSe3;
  AssociationRule assoc = AssociationRule::kUnique;
  double max_dt_s = 0.02;
  double rpe_delta_s = 1.0;   // used when rpe_delta_m <= 0
  double rpe_delta_m = -1.0;  // > 0: distance delta (metres of GT path) instead of time
  size_t min_matched = 3;
  bool fit_time_offset = false;
  TimeOffsetOptions time_offset;  // used when fit_time_offset
  bool Check(std::string* why) const;
};

struct TrajectoryErrors {
  size_t est_poses = 0, gt_poses = 0;
  size_t matched_poses = 0;
  Similarity3 alignment;  // p_gt = s R p_est + t
  double ate_rmse_m = 0, ate_mean_m = 0, ate_median_m = 0, ate_max_m = 0;
  double rot_rmse_deg = 0;
  size_t rpe_pairs = 0;  // 0: no pair at the requested delta (rpe_* then 0 and meaningless)
  double rpe_trans_rmse_m = 0, rpe_rot_rmse_deg = 0;
  bool has_time_offset = false;  // fit_time_offset was asked for (and succeeded)
  TimeOffsetFit time_offset;
  // Per matched pose, in est order: est / gt index, translation error [m].
  std::vector<PoseMatch> matches;
  std::vector<double> ate_per_pose_m;
};

// Errors (with the reason): invalid options, unsorted stamps, fewer than
// min_matched matched poses, degenerate alignment, and (fit_time_offset)
// fewer than min_matched poses usable at every offset of the search range.
Status EvaluateTrajectory(const Trajectory& gt, const Trajectory& est, const TrajectoryEvalOptions& options,
                          TrajectoryErrors* out);

// The estimate transformed by the alignment (all poses, matched or not).
Trajectory ApplyAlignment(const Trajectory& est, const Similarity3& alignment);

// rpg's comparison indices: for each i, the j >= i whose accumulated value
// (time or distance) is nearest to acc[i] + delta with |error| < max_diff,
// the first such j on a tie; -1 if none. acc must be non-decreasing.
std::vector<long> ComparisonIndices(const std::vector<double>& acc, double delta, double max_diff);

}  // namespace evtrack
