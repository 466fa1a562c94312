#pragma once
// Plot inputs of a sweep: OUT/plots/index.json lists, per sequence, the
// ground truth (written as OUT/plots/<seq>/groundtruth.txt), for each column
// its first finished trial (aligned trajectory, frames.csv, lambda_th), and the
// snapshot PNGs of `track --snapshot-at`, copied to OUT/plots/<seq>/snapshots/.
// The drawing is scripts/plot_sweep.py (matplotlib, run by /usr/bin/python3):
//   <seq>_pose.png    x/y/z/roll/pitch/yaw of the estimates against ground truth
//   <seq>_lambda.png  lambda over time, the threshold, the frames tracked on the EM
#include <string>
#include <vector>

#include "core/status.h"
#include "core/trajectory.h"
#include "solvers/study/run_result.h"
#include "solvers/study/sweep_config.h"

namespace evtrack {

// gts: ground truth per sequence name (same order as config.sequences; an
// empty trajectory skips that sequence's pose plot).
Status WritePlotIndex(const SweepConfig& config, const std::string& out_dir,
                      const std::vector<StudyRun>& results, const std::vector<Trajectory>& gts,
                      std::string* index_path);

// Runs `python script OUT/plots/index.json`. Returns the exit code; the
// script exits 77 when matplotlib is missing (the caller says so and goes on).
int RunPlotScript(const std::string& python, const std::string& script, const std::string& index_path,
                  const std::string& log_path);

}  // namespace evtrack
