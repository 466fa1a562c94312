// Sliding-window solve speed (solvers/window/sliding_window.h), one core:
// one Estimate of a full window of 5 frames x 2000 sampled points (the new
// frame's marginalisation of the oldest included), at most 10 iterations,
// on synthetic frames of a camera moving at a constant twist (~1 px
// prediction error), with Ceres and with the lean window solver
// (tracker.solver: lean), beside the per-frame solve of one such frame in
// the same run (compare as ratios).
//   bin/bench_window --benchmark_filter=.
// Counters: iterations (Ceres iterations per solve), window (frames).
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "core/time.h"
#include "solvers/tracker.h"
#include "solvers/window/sliding_window.h"
#include "tests/solvers/synthetic_scene.h"

namespace evtrack {
namespace {

constexpr int kFrames = 60;

struct WindowFrames {
  PinholeCamera cam = test_scene::Rig().rectified;
  std::vector<Eigen::Vector3d> pts;
  SemiDenseMap map;
  std::vector<Frame> frames;
  WindowFrames() {
    pts = test_scene::TexturedPoints(cam, 21, 80);
    Vector6d nu;
    nu << 0.3, -0.1, 0.05, 0.2, -0.3, 0.1;
    std::mt19937 rng(1);
    std::normal_distribution<double> g;
    for (int k = 0; k < kFrames; ++k) {
      const SE3 T_world_cam = SE3::Exp(0.01 * k * nu);
      Vector6d d;
      for (int i = 0; i < 6; ++i) d[i] = 0.002 * g(rng);
      Frame f;
      f.index = k + 1;
      f.t_ns = SecToNs(1.0 + 0.01 * k);
      f.T_world_cam_init = T_world_cam * SE3::Exp(d);
      f.kind = RepresentationKind::kTs;
      f.ts = test_scene::RenderNegative(cam, pts, T_world_cam.inverse(), 1.5, f.t_ns);
      // 2000 points spread over the scene.
      const size_t step = std::max<size_t>(1, pts.size() / 2000);
      for (size_t i = 0; i < pts.size() && f.points_ref.size() < 2000; i += step)
        f.points_ref.push_back(pts[i]);
      f.T_cur_ref_init = f.T_world_cam_init.inverse();
      frames.push_back(std::move(f));
    }
  }
};

const WindowFrames& TheFrames() {
  static const WindowFrames f;
  return f;
}

void WindowSolve(benchmark::State& state, const char* marginalization, const char* solver) {
  const WindowFrames& w = TheFrames();
  SlidingWindowOptions o;
  o.window = 5;
  o.marginalization = marginalization;
  TrackerOptions t;
  t.max_iterations = 10;
  t.solver = solver;
  SlidingWindowEstimator est(o, t);
  int k = 0;
  double iters = 0;
  int n = 0, lost = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (k == 0 || k == kFrames) {  // refill: a full window before the timed solves
      est.Reset();
      for (k = 0; k < o.window; ++k) {
        Frame f = w.frames[k];
        est.Estimate(w.map, w.cam, &f);
      }
    }
    Frame f = w.frames[k++];
    state.ResumeTiming();
    est.Estimate(w.map, w.cam, &f);
    iters += f.record.iterations;
    lost += f.tracked ? 0 : 1;
    ++n;
  }
  state.counters["iterations"] = n ? iters / n : 0;
  state.counters["window"] = o.window;
  state.counters["points"] = static_cast<double>(w.frames[0].points_ref.size());
  state.counters["lost"] = lost;
}

void PerFrameSolve(benchmark::State& state, const char* solver) {
  const WindowFrames& w = TheFrames();
  TrackerOptions t;
  t.max_iterations = 10;
  t.solver = solver;
  const Tracker tracker(t);
  int k = 0;
  double iters = 0;
  int n = 0;
  for (auto _ : state) {
    const Frame& f = w.frames[k];
    k = (k + 1) % kFrames;
    const TrackResult r = tracker.Solve(*f.ts, w.cam, f.points_ref, f.T_cur_ref_init);
    benchmark::DoNotOptimize(r.T_cur_ref);
    iters += r.record.iterations;
    ++n;
  }
  state.counters["iterations"] = n ? iters / n : 0;
}

BENCHMARK_CAPTURE(WindowSolve, schur, "schur", "ceres")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(WindowSolve, fixed, "fixed", "ceres")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(WindowSolve, schur_lean, "schur", "lean")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(WindowSolve, fixed_lean, "fixed", "lean")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(PerFrameSolve, ceres, "ceres")->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(PerFrameSolve, lean, "lean")->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace
}  // namespace evtrack

BENCHMARK_MAIN();
