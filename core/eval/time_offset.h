#pragma once
// The time offset of an estimate against ground truth: the shift d of its
// stamps that minimises the aligned ATE.
//
// Convention: d > 0 means the estimate lags: its pose stamped t describes the
// camera at t - d. For each candidate d on the grid {k * resolution_s,
// |k * resolution_s| <= range_s}, every estimated pose i is compared with the
// ground truth interpolated (Trajectory::Interpolate: slerp + linear) at
// t_i - d, never snapped to the nearest ground-truth pose. The positions are
// aligned with the same method as the ATE (core/eval/alignment.h) and the
// translation RMSE is taken (AlignedRmse). The minimum over the grid wins
// (the first, i.e. the most negative, on an exact tie).
//
// So that every candidate is scored on the same poses, only estimated poses
// usable at every offset of the grid take part: t_i - d inside the ground
// truth and a ground-truth pose within max_dt_s of t_i - d (the association
// rule's tolerance) for all d. Errors: bad options, fewer than min_matched
// such poses, unsorted stamps, degenerate alignment.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "core/eval/alignment.h"
#include "core/status.h"
#include "core/trajectory.h"

namespace evtrack {

struct TimeOffsetOptions {
  double range_s = 0.1;          // search d in [-range_s, range_s]
  double resolution_s = 1.0e-4;  // grid step
  bool Check(std::string* why) const;
};

struct TimeOffsetFit {
  double time_offset_s = 0;         // the best d (positive = the estimate lags)
  double ate_rmse_m_at_offset = 0;  // aligned translation RMSE at d
  double ate_rmse_m_at_zero = 0;    // the same poses at d = 0 (interpolated ground truth)
  size_t poses = 0;                 // estimated poses scored at every offset
  size_t candidates = 0;            // grid size
  bool at_bound = false;            // d is an end of the range: the minimum may lie outside it
};

// The fit's fields as `evtrack eval --json` and sweep results write them:
// time_offset_s, ate_rmse_m_at_offset, ate_rmse_m_at_zero_offset,
// time_offset_poses, time_offset_at_bound (merged into *j).
void TimeOffsetFitToJson(const TimeOffsetFit& fit, nlohmann::json* j);
// The inverse; throws nlohmann::json::exception on a missing key.
TimeOffsetFit TimeOffsetFitFromJson(const nlohmann::json& j);

Status FitTimeOffset(const Trajectory& gt, const Trajectory& est, AlignmentMethod align, double max_dt_s,
                     size_t min_poses, const TimeOffsetOptions& options, TimeOffsetFit* out);

}  // namespace evtrack
