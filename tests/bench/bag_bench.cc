// Reading events from a ROS bag: the whole path a tracker uses (BagCursor ->
// chunk decompression -> dvs_msgs/EventArray decoding straight into the
// EventStream SoA -> EventSource::ReadUntil slices). The bag (2 M events in
// messages of 4000 events, ~768 KB chunks, as `rosbag record` writes them) is
// written once per compression into the temp folder.
//   bin/bench_bag --benchmark_filter=BM_ReadBagEvents/lz4
// Reports items_per_second = events per second on one core.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <random>
#include <set>
#include <string>

#include "core/io/ros_msgs.h"
#include "core/io/rosbag.h"
#include "core/io/rosbag_sequence.h"
#include "core/io/rosbag_writer.h"

namespace evtrack {
namespace {

constexpr size_t kEvents = 2000000;
constexpr size_t kPerMessage = 4000;

std::string BagPath(const std::string& compression) {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp ? tmp : "/tmp") + "/evtrack_bench_" + compression + ".bag";
}

void WriteBenchBag(const std::string& path, const std::string& compression) {
  std::mt19937 rng(1);
  EventStream ev;
  ev.Reserve(kEvents);
  int64_t t = 1468939993000000000LL;
  // Events clustered like a moving edge (compressible like real data).
  for (size_t i = 0; i < kEvents; ++i) {
    t += 1000 + rng() % 2000;
    const uint16_t x = static_cast<uint16_t>((i / 64 + rng() % 8) % 346);
    ev.Append(x, static_cast<uint16_t>(rng() % 260), t, rng() & 1);
  }
  BagWriter w;
  if (!w.Open(path, compression).ok()) std::abort();
  const uint32_t c = w.AddConnection("/davis/left/events", "dvs_msgs/EventArray");
  std::vector<uint8_t> m;
  for (size_t i = 0; i < ev.size(); i += kPerMessage) {
    m.clear();
    RosHeader h;
    h.stamp_ns = ev.t_ns()[i];
    const size_t j = std::min(ev.size(), i + kPerMessage);
    EncodeEventArray(h, 346, 260, ev.SliceIndex(i, j), &m);
    if (!w.Write(c, ev.t_ns()[j - 1], m).ok()) std::abort();
  }
  if (!w.Close().ok()) std::abort();
}

void BM_ReadBagEvents(benchmark::State& state, const std::string& compression) {
  const std::string path = BagPath(compression);
  static std::set<std::string> written;  // once per compression (the runner calls this several times)
  if (written.insert(compression).second) WriteBenchBag(path, compression);
  std::unique_ptr<BagReader> bag;
  if (!BagReader::Open(path, &bag).ok()) std::abort();
  EventStream out;
  size_t total = 0;
  for (auto _ : state) {
    std::unique_ptr<EventSource> src;
    if (!OpenBagEventSource(*bag, "/davis/left/events", 346, 260, &src).ok()) std::abort();
    int64_t t_ns = bag->index().t_begin_ns();
    size_t n = 0;
    while (!src->Done()) {
      t_ns += 10000000;  // 10 ms slices, as the tracker at 100 Hz
      out.Clear();
      if (!src->ReadUntil(t_ns, &out).ok()) std::abort();
      n += out.size();
    }
    total += n;
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(static_cast<int64_t>(total));
  state.counters["events"] = static_cast<double>(kEvents);
}

BENCHMARK_CAPTURE(BM_ReadBagEvents, lz4, std::string("lz4"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadBagEvents, none, std::string("none"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadBagEvents, bz2, std::string("bz2"))->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_DecodeEventArray(benchmark::State& state) {
  EventStream ev;
  for (size_t i = 0; i < kPerMessage; ++i)
    ev.Append(i % 346, i % 260, 1468939993000000000LL + 1000 * i, i & 1);
  std::vector<uint8_t> m;
  EncodeEventArray(RosHeader(), 346, 260, ev.All(), &m);
  EventStream out;
  for (auto _ : state) {
    out.Clear();
    if (!DecodeEventArray(m.data(), m.size(), &out).ok()) std::abort();
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kPerMessage));
}
BENCHMARK(BM_DecodeEventArray);

}  // namespace
}  // namespace evtrack

BENCHMARK_MAIN();
