#pragma once
// rpg_trajectory_evaluation's RELATIVE error (Zhang & Scaramuzza 2018;
// src/rpg_trajectory_evaluation/trajectory.py, compute_trajectory_errors.py,
// trajectory_utils.py), computed exactly as that tool does:
//
//  1. associate est/gt stamps one-to-one (AssociationRule::kUnique, |dt| <
//     max_dt_s) and keep the pairs whose GROUND-TRUTH stamp lies in
//     [start_ns, end_ns] (inclusive, rpg's start_end_time.yaml);
//  2. the trajectory length is the travelled distance of the raw ground truth
//     inside [start, end]; automatic sub-trajectory lengths are 10, 20, 30,
//     40, 50 % of it truncated to centimetres (math.trunc(x * 100) / 100);
//  3. the travelled distance of the MATCHED ground truth gives, for every
//     matched pose i, the end index j >= i whose distance is nearest to
//     d_i + D with |error| < 0.2 D (the first one on a tie); indices without
//     one are dropped and the k-th remaining end index is paired with START
//     index k (rpg enumerates the compacted list: a transcription, not a fix);
//     fewer than 2 pairs give no sample;
//  4. per pair, with the UNALIGNED estimate (no per-segment alignment):
//     dE = (T_est_k^-1 T_est_j) with its translation times the scale of the
//     alignment (sim3: Umeyama's scale over all matched pairs; else 1),
//     dG = T_gt_k^-1 T_gt_j, E = R_est_j (dG^-1 dE) R_est_j^-1 (the error
//     rotated into the end pose); trans = |t(E)| [m], trans_perc = trans / D
//     * 100, rot = acos(clamp((tr R(E) - 1) / 2)) [deg], rot_deg_per_m = rot /
//     D, yaw = |z angle|, gravity = sqrt(y^2 + x^2) of E's 'rzyx' Euler
//     angles [deg];
//  5. statistics per metric: rmse, mean, median, std (population), min, max,
//     num_samples (all 0 without samples).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/eval/alignment.h"
#include "core/status.h"
#include "core/trajectory.h"

namespace evtrack {

struct RpgStatistics {
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
  size_t num_samples = 0;
};
// rpg's results_writer.compute_statistics.
RpgStatistics ComputeRpgStatistics(const std::vector<double>& values);

struct RpgRelativeError {
  double distance_m = 0;
  RpgStatistics trans, trans_perc, rot, rot_deg_per_m, yaw, gravity;
};

struct RpgRelativeErrorOptions {
  std::vector<double> distances_m;  // empty: automatic (10..50 % of the length)
  double max_dt_s = 0.02;
  int64_t start_ns = std::numeric_limits<int64_t>::min();  // inclusive, on gt stamps
  int64_t end_ns = std::numeric_limits<int64_t>::max();
  AlignmentMethod align = AlignmentMethod::kSe3;  // only its scale is used
  bool Check(std::string* why) const;
};

struct RpgRelativeErrorResult {
  double gt_length_m = 0;  // raw ground truth inside [start, end]
  size_t matched_poses = 0;
  double scale = 1.0;
  std::vector<RpgRelativeError> per_distance;
};

// Errors: invalid options, unsorted stamps, fewer than 3 matched poses in the
// window, a degenerate alignment.
Status ComputeRpgRelativeErrors(const Trajectory& gt, const Trajectory& est,
                                const RpgRelativeErrorOptions& options, RpgRelativeErrorResult* out);

// The distances rpg uses by default: truncate(pct * length, 2) for pct =
// 0.1 .. 0.5.
std::vector<double> RpgDefaultDistances(double gt_length_m);

}  // namespace evtrack
