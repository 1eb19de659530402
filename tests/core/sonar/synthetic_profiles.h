#pragma once
// Integer-only synthetic Ping360 profiles, bit for bit the generator in
// scripts/compare_range_scipy.py, so fixtures store (kind, seed, N) and scipy's answers only.
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pipescan/core/sonar/sonar_profile.h"

namespace pipescan::core::testing {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t below(std::uint64_t n) { return next() % n; }

 private:
  std::uint64_t state_;
};

inline int kind_id(const std::string& kind) {
  if (kind == "uniform") return 0;
  if (kind == "blocks") return 1;
  if (kind == "echo") return 2;
  if (kind == "step") return 3;
  throw std::invalid_argument("unknown profile kind " + kind);
}

inline std::vector<std::uint8_t> generate_profile(const std::string& kind, std::uint64_t seed,
                                                  std::size_t n) {
  SplitMix64 rng(seed * 1000003ull + static_cast<std::uint64_t>(kind_id(kind)));
  std::vector<std::uint8_t> out;
  out.reserve(n);
  const auto span_below = [&](std::size_t margin) {
    return rng.below(std::max<std::uint64_t>(1, n > margin ? n - margin : 0));
  };
  if (kind == "uniform") {
    for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<std::uint8_t>(rng.below(256)));
    return out;
  }
  if (kind == "blocks") {
    while (out.size() < n) {
      const std::uint64_t length = 1 + rng.below(12);
      const std::uint64_t level = rng.below(256);
      for (std::uint64_t j = 0; j < length; ++j) out.push_back(static_cast<std::uint8_t>(level));
    }
    out.resize(n);
    return out;
  }
  if (kind == "step") {
    const std::uint64_t lo = rng.below(60);
    const std::uint64_t hi = lo + 40 + rng.below(256 - lo - 40);
    const std::uint64_t edge = 30 + span_below(60);
    for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<std::uint8_t>(i < edge ? lo : hi));
    return out;
  }
  const std::uint64_t ring = 200 + rng.below(56);
  const std::uint64_t ring_len = 10 + rng.below(30);
  const std::uint64_t noise_amp = 5 + rng.below(40);
  const std::uint64_t wall = 25 + span_below(60);
  const std::uint64_t amp = 40 + rng.below(216);
  const std::uint64_t rise = 1 + rng.below(6);
  const std::uint64_t decay = 5 + rng.below(40);
  const bool multipath = rng.below(3) == 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    std::uint64_t v = rng.below(noise_amp + 1);
    if (i < ring_len) v += ring * (ring_len - i) / ring_len;
    const std::uint64_t walls[2] = {wall, 2 * wall};
    const std::uint64_t amps[2] = {amp, amp / 2};
    for (int e_i = 0; e_i < (multipath ? 2 : 1); ++e_i) {
      const std::uint64_t w = walls[e_i];
      const std::uint64_t a = amps[e_i];
      std::uint64_t e = 0;
      if (i >= w && i < w + rise) {
        e = a * (i - w + 1) / rise;
      } else if (i >= w + rise) {
        e = a * decay / (decay + i - w - rise);
      }
      v += e * (192 + rng.below(64)) / 256;
    }
    out.push_back(static_cast<std::uint8_t>(std::min<std::uint64_t>(v, 255)));
  }
  return out;
}

// The script's scale: 1.5 mm bins (2 us sample period at 1500 m/s).
inline SonarProfile make_profile(const std::vector<std::uint8_t>& samples) {
  SonarProfile p;
  p.sample_period_s = 2e-6;
  p.speed_of_sound_m_s = 1500.0;
  p.intensity = samples;
  return p;
}

inline std::string data_path(const std::string& name) {
  return std::string(PIPESCAN_SOURCE_DIR) + "/tests/core/sonar/data/" + name;
}

inline std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open fixture " + path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  return lines;
}

}  // namespace pipescan::core::testing

namespace pipescan::core::testing {

// A Ping360-like ping at 1.5 mm/bin for benchmarks (C++ only, not mirrored in the script: the dump
// tool writes the samples): saturated ring-down decaying over ~20 bins, speckled background, a
// wall 0.12-0.6 m out with a 2-4 bin rise and a 10-40 bin decay, a weaker multipath echo at twice
// the range one time in three, and one ping in ten with a wall too faint to pass tau.
inline std::vector<std::uint8_t> generate_ping_like(std::uint64_t seed, std::size_t n) {
  SplitMix64 rng(seed * 0x2545F4914F6CDD1Dull + 17);
  const std::uint64_t ring_len = 8 + rng.below(8);
  const std::uint64_t ring_decay = 15 + rng.below(10);
  const std::uint64_t background = 8 + rng.below(20);
  const std::uint64_t wall = 80 + rng.below(320);
  const bool faint = rng.below(10) == 0;
  const std::uint64_t amp = faint ? 10 + rng.below(15) : 120 + rng.below(136);
  const std::uint64_t rise = 2 + rng.below(3);
  const std::uint64_t decay = 10 + rng.below(31);
  const bool multipath = rng.below(3) == 0;
  std::vector<std::uint8_t> out(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    // Speckle: the product of two uniforms is a cheap heavy-tailed multiplier (0..2).
    const std::uint64_t speckle = rng.below(256) * rng.below(256) / 128;  // 0..510, mean ~128
    std::uint64_t v = background * speckle / 128;
    if (i < ring_len) {
      v += 255;
    } else if (i < ring_len + ring_decay) {
      v += 255 * (ring_len + ring_decay - i) / ring_decay;
    }
    for (int e = 0; e < (multipath ? 2 : 1); ++e) {
      const std::uint64_t w = e == 0 ? wall : 2 * wall;
      const std::uint64_t a = e == 0 ? amp : amp / 3;
      std::uint64_t echo = 0;
      if (i >= w && i < w + rise) {
        echo = a * (i - w + 1) / rise;
      } else if (i >= w + rise) {
        echo = a * decay / (decay + 2 * (i - w - rise));
      }
      v += echo * (160 + rng.below(96)) / 256;
    }
    out[i] = static_cast<std::uint8_t>(std::min<std::uint64_t>(v, 255));
  }
  return out;
}

}  // namespace pipescan::core::testing
