// Simulator speed: texture generation, one stereo render + event step, and
// a whole simu_office_6dof second (left+right, full resolution, no files).
//   bin/bench_sim --benchmark_filter=Office6dof
#include <benchmark/benchmark.h>

#include "core/io/builtin.h"
#include "core/sim/simulator.h"

namespace evtrack {
namespace sim {
namespace {

void BM_OfficeTexture(benchmark::State& state) {
  for (auto _ : state) {
    Scene s = MakeScene(SceneKind::kOffice, 1);
    benchmark::DoNotOptimize(s.textures.size());
  }
}
BENCHMARK(BM_OfficeTexture)->Unit(benchmark::kMillisecond);

void BM_RenderAndStep(benchmark::State& state) {
  const Scene scene = MakeScene(SceneKind::kOffice, 1);
  SimulatorOptions o;
  const StereoRig rig = o.Rig();
  Renderer r(scene, rig.rectified);
  std::vector<float> img(rig.rectified.width * rig.rectified.height);
  EventGenerator g(rig.rectified.width, rig.rectified.height, o.events);
  const auto m = MakeMotion(MotionKind::kSixDof, 1, scene.wall_z);
  r.Render(m->T_world_cam(0), img.data(), nullptr);
  g.Init(img.data(), 0);
  EventStream out;
  int64_t t = 0;
  for (auto _ : state) {
    t += 1000000;
    r.Render(m->T_world_cam(t * 1e-9), img.data(), nullptr);
    g.Step(img.data(), t, &out);
    if (out.size() > 1000000) out.Clear();
  }
  state.SetItemsProcessed(state.iterations() * img.size());
}
BENCHMARK(BM_RenderAndStep)->Unit(benchmark::kMillisecond);

// One second of simu_office_6dof (both cameras, depth at 20 Hz), in memory.
void BM_Office6dofOneSecond(benchmark::State& state) {
  SimulationSpec spec;
  BuiltinSequenceSpec("simu_office_6dof", &spec);
  SimulatorOptions o;
  BuiltinSimulatorOptions("simu_office_6dof", 1.0, -1, &o);
  o.progress = false;
  const Scene scene = MakeSpecScene(spec, o.seed);
  const auto motion = MakeSpecMotion(spec, o.seed, scene);
  uint64_t events = 0;
  for (auto _ : state) {
    Simulator sim(scene, *motion, o);
    SimulationSummary sum;
    sim.Run(
        [&](CameraSide, const EventStream& c) {
          events += c.size();
          return Status::Ok();
        },
        [](int64_t, const float*) { return Status::Ok(); }, "bench", &sum);
    state.counters["steps"] = static_cast<double>(sum.steps);
  }
  state.counters["events_per_sim_s"] = benchmark::Counter(static_cast<double>(events) / state.iterations());
}
BENCHMARK(BM_Office6dofOneSecond)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace sim
}  // namespace evtrack

BENCHMARK_MAIN();
