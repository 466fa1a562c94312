// Tracker and degeneracy-check speed on a synthetic frame (2000 sampled map
// points, 346x260, ~1 px initial error: a typical 100 Hz frame), one core.
//   bin/bench_tracker --benchmark_filter=.
// Counters: iterations (Ceres iterations per frame), points.
#include <benchmark/benchmark.h>

#include "solvers/degeneracy.h"
#include "solvers/tracker.h"
#include "tests/solvers/synthetic_scene.h"

namespace evtrack {
namespace {

struct Frame {
  PinholeCamera cam = test_scene::Rig().rectified;
  std::vector<Eigen::Vector3d> pts;
  std::unique_ptr<TrackingImage> img;
  SE3 T_true{ExpSO3(Eigen::Vector3d(0.01, -0.02, 0.015)), Eigen::Vector3d(0.02, 0.01, -0.03)};
  SE3 T_init;
  SemiDenseMap map;
  Frame() {
    pts = test_scene::TexturedPoints(cam, 21, 60);
    img = test_scene::RenderNegative(cam, pts, T_true, 1.5);
    // ~1 px: 3 mm and 0.2 deg.
    T_init =
        SE3(ExpSO3(Eigen::Vector3d(0.002, -0.002, 0.001)), Eigen::Vector3d(0.002, -0.0015, 0.0015)) * T_true;
    for (const auto& p : pts) map.points.push_back({p, 1.0 / p.z(), 0.0});
  }
};

const Frame& TheFrame() {
  static const Frame f;
  return f;
}

void TrackFrame(benchmark::State& state, bool autodiff, const std::string& param, int points_per_block,
                const std::string& solver = "ceres", bool zero_tolerances = false) {
  const Frame& f = TheFrame();
  TrackerOptions o;
  o.solver = solver;
  o.autodiff = autodiff;
  o.parameterization = param;
  o.points_per_block = points_per_block;
  if (zero_tolerances) o.function_tolerance = o.parameter_tolerance = 0.0;
  const Tracker tracker(o);
  std::vector<Eigen::Vector3d> sample;
  SE3 T_cur_ref;
  tracker.SelectPoints(f.map, f.T_init.inverse(), f.cam, *f.img, 1, &sample, &T_cur_ref);
  double iters = 0, err_px = 0;
  int n = 0;
  for (auto _ : state) {
    const TrackResult r = tracker.Solve(*f.img, f.cam, sample, T_cur_ref);
    benchmark::DoNotOptimize(r.T_cur_ref);
    iters += r.record.iterations;
    ++n;
    if (n == 1) {  // residual image misalignment of the solution (RMS px)
      double sq = 0;
      for (const auto& p : sample)
        sq += (f.cam.Project(r.T_cur_ref * p) - f.cam.Project(f.T_true * p)).squaredNorm();
      err_px = std::sqrt(sq / sample.size());
    }
  }
  state.counters["iterations"] = iters / std::max(1, n);
  state.counters["err_px"] = err_px;
  state.counters["points"] = static_cast<double>(sample.size());
}

// Like for like (issue 14): the same frame, both solvers exactly 10
// iterations (tolerances zero); the ratio of the two is the lean speed-up.
void BM_TrackFrameCeres(benchmark::State& s) { TrackFrame(s, false, "cayley", 50, "ceres", true); }
void BM_TrackFrameLean(benchmark::State& s) { TrackFrame(s, false, "cayley", 50, "lean", true); }
BENCHMARK(BM_TrackFrameCeres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackFrameLean)->Unit(benchmark::kMillisecond);
// The lean solve starting from the normal equations of the degeneracy check
// (lambda for free): check + solve, against BM_TrackFrameLean + BM_DegeneracyCheck2000.
void BM_TrackFrameLeanWithDegeneracy(benchmark::State& state) {
  const Frame& f = TheFrame();
  TrackerOptions o;
  o.solver = "lean";
  o.function_tolerance = o.parameter_tolerance = 0.0;
  const Tracker tracker(o);
  std::vector<Eigen::Vector3d> sample;
  SE3 T_cur_ref;
  tracker.SelectPoints(f.map, f.T_init.inverse(), f.cam, *f.img, 1, &sample, &T_cur_ref);
  AlignmentNormalEquations ne;
  for (auto _ : state) {
    tracker.Linearize(*f.img, f.cam, sample, T_cur_ref, 300, &ne);
    const DegeneracyResult d =
        DegeneracyFromBatches(ne.H_canonical_batches, 300, static_cast<int>(sample.size()), ne.points_valid);
    benchmark::DoNotOptimize(d.lambda_esvo);
    const TrackResult r = tracker.Solve(*f.img, f.cam, sample, T_cur_ref, &ne);
    benchmark::DoNotOptimize(r.T_cur_ref);
  }
}
BENCHMARK(BM_TrackFrameLeanWithDegeneracy)->Unit(benchmark::kMillisecond);

void BM_TrackFrameAnalytic(benchmark::State& s) { TrackFrame(s, false, "cayley", 50); }
void BM_TrackFrameLeanDefaultTolerances(benchmark::State& s) { TrackFrame(s, false, "cayley", 50, "lean"); }
BENCHMARK(BM_TrackFrameLeanDefaultTolerances)->Unit(benchmark::kMillisecond);
// ESVO's scheme: 10 steps on batches of 300 points (tolerance zero).
void BM_TrackFrameEsvoBatched(benchmark::State& s) {
  TrackFrame(s, false, "cayley", 50, "esvo_batched", true);
}
BENCHMARK(BM_TrackFrameEsvoBatched)->Unit(benchmark::kMillisecond);
void BM_TrackFrameAutodiff(benchmark::State& s) { TrackFrame(s, true, "cayley", 50); }
void BM_TrackFrameAnalyticSe3(benchmark::State& s) { TrackFrame(s, false, "se3", 50); }
void BM_TrackFrameAnalyticOneBlockPerPoint(benchmark::State& s) { TrackFrame(s, false, "cayley", 1); }
void BM_TrackFramePointsPerBlock(benchmark::State& s) {
  TrackFrame(s, false, "cayley", static_cast<int>(s.range(0)));
}
BENCHMARK(BM_TrackFrameAnalytic)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackFramePointsPerBlock)
    ->Arg(20)
    ->Arg(100)
    ->Arg(250)
    ->Arg(500)
    ->Arg(2000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackFrameAutodiff)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackFrameAnalyticSe3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackFrameAnalyticOneBlockPerPoint)->Unit(benchmark::kMillisecond);

void BM_DegeneracyCheck2000(benchmark::State& state) {
  const Frame& f = TheFrame();
  const Tracker tracker{TrackerOptions()};
  std::vector<Eigen::Vector3d> sample;
  SE3 T_cur_ref;
  tracker.SelectPoints(f.map, f.T_init.inverse(), f.cam, *f.img, 1, &sample, &T_cur_ref);
  const DegeneracyAnalyzer a;
  for (auto _ : state) {
    const DegeneracyResult d = a.Analyze(*f.img, f.cam, sample, T_cur_ref);
    benchmark::DoNotOptimize(d.lambda_esvo);
  }
  state.counters["points"] = static_cast<double>(sample.size());
}
BENCHMARK(BM_DegeneracyCheck2000)->Unit(benchmark::kMicrosecond);

void BM_SelectPoints(benchmark::State& state) {
  const Frame& f = TheFrame();
  const Tracker tracker{TrackerOptions()};
  std::vector<Eigen::Vector3d> sample;
  SE3 T_cur_ref;
  uint64_t seed = 0;
  for (auto _ : state) {
    tracker.SelectPoints(f.map, f.T_init.inverse(), f.cam, *f.img, ++seed, &sample, &T_cur_ref);
    benchmark::DoNotOptimize(sample.data());
  }
  state.counters["map_points"] = static_cast<double>(f.map.size());
}
BENCHMARK(BM_SelectPoints)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace evtrack

BENCHMARK_MAIN();
