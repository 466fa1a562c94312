#pragma once
// The result of one sweep run (one `evtrack track` process), judged against
// ground truth and stored as result.json in the run folder. A run folder
// counts only when result.json is present (it is renamed into place whole).
//
// Inputs read from the folder `evtrack track --out DIR` wrote:
//   trajectory.txt  TUM, T_world_leftcam
//   frames.csv      header + one row per frame (solvers/frame_record.h
//                   columns; columns are found by name, missing ones count 0)
//   run.json        frames, lost_frames, realtime_factor, tracker_ms_mean,
//                   iterations_mean, ... (optional: frames.csv is the fallback)
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/eval/trajectory_error.h"
#include "core/files.h"
#include "core/status.h"
#include "core/trajectory.h"
#include "solvers/frame_record.h"

namespace evtrack {

// Running sum for mean and sample standard deviation.
struct Accumulator {
  int64_t n = 0;
  double sum = 0, sum2 = 0;
  void Add(double v) {
    ++n;
    sum += v;
    sum2 += v * v;
  }
  void Merge(const Accumulator& o) {
    n += o.n;
    sum += o.sum;
    sum2 += o.sum2;
  }
  double Mean() const { return n ? sum / static_cast<double>(n) : 0.0; }
  // Sample standard deviation (n - 1); 0 for fewer than 2 values.
  double Std() const;
  nlohmann::json ToJson() const { return {{"n", n}, {"sum", sum}, {"sum2", sum2}}; }
  static Accumulator FromJson(const nlohmann::json& j);
};

// Per-frame statistics of one run, from frames.csv.
struct FrameStats {
  int64_t frames = 0;
  int64_t lost_frames = 0;
  int64_t em_frames = 0;      // frames tracked on the EM
  Accumulator solve_ms;       // every frame: the tracker's optimisation time
  Accumulator frame_ms;       // every frame: ts + em build + degeneracy + solve
  Accumulator ts_build_ms;    // frames where a TS was built (> 0)
  Accumulator em_build_ms;    // frames where an EM was built (> 0)
  Accumulator degeneracy_ms;  // frames where the check ran (> 0)
  Accumulator iterations;
};

// Parses frames.csv (solvers/frame_record.h's schema: a missing column is
// an error naming it); errors name the file and the line. *frames (may be
// null) receives the records.
Status ReadFrameStats(const std::string& path, FrameStats* out, std::vector<FrameRecord>* frames = nullptr);

struct StudyRun {
  // identity
  std::string sequence, variant, column;
  bool has_lambda = false;
  double lambda_th = 0;  // the lambda axis value, or the effective config's threshold if known
  bool lambda_known = false;
  int trial = 0;
  int64_t seed = 0;
  std::string key;
  std::string rel_dir;
  // outcome
  bool failed = false;      // lost > failed_lost_fraction of frames, or evaluation impossible
  std::string failure;      // why
  bool evaluated = false;   // ATE figures valid
  TrajectoryErrors errors;  // tracked frames (trajectory.txt); matches / per-pose vectors are not stored
                            // errors.time_offset: the fitted lag (eval.fit_time_offset), tracked frames
  std::string time_offset_error;  // why the lag could not be fitted (empty: fitted or not asked for)
  // ATE over every recorded frame's reported pose (frames.csv; the held pose
  // when lost), same alignment: a trial that drifts after a loss shows here.
  bool ate_all_evaluated = false;
  double ate_all_rmse_m = 0;
  std::string map_source, reinit;  // from run.json: how the run got its map and recovered
  FrameStats stats;
  double realtime_factor = 0;  // from run.json
  double wall_s = 0;           // the run's wall-clock time

  nlohmann::json ToJson() const;
  static Status FromJson(const nlohmann::json& j, StudyRun* out);
};

// Judges a finished tracker output folder: reads frames.csv and run.json
// (both required, solvers/run_summary.h's schema),
// evaluates trajectory.txt against gt, decides failed, writes
// trajectory_aligned.txt (the estimate under the ATE alignment) into the
// folder. The identity fields of *result must be set by the caller.
Status JudgeRun(const std::string& run_dir, const Trajectory& gt, const TrajectoryEvalOptions& eval,
                double failed_lost_fraction, StudyRun* result);

}  // namespace evtrack
