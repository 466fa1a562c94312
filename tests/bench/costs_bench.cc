// Benchmarks of the alignment costs (bin/bench_costs). A "frame" is the
// synthetic edge scene of tests/costs/synthetic_scene.h: 2000 map points, a
// TS-like (or EM-like) negative image, start 1 cm / 0.5 deg off the true pose,
// Huber 50, at most 10 Levenberg-Marquardt iterations, one thread.
//
//   BM_TrackFrame/<param>/<points_per_block>/<autodiff>/<linear solver>
//       problem construction + ceres::Solve, as a tracker does per frame;
//       counters: lm_iters (mean iterations), err_mm (final translation error).
//   BM_FixedIterations/<param>/<points_per_block>/<autodiff>
//       exactly 10 iterations (tolerances 0): per-iteration cost = time / 10.
//   BM_EvaluateAlignment: residuals + N x 6 canonical Jacobian (degeneracy).
//
// Parameter indices: param 0 se3, 1 so3xr3, 2 euler, 3 cayley; linear solver
// 0 DENSE_NORMAL_CHOLESKY, 1 DENSE_QR; image 0 TS-like, 1 EM-like.
#include <benchmark/benchmark.h>
#include <ceres/solver.h>

#include <memory>
#include <random>

#include "costs/alignment_cost.h"
#include "costs/robust_loss.h"
#include "tests/costs/synthetic_scene.h"

namespace evtrack {
namespace {

const char* kParams[] = {"se3", "so3xr3", "euler", "cayley"};

struct Frame {
  testing::EdgeScene scene;
  std::unique_ptr<TrackingImage> ts, em;
  SE3 T0;
  std::unique_ptr<ceres::LossFunction> loss;
};

const Frame& GetFrame() {
  static const Frame* frame = [] {
    auto* f = new Frame;
    f->scene = testing::MakeEdgeScene(2000, 42);
    f->ts = testing::RenderEdgeImage(f->scene.cam, f->scene.edge_px, testing::ImageKind::kTsLike);
    f->em = testing::RenderEdgeImage(f->scene.cam, f->scene.edge_px, testing::ImageKind::kEmLike);
    const SE3& T = f->scene.T_cur_ref;
    const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.8, 0.5).normalized();
    f->T0 = SE3(ExpSO3(axis * 0.5 * M_PI / 180.0) * T.rotation(),
                T.translation() + Eigen::Vector3d(0.6, -0.5, 0.62).normalized() * 0.01);
    f->loss = CreateLoss("huber", kDefaultHuberScale);
    return f;
  }();
  return *frame;
}

struct RunStats {
  double iterations = 0, err_m = 0;
};

RunStats SolveOnce(const Frame& f, const TrackingImage& image, const PoseParameterization& param,
                   const AlignmentCostOptions& o, const ceres::Solver::Options& so) {
  double x[7];
  param.FromPose(f.T0, x);
  ceres::Problem problem(AlignmentProblemOptions());
  AddAlignmentResiduals(image, f.scene.cam, f.scene.points_ref, param, f.loss.get(), o, x, &problem);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  RunStats s;
  s.iterations = static_cast<double>(summary.iterations.size() - 1);  // entry 0 = initial state
  s.err_m = (param.ToPose(x).translation() - f.scene.T_cur_ref.translation()).norm();
  return s;
}

void BM_TrackFrame(benchmark::State& state) {
  const Frame& f = GetFrame();
  const auto param = CreatePoseParameterization(kParams[state.range(0)]);
  AlignmentCostOptions o;
  o.points_per_block = static_cast<int>(state.range(1));
  o.autodiff = state.range(2) != 0;
  ceres::Solver::Options so = AlignmentSolverOptions(10);
  if (state.range(3) == 1) so.linear_solver_type = ceres::DENSE_QR;
  const TrackingImage& image = state.range(4) == 0 ? *f.ts : *f.em;
  RunStats total;
  for (auto _ : state) {
    const RunStats s = SolveOnce(f, image, *param, o, so);
    total.iterations += s.iterations;
    total.err_m = s.err_m;
  }
  state.counters["lm_iters"] = benchmark::Counter(total.iterations, benchmark::Counter::kAvgIterations);
  state.counters["err_mm"] = total.err_m * 1e3;
  state.SetLabel(std::string(kParams[state.range(0)]) + (o.autodiff ? " autodiff" : " analytic") +
                 " ppb=" + std::to_string(o.points_per_block) + (state.range(3) ? " DENSE_QR" : " DNC") +
                 (state.range(4) ? " EM" : " TS"));
}
BENCHMARK(BM_TrackFrame)
    ->ArgNames({"param", "ppb", "autodiff", "qr", "em"})
    ->Args({0, 50, 0, 0, 0})
    ->Args({0, 50, 1, 0, 0})
    ->Args({0, 1, 0, 0, 0})
    ->Args({0, 1, 1, 0, 0})
    ->Args({0, 100, 0, 0, 0})
    ->Args({0, 300, 0, 0, 0})
    ->Args({0, 50, 0, 1, 0})
    ->Args({1, 50, 0, 0, 0})
    ->Args({2, 50, 0, 0, 0})
    ->Args({3, 50, 0, 0, 0})
    ->Args({0, 50, 0, 0, 1})
    ->Unit(benchmark::kMillisecond);

void BM_FixedIterations(benchmark::State& state) {
  const Frame& f = GetFrame();
  const auto param = CreatePoseParameterization(kParams[state.range(0)]);
  AlignmentCostOptions o;
  o.points_per_block = static_cast<int>(state.range(1));
  o.autodiff = state.range(2) != 0;
  ceres::Solver::Options so = AlignmentSolverOptions(10);
  so.function_tolerance = so.gradient_tolerance = so.parameter_tolerance = 0.0;
  double iters = 0;
  for (auto _ : state) iters += SolveOnce(f, *f.ts, *param, o, so).iterations;
  state.counters["lm_iters"] = benchmark::Counter(iters, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_FixedIterations)
    ->ArgNames({"param", "ppb", "autodiff"})
    ->Args({0, 1, 0})
    ->Args({0, 50, 0})
    ->Args({0, 1, 1})
    ->Args({0, 50, 1})
    ->Unit(benchmark::kMillisecond);

void BM_EvaluateAlignment(benchmark::State& state) {
  const Frame& f = GetFrame();
  Eigen::VectorXd r;
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  std::vector<uint8_t> valid;
  for (auto _ : state) {
    EvaluateAlignment(*f.ts, f.scene.cam, f.scene.points_ref, f.T0, &r, &J, &valid);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_EvaluateAlignment)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace evtrack

BENCHMARK_MAIN();
