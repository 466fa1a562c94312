// evtrack convert PATH --out DIR [--start S] [--end S] [--dataset X.yaml] [--json]
// Writes any readable input (or a time slice of it) in the project's
// sequence format; a thin wrapper around WriteSequenceFolder (which streams).
#include <dirent.h>
#include <sys/stat.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "core/io/dvs_bag_export.h"
#include "core/io/evtrack_format.h"
#include "core/io/sequence.h"
#include "core/time.h"

namespace evtrack {
namespace app {
namespace {

bool IsBagPath(const std::string& p) { return p.size() > 4 && p.substr(p.size() - 4) == ".bag"; }

// Writes a dvs_msgs bag (no calibration needed) and prints what it wrote.
int ConvertToBag(const Sequence& seq, const std::string& input, int64_t t0, int64_t t1) {
  struct stat st;
  if (stat(FLAGS_out.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    return Fail("convert", FLAGS_out + ": exists and is not a file; refusing to write a bag there");
  Status s = WriteDvsBag(seq, FLAGS_out, t0, t1);
  if (!s.ok()) return Fail("convert", s.message());
  std::unique_ptr<Sequence> written;
  s = OpenSequence(FLAGS_out, SequenceOpenOptions(), &written);
  if (!s.ok()) return Fail("convert", "the written bag does not read back: " + s.message());
  if (FLAGS_json) {
    nlohmann::json j = {{"input", input},
                        {"format", seq.format()},
                        {"out", FLAGS_out},
                        {"out_format", "rosbag"},
                        {"t_begin_s", FormatSec9(written->t_begin_ns())},
                        {"duration_s", NsToSec(written->t_end_ns() - written->t_begin_ns())},
                        {"stereo", written->has_right()}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf(
        "%s (%s) -> %s (dvs_msgs/EventArray bag)\n  duration:     %.3f s from %s s\n  stereo:       %s\n",
        input.c_str(), seq.format().c_str(), FLAGS_out.c_str(),
        NsToSec(written->t_end_ns() - written->t_begin_ns()), FormatSec9(written->t_begin_ns()).c_str(),
        written->has_right() ? "yes" : "no");
  }
  return 0;
}

int RunConvert(const std::vector<std::string>& args) {
  if (args.size() != 1)
    return Fail("convert", "expected exactly one input PATH (see evtrack convert --help)");
  if (FLAGS_out.empty()) return Fail("convert", "--out DIR is required");
  const bool to_bag = IsBagPath(FLAGS_out);
  if (!to_bag && !SafeToWriteSequenceFolder(FLAGS_out))
    return Fail("convert",
                FLAGS_out + ": exists and is neither empty nor a sequence folder; refusing to write into it");
  if (FLAGS_start != -1 && FLAGS_start < 0) return Fail("convert", "--start must be >= 0 seconds");
  if (FLAGS_end != -1 && FLAGS_end < 0) return Fail("convert", "--end must be >= 0 seconds");
  if (FLAGS_start >= 0 && FLAGS_end >= 0 && FLAGS_end <= FLAGS_start)
    return Fail("convert", "--end must be after --start");
  std::unique_ptr<Sequence> seq;
  SequenceOpenOptions opts;
  opts.dataset_config = FLAGS_dataset;
  Status s = OpenSequence(args[0], opts, &seq);
  if (!s.ok()) return Fail("convert", s.message());
  const int64_t t0 = FLAGS_start >= 0 ? seq->t_begin_ns() + SecToNs(FLAGS_start) : seq->t_begin_ns();
  const int64_t t1 = FLAGS_end >= 0 ? seq->t_begin_ns() + SecToNs(FLAGS_end) : INT64_MAX;
  if (t0 > seq->t_end_ns())
    return Fail("convert", "--start " + std::to_string(FLAGS_start) + " s is after the end of the input (" +
                               std::to_string(NsToSec(seq->t_end_ns() - seq->t_begin_ns())) + " s)");
  if (to_bag) return ConvertToBag(*seq, args[0], t0, t1);
  const Status rig_ok = seq->rig().Check();
  if (!rig_ok.ok())
    return Fail("convert",
                args[0] + ": no usable calibration (" + rig_ok.message() +
                    "): pass --dataset configs/datasets/X.yaml (or write a .bag, which needs none)");
  s = WriteSequenceFolder(*seq, FLAGS_out, t0, t1);
  if (!s.ok()) return Fail("convert", s.message());
  std::unique_ptr<Sequence> written;
  s = OpenSequenceFolder(FLAGS_out, &written);
  if (!s.ok()) return Fail("convert", "the written folder does not read back: " + s.message());
  const Trajectory* gt = written->groundtruth();
  if (FLAGS_json) {
    nlohmann::json j = {{"input", args[0]},
                        {"format", seq->format()},
                        {"out", FLAGS_out},
                        {"t_begin_s", FormatSec9(written->t_begin_ns())},
                        {"duration_s", NsToSec(written->t_end_ns() - written->t_begin_ns())},
                        {"stereo", written->has_right()},
                        {"groundtruth_poses", gt ? gt->size() : 0},
                        {"depth", written->has_depth()}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf(
        "%s (%s) -> %s\n  duration:     %.3f s from %s s\n  stereo:       %s\n  ground truth: %zu poses\n"
        "  depth:        %s\n",
        args[0].c_str(), seq->format().c_str(), FLAGS_out.c_str(),
        NsToSec(written->t_end_ns() - written->t_begin_ns()), FormatSec9(written->t_begin_ns()).c_str(),
        written->has_right() ? "yes" : "no", gt ? gt->size() : size_t{0},
        written->has_depth() ? "yes" : "no");
  }
  return 0;
}

}  // namespace

EVTRACK_REGISTER_COMMAND(
    kConvert,
    {"convert",
     "writes any readable input (or a time slice of it) in the project's sequence format",
     "evtrack convert PATH --out DIR|X.bag [--start S] [--end S] [--dataset configs/datasets/X.yaml] "
     "[--json]\n\n"
     "PATH: a ROS bag, an MVSEC, DSEC, TUM-VIE or M3ED HDF5 file, a Prophesee .raw file, a\n"
     "DV .aedat4 file, an Event Camera Dataset folder, a sequence folder or a built-in name\n"
     "(what evtrack info reads). --start/--end: seconds from the beginning of the input.\n"
     "DIR must be missing, empty or a sequence folder (then rewritten); the project's\n"
     "format needs a calibration (--dataset for bare files: calibration.file, e.g. a\n"
     "Kalibr camchain; ground truth with groundtruth.file and time_offset_s).\n"
     "--out X.bag writes a ROS bag instead: dvs_msgs/EventArray on /davis/left/events\n"
     "(and /davis/right/events), 1 ms per message, camera_info if calibrated, ground truth\n"
     "as geometry_msgs/PoseStamped on /groundtruth/pose (for ESVO and other ROS tools).",
     {"out", "start", "end", "dataset"},
     &RunConvert});

}  // namespace app
}  // namespace evtrack
