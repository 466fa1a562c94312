#include "solvers/track_judgement.h"

#include <cmath>
#include <cstdio>

#include "solvers/tracker.h"

namespace evtrack {

TrackJudgement TrackJudgement::FromTracker(const TrackerOptions& options) {
  TrackJudgement j;
  j.min_valid_points = options.min_valid_points;
  j.max_jump_m = options.max_jump_m;
  j.max_jump_deg = options.max_jump_deg;
  j.min_inlier_fraction = options.min_inlier_fraction;
  j.reject = options.reject != "never";
  return j;
}

bool TrackJudgement::EnoughSampled(int points_sampled, std::string* why) const {
  if (points_sampled >= min_valid_points) return true;
  *why = "too few valid points (" + std::to_string(points_sampled) + " < " +
         std::to_string(min_valid_points) + ")";
  return false;
}

bool TrackJudgement::PlausibleSolution(const SE3& T_cur_ref_init, const SE3& T_cur_ref, double cost_final,
                                       std::string* why) const {
  const bool finite = T_cur_ref.translation().allFinite() && T_cur_ref.quaternion().coeffs().allFinite() &&
                      std::isfinite(cost_final);
  if (!finite) {
    *why = "non-finite solution";
    return false;
  }
  if (!reject) return true;
  const SE3 delta = T_cur_ref * T_cur_ref_init.inverse();
  const double jump_m = delta.translation().norm();
  const double jump_deg = RotationAngle(delta.rotation()) * 180.0 / M_PI;
  if (jump_m > max_jump_m || jump_deg > max_jump_deg) {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "implausible jump (%.3f m, %.2f deg > %.3f m, %.2f deg)", jump_m,
                  jump_deg, max_jump_m, max_jump_deg);
    *why = buf;
    return false;
  }
  return true;
}

bool TrackJudgement::Supported(int points_sampled, int points_valid, int points_inlier,
                               std::string* why) const {
  if (!reject) return true;
  if (points_valid < min_valid_points) {
    *why = "too few valid points at the solution (" + std::to_string(points_valid) + " < " +
           std::to_string(min_valid_points) + ")";
    return false;
  }
  if (points_inlier < min_inlier_fraction * points_sampled) {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "too few inliers at the solution (%d of %d < %.3g)", points_inlier,
                  points_sampled, min_inlier_fraction);
    *why = buf;
    return false;
  }
  return true;
}

}  // namespace evtrack
