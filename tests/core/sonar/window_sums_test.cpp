// The detector's blocked prefix sums (core/src/sonar/window_sums.h, a private header) against exact
// integer sums: every length (tails of 0..3 past the four-lane blocks) and the largest window sums.
#include "sonar/window_sums.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace pipescan::core::detail {
namespace {

void expect_exact(const std::vector<double>& window_sum, double inv_w) {
  const std::size_t n = window_sum.size();
  std::vector<double> index(n), y(n), sum(n + 1, -1.0), sum_sq(n + 1, -1.0), sum_ky(n + 1, -1.0);
  for (std::size_t k = 0; k < n; ++k) index[k] = static_cast<double>(k);
  smooth_and_prefix_sums(window_sum.data(), index.data(), inv_w, n, y.data(), sum.data(), sum_sq.data(),
                         sum_ky.data());
  std::int64_t s = 0, s_sq = 0, s_ky = 0;
  ASSERT_EQ(sum[0], 0.0);
  ASSERT_EQ(sum_sq[0], 0.0);
  ASSERT_EQ(sum_ky[0], 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto w = static_cast<std::int64_t>(window_sum[i]);
    s += w;
    s_sq += w * w;
    s_ky += static_cast<std::int64_t>(i) * w;
    ASSERT_EQ(y[i], window_sum[i] * inv_w) << "n " << n << " i " << i;
    ASSERT_EQ(sum[i + 1], static_cast<double>(s)) << "n " << n << " i " << i;
    ASSERT_EQ(sum_sq[i + 1], static_cast<double>(s_sq)) << "n " << n << " i " << i;
    ASSERT_EQ(sum_ky[i + 1], static_cast<double>(s_ky)) << "n " << n << " i " << i;
  }
}

TEST(WindowSums, EqualTheExactIntegerSumsAtEveryLength) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(0, 3 * 255);
  for (std::size_t n = 0; n <= 41; ++n) {
    std::vector<double> w(n);
    for (auto& v : w) v = value(rng);
    expect_exact(w, 1.0 / 3.0);
  }
}

TEST(WindowSums, StayExactForTheLongestProfileOfTheWidestWindow) {
  // 65 535 samples (a Ping message's 16-bit length) of the largest window sum, 63 * 255.
  expect_exact(std::vector<double>(65535, 63.0 * 255.0), 1.0 / 63.0);
}

}  // namespace
}  // namespace pipescan::core::detail
