#include "core/io/tum.h"

#include <climits>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/time.h"

namespace evtrack {

namespace {
bool SplitNumbers(const std::string& line, std::vector<std::string>* fields) {
  fields->clear();
  std::istringstream ss(line);
  std::string tok;
  while (ss >> tok) fields->push_back(tok);
  return true;
}
bool ParseDouble(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*v);
}
// A decimal number of `ns_per_unit` units -> ns, exactly (rounded to the ns
// past the unit's digits); false if it is not a plain decimal or overflows.
bool ParseStampToNs(const std::string& s, int64_t ns_per_unit, int64_t* t_ns) {
  if (ns_per_unit == kNsPerSec) return ParseSecToNs(s, t_ns);
  size_t k = 0;
  const bool neg = !s.empty() && s[0] == '-';
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) ++k;
  int64_t whole = 0;
  bool digits = false;
  for (; k < s.size() && s[k] >= '0' && s[k] <= '9'; ++k, digits = true) {
    if (whole > (INT64_MAX / ns_per_unit - 9) / 10) return false;
    whole = whole * 10 + (s[k] - '0');
  }
  int64_t frac_ns = 0;
  if (k < s.size() && s[k] == '.') {
    int64_t scale = ns_per_unit;  // ns of the current decimal place * 10
    bool round_up = false, first_dropped = true;
    for (++k; k < s.size() && s[k] >= '0' && s[k] <= '9'; ++k, digits = true) {
      if (scale >= 10) {
        scale /= 10;
        frac_ns += (s[k] - '0') * scale;
      } else if (first_dropped) {
        round_up = s[k] >= '5';
        first_dropped = false;
      }
    }
    if (round_up) ++frac_ns;
  }
  if (!digits || k != s.size()) return false;
  const int64_t v = whole * ns_per_unit + frac_ns;
  *t_ns = neg ? -v : v;
  return true;
}
}  // namespace

Status ReadTum(const std::string& path, Trajectory* traj, bool allow_unsorted, int64_t ns_per_stamp_unit) {
  std::ifstream f(path);
  if (!f) return Status::Error(path + ": cannot open file");
  Trajectory out;
  std::string line;
  std::vector<std::string> fields;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    for (char& c : line)
      if (c == ',') c = ' ';
    SplitNumbers(line, &fields);
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (fields.size() != 8)
      return Status::Error(where + "expected 8 columns (t tx ty tz qx qy qz qw), got " +
                           std::to_string(fields.size()));
    int64_t t_ns;
    if (!ParseStampToNs(fields[0], ns_per_stamp_unit, &t_ns))
      return Status::Error(where + "bad timestamp '" + fields[0] + "'");
    double v[7];
    for (int i = 0; i < 7; ++i)
      if (!ParseDouble(fields[i + 1], &v[i]))
        return Status::Error(where + "column " + std::to_string(i + 2) + " is not a finite number: '" +
                             fields[i + 1] + "'");
    Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (q.norm() < 1e-9) return Status::Error(where + "zero quaternion");
    if (!out.empty() && t_ns <= out.poses().back().t_ns && !allow_unsorted)
      return Status::Error(where + "timestamp " + fields[0] + " does not increase");
    out.Append(t_ns, SE3(q.normalized(), Eigen::Vector3d(v[0], v[1], v[2])));
  }
  if (f.bad()) return Status::Error(path + ": read error");
  if (allow_unsorted) out.SortByTime();
  *traj = std::move(out);
  return Status::Ok();
}

Status WriteTum(const std::string& path, const Trajectory& traj, const std::string& header_comment) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return Status::Error(path + ": cannot open for writing");
  std::fprintf(f, "# %s\n# timestamp tx ty tz qx qy qz qw\n",
               header_comment.empty() ? "T_world_cam (left camera), TUM format" : header_comment.c_str());
  for (const StampedPose& p : traj.poses()) {
    const Eigen::Vector3d& t = p.T_world_cam.translation();
    const Eigen::Quaterniond& q = p.T_world_cam.quaternion();
    std::fprintf(f, "%s %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", FormatSec9(p.t_ns).c_str(), t.x(), t.y(),
                 t.z(), q.x(), q.y(), q.z(), q.w());
  }
  const bool ok = std::fclose(f) == 0;
  return ok ? Status::Ok() : Status::Error(path + ": write failed");
}

bool LooksLikeTum(const std::string& path) {
  std::ifstream f(path);
  if (!f) return false;
  std::string line;
  std::vector<std::string> fields;
  int checked = 0;
  while (std::getline(f, line) && checked < 3) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    SplitNumbers(line, &fields);
    if (fields.size() != 8) return false;
    double v;
    for (const auto& s : fields)
      if (!ParseDouble(s, &v)) return false;
    ++checked;
  }
  return checked > 0;
}

}  // namespace evtrack
