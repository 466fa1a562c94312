#pragma once
// A results folder as rpg_trajectory_evaluation reads it
// (analyze_trajectory_single.py DIR):
//   stamped_traj_estimate.txt, stamped_groundtruth.txt  "# timestamp tx ty tz
//       qx qy qz qw", seconds with 9 decimals (TUM)
//   eval_cfg.yaml        align_type (se3 | sim3 | posyaw | none), align_num_frames: -1
//   start_end_time.yaml  start_time_sec / end_time_sec (only if a window is set)
#include <cstdint>
#include <limits>
#include <string>

#include "core/eval/alignment.h"
#include "core/status.h"
#include "core/trajectory.h"

namespace evtrack {

// Creates `dir` if needed. start_ns / end_ns: the inclusive window on
// ground-truth stamps (the int64 limits: none).
Status ExportRpgResultsFolder(const std::string& dir, const Trajectory& gt, const Trajectory& est,
                              AlignmentMethod align, int64_t start_ns = std::numeric_limits<int64_t>::min(),
                              int64_t end_ns = std::numeric_limits<int64_t>::max());

}  // namespace evtrack
