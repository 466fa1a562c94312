// evtrack track: runs one tracker variant on one sequence (solvers/pipeline.h).
#include <gflags/gflags.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "core/eval/trajectory_error.h"
#include "core/io/sequence.h"
#include "core/io/tum.h"
#include "core/time.h"
#include "solvers/pipeline.h"
#include "solvers/snapshot.h"
#include "solvers/tracker_config.h"
#include "solvers/version.h"

DEFINE_string(map, "gt",
              "map source: gt (semi-dense map from ground-truth depth; the only one until a stereo "
              "mapper exists)");
DEFINE_string(snapshot_at, "",
              "comma-separated times (s from the sequence begin) at which to write the map "
              "reprojected on the negative TS and EM (PNG) and the map (PLY)");
DEFINE_int64(sequence_seed, -1, "seed of a built-in sequence (-1: the catalogue's)");

namespace evtrack {
namespace app {
namespace {

constexpr char kDefaultSequence[] = "simu_office_planar";

bool ParseTimes(const std::string& text, std::vector<double>* out) {
  out->clear();
  if (text.empty()) return true;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || errno != 0 || *end != '\0' || !std::isfinite(v) || v < 0) return false;
    out->push_back(v);
  }
  return true;
}

nlohmann::json YamlToJson(const YAML::Node& n) {
  if (n.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : n) j[kv.first.as<std::string>()] = YamlToJson(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& e : n) j.push_back(YamlToJson(e));
    return j;
  }
  if (!n.IsScalar()) return nullptr;
  const std::string s = n.Scalar();
  if (s == "true") return true;
  if (s == "false") return false;
  char* end = nullptr;
  const long long i = std::strtoll(s.c_str(), &end, 10);
  if (!s.empty() && *end == '\0') return i;
  const double d = std::strtod(s.c_str(), &end);
  if (!s.empty() && *end == '\0') return d;
  return s;
}

Status MakeDir(const std::string& dir) {
  std::string acc;
  std::stringstream ss(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') acc = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    acc += part + "/";
    if (mkdir(acc.c_str(), 0755) != 0 && errno != EEXIST)
      return Status::Error(acc + ": cannot create folder: " + std::strerror(errno));
  }
  struct stat st;
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return Status::Error(dir + ": not a folder");
  return Status::Ok();
}

Status WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) return Status::Error(path + ": cannot open for writing");
  f << text;
  f.close();
  if (!f) return Status::Error(path + ": write failed");
  return Status::Ok();
}

Status Rename(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0)
    return Status::Error(to + ": cannot rename from " + from + ": " + std::strerror(errno));
  return Status::Ok();
}

int RunTrack(const std::vector<std::string>& args) {
  if (!args.empty()) return Fail("track", "unexpected argument '" + args[0] + "' (see evtrack track --help)");
  if (FLAGS_config.empty()) return Fail("track", "--config configs/trackers/X.yaml is required");
  if (FLAGS_out.empty()) return Fail("track", "--out DIR is required");
  std::vector<double> snapshots;
  if (!ParseTimes(FLAGS_snapshot_at, &snapshots))
    return Fail("track", "--snapshot-at: expected comma-separated non-negative seconds, got '" +
                             FLAGS_snapshot_at + "'");

  const TrackerConfig config = TrackerConfig::FromFile(FLAGS_config);  // throws Error naming file + key

  const std::string seq_name = FLAGS_sequence.empty() ? kDefaultSequence : FLAGS_sequence;
  SequenceOpenOptions so;
  so.dataset_config = FLAGS_dataset;
  so.duration_s = FLAGS_duration;
  so.seed = FLAGS_sequence_seed;
  std::unique_ptr<Sequence> seq;
  Status s = OpenSequence(seq_name, so, &seq);
  if (!s.ok()) return Fail("track", s.message());
  config.ValidateRepresentations(seq->rig());

  const std::string dir = FLAGS_out;
  s = MakeDir(dir);
  if (!s.ok()) return Fail("track", s.message());
  const std::string tmp = ".tmp" + std::to_string(getpid());
  std::vector<std::pair<std::string, std::string>> to_rename;  // tmp -> final, in order

  RunOptions ro;
  ro.seed = FLAGS_seed >= 0 ? static_cast<uint64_t>(FLAGS_seed) : 1;
  ro.start_s = FLAGS_start;
  ro.end_s = FLAGS_end;
  ro.map_source = FLAGS_map;
  ro.snapshot_at_s = snapshots;
  ro.on_snapshot = [&](const SnapshotData& sd) -> Status {
    char name[64];
    std::snprintf(name, sizeof(name), "snapshot_%.3f", sd.at_s);
    const std::string base = dir + "/" + name;
    EVTRACK_RETURN_IF_ERROR(WriteSnapshot(sd, base + tmp));
    for (const char* suffix : {"_ts.png", "_em.png", "_map.ply"}) {
      struct stat st;
      if (stat((base + tmp + suffix).c_str(), &st) == 0)
        to_rename.push_back({base + tmp + suffix, base + suffix});
    }
    return Status::Ok();
  };
  RunResult res;
  s = RunOfflinePipeline(*seq, config, ro, &res);
  if (!s.ok()) return Fail("track", s.message());

  // Accuracy against ground truth when there is one (SE3-aligned ATE).
  nlohmann::json ate = nullptr;
  if (seq->groundtruth() && res.trajectory.size() >= 3) {
    TrajectoryErrors e;
    if (EvaluateTrajectory(*seq->groundtruth(), res.trajectory, TrajectoryEvalOptions(), &e).ok())
      ate = {{"align", "se3"},       {"rmse_m", e.ate_rmse_m},         {"mean_m", e.ate_mean_m},
             {"max_m", e.ate_max_m}, {"rot_rmse_deg", e.rot_rmse_deg}, {"matched_poses", e.matched_poses}};
  }

  // trajectory.txt, frames.csv, config.yaml, then run.json last.
  s = WriteTum(dir + "/trajectory.txt" + tmp, res.trajectory,
               "evtrack track " + config.name + " on " + seq->name() + ": T_world_leftcam (raw left camera)");
  if (!s.ok()) return Fail("track", s.message());
  to_rename.push_back({dir + "/trajectory.txt" + tmp, dir + "/trajectory.txt"});
  {
    std::ostringstream csv;
    WriteFrameCsvHeader(csv);
    for (const FrameRecord& r : res.frames) WriteFrameCsvRow(r, csv);
    s = WriteText(dir + "/frames.csv" + tmp, csv.str());
    if (!s.ok()) return Fail("track", s.message());
    to_rename.push_back({dir + "/frames.csv" + tmp, dir + "/frames.csv"});
  }
  const YAML::Node effective = config.ToYaml();
  s = WriteText(dir + "/config.yaml" + tmp, ToYamlString(effective) + "\n");
  if (!s.ok()) return Fail("track", s.message());
  to_rename.push_back({dir + "/config.yaml" + tmp, dir + "/config.yaml"});

  const int frames = static_cast<int>(res.frames.size());
  nlohmann::json j;
  j["command"] = "track";
  j["variant"] = config.name;
  j["config_file"] = FLAGS_config;
  j["config"] = YamlToJson(effective);
  j["sequence"] = {{"name", seq->name()},
                   {"path", seq->path()},
                   {"format", seq->format()},
                   {"seed", FLAGS_sequence_seed},
                   {"duration_s", FLAGS_duration},
                   {"t_begin_s", NsToSec(seq->t_begin_ns())},
                   {"t_end_s", NsToSec(seq->t_end_ns())}};
  j["seed"] = ro.seed;
  j["map"] = FLAGS_map;
  j["start_s"] = FLAGS_start;
  j["end_s"] = FLAGS_end;
  j["versions"] = VersionSummary();
  j["frames"] = frames;
  j["tracked_frames"] = res.trajectory.size();
  j["lost_frames"] = res.lost_frames;
  j["em_frames"] = res.em_frames;
  j["map_refreshes"] = res.map_refreshes;
  j["map_refreshes_kept"] = res.map_refreshes_kept;
  j["events_left"] = res.events_left;
  j["tracker_ms_mean"] = res.tracker_ms_mean;
  j["iterations_mean"] = res.iterations_mean;
  j["ts_build_ms_mean"] = res.ts_build_ms_mean;
  j["em_build_ms_mean"] = res.em_build_ms_mean;
  j["degeneracy_ms_mean"] = res.degeneracy_ms_mean;
  j["frame_ms_mean"] = res.frame_ms_mean;
  j["processed_s"] = res.processed_s;
  j["wall_s"] = res.wall_s;
  j["realtime_factor"] = res.realtime_factor;
  j["ate"] = ate;
  j["snapshots"] = snapshots;
  s = WriteText(dir + "/run.json" + tmp, j.dump(2) + "\n");
  if (!s.ok()) return Fail("track", s.message());
  to_rename.push_back({dir + "/run.json" + tmp, dir + "/run.json"});
  for (const auto& fr : to_rename) {
    s = Rename(fr.first, fr.second);
    if (!s.ok()) return Fail("track", s.message());
  }

  if (FLAGS_json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf(
        "track %s on %s: %d frames, %d lost, %.2f ms/frame (tracker %.2f ms, %.1f iterations), "
        "real-time factor %.2f",
        config.name.c_str(), seq->name().c_str(), frames, res.lost_frames, res.frame_ms_mean,
        res.tracker_ms_mean, res.iterations_mean, res.realtime_factor);
    if (!ate.is_null()) std::printf(", ATE %.4f m", ate["rmse_m"].get<double>());
    std::printf(" -> %s\n", dir.c_str());
  }
  return 0;
}

}  // namespace

EVTRACK_REGISTER_COMMAND(
    kTrack, {"track",
             "runs one tracker variant on one sequence; writes trajectory, frames.csv, run.json",
             "evtrack track --config configs/trackers/X.yaml [--sequence NAME|PATH] [--map gt]\n"
             "              [--seed N] [--start S] [--end S] [--snapshot-at S,...] --out DIR\n\n"
             "With no --sequence: the built-in simu_office_planar. --seed seeds the tracker's point\n"
             "sampling; --sequence-seed and --duration select a built-in sequence's variant.\n"
             "Writes DIR/trajectory.txt (TUM, T_world_leftcam), DIR/frames.csv (one row per frame),\n"
             "DIR/config.yaml (effective configuration), DIR/snapshot_S_{ts,em}.png and _map.ply,\n"
             "and DIR/run.json last (each file is written under a temporary name and renamed).",
             {"config", "sequence", "dataset", "duration", "sequence_seed", "map", "seed", "start", "end",
              "snapshot_at", "out"},
             &RunTrack});

}  // namespace app
}  // namespace evtrack
