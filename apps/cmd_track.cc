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
#include "core/files.h"
#include "core/io/sequence.h"
#include "core/io/tum.h"
#include "core/time.h"
#include "solvers/pipeline.h"
#include "solvers/run_summary.h"
#include "solvers/snapshot.h"
#include "solvers/tracker_config.h"
#include "solvers/version.h"

DEFINE_string(map, "",
              "map source (overrides pipeline.map): gt (semi-dense map from ground-truth depth at "
              "ground-truth poses: tracking only) or a registered mapper such as stereo; default: the "
              "config's pipeline.map (auto: gt if the input has ground-truth depth, else stereo)");
DEFINE_string(reinit, "",
              "after a lost frame (overrides pipeline.reinit): gt = restart from the ground-truth pose at "
              "the next map refresh (only with --map gt); map = hold the last pose and track on against "
              "the next map (never reads ground truth); default auto: gt with --map gt, else map");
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
  s = MakeDirs(dir);
  if (!s.ok()) return Fail("track", s.message());
  const std::string tmp = ".tmp" + std::to_string(getpid());
  std::vector<std::pair<std::string, std::string>> to_rename;  // tmp -> final, in order

  RunOptions ro;
  ro.seed = FLAGS_seed >= 0 ? static_cast<uint64_t>(FLAGS_seed) : 1;
  ro.start_s = FLAGS_start;
  ro.end_s = FLAGS_end;
  ro.map_source = FLAGS_map;
  ro.reinit = FLAGS_reinit;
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
  PipelineResult run;
  s = RunOfflinePipeline(*seq, config, ro, &run);
  if (!s.ok()) return Fail("track", s.message());
  const OdometryResult& res = run.odometry;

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
    s = WriteFileAtomic(dir + "/frames.csv" + tmp, csv.str());
    if (!s.ok()) return Fail("track", s.message());
    to_rename.push_back({dir + "/frames.csv" + tmp, dir + "/frames.csv"});
  }
  const YAML::Node& effective = run.effective_config;
  s = WriteFileAtomic(dir + "/config.yaml" + tmp, ToYamlString(effective) + "\n");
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
  j["start_s"] = FLAGS_start;
  j["end_s"] = FLAGS_end;
  j["versions"] = VersionSummary();
  RunSummary summary;
  summary.map_source = run.map_source;
  summary.reinit = run.reinit;
  summary.frames = frames;
  summary.tracked_frames = static_cast<int64_t>(res.trajectory.size());
  summary.lost_frames = res.lost_frames;
  summary.em_frames = res.em_frames;
  summary.map_updates = res.map_updates;
  summary.map_updates_kept = res.map_updates_kept;
  summary.events_left = static_cast<int64_t>(res.events_left);
  summary.events_right = static_cast<int64_t>(res.events_right);
  summary.tracker_ms_mean = res.tracker_ms_mean;
  summary.iterations_mean = res.iterations_mean;
  summary.ts_build_ms_mean = res.ts_build_ms_mean;
  summary.em_build_ms_mean = res.em_build_ms_mean;
  summary.degeneracy_ms_mean = res.degeneracy_ms_mean;
  summary.map_ms_mean = res.map_ms_mean;
  summary.frame_ms_mean = res.frame_ms_mean;
  summary.processed_s = run.processed_s;
  summary.wall_s = run.wall_s;
  summary.realtime_factor = run.realtime_factor;
  summary.ToJson(&j);
  j["ate"] = ate;
  j["snapshots"] = snapshots;
  s = WriteFileAtomic(dir + "/run.json" + tmp, j.dump(2) + "\n");
  if (!s.ok()) return Fail("track", s.message());
  to_rename.push_back({dir + "/run.json" + tmp, dir + "/run.json"});
  for (const auto& fr : to_rename) {
    s = RenameFile(fr.first, fr.second);
    if (!s.ok()) return Fail("track", s.message());
  }

  if (FLAGS_json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf(
        "track %s on %s: %d frames, %d lost, %.2f ms/frame (tracker %.2f ms, %.1f iterations), "
        "real-time factor %.2f",
        config.name.c_str(), seq->name().c_str(), frames, res.lost_frames, res.frame_ms_mean,
        res.tracker_ms_mean, res.iterations_mean, run.realtime_factor);
    if (!ate.is_null()) std::printf(", ATE %.4f m", ate["rmse_m"].get<double>());
    std::printf(" -> %s\n", dir.c_str());
  }
  return 0;
}

}  // namespace

EVTRACK_REGISTER_COMMAND(
    kTrack,
    {"track",
     "runs one tracker variant on one sequence; writes trajectory, frames.csv, run.json",
     "evtrack track --config configs/trackers/X.yaml [--sequence NAME|PATH] [--map gt|stereo]\n"
     "              [--reinit gt|map] [--seed N] [--start S] [--end S] [--snapshot-at S,...] --out DIR\n\n"
     "With no --sequence: the built-in simu_office_planar. --seed seeds the tracker's point\n"
     "sampling; --sequence-seed and --duration select a built-in sequence's variant.\n"
     "Writes DIR/trajectory.txt (TUM, T_world_leftcam, tracked frames), DIR/frames.csv (one row\n"
     "per recorded frame, with its reported pose: the held pose if lost),\n"
     "DIR/config.yaml (effective configuration), DIR/snapshot_S_{ts,em}.png and _map.ply,\n"
     "and DIR/run.json last (each file is written under a temporary name and renamed).",
     {"config", "sequence", "dataset", "duration", "sequence_seed", "map", "reinit", "seed", "start", "end",
      "snapshot_at", "out"},
     &RunTrack});

}  // namespace app
}  // namespace evtrack
