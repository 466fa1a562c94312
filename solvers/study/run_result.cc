#include "solvers/study/run_result.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/io/tum.h"
#include "solvers/run_summary.h"

namespace evtrack {

namespace fs = std::filesystem;

double Accumulator::Std() const {
  if (n < 2) return 0.0;
  const double m = Mean();
  const double var = (sum2 - static_cast<double>(n) * m * m) / static_cast<double>(n - 1);
  return var > 0 ? std::sqrt(var) : 0.0;
}

Accumulator Accumulator::FromJson(const nlohmann::json& j) {
  Accumulator a;
  a.n = j.at("n").get<int64_t>();
  a.sum = j.at("sum").get<double>();
  a.sum2 = j.at("sum2").get<double>();
  return a;
}

Status ReadFrameStats(const std::string& path, FrameStats* out, std::vector<FrameRecord>* frames) {
  std::vector<FrameRecord> local;
  std::vector<FrameRecord>& recs = frames ? *frames : local;
  EVTRACK_RETURN_IF_ERROR(ReadFramesCsv(path, &recs));
  FrameStats s;
  for (const FrameRecord& r : recs) {
    ++s.frames;
    if (r.lost) ++s.lost_frames;
    if (r.representation == "em") ++s.em_frames;
    s.iterations.Add(r.iterations);
    s.solve_ms.Add(r.solve_ms);
    s.frame_ms.Add(r.ts_build_ms + r.em_build_ms + r.degeneracy_ms + r.solve_ms);
    if (r.ts_build_ms > 0) s.ts_build_ms.Add(r.ts_build_ms);
    if (r.em_build_ms > 0) s.em_build_ms.Add(r.em_build_ms);
    if (r.degeneracy_ms > 0) s.degeneracy_ms.Add(r.degeneracy_ms);
  }
  *out = s;
  return Status::Ok();
}

namespace {

nlohmann::json StatsToJson(const FrameStats& s) {
  return {{"frames", s.frames},
          {"lost_frames", s.lost_frames},
          {"em_frames", s.em_frames},
          {"solve_ms", s.solve_ms.ToJson()},
          {"frame_ms", s.frame_ms.ToJson()},
          {"ts_build_ms", s.ts_build_ms.ToJson()},
          {"em_build_ms", s.em_build_ms.ToJson()},
          {"degeneracy_ms", s.degeneracy_ms.ToJson()},
          {"iterations", s.iterations.ToJson()}};
}

FrameStats StatsFromJson(const nlohmann::json& j) {
  FrameStats s;
  s.frames = j.at("frames").get<int64_t>();
  s.lost_frames = j.at("lost_frames").get<int64_t>();
  s.em_frames = j.at("em_frames").get<int64_t>();
  auto acc = [&](const char* k) { return Accumulator::FromJson(j.at(k)); };
  s.solve_ms = acc("solve_ms");
  s.frame_ms = acc("frame_ms");
  s.ts_build_ms = acc("ts_build_ms");
  s.em_build_ms = acc("em_build_ms");
  s.degeneracy_ms = acc("degeneracy_ms");
  s.iterations = acc("iterations");
  return s;
}

}  // namespace

nlohmann::json StudyRun::ToJson() const {
  nlohmann::json j;
  j["sequence"] = sequence;
  j["variant"] = variant;
  j["column"] = column;
  j["has_lambda"] = has_lambda;
  j["lambda_known"] = lambda_known;
  j["lambda_th"] = lambda_th;
  j["trial"] = trial;
  j["seed"] = seed;
  j["key"] = key;
  j["dir"] = rel_dir;
  j["failed"] = failed;
  j["failure"] = failure;
  j["evaluated"] = evaluated;
  if (evaluated) {
    j["matched_poses"] = errors.matched_poses;
    j["est_poses"] = errors.est_poses;
    j["gt_poses"] = errors.gt_poses;
    j["ate_rmse_m"] = errors.ate_rmse_m;
    j["ate_mean_m"] = errors.ate_mean_m;
    j["ate_median_m"] = errors.ate_median_m;
    j["ate_max_m"] = errors.ate_max_m;
    j["rot_rmse_deg"] = errors.rot_rmse_deg;
    j["scale"] = errors.alignment.scale;
    j["rpe_pairs"] = errors.rpe_pairs;
    j["rpe_trans_rmse_m"] = errors.rpe_trans_rmse_m;
    j["rpe_rot_rmse_deg"] = errors.rpe_rot_rmse_deg;
    if (errors.has_time_offset) TimeOffsetFitToJson(errors.time_offset, &j);
    if (!time_offset_error.empty()) j["time_offset_error"] = time_offset_error;
  }
  j["ate_all_evaluated"] = ate_all_evaluated;
  j["ate_all_rmse_m"] = ate_all_rmse_m;
  j["map_source"] = map_source;
  j["reinit"] = reinit;
  j["stats"] = StatsToJson(stats);
  j["realtime_factor"] = realtime_factor;
  j["wall_s"] = wall_s;
  return j;
}

Status StudyRun::FromJson(const nlohmann::json& j, StudyRun* out) {
  try {
    StudyRun r;
    r.sequence = j.at("sequence").get<std::string>();
    r.variant = j.at("variant").get<std::string>();
    r.column = j.at("column").get<std::string>();
    r.has_lambda = j.at("has_lambda").get<bool>();
    r.lambda_known = j.at("lambda_known").get<bool>();
    r.lambda_th = j.at("lambda_th").get<double>();
    r.trial = j.at("trial").get<int>();
    r.seed = j.at("seed").get<int64_t>();
    r.key = j.at("key").get<std::string>();
    r.rel_dir = j.at("dir").get<std::string>();
    r.failed = j.at("failed").get<bool>();
    r.failure = j.at("failure").get<std::string>();
    r.evaluated = j.at("evaluated").get<bool>();
    if (r.evaluated) {
      r.errors.matched_poses = j.at("matched_poses").get<size_t>();
      r.errors.est_poses = j.at("est_poses").get<size_t>();
      r.errors.gt_poses = j.at("gt_poses").get<size_t>();
      r.errors.ate_rmse_m = j.at("ate_rmse_m").get<double>();
      r.errors.ate_mean_m = j.at("ate_mean_m").get<double>();
      r.errors.ate_median_m = j.at("ate_median_m").get<double>();
      r.errors.ate_max_m = j.at("ate_max_m").get<double>();
      r.errors.rot_rmse_deg = j.at("rot_rmse_deg").get<double>();
      r.errors.alignment.scale = j.at("scale").get<double>();
      r.errors.rpe_pairs = j.at("rpe_pairs").get<size_t>();
      r.errors.rpe_trans_rmse_m = j.at("rpe_trans_rmse_m").get<double>();
      r.errors.rpe_rot_rmse_deg = j.at("rpe_rot_rmse_deg").get<double>();
      // Absent when the sweep did not fit the lag (eval.fit_time_offset: false).
      r.errors.has_time_offset = j.contains("time_offset_s");
      if (r.errors.has_time_offset) r.errors.time_offset = TimeOffsetFitFromJson(j);
      if (j.contains("time_offset_error")) r.time_offset_error = j.at("time_offset_error").get<std::string>();
    }
    r.ate_all_evaluated = j.at("ate_all_evaluated").get<bool>();
    r.ate_all_rmse_m = j.at("ate_all_rmse_m").get<double>();
    r.map_source = j.at("map_source").get<std::string>();
    r.reinit = j.at("reinit").get<std::string>();
    r.stats = StatsFromJson(j.at("stats"));
    r.realtime_factor = j.at("realtime_factor").get<double>();
    r.wall_s = j.at("wall_s").get<double>();
    *out = std::move(r);
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(std::string("result.json: ") + e.what());
  }
  return Status::Ok();
}

Status JudgeRun(const std::string& run_dir, const Trajectory& gt, const TrajectoryEvalOptions& eval,
                double failed_lost_fraction, StudyRun* r) {
  std::vector<FrameRecord> frames;
  EVTRACK_RETURN_IF_ERROR(ReadFrameStats(run_dir + "/frames.csv", &r->stats, &frames));
  // The lag is fitted below, on the tracked frames, and its failure (e.g. a
  // trajectory shorter than the search range) does not void the ATE.
  TrajectoryEvalOptions at_stamps = eval;
  at_stamps.fit_time_offset = false;
  {
    const std::string run_json = run_dir + "/run.json";
    std::string text;
    EVTRACK_RETURN_IF_ERROR(ReadTextFile(run_json, &text));
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded()) return Status::Error(run_json + ": not valid JSON");
    RunSummary summary;
    EVTRACK_RETURN_IF_ERROR(RunSummary::FromJson(j, run_json, &summary));
    if (summary.frames != r->stats.frames || summary.lost_frames != r->stats.lost_frames)
      return Status::Error(run_json + ": frames / lost_frames (" + std::to_string(summary.frames) + " / " +
                           std::to_string(summary.lost_frames) + ") disagree with frames.csv (" +
                           std::to_string(r->stats.frames) + " / " + std::to_string(r->stats.lost_frames) +
                           ")");
    r->realtime_factor = summary.realtime_factor;
    r->map_source = summary.map_source;
    r->reinit = summary.reinit;
  }
  {
    TrajectoryErrors all;
    r->ate_all_evaluated = EvaluateTrajectory(gt, ReportedTrajectory(frames), at_stamps, &all).ok();
    r->ate_all_rmse_m = r->ate_all_evaluated ? all.ate_rmse_m : 0.0;
  }
  Trajectory est;
  const std::string traj_path = run_dir + "/trajectory.txt";
  Status s = ReadTum(traj_path, &est);
  if (!s.ok()) return s;  // the tracker did not produce a readable trajectory: an error, not a result
  r->failed = false;
  r->failure.clear();
  TrajectoryErrors e;
  s = EvaluateTrajectory(gt, est, at_stamps, &e);
  r->time_offset_error.clear();
  if (s.ok() && eval.fit_time_offset) {
    const Status fit =
        FitTimeOffset(gt, est, eval.align, eval.max_dt_s, eval.min_matched, eval.time_offset, &e.time_offset);
    e.has_time_offset = fit.ok();
    if (!fit.ok()) r->time_offset_error = fit.message();
  }
  if (!s.ok()) {
    r->evaluated = false;
    r->failed = true;
    r->failure = "evaluation: " + s.message();
  } else {
    r->evaluated = true;
    r->errors = e;
    r->errors.matches.clear();
    r->errors.ate_per_pose_m.clear();
    EVTRACK_RETURN_IF_ERROR(
        WriteTum(run_dir + "/trajectory_aligned.txt", ApplyAlignment(est, e.alignment),
                 std::string("estimate under the ATE alignment (") + AlignmentMethodName(eval.align) + ")"));
  }
  if (r->stats.frames > 0) {
    const double lost = static_cast<double>(r->stats.lost_frames) / static_cast<double>(r->stats.frames);
    if (lost > failed_lost_fraction) {
      r->failed = true;
      char buf[160];
      std::snprintf(buf, sizeof(buf), "lost %lld of %lld frames (%.1f%% > %.1f%%)",
                    static_cast<long long>(r->stats.lost_frames), static_cast<long long>(r->stats.frames),
                    100 * lost, 100 * failed_lost_fraction);
      r->failure = r->failure.empty() ? buf : r->failure + "; " + buf;
    }
  }
  return Status::Ok();
}

}  // namespace evtrack
