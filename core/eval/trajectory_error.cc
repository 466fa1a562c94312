#include "core/eval/trajectory_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/time.h"

namespace evtrack {

bool TrajectoryEvalOptions::Check(std::string* why) const {
  if (!(max_dt_s > 0) || !std::isfinite(max_dt_s)) {
    *why = "max-dt must be a positive number of seconds";
    return false;
  }
  if (rpe_delta_m <= 0 && (!(rpe_delta_s > 0) || !std::isfinite(rpe_delta_s))) {
    *why = "rpe-delta must be a positive number of seconds";
    return false;
  }
  if (!std::isfinite(rpe_delta_m)) {
    *why = "rpe-delta-m must be a finite number of metres";
    return false;
  }
  if (min_matched < 3) {
    *why = "min_matched must be at least 3";
    return false;
  }
  if (fit_time_offset && !time_offset.Check(why)) return false;
  return true;
}

std::vector<long> ComparisonIndices(const std::vector<double>& acc, double delta, double max_diff) {
  std::vector<long> out(acc.size(), -1);
  for (size_t i = 0; i < acc.size(); ++i) {
    const double target = acc[i] + delta;
    double best = max_diff;
    for (size_t j = i; j < acc.size(); ++j) {
      const double e = std::abs(acc[j] - target);
      if (e < best) {
        best = e;
        out[i] = static_cast<long>(j);
      }
      if (acc[j] - target >= best) break;  // non-decreasing: only worse from here
    }
  }
  return out;
}

Trajectory ApplyAlignment(const Trajectory& est, const Similarity3& a) {
  Trajectory out;
  for (const StampedPose& p : est.poses()) out.Append(p.t_ns, a.Apply(p.T_world_cam));
  return out;
}

Status EvaluateTrajectory(const Trajectory& gt, const Trajectory& est, const TrajectoryEvalOptions& o,
                          TrajectoryErrors* out) {
  std::string why;
  if (!o.Check(&why)) return Status::Error(why);
  if (!gt.IsSorted()) return Status::Error("ground-truth stamps are not strictly increasing");
  if (!est.IsSorted()) return Status::Error("estimated stamps are not strictly increasing");
  TrajectoryErrors r;
  r.est_poses = est.size();
  r.gt_poses = gt.size();
  const int64_t max_dt_ns = SecToNs(o.max_dt_s);
  r.matches = AssociatePoses(est, gt, max_dt_ns, o.assoc);
  r.matched_poses = r.matches.size();
  if (r.matched_poses < o.min_matched) {
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "only %zu pose(s) of the estimate (%zu poses) match the ground truth (%zu poses) within "
                  "max-dt %.6g s (%s association); at least %zu are needed",
                  r.matched_poses, est.size(), gt.size(), o.max_dt_s, AssociationRuleName(o.assoc),
                  o.min_matched);
    return Status::Error(buf);
  }
  std::vector<Eigen::Vector3d> p_gt, p_est;
  for (const PoseMatch& m : r.matches) {
    p_gt.push_back(gt[m.gt_index].T_world_cam.translation());
    p_est.push_back(est[m.est_index].T_world_cam.translation());
  }
  EVTRACK_RETURN_IF_ERROR(AlignedTranslationRmse(o.align, p_gt, p_est, &r.alignment, &r.ate_rmse_m));

  // ATE.
  double sum = 0, rot2 = 0;
  r.ate_per_pose_m.reserve(r.matched_poses);
  for (const PoseMatch& m : r.matches) {
    const SE3 T_est = r.alignment.Apply(est[m.est_index].T_world_cam);
    const SE3& T_gt = gt[m.gt_index].T_world_cam;
    const double e = (T_gt.translation() - T_est.translation()).norm();
    r.ate_per_pose_m.push_back(e);
    sum += e;
    const double ang = RotationAngle(T_est.rotation() * T_gt.rotation().transpose()) * 180.0 / M_PI;
    rot2 += ang * ang;
  }
  const double n = static_cast<double>(r.matched_poses);
  r.ate_mean_m = sum / n;
  r.rot_rmse_deg = std::sqrt(rot2 / n);
  std::vector<double> sorted = r.ate_per_pose_m;
  std::sort(sorted.begin(), sorted.end());
  const size_t k = sorted.size();
  r.ate_median_m = k % 2 ? sorted[k / 2] : 0.5 * (sorted[k / 2 - 1] + sorted[k / 2]);
  r.ate_max_m = sorted.back();

  // RPE over matched poses.
  std::vector<double> acc(r.matched_poses, 0.0);
  double delta;
  if (o.rpe_delta_m > 0) {
    delta = o.rpe_delta_m;
    for (size_t i = 1; i < r.matched_poses; ++i) acc[i] = acc[i - 1] + (p_gt[i] - p_gt[i - 1]).norm();
  } else {
    delta = o.rpe_delta_s;
    const int64_t t0 = gt[r.matches[0].gt_index].t_ns;
    for (size_t i = 0; i < r.matched_poses; ++i) acc[i] = NsToSec(gt[r.matches[i].gt_index].t_ns - t0);
    // nearest association may reuse a gt pose: keep acc non-decreasing
    for (size_t i = 1; i < r.matched_poses; ++i) acc[i] = std::max(acc[i], acc[i - 1]);
  }
  const std::vector<long> cmp = ComparisonIndices(acc, delta, 0.2 * delta);
  double rt2 = 0, rr2 = 0;
  for (size_t i = 0; i < cmp.size(); ++i) {
    if (cmp[i] < 0 || static_cast<size_t>(cmp[i]) == i) continue;
    const PoseMatch& a = r.matches[i];
    const PoseMatch& b = r.matches[static_cast<size_t>(cmp[i])];
    SE3 d_est = est[a.est_index].T_world_cam.inverse() * est[b.est_index].T_world_cam;
    d_est.translation() *= r.alignment.scale;
    const SE3 d_gt = gt[a.gt_index].T_world_cam.inverse() * gt[b.gt_index].T_world_cam;
    const SE3 E = d_gt.inverse() * d_est;
    const double et = E.translation().norm();
    const double er = RotationAngle(E.rotation()) * 180.0 / M_PI;
    rt2 += et * et;
    rr2 += er * er;
    ++r.rpe_pairs;
  }
  if (r.rpe_pairs > 0) {
    r.rpe_trans_rmse_m = std::sqrt(rt2 / static_cast<double>(r.rpe_pairs));
    r.rpe_rot_rmse_deg = std::sqrt(rr2 / static_cast<double>(r.rpe_pairs));
  }
  if (o.fit_time_offset) {
    EVTRACK_RETURN_IF_ERROR(
        FitTimeOffset(gt, est, o.align, o.max_dt_s, o.min_matched, o.time_offset, &r.time_offset));
    r.has_time_offset = true;
  }
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace evtrack
