#pragma once
// Deterministic random numbers for the simulator: the same seed gives the same stream on every
// platform and standard library (std::normal_distribution is implementation-defined, so we do not
// use <random> distributions). xoshiro256** seeded through splitmix64; not thread-safe.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace pipescan::sim {

class Rng {
 public:
  // stream separates independent users of one scenario seed (pipe, trajectory, each sensor), so
  // adding draws to one model never changes another model's noise.
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0) {
    std::uint64_t x = seed ^ (0x9e3779b97f4a7c15ULL * (stream + 1));
    for (std::uint64_t& s : state_) s = splitmix64(x);
  }

  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal by Box-Muller (no cached second value: every call costs two uniforms, so the
  // stream position depends only on the number of calls).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  double normal(double sigma) { return sigma * normal(); }
  bool bernoulli(double p) { return uniform() < p; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_[4]{};
};

// Stream ids, one per consumer of the scenario seed.
inline constexpr std::uint64_t kStreamTrajectory = 1;
inline constexpr std::uint64_t kStreamPing360 = 2;
inline constexpr std::uint64_t kStreamPing1d = 3;
inline constexpr std::uint64_t kStreamNav = 4;
inline constexpr std::uint64_t kStreamAccel = 5;  // the accelerometer and the attitude's bias

}  // namespace pipescan::sim
