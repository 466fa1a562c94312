#include "solvers/vo/lag_compensation.h"

#include <algorithm>
#include <cmath>

#include "core/projection.h"

namespace evtrack {

namespace {

// The image speed [px/s] along the edge normal at (u, v): |flow . g| / |g|
// with g the image's gradient there; |flow| where the gradient vanishes.
double NormalSpeed(const TrackingImage& image, double u, double v, const Eigen::Vector2d& flow) {
  double value, gx, gy;
  image.Sample(u, v, &value, &gx, &gy);
  const double g = std::hypot(gx, gy);
  return g > 1e-6 ? std::abs(flow.x() * gx + flow.y() * gy) / g : flow.norm();
}

}  // namespace

Vector6d LagTwistPerSecond(const SE3& T_world_cam_t, const SE3& T_world_cam_earlier, double h_s) {
  if (!(h_s > 0)) return Vector6d::Zero();
  // T_world_cam(t - h) = T_world_cam(t) Exp(-h xi).
  return -(T_world_cam_t.inverse() * T_world_cam_earlier).Log() / h_s;
}

Vector6d LagTwistFromHistory(const PoseHistory& history) {
  if (history.poses.size() < 2) return Vector6d::Zero();
  const auto& [t1, T1] = history.poses.back();
  const auto& [t0, T0] = history.poses.front();
  if (t1 - t0 < kLagTwistMinBaselineNs) return Vector6d::Zero();
  return LagTwistPerSecond(T1, T0, 1e-9 * static_cast<double>(t1 - t0));
}

LagCompensationResult CompensateLag(LagCompensation mode, const Representation& rep,
                                    const TrackingImage& image, const PinholeCamera& cam,
                                    const SE3& T_cur_ref, const Vector6d& xi_per_s,
                                    std::vector<Eigen::Vector3d>* points_ref) {
  LagCompensationResult out;
  if (!LagCompensationInTracker(mode) || LagCompensationMeasuresAge(mode) || xi_per_s.isZero(0.0)) return out;
  const bool move = mode == LagCompensation::kWarp || mode == LagCompensation::kWarpPoint;
  const Eigen::Vector3d rho = xi_per_s.head<3>(), phi = xi_per_s.tail<3>();
  const SE3 T_ref_cur = T_cur_ref.inverse();
  std::vector<Eigen::Vector3d>& pts = *points_ref;
  std::vector<double> lag(pts.size(), -1.0);  // < 0: left as it is
  std::vector<Eigen::Vector3d> X(pts.size()), Xdot(pts.size());
  std::vector<double> moved;
  moved.reserve(pts.size());
  // predict modes need only the median: every stride-th point, at most
  // kLagMedianPoints of them (warp / warp_point move every point).
  const size_t stride = move ? 1 : std::max<size_t>(1, pts.size() / kLagMedianPoints);
  for (size_t i = 0; i < pts.size(); i += stride) {
    X[i] = T_cur_ref * pts[i];
    double u, v;
    if (!ProjectRectified(cam, X[i], &u, &v) || !image.IsValid(u, v)) continue;
    Xdot[i] = phi.cross(X[i]) + rho;                                             // d X' / d d
    const Eigen::Vector2d flow = ProjectRectifiedJacobian(cam, X[i]) * Xdot[i];  // px per second of lag
    lag[i] = rep.ExpectedLagS(NormalSpeed(image, u, v, flow));
    moved.push_back(lag[i]);
  }
  if (moved.empty()) return out;
  std::nth_element(moved.begin(), moved.begin() + moved.size() / 2, moved.end());
  out.lag_median_s = moved[moved.size() / 2];
  out.points_moved = static_cast<int>(moved.size());
  for (size_t i = 0; move && i < pts.size(); ++i) {
    if (lag[i] < 0) continue;
    const double d = mode != LagCompensation::kWarpPoint ? out.lag_median_s : lag[i];
    pts[i] = T_ref_cur * (X[i] + d * Xdot[i]);
  }
  return out;
}

double WeightedMedian(const std::vector<double>& values, const std::vector<double>& weights) {
  std::vector<size_t> order(values.size());
  double total = 0;
  for (size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
    total += weights[i];
  }
  if (order.empty()) return 0.0;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return values[a] < values[b]; });
  double cum = 0;
  for (size_t i : order) {
    cum += weights[i];
    if (cum >= 0.5 * total) return values[i];
  }
  return values[order.back()];
}

LagCompensationResult MeasureLag(const Representation& clock, const TrackingImage& image,
                                 const PinholeCamera& cam, const SE3& T_cur_ref, const Vector6d& xi_per_s,
                                 const std::vector<Eigen::Vector3d>& points_ref, int64_t t_ns) {
  LagCompensationResult out;
  if (xi_per_s.isZero(0.0)) return out;
  const Eigen::Vector3d rho = xi_per_s.head<3>(), phi = xi_per_s.tail<3>();
  const size_t stride = std::max<size_t>(1, points_ref.size() / kLagMedianPoints);
  std::vector<double> age, weight;
  age.reserve(kLagMedianPoints + 1);
  weight.reserve(kLagMedianPoints + 1);
  for (size_t i = 0; i < points_ref.size(); i += stride) {
    const Eigen::Vector3d X = T_cur_ref * points_ref[i];
    double u, v, xn, yn, a;
    if (!ProjectRectified(cam, X, &u, &v) || !image.IsValid(u, v) ||
        !clock.NewestEventNear(u, v, t_ns, &xn, &yn, &a))
      continue;
    const Eigen::Vector2d flow = ProjectRectifiedJacobian(cam, X) * (phi.cross(X) + rho);
    const double f2 = flow.squaredNorm();
    if (!(f2 > 0)) continue;
    // flow: the point's image motion per second of lag (backwards in time).
    // The edge was at the newest pixel a ago, so at (u, v)
    // a + ((u, v) - newest) . flow / |flow|^2 ago.
    a += ((u - xn) * flow.x() + (v - yn) * flow.y()) / f2;
    const double speed = NormalSpeed(image, u, v, flow);
    age.push_back(a);
    weight.push_back(speed * speed);
  }
  double total = 0;
  for (double w : weight) total += w;
  if (!(total > 0)) return out;
  out.lag_median_s = WeightedMedian(age, weight);
  out.points_moved = static_cast<int>(age.size());
  return out;
}

}  // namespace evtrack
