// Lag compensation (solvers/vo/lag_compensation.h) with known motions and a
// representation whose lag is a known function of the edge speed.
#include "solvers/vo/lag_compensation.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/projection.h"
#include "representations/time_surface.h"
#include "synthetic_scene.h"

namespace evtrack {
namespace {

// lag = base_s + per_px_s * speed: known, so the test can check each point.
class SpeedLagRepresentation : public Representation {
 public:
  SpeedLagRepresentation(double base_s, double per_px_s) : base_s_(base_s), per_px_s_(per_px_s) {}
  std::string name() const override { return "speed_lag"; }
  void AddEvents(const EventView&) override {}
  std::shared_ptr<const TrackingImage> Build(int64_t) override { return nullptr; }
  std::vector<float> BuildPositive(int64_t) override { return {}; }
  uint64_t events_added() const override { return 0; }
  int width() const override { return 346; }
  int height() const override { return 260; }
  double ExpectedLagS(double speed) const override { return base_s_ + per_px_s_ * speed; }

 private:
  double base_s_, per_px_s_;
};

// 346x260, value = slope_x * x + slope_y * y (gradient known everywhere).
std::shared_ptr<TrackingImage> Ramp(double slope_x, double slope_y) {
  std::vector<float> v(346 * 260);
  for (int y = 0; y < 260; ++y)
    for (int x = 0; x < 346; ++x) v[y * 346 + x] = static_cast<float>(100 + slope_x * x + slope_y * y);
  return std::make_shared<TrackingImage>(346, 260, std::move(v), std::vector<uint8_t>(), 0);
}

std::vector<Eigen::Vector3d> SomePoints() {
  return {{0.1, 0.05, 1.0}, {-0.2, 0.1, 1.5}, {0.3, -0.2, 2.0}, {0.0, 0.0, 1.2}, {5.0, 0.0, 1.0}};
}

TEST(LagCompensation, TwistPerSecondOfAKnownMotion) {
  Vector6d xi;
  xi << 0.4, -0.1, 0.2, 0.3, -0.5, 0.1;  // [rho; phi] per second
  const SE3 T_t(ExpSO3(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(1, 2, 3));
  const SE3 T_earlier = T_t * SE3::Exp(-0.01 * xi);
  EXPECT_LT((LagTwistPerSecond(T_t, T_earlier, 0.01) - xi).norm(), 1e-9);
  EXPECT_TRUE(LagTwistPerSecond(T_t, T_t, 0.01).isZero(0.0));
  EXPECT_TRUE(LagTwistPerSecond(T_t, T_earlier, 0.0).isZero(0.0));
}

TEST(LagCompensation, EachPointMovesByTheCameraMotionOverItsLag) {
  const PinholeCamera cam = test_scene::Rig().rectified;
  const SpeedLagRepresentation rep(0.02, 0.0);  // 20 ms whatever the speed
  Vector6d xi;
  xi << 0.5, 0.0, 0.1, 0.0, 0.3, 0.0;  // forward/sideways translation and a yaw rate
  const SE3 T_cur_ref(ExpSO3(Eigen::Vector3d(0.0, 0.05, 0.0)), Eigen::Vector3d(0.01, 0.0, 0.02));
  std::vector<Eigen::Vector3d> pts = SomePoints();
  const LagCompensationResult r =
      CompensateLag(LagCompensation::kWarpPoint, rep, *Ramp(1, 0), cam, T_cur_ref, xi, &pts);
  EXPECT_EQ(r.points_moved, 4);  // the fifth projects outside the image
  EXPECT_NEAR(r.lag_median_s, 0.02, 1e-12);
  const SE3 T_back = SE3::Exp(0.02 * xi);  // camera at t - 20 ms from the camera at t
  for (size_t i = 0; i < 4; ++i) {
    // Where the lagged image shows the point, to first order in the lag.
    const Eigen::Vector3d expected = T_back * (T_cur_ref * SomePoints()[i]);
    EXPECT_LT((T_cur_ref * pts[i] - expected).norm(), 2e-4) << i;
    EXPECT_GT((pts[i] - SomePoints()[i]).norm(), 5e-3) << i;
  }
  EXPECT_EQ(pts[4], SomePoints()[4]);
  // No motion, or none asked for: nothing moves.
  std::vector<Eigen::Vector3d> same = SomePoints();
  CompensateLag(LagCompensation::kWarpPoint, rep, *Ramp(1, 0), cam, T_cur_ref, Vector6d::Zero(), &same);
  CompensateLag(LagCompensation::kNone, rep, *Ramp(1, 0), cam, T_cur_ref, xi, &same);
  EXPECT_EQ(same, SomePoints());
}

TEST(LagCompensation, LagFollowsTheSpeedAlongTheEdgeNormalAndFrameTakesTheMedian) {
  const PinholeCamera cam = test_scene::Rig().rectified;
  const SpeedLagRepresentation rep(0.0, 1e-4);  // lag = speed * 0.1 ms
  Vector6d xi;
  xi << 0.0, 0.3, 0.0, 0.0, 0.0, 0.0;  // the camera moves along y: image flow along y
  // Gradient along x (vertical edges): the motion runs along them, no lag.
  std::vector<Eigen::Vector3d> pts = SomePoints();
  LagCompensationResult r =
      CompensateLag(LagCompensation::kWarpPoint, rep, *Ramp(1, 0), cam, SE3(), xi, &pts);
  EXPECT_EQ(r.points_moved, 4);
  EXPECT_NEAR(r.lag_median_s, 0.0, 1e-12);
  for (size_t i = 0; i < 4; ++i) EXPECT_LT((pts[i] - SomePoints()[i]).norm(), 1e-12);
  // Gradient along y (horizontal edges): the whole flow is normal; points at
  // different depths get different lags (flow = f 0.3 / z px/s).
  pts = SomePoints();
  r = CompensateLag(LagCompensation::kWarpPoint, rep, *Ramp(0, 1), cam, SE3(), xi, &pts);
  std::vector<double> lags;
  for (size_t i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = SomePoints()[i];
    const Eigen::Vector3d Xdot(0.0, 0.3, 0.0);
    const double speed = (ProjectRectifiedJacobian(cam, p) * Xdot).norm();
    lags.push_back(1e-4 * speed);
    EXPECT_LT((pts[i] - (p + lags.back() * Xdot)).norm(), 1e-12) << i;
  }
  // warp: every point by the median lag; predict: the lag, no point moves.
  std::vector<double> sorted = lags;
  std::sort(sorted.begin(), sorted.end());
  pts = SomePoints();
  r = CompensateLag(LagCompensation::kWarp, rep, *Ramp(0, 1), cam, SE3(), xi, &pts);
  EXPECT_NEAR(r.lag_median_s, sorted[2], 1e-15);
  for (size_t i = 0; i < 4; ++i)
    EXPECT_LT((pts[i] - (SomePoints()[i] + sorted[2] * Eigen::Vector3d(0, 0.3, 0))).norm(), 1e-12) << i;
}

// predict / offset_free_predict: the median over every k-th point (at most
// kLagMedianPoints of them), no point moved; warp gives every point a lag.
TEST(LagCompensation, PredictTakesTheMedianOverASubsample) {
  const PinholeCamera cam = test_scene::Rig().rectified;
  const SpeedLagRepresentation rep(0.0, 1e-4);
  Vector6d xi;
  xi << 0.0, 0.3, 0.0, 0.0, 0.0, 0.0;
  // 2000 points on a fronto-parallel grid at depths 1..3 m: lags f 0.3 / z 1e-4.
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 2000; ++i)
    pts.emplace_back(0.002 * (i % 40) - 0.04, 0.002 * (i / 40 % 50) - 0.05, 1.0 + 0.001 * i);
  const std::vector<Eigen::Vector3d> before = pts;
  for (const LagCompensation mode : {LagCompensation::kPredict, LagCompensation::kOffsetFreePredict}) {
    const LagCompensationResult r = CompensateLag(mode, rep, *Ramp(0, 1), cam, SE3(), xi, &pts);
    EXPECT_EQ(r.points_moved, 2000 / (2000 / static_cast<int>(kLagMedianPoints)));             // every 8th
    EXPECT_NEAR(r.lag_median_s, 1e-4 * cam.fx * 0.3 / 2.0, 0.01 * 1e-4 * cam.fx * 0.3 / 2.0);  // z ~ 2 m
    EXPECT_EQ(pts, before);
  }
  const LagCompensationResult all =
      CompensateLag(LagCompensation::kWarp, rep, *Ramp(0, 1), cam, SE3(), xi, &pts);
  EXPECT_EQ(all.points_moved, 2000);
}

TEST(LagCompensation, WeightedMedianOfKnownValues) {
  EXPECT_EQ(WeightedMedian({3.0, 1.0, 2.0}, {1.0, 1.0, 1.0}), 2.0);
  EXPECT_EQ(WeightedMedian({3.0, 1.0, 2.0}, {5.0, 1.0, 1.0}), 3.0);  // 3 holds most of the weight
  EXPECT_EQ(WeightedMedian({3.0, 1.0, 2.0}, {0.0, 1.0, 0.0}), 1.0);  // weight 0 says nothing
  EXPECT_EQ(WeightedMedian({1.0, 2.0}, {1.0, 1.0}), 1.0);            // the lower at an even split
  EXPECT_EQ(WeightedMedian({}, {}), 0.0);
}

// predict_age: MeasureLag on the real TimeSurface of a vertical edge moving
// at v px/s (column c fires at c / v; the camera translating along -x at
// depth 1 m moves the image so): points where the edge was d ago give lag d,
// whatever the edge's phase within its pixel, behind the newest column
// (read behind it) and ahead of it (extrapolated, d < 0 ahead of the edge).
TEST(LagCompensation, MeasureLagIsTheTimeSinceTheEdgeWasWhereThePointsLand) {
  constexpr int kW = 420, kH = 24;
  const StereoRig rig = StereoRig::Rectified(kW, kH, 200.0, kW / 2.0, kH / 2.0, 0.1);
  const PinholeCamera& cam = rig.rectified;
  TimeSurfaceOptions o;
  o.lag_compensation = "offset_free_predict_age";
  for (double v : {30.0, 100.0, 300.0}) {
    EventStream s;
    for (int c = 0; c < 340; ++c)
      for (int y = 0; y < kH; ++y)
        s.Append(static_cast<uint16_t>(c), static_cast<uint16_t>(y), std::llround(c / v * 1e9), 1);
    Vector6d xi = Vector6d::Zero();
    xi(0) = -v / cam.fx;  // d u / d lag = fx rho_x / z = -v: going back in time the edge is further left
    TimeSurface ts(rig, CameraSide::kLeft, o);
    size_t fed = 0;
    for (int k = 0; k < 10; ++k) {
      const double x_e = 330.0 + k / 10.0;
      const int64_t t = std::llround(x_e / v * 1e9);
      const size_t upto = s.UpperBound(t);
      if (upto > fed) ts.AddEvents(s.SliceIndex(fed, upto));
      fed = upto;
      const auto img = ts.Build(t);
      for (double d_px : {0.0, 0.4, 1.0, 2.5, -0.3}) {  // behind the edge by d_px: d = d_px / v
        std::vector<Eigen::Vector3d> pts;
        for (int y = 4; y < 20; ++y) pts.push_back(cam.BackProject(Eigen::Vector2d(x_e - d_px, y), 1.0));
        const LagCompensationResult r = MeasureLag(ts, *img, cam, SE3(), xi, pts, t);
        EXPECT_EQ(r.points_moved, 16) << v << " " << k << " " << d_px;
        EXPECT_NEAR(r.lag_median_s * v, d_px, 1e-3) << v << " " << k << " " << d_px;
      }
    }
    // No motion: no lag measured.
    const int64_t t = std::llround(330.5 / v * 1e9);
    EXPECT_EQ(MeasureLag(ts, *ts.Build(t), cam, SE3(), Vector6d::Zero(),
                         {cam.BackProject(Eigen::Vector2d(330, 12), 1.0)}, t)
                  .points_moved,
              0);
  }
}

}  // namespace
}  // namespace evtrack
