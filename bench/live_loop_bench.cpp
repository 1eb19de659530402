// The live loop's work per Ping360 profile, the network left out: the estimator (range extraction and
// centre tracker, causal), the controller and the stick mapping, on a bundled traversal's profiles
// (1 m range, 666 samples) after a warm-up turn. Counters: p50 and p99 latency, heap allocations per
// profile (a counting operator new). Baseline in the same run: the range extraction alone.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <vector>

#include "pipescan/core/centre/centring_controller.h"
#include "pipescan/core/control/stick_mapping.h"
#include "pipescan/io/pingviewer/log_reader.h"
#include "pipescan/pipeline/live_estimator.h"

namespace {
std::atomic<std::size_t> g_allocations{0};
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace pipescan;

struct Profile {
  double t_s;
  io::ping::Ping360DeviceData data;
  std::vector<std::uint8_t> samples;
};

std::vector<Profile> profiles() {
  auto reader = io::pingviewer::LogReader::open(std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" /
                                                "sim" / "straight_clean" / "ping360.bin");
  std::vector<Profile> out;
  while (auto m = (*reader)->next()) {
    if (!*m) continue;
    if (const auto* d = std::get_if<io::ping::Ping360DeviceData>(&(*m)->message))
      out.push_back({(*m)->t_s, *d, {d->data.begin(), d->data.end()}});
  }
  for (Profile& p : out) p.data.data = p.samples;
  return out;
}

void BM_LiveLoopPerProfile(benchmark::State& state) {
  const std::vector<Profile> input = profiles();
  std::vector<double> latencies_us;
  std::size_t allocations = 0, measured = 0;
  for (auto _ : state) {
    auto estimator = *pipeline::LiveEstimator::create({});
    core::CentringController controller;
    const core::StickMappingOptions sticks;
    const std::size_t warm = 80;  // two turns at 10-grad steps
    for (std::size_t i = 0; i < input.size(); ++i) {
      const std::size_t before = g_allocations.load();
      const auto t0 = std::chrono::steady_clock::now();
      estimator.add_depth(input[i].t_s, 2.0);
      const pipeline::PingOutput* out = estimator.add_ping360(input[i].t_s, input[i].data);
      core::CentringInput in;
      if (out) {
        in.centre_valid = out->track.output.estimate.initialised;
        in.centre_body_m = out->track.output.estimate.centre_body_m;
        in.centre_variance_m2 = out->track.output.control_variance_m2;
      }
      const core::Sticks s = core::to_sticks(controller.update(in, 0.05), sticks);
      benchmark::DoNotOptimize(s);
      const auto t1 = std::chrono::steady_clock::now();
      const std::size_t after = g_allocations.load();  // before the bench's own vector grows
      if (i < warm) continue;
      allocations += after - before;
      latencies_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      ++measured;
    }
  }
  std::sort(latencies_us.begin(), latencies_us.end());
  state.counters["p50_us"] = latencies_us[latencies_us.size() / 2];
  state.counters["p99_us"] = latencies_us[latencies_us.size() * 99 / 100];
  state.counters["allocs_per_profile"] = static_cast<double>(allocations) / static_cast<double>(measured);
}
BENCHMARK(BM_LiveLoopPerProfile)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
