#include "solvers/frame_record.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "core/time.h"

namespace evtrack {

namespace {

std::string NoCommas(std::string s) {
  std::replace(s.begin(), s.end(), ',', ';');
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}
std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}
std::string Pose(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9f", v);
  return buf;
}
bool ParseDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *v = std::strtod(s.c_str(), &end);
  return errno == 0 && *end == '\0';
}
bool ParseInt(const std::string& s, int* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0' || x < INT32_MIN || x > INT32_MAX) return false;
  *v = static_cast<int>(x);
  return true;
}
bool ParseBool(const std::string& s, bool* v) {
  if (s == "1" || s == "true") return *v = true, true;
  if (s == "0" || s == "false") return *v = false, true;
  return false;
}

// One column: its name, how to print a record's cell, how to parse it back.
// Pose columns (pose_index 0..6 = tx ty tz qx qy qz qw) are parsed together
// by ReadFramesCsv, since a rotation needs all four quaternion cells.
struct Column {
  std::string name;
  std::function<std::string(const FrameRecord&)> get;
  std::function<bool(const std::string&, FrameRecord*)> set;  // false: malformed
  int pose_index = -1;
};

template <typename T>
Column NumCol(const char* name, T FrameRecord::*field) {
  return {name,
          [field](const FrameRecord& r) {
            if constexpr (std::is_same_v<T, double>)
              return Num(r.*field);
            else
              return std::to_string(r.*field);
          },
          [field](const std::string& s, FrameRecord* r) {
            if constexpr (std::is_same_v<T, double>)
              return ParseDouble(s, &(r->*field));
            else
              return ParseInt(s, &(r->*field));
          }};
}
Column StrCol(const char* name, std::string FrameRecord::*field) {
  return {name, [field](const FrameRecord& r) { return NoCommas(r.*field); },
          [field](const std::string& s, FrameRecord* r) {
            r->*field = s;
            return true;
          }};
}
Column BoolCol(const char* name, bool FrameRecord::*field) {
  return {name, [field](const FrameRecord& r) { return std::string(r.*field ? "1" : "0"); },
          [field](const std::string& s, FrameRecord* r) { return ParseBool(s, &(r->*field)); }};
}
// Pose components: translation k = 0..2, quaternion k = 3..6 (x, y, z, w).
Column PoseCol(const char* name, int k) {
  return {name,
          [k](const FrameRecord& r) {
            const Eigen::Vector3d& t = r.T_world_cam.translation();
            const Eigen::Quaterniond& q = r.T_world_cam.quaternion();
            const double v[7] = {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
            return Pose(v[k]);
          },
          nullptr, k};
}

const std::vector<Column>& Columns() {
  static const std::vector<Column> cols = {
      {"t", [](const FrameRecord& r) { return FormatSec9(r.t_ns); },
       [](const std::string& s, FrameRecord* r) { return ParseSecToNs(s, &r->t_ns); }},
      StrCol("representation", &FrameRecord::representation),
      StrCol("lambda_mode", &FrameRecord::lambda_mode),
      NumCol("lambda", &FrameRecord::lambda),
      NumCol("lambda_canonical", &FrameRecord::lambda_canonical),
      NumCol("lambda_esvo", &FrameRecord::lambda_esvo),
      NumCol("iterations", &FrameRecord::iterations),
      NumCol("cost_initial", &FrameRecord::cost_initial),
      NumCol("cost_final", &FrameRecord::cost_final),
      NumCol("points_map", &FrameRecord::points_map),
      NumCol("points_sampled", &FrameRecord::points_sampled),
      NumCol("points_valid", &FrameRecord::points_valid),
      NumCol("points_inlier", &FrameRecord::points_inlier),
      NumCol("ts_build_ms", &FrameRecord::ts_build_ms),
      NumCol("em_build_ms", &FrameRecord::em_build_ms),
      NumCol("degeneracy_ms", &FrameRecord::degeneracy_ms),
      NumCol("solve_ms", &FrameRecord::solve_ms),
      BoolCol("map_updated", &FrameRecord::map_updated),
      NumCol("map_ms", &FrameRecord::map_ms),
      StrCol("termination", &FrameRecord::termination),
      BoolCol("lost", &FrameRecord::lost),
      StrCol("lost_reason", &FrameRecord::lost_reason),
      {"stamp", [](const FrameRecord& r) { return FormatSec9(r.stamp_ns); },
       [](const std::string& s, FrameRecord* r) { return ParseSecToNs(s, &r->stamp_ns); }},
      PoseCol("tx", 0),
      PoseCol("ty", 1),
      PoseCol("tz", 2),
      PoseCol("qx", 3),
      PoseCol("qy", 4),
      PoseCol("qz", 5),
      PoseCol("qw", 6),
  };
  return cols;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

Trajectory ReportedTrajectory(const std::vector<FrameRecord>& frames) {
  std::vector<StampedPose> poses;
  poses.reserve(frames.size());
  for (const FrameRecord& r : frames) poses.push_back({r.stamp_ns, r.T_world_cam});
  std::stable_sort(poses.begin(), poses.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.t_ns < b.t_ns; });
  poses.erase(std::unique(poses.begin(), poses.end(),
                          [](const StampedPose& a, const StampedPose& b) { return a.t_ns == b.t_ns; }),
              poses.end());
  return Trajectory(std::move(poses));
}

const std::vector<std::string>& FrameCsvColumns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Column& c : Columns()) n.push_back(c.name);
    return n;
  }();
  return names;
}

void WriteFrameCsvHeader(std::ostream& out) {
  const std::vector<std::string>& n = FrameCsvColumns();
  for (size_t i = 0; i < n.size(); ++i) out << (i ? "," : "") << n[i];
  out << '\n';
}

void WriteFrameCsvRow(const FrameRecord& r, std::ostream& out) {
  const std::vector<Column>& cols = Columns();
  for (size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i].get(r);
  out << '\n';
}

Status ReadFramesCsv(const std::string& path, std::vector<FrameRecord>* frames) {
  frames->clear();
  std::ifstream f(path);
  if (!f) return Status::Error(path + ": cannot open file");
  std::string line;
  if (!std::getline(f, line)) return Status::Error(path + ": empty file (expected the frames.csv header)");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = SplitCsv(line);
  std::map<std::string, size_t> where;
  for (size_t i = 0; i < header.size(); ++i) where[header[i]] = i;
  const std::vector<Column>& cols = Columns();
  std::vector<size_t> idx(cols.size());
  for (size_t c = 0; c < cols.size(); ++c) {
    auto it = where.find(cols[c].name);
    if (it == where.end()) return Status::Error(path + ": column '" + cols[c].name + "' is missing");
    idx[c] = it->second;
  }
  int line_no = 1;
  while (std::getline(f, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsv(line);
    if (cells.size() != header.size())
      return Status::Error(path + ":" + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                           " columns, the header has " + std::to_string(header.size()));
    FrameRecord r;
    double pose[7];
    for (size_t c = 0; c < cols.size(); ++c) {
      const std::string& cell = cells[idx[c]];
      const int k = cols[c].pose_index;
      const bool ok = k >= 0 ? ParseDouble(cell, &pose[k]) && std::isfinite(pose[k]) : cols[c].set(cell, &r);
      if (!ok)
        return Status::Error(path + ":" + std::to_string(line_no) + ": column '" + cols[c].name +
                             "': malformed value '" + cell + "'");
    }
    Eigen::Quaterniond q(pose[6], pose[3], pose[4], pose[5]);
    if (!(q.norm() > 0.5))
      return Status::Error(path + ":" + std::to_string(line_no) + ": columns qx..qw: not a rotation");
    r.T_world_cam = SE3(q.normalized(), Eigen::Vector3d(pose[0], pose[1], pose[2]));
    frames->push_back(std::move(r));
  }
  return Status::Ok();
}

}  // namespace evtrack
