#include "core/eval/rpg_relative_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/eval/association.h"
#include "core/eval/trajectory_error.h"
#include "core/time.h"

namespace evtrack {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// transformations.euler_from_matrix(M, 'rzyx') -> (z, y, x).
Eigen::Vector3d EulerRzyx(const Eigen::Matrix3d& M) {
  const double eps = std::numeric_limits<double>::epsilon() * 4.0;
  const double cy = std::sqrt(M(0, 0) * M(0, 0) + M(1, 0) * M(1, 0));
  if (cy > eps)
    return Eigen::Vector3d(std::atan2(M(1, 0), M(0, 0)), std::atan2(-M(2, 0), cy),
                           std::atan2(M(2, 1), M(2, 2)));
  return Eigen::Vector3d(0.0, std::atan2(-M(2, 0), cy), std::atan2(-M(1, 2), M(1, 1)));
}

Eigen::Matrix4d Rigid(const SE3& T) { return T.matrix(); }

}  // namespace

RpgStatistics ComputeRpgStatistics(const std::vector<double>& v) {
  RpgStatistics s;
  if (v.empty()) return s;
  const double n = static_cast<double>(v.size());
  double sum = 0, sum2 = 0;
  for (double x : v) sum += x, sum2 += x * x;
  s.rmse = std::sqrt(sum2 / n);
  s.mean = sum / n;
  double var = 0;
  for (double x : v) var += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(var / n);
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const size_t k = sorted.size();
  s.median = k % 2 ? sorted[k / 2] : 0.5 * (sorted[k / 2 - 1] + sorted[k / 2]);
  s.min = sorted.front();
  s.max = sorted.back();
  s.num_samples = k;
  return s;
}

bool RpgRelativeErrorOptions::Check(std::string* why) const {
  for (double d : distances_m) {
    if (!(d > 0) || !std::isfinite(d)) {
      *why = "relative-error distances must be positive (got " + std::to_string(d) + ")";
      return false;
    }
  }
  if (!(max_dt_s > 0)) {
    *why = "max-dt must be positive";
    return false;
  }
  if (end_ns < start_ns) {
    *why = "end time is before start time";
    return false;
  }
  return true;
}

std::vector<double> RpgDefaultDistances(double length_m) {
  std::vector<double> d;
  for (double pct : {0.1, 0.2, 0.3, 0.4, 0.5}) d.push_back(std::trunc(pct * length_m * 100.0) / 100.0);
  return d;
}

Status ComputeRpgRelativeErrors(const Trajectory& gt, const Trajectory& est, const RpgRelativeErrorOptions& o,
                                RpgRelativeErrorResult* out) {
  std::string why;
  if (!o.Check(&why)) return Status::Error(why);
  if (!gt.IsSorted()) return Status::Error("ground-truth stamps are not strictly increasing");
  if (!est.IsSorted()) return Status::Error("estimated stamps are not strictly increasing");
  RpgRelativeErrorResult r;
  // 1. Association, then the window on ground-truth stamps.
  const std::vector<PoseMatch> all = AssociatePoses(est, gt, SecToNs(o.max_dt_s), AssociationRule::kUnique);
  std::vector<PoseMatch> m;
  for (const PoseMatch& pm : all) {
    const int64_t t = gt[pm.gt_index].t_ns;
    if (t >= o.start_ns && t <= o.end_ns) m.push_back(pm);
  }
  r.matched_poses = m.size();
  if (m.size() < 3)
    return Status::Error(
        "only " + std::to_string(m.size()) +
        " estimated pose(s) match the ground truth inside the evaluation window; at least 3 are "
        "needed");
  // 2. Length of the raw ground truth in the window.
  const Eigen::Vector3d* prev = nullptr;
  for (const StampedPose& p : gt.poses()) {
    if (p.t_ns < o.start_ns || p.t_ns > o.end_ns) continue;
    if (prev) r.gt_length_m += (p.T_world_cam.translation() - *prev).norm();
    prev = &p.T_world_cam.translation();
  }
  // Alignment (its scale only).
  std::vector<Eigen::Vector3d> p_gt, p_est;
  for (const PoseMatch& pm : m) {
    p_gt.push_back(gt[pm.gt_index].T_world_cam.translation());
    p_est.push_back(est[pm.est_index].T_world_cam.translation());
  }
  Similarity3 align;
  EVTRACK_RETURN_IF_ERROR(AlignPositions(o.align, p_gt, p_est, &align));
  r.scale = align.scale;
  // 3. Travelled distance of the matched ground truth.
  std::vector<double> acc(m.size(), 0.0);
  for (size_t i = 1; i < m.size(); ++i) acc[i] = acc[i - 1] + (p_gt[i] - p_gt[i - 1]).norm();
  const std::vector<double> distances =
      o.distances_m.empty() ? RpgDefaultDistances(r.gt_length_m) : o.distances_m;
  for (double dist : distances) {
    RpgRelativeError e;
    e.distance_m = dist;
    std::vector<long> ends;
    for (long j : ComparisonIndices(acc, dist, 0.2 * dist))
      if (j >= 0) ends.push_back(j);
    std::vector<double> trans, trans_perc, rot, rot_per_m, yaw, gravity;
    if (ends.size() >= 2) {
      for (size_t k = 0; k < ends.size(); ++k) {
        const size_t j = static_cast<size_t>(ends[k]);
        const Eigen::Matrix4d T_c1 = Rigid(est[m[k].est_index].T_world_cam);
        const Eigen::Matrix4d T_c2 = Rigid(est[m[j].est_index].T_world_cam);
        Eigen::Matrix4d T_c1_c2 = T_c1.inverse() * T_c2;
        T_c1_c2.block<3, 1>(0, 3) *= r.scale;
        const Eigen::Matrix4d T_m1 = Rigid(gt[m[k].gt_index].T_world_cam);
        const Eigen::Matrix4d T_m2 = Rigid(gt[m[j].gt_index].T_world_cam);
        const Eigen::Matrix4d T_m1_m2 = T_m1.inverse() * T_m2;
        const Eigen::Matrix4d T_err_c2 = T_m1_m2.inverse() * T_c1_c2;
        Eigen::Matrix4d R_c2 = Eigen::Matrix4d::Identity();
        R_c2.block<3, 3>(0, 0) = T_c2.block<3, 3>(0, 0);
        const Eigen::Matrix4d E = R_c2 * T_err_c2 * R_c2.inverse();
        const double tn = E.block<3, 1>(0, 3).norm();
        trans.push_back(tn);
        trans_perc.push_back(tn / dist * 100.0);
        const Eigen::Vector3d ypr = EulerRzyx(E.block<3, 3>(0, 0));
        const double angle =
            std::acos(std::min(1.0, std::max(-1.0, (E.block<3, 3>(0, 0).trace() - 1.0) / 2.0))) * kRadToDeg;
        rot.push_back(angle);
        yaw.push_back(std::abs(ypr[0]) * kRadToDeg);
        gravity.push_back(std::sqrt(ypr[1] * ypr[1] + ypr[2] * ypr[2]) * kRadToDeg);
        rot_per_m.push_back(angle / dist);
      }
    }
    e.trans = ComputeRpgStatistics(trans);
    e.trans_perc = ComputeRpgStatistics(trans_perc);
    e.rot = ComputeRpgStatistics(rot);
    e.rot_deg_per_m = ComputeRpgStatistics(rot_per_m);
    e.yaw = ComputeRpgStatistics(yaw);
    e.gravity = ComputeRpgStatistics(gravity);
    r.per_distance.push_back(e);
  }
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace evtrack
