// Profiles per second of each range detector on Ping360-like pings (ring-down, speckle, a wall
// 0.12-0.6 m out, multipath; fixed seed) at 666 samples (1 m range) and 1200 samples.
// items_per_second = profiles/s on one core. Figures and the scipy ratio: docs/range-extraction.md.
#include <benchmark/benchmark.h>

#include <vector>

#include "../tests/core/sonar/synthetic_profiles.h"
#include "pipescan/core/sonar/range_extractor.h"

namespace {

using namespace pipescan::core;

constexpr std::size_t kPings = 512;  // distinct pings cycled through, so branches do not memorise

struct Pings {
  std::vector<std::vector<std::uint8_t>> samples;
  std::vector<SonarProfile> profiles;
  explicit Pings(std::size_t n) {
    samples.reserve(kPings);
    for (std::size_t s = 0; s < kPings; ++s) samples.push_back(testing::generate_ping_like(s, n));
    for (const auto& v : samples) profiles.push_back(testing::make_profile(v));
  }
};

const Pings& pings(std::size_t n) {
  static const Pings p666(666);
  static const Pings p1200(1200);
  return n == 666 ? p666 : p1200;
}

template <class Run>
void run_pings(benchmark::State& state, Run&& run) {
  const Pings& p = pings(static_cast<std::size_t>(state.range(0)));
  std::size_t i = 0;
  std::size_t found = 0;
  for (auto _ : state) {
    const RangeDetection d = run(p.profiles[i]);
    found += d.ok() ? 1 : 0;
    benchmark::DoNotOptimize(d);
    i = (i + 1) % kPings;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}

void BM_Paper(benchmark::State& state) {
  PaperDetector detector;
  run_pings(state, [&](const SonarProfile& p) { return detector.detect(p); });
}

void BM_PaperEdgeCentre(benchmark::State& state) {
  PaperDetector detector;
  run_pings(state, [&](const SonarProfile& p) { return detector.detect(p, BinMapping::EdgeCentre); });
}

void BM_Cwt(benchmark::State& state) {
  CwtDetector detector;
  run_pings(state, [&](const SonarProfile& p) { return detector.detect(p); });
}

void BM_Threshold(benchmark::State& state) {
  ThresholdDetector detector;
  run_pings(state, [&](const SonarProfile& p) { return detector.detect(p); });
}

void BM_Strongest(benchmark::State& state) {
  StrongestDetector detector;
  run_pings(state, [&](const SonarProfile& p) { return detector.detect(p); });
}

void BM_FirstReturn(benchmark::State& state) {
  FirstReturnDetector detector;
  run_pings(state, [&](const SonarProfile& p) { return detector.detect(p); });
}

// The default extractor (RangeExtractorOptions{}: first_return, no filter), as `pipescan ranges` runs it.
void BM_ExtractorDefault(benchmark::State& state) {
  RangeExtractor extractor;
  run_pings(state, [&](const SonarProfile& p) { return extractor.process(p).detection; });
}

}  // namespace

BENCHMARK(BM_Paper)->Arg(666)->Arg(1200);
BENCHMARK(BM_PaperEdgeCentre)->Arg(666)->Arg(1200);
BENCHMARK(BM_Cwt)->Arg(666)->Arg(1200);
BENCHMARK(BM_Threshold)->Arg(666)->Arg(1200);
BENCHMARK(BM_Strongest)->Arg(666)->Arg(1200);
BENCHMARK(BM_FirstReturn)->Arg(666)->Arg(1200);
BENCHMARK(BM_ExtractorDefault)->Arg(666)->Arg(1200);
