// The worked example of docs/extending.md, "Writing your own factor": a
// speed prior between consecutive window frames, its Jacobian test, an
// estimator that adds it to the sliding window, registered by name and run
// through the odometry. The docs quote this file; keep them in step.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "core/io/sequence.h"
#include "core/time.h"
#include "costs/pose_factors.h"
#include "solvers/tracker_config.h"
#include "solvers/vo/odometry.h"
#include "solvers/window/sliding_window.h"

namespace evtrack {
namespace {

// --- 1. The factor: r = w Log(T_a T_b^-1) / dt on two pose blocks (the mean
// twist between frames a and b, times w: a prior towards a slow camera).
class SpeedPriorCost final : public ceres::CostFunction {
 public:
  SpeedPriorCost(const PoseParameterization& param, double dt, double w) : param_(param), dt_(dt), w_(w) {
    set_num_residuals(6);
    mutable_parameter_block_sizes()->push_back(param.ambient_size());
    mutable_parameter_block_sizes()->push_back(param.ambient_size());
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Vector6d xi = (param_.ToPose(x[0]) * param_.ToPose(x[1]).inverse()).Log();
    Eigen::Map<Vector6d>{residuals} = (w_ / dt_) * xi;
    // Canonical (left-perturbation) Jacobians from core/geometry.h's SE(3)
    // Jacobians, mapped to the ambient layout of any parameterisation.
    const Eigen::Matrix<double, 6, 6, Eigen::RowMajor> Ja = (w_ / dt_) * LeftJacobianInvSE3(xi);
    const Eigen::Matrix<double, 6, 6, Eigen::RowMajor> Jb = -(w_ / dt_) * RightJacobianInvSE3(xi);
    if (jacobians && jacobians[0]) AmbientFromCanonical(param_, x[0], Ja.data(), 6, jacobians[0]);
    if (jacobians && jacobians[1]) AmbientFromCanonical(param_, x[1], Jb.data(), 6, jacobians[1]);
    return xi.allFinite();
  }

 private:
  const PoseParameterization& param_;
  double dt_, w_;
};

// --- 2. Its Jacobian against central differences on the manifold.
TEST(WindowFactorExample, SpeedPriorJacobianMatchesCentralDifferences) {
  for (const std::string name : {"se3", "so3xr3", "euler", "cayley"}) {
    const auto param = CreatePoseParameterization(name);
    const SE3 Ta(ExpSO3(Eigen::Vector3d(0.3, -0.2, 0.1)), Eigen::Vector3d(1, 0.5, -0.2));
    const SE3 Tb = SE3(ExpSO3(Eigen::Vector3d(0.02, 0.01, -0.03)), Eigen::Vector3d(0.01, 0.0, 0.02)) * Ta;
    std::vector<double> xa(param->ambient_size()), xb(param->ambient_size());
    param->FromPose(Ta, xa.data());
    param->FromPose(Tb, xb.data());
    const SpeedPriorCost cost(*param, 0.01, 2.0);
    const int A = param->ambient_size();
    std::vector<double> Ja(6 * A), Jb(6 * A);
    double r[6];
    const double* xs[] = {xa.data(), xb.data()};
    double* js[] = {Ja.data(), Jb.data()};
    ASSERT_TRUE(cost.Evaluate(xs, r, js));
    for (int blk = 0; blk < 2; ++blk) {
      using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
      RowMat P(A, 6);
      ASSERT_TRUE(param->manifold()->PlusJacobian(xs[blk], P.data()));
      const Eigen::MatrixXd J = Eigen::Map<const RowMat>(js[blk], 6, A) * P;
      for (int k = 0; k < 6; ++k) {
        double d[6] = {0, 0, 0, 0, 0, 0};
        std::vector<double> xp(A), xm(A);
        d[k] = 1e-6;
        param->manifold()->Plus(xs[blk], d, xp.data());
        d[k] = -1e-6;
        param->manifold()->Plus(xs[blk], d, xm.data());
        const double* sp[] = {blk == 0 ? xp.data() : xa.data(), blk == 1 ? xp.data() : xb.data()};
        const double* sm[] = {blk == 0 ? xm.data() : xa.data(), blk == 1 ? xm.data() : xb.data()};
        double rp[6], rm[6];
        ASSERT_TRUE(cost.Evaluate(sp, rp, nullptr));
        ASSERT_TRUE(cost.Evaluate(sm, rm, nullptr));
        for (int i = 0; i < 6; ++i)
          EXPECT_NEAR(J(i, k), (rp[i] - rm[i]) / 2e-6, 1e-5 * (1 + J.norm())) << name << " " << blk;
      }
    }
  }
}

// --- 3. An estimator: the sliding window plus the factor on every
// consecutive pair (weight from its own YAML key).
class SpeedPriorWindow : public SlidingWindowEstimator {
 public:
  SpeedPriorWindow(const SlidingWindowOptions& o, const TrackerOptions& t, double speed_weight)
      : SlidingWindowEstimator(o, t), speed_weight_(speed_weight) {}
  std::string name() const override { return "speed_prior_window"; }

 protected:
  void AddWindowFactors(const PoseParameterization& param, const std::vector<int64_t>& stamps_ns,
                        std::vector<WindowFactor>* out) const override {
    for (size_t k = 0; k + 1 < stamps_ns.size(); ++k) {
      const double dt = 1e-9 * static_cast<double>(stamps_ns[k + 1] - stamps_ns[k]);
      const double w = speed_weight_ * options().image_noise;  // in alignment-residual units
      out->push_back({new SpeedPriorCost(param, dt, w), {static_cast<int>(k), static_cast<int>(k + 1)}});
    }
  }

 private:
  double speed_weight_;
};

// --- 4. Registration: one line (here in the test; built-ins in estimator.cc).
void RegisterSpeedPriorWindow() {
  static const bool once = [] {
    RegisterEstimator("speed_prior_window",
                      [](YamlReader* r, const TrackerOptions& t) -> std::unique_ptr<Estimator> {
                        SlidingWindowOptions o;
                        double speed_weight = 1.0;
                        r->Get("speed_weight", &speed_weight);
                        ReadFields(*r, &o);  // the window's keys; Finish() refuses unknown ones
                        CheckOrThrow(o, r->file());
                        if (!(speed_weight >= 0.0)) r->Fail("speed_weight", "must be >= 0");
                        return std::make_unique<SpeedPriorWindow>(o, t, speed_weight);
                      });
    return true;
  }();
  (void)once;
}

// --- 5. Run it from YAML, like any estimator.
Trajectory Track(const Sequence& seq, const std::string& estimator_yaml) {
  const TrackerConfig cfg = TrackerConfig::FromString("estimator:\n" + estimator_yaml, "example.yaml");
  OdometryOptions oo;
  oo.map_source = "gt";
  oo.t_stop_ns = seq.t_begin_ns() + SecToNs(0.4);
  Odometry odo(seq, cfg, oo);
  EXPECT_TRUE(odo.Open().ok());
  for (;;) {
    int64_t t;
    bool have;
    EXPECT_TRUE(odo.NextTick(&t, &have).ok());
    if (!have) break;
    EXPECT_TRUE(odo.Tick(t).ok());
  }
  odo.Finish();
  EXPECT_EQ(odo.result().lost_frames, 0);
  return odo.result().trajectory;
}

double PathLength(const Trajectory& t) { return t.PathLengthM(); }

TEST(WindowFactorExample, RegisteredByNameAndSlowsTheCameraDown) {
  RegisterSpeedPriorWindow();
  SequenceOpenOptions so;
  so.duration_s = 1;
  std::unique_ptr<Sequence> seq;
  ASSERT_TRUE(OpenSequence("simu_office_planar", so, &seq).ok());
  const Trajectory none = Track(*seq, "  name: speed_prior_window\n  speed_weight: 0\n");
  const Trajectory plain = Track(*seq, "  name: sliding_window\n");
  const Trajectory slow = Track(*seq, "  name: speed_prior_window\n  speed_weight: 1000\n");
  ASSERT_EQ(none.size(), plain.size());
  // Weight 0 adds zero residuals: the plain window's poses.
  for (size_t i = 0; i < none.size(); ++i)
    EXPECT_LT((none[i].T_world_cam.translation() - plain[i].T_world_cam.translation()).norm(), 1e-9);
  // A strong speed prior shortens the estimated path.
  EXPECT_LT(PathLength(slow), 0.95 * PathLength(plain)) << PathLength(slow) << " vs " << PathLength(plain);
  // A misspelt key names itself.
  try {
    Track(*seq, "  name: speed_prior_window\n  sped_weight: 3\n");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("estimator.sped_weight"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evtrack
