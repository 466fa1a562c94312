#include "solvers/study/plots.h"

#include <filesystem>
#include <map>

#include "core/io/tum.h"
#include "solvers/study/process.h"

namespace evtrack {

namespace fs = std::filesystem;

Status WritePlotIndex(const SweepConfig& c, const std::string& out_dir, const std::vector<StudyRun>& results,
                      const std::vector<Trajectory>& gts, std::string* index_path) {
  const fs::path plots = fs::path(out_dir) / "plots";
  std::error_code ec;
  fs::create_directories(plots, ec);
  if (ec) return Status::Error(plots.string() + ": cannot create folder: " + ec.message());
  nlohmann::json index;
  index["sweep"] = c.name;
  index["out"] = fs::absolute(plots).string();
  nlohmann::json seqs = nlohmann::json::array();
  for (size_t si = 0; si < c.sequences.size(); ++si) {
    const SweepSequence& s = c.sequences[si];
    const std::string label = SafeLabel(s.name);
    const fs::path dir = plots / label;
    fs::create_directories(dir, ec);
    nlohmann::json js;
    js["name"] = s.name;
    js["label"] = label;
    if (si < gts.size() && !gts[si].empty()) {
      const std::string gt_path = (dir / "groundtruth.txt").string();
      EVTRACK_RETURN_IF_ERROR(WriteTum(gt_path, gts[si]));
      js["groundtruth"] = fs::absolute(gt_path).string();
    }
    // First finished trial per column, in sweep order.
    std::map<std::string, const StudyRun*> first;
    std::vector<std::string> order;
    for (const StudyRun& r : results) {
      if (r.sequence != s.name) continue;
      auto it = first.find(r.column);
      if (it == first.end()) order.push_back(r.column);
      if (it == first.end() || r.trial < it->second->trial) first[r.column] = &r;
    }
    nlohmann::json runs = nlohmann::json::array();
    nlohmann::json snaps = nlohmann::json::array();
    for (const std::string& col : order) {
      const StudyRun& r = *first[col];
      const fs::path run = fs::path(out_dir) / r.rel_dir;
      nlohmann::json jr = {{"column", r.column}, {"trial", r.trial}, {"failed", r.failed}};
      if (fs::exists(run / "trajectory_aligned.txt", ec))
        jr["trajectory"] = fs::absolute(run / "trajectory_aligned.txt").string();
      if (fs::exists(run / "frames.csv", ec)) jr["frames_csv"] = fs::absolute(run / "frames.csv").string();
      if (r.lambda_known) jr["lambda_th"] = r.lambda_th;
      if (r.evaluated) jr["ate_cm"] = 100 * r.errors.ate_rmse_m;
      runs.push_back(jr);
      // Snapshot PNGs anywhere in the run folder.
      if (fs::exists(run, ec)) {
        for (auto it = fs::recursive_directory_iterator(run, ec); it != fs::recursive_directory_iterator();
             it.increment(ec)) {
          if (ec) break;
          if (!it->is_regular_file() || it->path().extension() != ".png") continue;
          const fs::path dst_dir = dir / "snapshots";
          fs::create_directories(dst_dir, ec);
          const fs::path dst = dst_dir / (SafeLabel(r.column) + "_" + it->path().filename().string());
          fs::copy_file(it->path(), dst, fs::copy_options::overwrite_existing, ec);
          if (!ec) snaps.push_back({{"column", r.column}, {"path", fs::absolute(dst).string()}});
        }
      }
    }
    js["runs"] = runs;
    js["snapshots"] = snaps;
    seqs.push_back(js);
  }
  index["sequences"] = seqs;
  *index_path = (plots / "index.json").string();
  return WriteFileAtomic(*index_path, index.dump(2) + "\n");
}

int RunPlotScript(const std::string& python, const std::string& script, const std::string& index_path,
                  const std::string& log_path) {
  return RunProcess({python, script, index_path}, log_path);
}

}  // namespace evtrack
