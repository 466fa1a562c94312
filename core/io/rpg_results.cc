#include "core/io/rpg_results.h"

#include <cstdio>

#include "core/io/evtrack_format.h"
#include "core/io/tum.h"
#include "core/time.h"

namespace evtrack {

namespace {
Status WriteText(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return Status::Error(path + ": cannot open for writing");
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  return std::fclose(f) == 0 && ok ? Status::Ok() : Status::Error(path + ": write failed");
}
}  // namespace

Status ExportRpgResultsFolder(const std::string& dir, const Trajectory& gt, const Trajectory& est,
                              AlignmentMethod align, int64_t start_ns, int64_t end_ns) {
  EVTRACK_RETURN_IF_ERROR(MakeDirs(dir));
  EVTRACK_RETURN_IF_ERROR(
      WriteTum(dir + "/stamped_traj_estimate.txt", est, "estimate, written by evtrack eval"));
  EVTRACK_RETURN_IF_ERROR(
      WriteTum(dir + "/stamped_groundtruth.txt", gt, "ground truth, written by evtrack eval"));
  EVTRACK_RETURN_IF_ERROR(
      WriteText(dir + "/eval_cfg.yaml",
                std::string("align_type: ") + AlignmentMethodName(align) + "\nalign_num_frames: -1\n"));
  const bool has_start = start_ns != std::numeric_limits<int64_t>::min();
  const bool has_end = end_ns != std::numeric_limits<int64_t>::max();
  const std::string window = dir + "/start_end_time.yaml";
  if (has_start || has_end) {
    std::string text;
    if (has_start) text += "start_time_sec: " + FormatSec9(start_ns) + "\n";
    if (has_end) text += "end_time_sec: " + FormatSec9(end_ns) + "\n";
    EVTRACK_RETURN_IF_ERROR(WriteText(window, text));
  } else {
    std::remove(window.c_str());  // a stale window from an earlier export would crop rpg's run
  }
  return Status::Ok();
}

}  // namespace evtrack
