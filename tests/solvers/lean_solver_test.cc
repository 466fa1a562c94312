// The lean solver (solvers/lean_solver.h) against the Ceres path it
// transcribes: same solution and iterations on one frame, same ATE on the
// built-in sequences; and the degeneracy terms taken from its first
// linearisation against DegeneracyAnalyzer.
#include "solvers/lean_solver.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <random>

#include "core/eval/trajectory_error.h"
#include "core/io/sequence.h"
#include "costs/robust_loss.h"
#include "solvers/degeneracy.h"
#include "solvers/pipeline.h"
#include "solvers/tracker.h"
#include "tests/costs/ceres_normal_equations.h"
#include "tests/solvers/synthetic_scene.h"

namespace evtrack {
namespace {

struct Scene {
  PinholeCamera cam = test_scene::Rig().rectified;
  std::vector<Eigen::Vector3d> pts;
  std::unique_ptr<TrackingImage> img;
  SE3 T_true{ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.015)), Eigen::Vector3d(0.02, 0.01, -0.03)};
  SE3 T_init;
  // shuffled: in random order, as the tracker's sample (ESVO's batches of
  // consecutive points then spread over the image).
  explicit Scene(double init_scale = 1.0, bool shuffled = false) {
    pts = test_scene::TexturedPoints(cam, 21, 60);
    if (shuffled) {
      std::mt19937_64 rng(7);
      for (size_t i = pts.size(); i > 1; --i) std::swap(pts[i - 1], pts[rng() % i]);
    }
    if (pts.size() > 2000) pts.resize(2000);
    img = test_scene::RenderNegative(cam, pts, T_true, 1.5);
    T_init = SE3(ExpSO3(init_scale * Eigen::Vector3d(0.002, -0.002, 0.001)),
                 init_scale * Eigen::Vector3d(0.002, -0.0015, 0.0015)) *
             T_true;
  }
};

TrackResult SolveWith(const Scene& s, TrackerOptions o, const std::string& solver) {
  o.solver = solver;
  const Tracker t(o);
  return t.Solve(*s.img, s.cam, s.pts, s.T_init);
}

void ExpectSame(const TrackResult& a, const TrackResult& b, int max_iteration_gap) {
  ASSERT_TRUE(a.ok) << a.lost_reason;
  ASSERT_TRUE(b.ok) << b.lost_reason;
  const SE3 d = a.T_cur_ref.inverse() * b.T_cur_ref;
  EXPECT_LT(d.translation().norm(), 1e-6);
  EXPECT_LT(RotationAngle(d.rotation()), 1e-6);
  EXPECT_LE(std::abs(a.record.iterations - b.record.iterations), max_iteration_gap);
  EXPECT_NEAR(a.record.cost_initial, b.record.cost_initial, 1e-9 * a.record.cost_initial);
  EXPECT_NEAR(a.record.cost_final, b.record.cost_final, 1e-6 * a.record.cost_final);
  EXPECT_EQ(a.record.termination, b.record.termination);
  EXPECT_EQ(a.record.points_valid, b.record.points_valid);
  EXPECT_EQ(a.record.points_inlier, b.record.points_inlier);
}

class LeanVsCeres : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(LeanVsCeres, SameSolutionAndIterationsOnTheSameFrame) {
  const Scene s(3.0);  // ~3 px initial error
  TrackerOptions o;
  o.parameterization = std::get<0>(GetParam());
  o.loss = std::get<1>(GetParam());
  const TrackResult c = SolveWith(s, o, "ceres"), l = SolveWith(s, o, "lean");
  ExpectSame(c, l, 1);
  EXPECT_GT(l.record.iterations, 1);
  // Tolerances zero: both run exactly max_iterations (the benchmark's setting).
  o.function_tolerance = o.parameter_tolerance = 0.0;
  const TrackResult c0 = SolveWith(s, o, "ceres"), l0 = SolveWith(s, o, "lean");
  ExpectSame(c0, l0, 0);
  EXPECT_EQ(l0.record.iterations, o.max_iterations);
  EXPECT_EQ(c0.record.iterations, o.max_iterations);
}

INSTANTIATE_TEST_SUITE_P(ParameterizationsAndLosses, LeanVsCeres,
                         ::testing::Combine(::testing::Values("cayley", "se3", "so3xr3", "euler"),
                                            ::testing::Values("huber", "cauchy", "none")));

TEST(LeanSolver, NormalEquationsAreCeresJacobianProducts) {
  // J^T J and J^T r from LinearizeAlignment against the Ceres problem's own
  // Jacobian in the manifold's tangent (Problem::Evaluate), loss applied.
  const Scene s;
  for (const std::string& name : PoseParameterizationNames()) {
    const auto param = CreatePoseParameterization(name);
    const auto loss = CreateLoss("huber", 50.0);
    std::vector<double> x(param->ambient_size());
    param->FromPose(s.T_init, x.data());
    const testing::CeresNormalEquations c =
        testing::CeresAlignmentNormalEquations(*s.img, s.cam, s.pts, *param, loss.get(), x);
    AlignmentNormalEquations ne;
    LinearizeAlignment(*s.img, s.cam, s.pts, *param, loss.get(), x.data(), true, 0, &ne);
    EXPECT_NEAR(ne.cost, c.cost, 1e-9 * c.cost) << name;
    EXPECT_LT((ne.JtJ - c.JtJ).norm(), 1e-8 * c.JtJ.norm()) << name;
    EXPECT_LT((ne.Jtr - c.g).norm(), 1e-8 * ne.Jtr.norm()) << name;
  }
}

TEST(LeanSolver, DegeneracyFromTheFirstLinearisationEqualsTheAnalyzer) {
  const Scene s;
  const DegeneracyAnalyzer analyzer;
  const DegeneracyResult ref = analyzer.Analyze(*s.img, s.cam, s.pts, s.T_init);
  const auto param = CreatePoseParameterization("cayley");
  const auto loss = CreateLoss("huber", 50.0);
  std::vector<double> x(6);
  param->FromPose(s.T_init, x.data());
  AlignmentNormalEquations ne;
  LinearizeAlignment(*s.img, s.cam, s.pts, *param, loss.get(), x.data(), true, 300, &ne);
  const DegeneracyResult d =
      DegeneracyFromBatches(ne.H_canonical_batches, 300, static_cast<int>(s.pts.size()), ne.points_valid);
  EXPECT_EQ(d.points_valid, ref.points_valid);
  EXPECT_EQ(d.esvo_batches, ref.esvo_batches);
  EXPECT_NEAR(d.lambda_canonical, ref.lambda_canonical, 1e-9 * ref.lambda_canonical);
  EXPECT_NEAR(d.lambda_esvo, ref.lambda_esvo, 1e-9 * ref.lambda_esvo);
  EXPECT_LT((d.H_canonical - ref.H_canonical).norm(), 1e-10 * ref.H_canonical.norm());
  // The lean solve started from that linearisation gives the same answer.
  TrackerOptions o;
  o.solver = "lean";
  const Tracker t(o);
  const TrackResult a = t.Solve(*s.img, s.cam, s.pts, s.T_init),
                    b = t.Solve(*s.img, s.cam, s.pts, s.T_init, &ne);
  EXPECT_EQ(a.T_cur_ref.translation(), b.T_cur_ref.translation());
  EXPECT_EQ(a.record.iterations, b.record.iterations);
}

TEST(TrackerOptions, SolverKeyIsCheckedByName) {
  TrackerOptions o;
  std::string why;
  EXPECT_TRUE(o.Check(&why)) << why;
  o.solver = "gauss";
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("tracker.solver"), std::string::npos) << why;
  EXPECT_NE(why.find("ceres|lean"), std::string::npos) << why;
  o.solver = "lean";
  EXPECT_TRUE(o.Check(&why)) << why;
  o.autodiff = true;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("tracker.autodiff"), std::string::npos) << why;
}

TEST(EsvoBatched, StepsOnBatchesAndConverges) {
  const Scene s(1.0, true);  // ~1 px initial error
  TrackerOptions o;
  o.solver = "esvo_batched";
  o.parameter_tolerance = 0.0;
  const TrackResult r = SolveWith(s, o, "esvo_batched");
  ASSERT_TRUE(r.ok) << r.lost_reason;
  EXPECT_EQ(r.record.iterations, o.max_iterations);
  EXPECT_LT(r.record.cost_final, r.record.cost_initial);
  // Within 1 mm / 0.05 deg of the full problem's solution (Ceres).
  const TrackResult c = SolveWith(s, TrackerOptions(), "ceres");
  const SE3 e = r.T_cur_ref * c.T_cur_ref.inverse();
  EXPECT_LT(e.translation().norm(), 1e-3);
  EXPECT_LT(RotationAngle(e.rotation()), 0.05 * M_PI / 180.0);
  // One step on one batch is the transcription of the original's
  // (tests/solvers/esvo_literal_test.cc).
}

// tracker.solver is listed in every tracker config, and every value tracks.
TEST(TrackerConfig, EveryConfigListsTheSolverAndEveryValueTracks) {
  const Scene s(1.0, true);
  for (const char* name : {"ts", "em2000", "em3000", "em4000", "em5000", "tsem4000"}) {
    const std::string path = std::string(EVTRACK_SOURCE_DIR) + "/configs/trackers/" + name + ".yaml";
    const YAML::Node yaml = YAML::LoadFile(path);
    ASSERT_TRUE(yaml["tracker"]["solver"].IsDefined()) << path;
    ASSERT_TRUE(yaml["tracker"]["esvo_batch_size"].IsDefined()) << path;
    for (const std::string& solver : TrackerSolverNames()) {
      TrackerConfig config = TrackerConfig::FromFile(path);
      config.tracker.solver = solver;
      const Tracker t(config.tracker);
      const TrackResult r = t.Solve(*s.img, s.cam, s.pts, s.T_init);
      ASSERT_TRUE(r.ok) << path << " solver " << solver << ": " << r.lost_reason;
      EXPECT_LT(r.record.cost_final, 0.9 * r.record.cost_initial) << path << " solver " << solver;
      EXPECT_EQ(r.record.termination == "FAILURE", false) << path << " solver " << solver;
    }
  }
  EXPECT_EQ(TrackerSolverNames(), (std::vector<std::string>{"ceres", "lean", "esvo_batched"}));
}

// Mean ATE over 3 seeds, lean within 10 % of Ceres, on 2 s of two built-in
// sequences with the TS tracker.
TEST(LeanSolver, MeanAteOfThreeSeedsWithinTenPercentOfCeres) {
  for (const std::string name : {"simu_office_planar", "simu_office_6dof"}) {
    std::unique_ptr<Sequence> seq;
    ASSERT_TRUE(OpenSequence(name, SequenceOpenOptions(), &seq).ok());
    double ate[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      TrackerConfig config =
          TrackerConfig::FromFile(std::string(EVTRACK_SOURCE_DIR) + "/configs/trackers/ts.yaml");
      config.tracker.solver = k == 0 ? "ceres" : "lean";
      for (uint64_t seed = 1; seed <= 3; ++seed) {
        RunOptions ro;
        ro.seed = seed;
        ro.progress = false;
        ro.end_s = 2.0;
        ro.map_source = "gt";
        PipelineResult run;
        const Status st = RunOfflinePipeline(*seq, config, ro, &run);
        ASSERT_TRUE(st.ok()) << st.message();
        TrajectoryErrors e;
        ASSERT_TRUE(
            EvaluateTrajectory(*seq->groundtruth(), run.odometry.trajectory, TrajectoryEvalOptions(), &e)
                .ok());
        ate[k] += e.ate_rmse_m / 3.0;
      }
    }
    std::printf("%s: mean ATE of seeds 1-3, ceres %.5f m, lean %.5f m\n", name.c_str(), ate[0], ate[1]);
    EXPECT_GT(ate[0], 0.0) << name;
    EXPECT_NEAR(ate[1], ate[0], 0.1 * ate[0]) << name << " ceres " << ate[0] << " lean " << ate[1];
  }
}

}  // namespace
}  // namespace evtrack
