// evtrack info PATH: summarises a TUM trajectory or any readable sequence.
#include <sys/stat.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "core/io/sequence.h"
#include "core/io/tum.h"
#include "core/progress.h"
#include "core/time.h"

namespace evtrack {
namespace app {
namespace {

bool IsDirectory(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

int InfoTum(const std::string& path) {
  Trajectory traj;
  const Status s = ReadTum(path, &traj);
  if (!s.ok()) return Fail("info", s.message());
  if (FLAGS_json) {
    nlohmann::json j = {{"format", "tum"},
                        {"poses", traj.size()},
                        {"duration_s", traj.DurationSec()},
                        {"path_length_m", traj.PathLengthM()}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("%s: TUM trajectory\n  poses:       %zu\n  duration:    %.3f s\n  path length: %.3f m\n",
                path.c_str(), traj.size(), traj.DurationSec(), traj.PathLengthM());
    if (!traj.empty())
      std::printf("  time range:  %s .. %s s\n", FormatSec9(traj.t_begin_ns()).c_str(),
                  FormatSec9(traj.t_end_ns()).c_str());
  }
  return 0;
}

Status CountEvents(const Sequence& seq, CameraSide side, EventCounts* c) {
  if (seq.KnownEventCounts(side, c)) return Status::Ok();
  std::unique_ptr<EventSource> src;
  EVTRACK_RETURN_IF_ERROR(seq.OpenEvents(side, &src));
  const int64_t step = kNsPerSec / 2;
  const int64_t t0 = seq.t_begin_ns(), t1 = seq.t_end_ns();
  ProgressBar bar(side == CameraSide::kLeft ? "counting left events" : "counting right events",
                  std::max<int64_t>(1, (t1 - t0) / step + 1));
  // Chunks jump over stretches without events: the work follows the file's
  // size, not its time span (a stray stamp years ahead costs one step).
  return ForEachEventChunk(src.get(), t0, step, [&](const EventStream& chunk) {
    c->total += chunk.size();
    const size_t pos = chunk.CountPositive();
    c->positive += pos;
    c->negative += chunk.size() - pos;
    bar.Update(std::min<int64_t>((t1 - t0) / step + 1, (chunk.t_back_ns() - t0) / step + 1));
    return Status::Ok();
  });
}

int InfoSequence(const std::string& path) {
  std::unique_ptr<Sequence> seq;
  SequenceOpenOptions opts;
  opts.dataset_config = FLAGS_dataset;
  opts.duration_s = FLAGS_duration;
  opts.seed = FLAGS_seed;
  Status s = OpenSequence(path, opts, &seq);
  if (!s.ok()) return Fail("info", s.message());
  EventCounts left, right, all;
  s = CountEvents(*seq, CameraSide::kLeft, &left);
  if (s.ok() && seq->has_right()) s = CountEvents(*seq, CameraSide::kRight, &right);
  if (!s.ok()) return Fail("info", s.message());
  all.total = left.total + right.total;
  all.positive = left.positive + right.positive;
  all.negative = left.negative + right.negative;
  const double duration = NsToSec(seq->t_end_ns() - seq->t_begin_ns());
  const Trajectory* gt = seq->groundtruth();
  const PinholeCamera& cam = seq->rig().left;
  if (FLAGS_json) {
    nlohmann::json j;
    j["format"] = seq->format();
    j["name"] = seq->name();
    j["duration_s"] = duration;
    j["t_begin_s"] = NsToSec(seq->t_begin_ns());
    j["width"] = cam.width;
    j["height"] = cam.height;
    j["events"] = {{"total", all.total}, {"positive", all.positive}, {"negative", all.negative}};
    j["events_left"] = left.total;
    j["events_right"] = right.total;
    j["stereo"] = seq->has_right();
    j["groundtruth_poses"] = gt ? gt->size() : 0;
    j["depth"] = seq->has_depth();
    nlohmann::json topics = nlohmann::json::array();
    for (const TopicInfo& t : seq->topics())
      topics.push_back({{"name", t.name}, {"type", t.type}, {"messages", t.messages}});
    j["topics"] = topics;
    if (seq->trigger_count() >= 0) j["triggers"] = seq->trigger_count();
    j["notes"] = seq->notes();
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("%s: %s sequence '%s'\n", path.c_str(), seq->format().c_str(), seq->name().c_str());
  std::printf("  duration:     %.3f s (from %s s)\n", duration, FormatSec9(seq->t_begin_ns()).c_str());
  std::printf("  resolution:   %d x %d%s\n", cam.width, cam.height,
              seq->has_right() ? " (stereo)" : " (monocular)");
  std::printf("  events left:  %llu\n", static_cast<unsigned long long>(left.total));
  if (seq->has_right()) std::printf("  events right: %llu\n", static_cast<unsigned long long>(right.total));
  std::printf("  events:       %llu (%llu positive, %llu negative)\n",
              static_cast<unsigned long long>(all.total), static_cast<unsigned long long>(all.positive),
              static_cast<unsigned long long>(all.negative));
  std::printf("  ground truth: %zu poses\n", gt ? gt->size() : size_t{0});
  std::printf("  depth:        %s\n", seq->has_depth() ? "yes" : "no");
  if (seq->trigger_count() >= 0)
    std::printf("  triggers:     %lld (not counted as events)\n",
                static_cast<long long>(seq->trigger_count()));
  for (const TopicInfo& t : seq->topics())
    std::printf("  topic %-32s %-36s %llu messages\n", t.name.c_str(), t.type.c_str(),
                static_cast<unsigned long long>(t.messages));
  for (const std::string& n : seq->notes()) std::printf("  note: %s\n", n.c_str());
  return 0;
}

int RunInfo(const std::vector<std::string>& args) {
  if (args.size() != 1) return Fail("info", "expected exactly one PATH (see evtrack info --help)");
  const std::string& path = args[0];
  // A .txt file is a TUM trajectory (ECD text datasets are folders): read it
  // as such, so a malformed file is reported with the line that is wrong.
  if (path.size() > 4 && path.substr(path.size() - 4) == ".txt" && !IsDirectory(path)) return InfoTum(path);
  return InfoSequence(path);
}

}  // namespace

EVTRACK_REGISTER_COMMAND(kInfo,
                         {"info",
                          "summarises any readable input: format, counts, duration, resolution",
                          "evtrack info PATH|NAME [--dataset configs/datasets/X.yaml] [--json]\n\n"
                          "PATH: a TUM trajectory (.txt, 8 columns), a sequence folder, a ROS bag\n"
                          "(dvs_msgs, prophesee_event_msgs, event_camera_msgs), an HDF5 file (MVSEC,\n"
                          "DSEC, TUM-VIE, M3ED), a Prophesee .raw file (EVT 2.0/2.1/3.0), a DV .aedat4\n"
                          "file, an Event Camera Dataset folder, or a built-in sequence name; the\n"
                          "format is detected by content. Bare files need no calibration: the\n"
                          "resolution comes from the file; external triggers are reported apart from\n"
                          "the event counts; IMU / trigger / frame streams are listed as topics.",
                          {"dataset", "duration", "seed"},
                          &RunInfo});

}  // namespace app
}  // namespace evtrack
