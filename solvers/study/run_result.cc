#include "solvers/study/run_result.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/io/tum.h"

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
  a.n = j.value("n", int64_t{0});
  a.sum = j.value("sum", 0.0);
  a.sum2 = j.value("sum2", 0.0);
  return a;
}

Status ReadTextFile(const std::string& path, std::string* text) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Status::Error(path + ": cannot open file");
  std::stringstream ss;
  ss << f.rdbuf();
  *text = ss.str();
  return Status::Ok();
}

Status WriteFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Status::Error(tmp + ": cannot write file");
    f << text;
    f.flush();
    if (!f) return Status::Error(tmp + ": write failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return Status::Error(path + ": cannot rename into place: " + ec.message());
  return Status::Ok();
}

namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool ToDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(*v);
}

}  // namespace

Status ReadFrameStats(const std::string& path, FrameStats* out) {
  std::ifstream f(path);
  if (!f) return Status::Error(path + ": cannot open file");
  std::string line;
  if (!std::getline(f, line)) return Status::Error(path + ": empty file (expected a header line)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = SplitCsv(line);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  auto idx = [&](const char* name) -> long { return col.count(name) ? static_cast<long>(col[name]) : -1; };
  const long c_rep = idx("representation"), c_it = idx("iterations"), c_ts = idx("ts_build_ms"),
             c_em = idx("em_build_ms"), c_deg = idx("degeneracy_ms"), c_solve = idx("solve_ms"),
             c_lost = idx("lost");
  FrameStats s;
  int line_no = 1;
  while (std::getline(f, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsv(line);
    if (cells.size() != header.size())
      return Status::Error(path + ":" + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                           " columns, the header has " + std::to_string(header.size()));
    auto num = [&](long c, double* v) -> Status {
      if (c < 0) {
        *v = 0;
        return Status::Ok();
      }
      if (!ToDouble(cells[static_cast<size_t>(c)], v))
        return Status::Error(path + ":" + std::to_string(line_no) + ": column '" +
                             header[static_cast<size_t>(c)] + "': not a number: '" +
                             cells[static_cast<size_t>(c)] + "'");
      return Status::Ok();
    };
    double it, ts, em, deg, solve, lost;
    EVTRACK_RETURN_IF_ERROR(num(c_it, &it));
    EVTRACK_RETURN_IF_ERROR(num(c_ts, &ts));
    EVTRACK_RETURN_IF_ERROR(num(c_em, &em));
    EVTRACK_RETURN_IF_ERROR(num(c_deg, &deg));
    EVTRACK_RETURN_IF_ERROR(num(c_solve, &solve));
    if (c_lost >= 0) {
      const std::string& l = cells[static_cast<size_t>(c_lost)];
      if (l == "true" || l == "True") {
        lost = 1;
      } else if (l == "false" || l == "False") {
        lost = 0;
      } else {
        EVTRACK_RETURN_IF_ERROR(num(c_lost, &lost));
      }
    } else {
      lost = 0;
    }
    ++s.frames;
    if (lost != 0) ++s.lost_frames;
    if (c_rep >= 0 && cells[static_cast<size_t>(c_rep)] == "em") ++s.em_frames;
    s.iterations.Add(it);
    s.solve_ms.Add(solve);
    s.frame_ms.Add(ts + em + deg + solve);
    if (ts > 0) s.ts_build_ms.Add(ts);
    if (em > 0) s.em_build_ms.Add(em);
    if (deg > 0) s.degeneracy_ms.Add(deg);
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
  s.frames = j.value("frames", int64_t{0});
  s.lost_frames = j.value("lost_frames", int64_t{0});
  s.em_frames = j.value("em_frames", int64_t{0});
  auto acc = [&](const char* k) { return j.contains(k) ? Accumulator::FromJson(j[k]) : Accumulator(); };
  s.solve_ms = acc("solve_ms");
  s.frame_ms = acc("frame_ms");
  s.ts_build_ms = acc("ts_build_ms");
  s.em_build_ms = acc("em_build_ms");
  s.degeneracy_ms = acc("degeneracy_ms");
  s.iterations = acc("iterations");
  return s;
}

}  // namespace

nlohmann::json RunResult::ToJson() const {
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
  }
  j["stats"] = StatsToJson(stats);
  j["realtime_factor"] = realtime_factor;
  j["wall_s"] = wall_s;
  return j;
}

Status RunResult::FromJson(const nlohmann::json& j, RunResult* out) {
  try {
    RunResult r;
    r.sequence = j.at("sequence").get<std::string>();
    r.variant = j.at("variant").get<std::string>();
    r.column = j.at("column").get<std::string>();
    r.has_lambda = j.value("has_lambda", false);
    r.lambda_known = j.value("lambda_known", false);
    r.lambda_th = j.value("lambda_th", 0.0);
    r.trial = j.at("trial").get<int>();
    r.seed = j.value("seed", int64_t{0});
    r.key = j.value("key", std::string());
    r.rel_dir = j.value("dir", std::string());
    r.failed = j.at("failed").get<bool>();
    r.failure = j.value("failure", std::string());
    r.evaluated = j.at("evaluated").get<bool>();
    if (r.evaluated) {
      r.errors.matched_poses = j.at("matched_poses").get<size_t>();
      r.errors.est_poses = j.value("est_poses", size_t{0});
      r.errors.gt_poses = j.value("gt_poses", size_t{0});
      r.errors.ate_rmse_m = j.at("ate_rmse_m").get<double>();
      r.errors.ate_mean_m = j.at("ate_mean_m").get<double>();
      r.errors.ate_median_m = j.at("ate_median_m").get<double>();
      r.errors.ate_max_m = j.at("ate_max_m").get<double>();
      r.errors.rot_rmse_deg = j.at("rot_rmse_deg").get<double>();
      r.errors.alignment.scale = j.value("scale", 1.0);
      r.errors.rpe_pairs = j.value("rpe_pairs", size_t{0});
      r.errors.rpe_trans_rmse_m = j.value("rpe_trans_rmse_m", 0.0);
      r.errors.rpe_rot_rmse_deg = j.value("rpe_rot_rmse_deg", 0.0);
    }
    if (j.contains("stats")) r.stats = StatsFromJson(j["stats"]);
    r.realtime_factor = j.value("realtime_factor", 0.0);
    r.wall_s = j.value("wall_s", 0.0);
    *out = std::move(r);
  } catch (const nlohmann::json::exception& e) {
    return Status::Error(std::string("result.json: ") + e.what());
  }
  return Status::Ok();
}

Status JudgeRun(const std::string& run_dir, const Trajectory& gt, const TrajectoryEvalOptions& eval,
                double failed_lost_fraction, RunResult* r) {
  const std::string frames_csv = run_dir + "/frames.csv";
  std::error_code ec;
  if (fs::exists(frames_csv, ec)) EVTRACK_RETURN_IF_ERROR(ReadFrameStats(frames_csv, &r->stats));
  const std::string run_json = run_dir + "/run.json";
  if (fs::exists(run_json, ec)) {
    std::string text;
    EVTRACK_RETURN_IF_ERROR(ReadTextFile(run_json, &text));
    nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return Status::Error(run_json + ": not a JSON object");
    if (j.contains("realtime_factor") && j["realtime_factor"].is_number())
      r->realtime_factor = j["realtime_factor"].get<double>();
    // run.json is the tracker's own count; prefer it when frames.csv is absent.
    if (r->stats.frames == 0 && j.contains("frames") && j["frames"].is_number_integer())
      r->stats.frames = j["frames"].get<int64_t>();
    if (j.contains("lost_frames") && j["lost_frames"].is_number_integer())
      r->stats.lost_frames = std::max(r->stats.lost_frames, j["lost_frames"].get<int64_t>());
  }
  Trajectory est;
  const std::string traj_path = run_dir + "/trajectory.txt";
  Status s = ReadTum(traj_path, &est);
  if (!s.ok()) return s;  // the tracker did not produce a readable trajectory: an error, not a result
  r->failed = false;
  r->failure.clear();
  TrajectoryErrors e;
  s = EvaluateTrajectory(gt, est, eval, &e);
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
