#pragma once
// The paper's tables from sweep results (solvers/study/run_result.h):
//
//  * table_ate.md  mean ATE [cm] over the non-failed trials, sequences as
//                  rows, columns (variants, or variant@lambda) as columns, the
//                  two lowest per row in bold (Table 1). Failed trials (lost
//                  more than failed_lost_fraction of frames, or no evaluable
//                  trajectory) are shown as "(k failed)" and not averaged.
//  * table_ate.csv the same cells with trials, finished, failed, mean, sample
//                  std, median (cm), mean lost frames, RPE, rotation error.
//                  With eval.fit_time_offset, table_ate.md also has the
//                  fitted lag [ms] (mean +- std over the non-failed trials)
//                  and the ATE at that lag, per sequence and column.
//  * table_lambda.md  per variant on the lambda axis: sequences x lambda_th,
//                  bold two lowest per row, and a "Count of best score" row
//                  (bold cells per column; the largest count bold) (Table 2).
//  * table_time.md mean +- std per-frame time [ms] per column: tracker
//                  (solve), TS creation, EM creation, degeneracy check, whole
//                  frame; mean iterations; share of EM frames (Table 3).
// Bold rule: a cell is bold if its displayed value (1 decimal) is at most
// the second smallest displayed value of the row (so ties share the bold).
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"
#include "solvers/study/run_result.h"
#include "solvers/study/sweep_config.h"

namespace evtrack {

struct AteCell {
  int trials = 0;    // expected
  int finished = 0;  // with a result
  int failed = 0;
  std::vector<double> ate_cm;      // non-failed trials, tracked frames (trajectory.txt)
  std::vector<double> ate_all_cm;  // every finished trial with an evaluable frames.csv: all recorded frames
  // Non-failed trials whose lag was fitted (eval.fit_time_offset): the
  // offset [ms] (positive = the estimate lags) and the ATE there [cm].
  std::vector<double> lag_ms, ate_at_offset_cm;
  int lag_at_bound = 0;  // of those, fits at an end of the search range
  double lost_frames_mean = 0;
  double rpe_trans_cm_mean = 0, rot_deg_mean = 0;
  std::optional<double> Mean() const;
  std::optional<double> MeanAll() const;  // of ate_all_cm
  double Std() const;                     // sample std (0 for < 2)
  double Median() const;                  // 0 if none
};

struct SweepTables {
  std::vector<std::string> rows;                    // sequences
  std::vector<std::string> columns;                 // columns in job order
  std::vector<std::vector<AteCell>> cells;          // [row][column]
  std::string ate_md, ate_csv, lambda_md, time_md;  // lambda_md empty without a lambda axis
  std::string run_kind;  // "ground-truth map (--map gt), restarts from ground truth after a loss", ...
};

// Two-lowest mask over a row (nullopt = no value, never bold).
std::vector<bool> TwoLowestMask(const std::vector<std::optional<double>>& values);

SweepTables BuildTables(const SweepConfig& config, const std::vector<StudyRun>& results);

// Writes table_ate.md/.csv, table_time.md and (if any) table_lambda.md into out_dir.
Status WriteTables(const SweepTables& tables, const std::string& out_dir);

}  // namespace evtrack
