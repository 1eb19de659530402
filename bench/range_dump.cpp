// Writes Ping360-like pings and the PaperDetector's answers for scripts/compare_range_scipy.py,
// and times the detector on exactly those pings so the script can print a same-run speed ratio.
// Usage: range_dump --out FILE [--count 2000] [--samples 666] [--seed 42]
// Format (little-endian): "PSRANGE\0", u32 version 1, u32 count, u32 samples, f64 C++ seconds per
// profile; then per profile: f64 r_max, i32 peak k* (-1 none), i32 has_range, f64 range, samples.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "../tests/core/sonar/synthetic_profiles.h"
#include "pipescan/core/sonar/paper_detector.h"

int main(int argc, char** argv) {
  using namespace pipescan::core;
  std::string out_path;
  std::uint32_t count = 2000;
  std::uint32_t samples = 666;
  std::uint64_t seed = 42;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::string value = argv[i + 1];
    if (key == "--out")
      out_path = value;
    else if (key == "--count")
      count = static_cast<std::uint32_t>(std::stoul(value));
    else if (key == "--samples")
      samples = static_cast<std::uint32_t>(std::stoul(value));
    else if (key == "--seed")
      seed = std::stoull(value);
    else {
      std::cerr << "unknown option " << key << "\n";
      return 2;
    }
  }
  if (out_path.empty()) {
    std::cerr << "usage: range_dump --out FILE [--count N] [--samples N] [--seed S]\n";
    return 2;
  }
  std::vector<std::vector<std::uint8_t>> pings;
  for (std::uint32_t i = 0; i < count; ++i)
    pings.push_back(testing::generate_ping_like(seed * 100003 + i, samples));
  std::vector<SonarProfile> profiles;
  for (const auto& v : pings) profiles.push_back(testing::make_profile(v));

  PaperDetector detector;
  std::vector<RangeDetection> results(count);
  // Best of several passes over all pings: the figure the script divides by.
  double best = 1e300;
  for (int pass = 0; pass < 20; ++pass) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint32_t i = 0; i < count; ++i) results[i] = detector.detect(profiles[i]);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count() / count);
  }

  std::ofstream out(out_path, std::ios::binary);
  const auto put = [&](const auto& v) { out.write(reinterpret_cast<const char*>(&v), sizeof(v)); };
  out.write("PSRANGE\0", 8);
  put(std::uint32_t{1});
  put(count);
  put(samples);
  put(best);
  for (std::uint32_t i = 0; i < count; ++i) {
    const RangeDetection& d = results[i];
    put(profiles[i].max_range_m());
    // Published mapping: bin = n0 + k* + (L - 1) unless clipped; the script recomputes k*.
    const std::int32_t peak = d.ok() ? static_cast<std::int32_t>(*d.bin) - 20 - 14 : -1;
    put(peak);
    put(std::int32_t{d.ok() ? 1 : 0});
    put(d.ok() ? *d.range_m : 0.0);
    out.write(reinterpret_cast<const char*>(pings[i].data()), static_cast<std::streamsize>(samples));
  }
  std::cout << "wrote " << count << " pings of " << samples << " samples to " << out_path << "; C++ "
            << best * 1e6 << " us/profile\n";
  return out ? 0 : 1;
}
