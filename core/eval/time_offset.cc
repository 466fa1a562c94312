#include "core/eval/time_offset.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/time.h"

namespace evtrack {

namespace {

constexpr int64_t kMaxCandidates = 2000001;  // e.g. +-100 ms at 0.1 us

// True if t lies inside the ground truth and a ground-truth stamp is closer
// than max_dt_ns (the unique association's strict rule).
bool Usable(const Trajectory& gt, int64_t t_ns, int64_t max_dt_ns) {
  if (t_ns < gt.t_begin_ns() || t_ns > gt.t_end_ns()) return false;
  const auto& p = gt.poses();
  auto it =
      std::lower_bound(p.begin(), p.end(), t_ns, [](const StampedPose& a, int64_t v) { return a.t_ns < v; });
  int64_t nearest = it->t_ns - t_ns;  // it != end: t_ns <= t_end
  if (it != p.begin()) nearest = std::min(nearest, t_ns - (it - 1)->t_ns);
  return nearest < max_dt_ns;
}

}  // namespace

bool TimeOffsetOptions::Check(std::string* why) const {
  if (!(range_s > 0) || !std::isfinite(range_s)) {
    *why = "time-offset-range must be a positive number of seconds";
    return false;
  }
  if (!(resolution_s > 0) || !std::isfinite(resolution_s) || resolution_s > range_s) {
    *why = "time-offset-resolution must be a positive number of seconds, at most time-offset-range";
    return false;
  }
  if (2 * std::floor(range_s / resolution_s + 1e-9) + 1 > static_cast<double>(kMaxCandidates)) {
    *why = "time-offset-range / time-offset-resolution gives more than " + std::to_string(kMaxCandidates) +
           " candidate offsets";
    return false;
  }
  if (resolution_s < 1e-9) {
    *why = "time-offset-resolution must be at least 1 ns";
    return false;
  }
  return true;
}

void TimeOffsetFitToJson(const TimeOffsetFit& fit, nlohmann::json* j) {
  (*j)["time_offset_s"] = fit.time_offset_s;
  (*j)["ate_rmse_m_at_offset"] = fit.ate_rmse_m_at_offset;
  (*j)["ate_rmse_m_at_zero_offset"] = fit.ate_rmse_m_at_zero;
  (*j)["time_offset_poses"] = fit.poses;
  (*j)["time_offset_at_bound"] = fit.at_bound;
}

TimeOffsetFit TimeOffsetFitFromJson(const nlohmann::json& j) {
  TimeOffsetFit fit;
  fit.time_offset_s = j.at("time_offset_s").get<double>();
  fit.ate_rmse_m_at_offset = j.at("ate_rmse_m_at_offset").get<double>();
  fit.ate_rmse_m_at_zero = j.at("ate_rmse_m_at_zero_offset").get<double>();
  fit.poses = j.at("time_offset_poses").get<size_t>();
  fit.at_bound = j.at("time_offset_at_bound").get<bool>();
  return fit;
}

Status FitTimeOffset(const Trajectory& gt, const Trajectory& est, AlignmentMethod align, double max_dt_s,
                     size_t min_poses, const TimeOffsetOptions& o, TimeOffsetFit* out) {
  std::string why;
  if (!o.Check(&why)) return Status::Error(why);
  if (!(max_dt_s > 0)) return Status::Error("time offset: max-dt must be positive");
  if (!gt.IsSorted() || gt.empty()) return Status::Error("time offset: ground truth empty or unsorted");
  if (!est.IsSorted()) return Status::Error("time offset: estimated stamps are not strictly increasing");
  const int64_t n = static_cast<int64_t>(std::floor(o.range_s / o.resolution_s + 1e-9));
  std::vector<int64_t> offsets_ns;
  offsets_ns.reserve(static_cast<size_t>(2 * n + 1));
  for (int64_t k = -n; k <= n; ++k)
    offsets_ns.push_back(std::llround(static_cast<double>(k) * o.resolution_s * 1e9));
  const int64_t max_dt_ns = SecToNs(max_dt_s);

  // The poses usable at every candidate offset.
  std::vector<size_t> use;
  for (size_t i = 0; i < est.size(); ++i) {
    bool ok = true;
    for (int64_t d : offsets_ns)
      if (!Usable(gt, est[i].t_ns - d, max_dt_ns)) {
        ok = false;
        break;
      }
    if (ok) use.push_back(i);
  }
  if (use.size() < min_poses) {
    char buf[320];
    std::snprintf(buf, sizeof(buf),
                  "time offset: only %zu of %zu estimated poses have ground truth (a pose within max-dt "
                  "%.6g s) at every offset in +-%.6g s; at least %zu are needed (narrow "
                  "time-offset-range?)",
                  use.size(), est.size(), max_dt_s, o.range_s, min_poses);
    return Status::Error(buf);
  }

  std::vector<Eigen::Vector3d> p_est(use.size()), p_gt(use.size());
  for (size_t k = 0; k < use.size(); ++k) p_est[k] = est[use[k]].T_world_cam.translation();
  TimeOffsetFit fit;
  fit.poses = use.size();
  fit.candidates = offsets_ns.size();
  double best = std::numeric_limits<double>::infinity();
  size_t best_k = 0;
  for (size_t c = 0; c < offsets_ns.size(); ++c) {
    for (size_t k = 0; k < use.size(); ++k) {
      SE3 T;
      const bool inside = gt.Interpolate(est[use[k]].t_ns - offsets_ns[c], &T);
      CHECK(inside);  // checked above
      p_gt[k] = T.translation();
    }
    Similarity3 a;
    double rmse = 0;
    EVTRACK_RETURN_IF_ERROR(AlignedTranslationRmse(align, p_gt, p_est, &a, &rmse));
    if (offsets_ns[c] == 0) fit.ate_rmse_m_at_zero = rmse;
    if (rmse < best) {
      best = rmse;
      best_k = c;
    }
  }
  fit.time_offset_s = NsToSec(offsets_ns[best_k]);
  fit.ate_rmse_m_at_offset = best;
  fit.at_bound = best_k == 0 || best_k + 1 == offsets_ns.size();
  *out = fit;
  return Status::Ok();
}

}  // namespace evtrack
