#include "sonar/numpy_emulation.h"

#include <cmath>

#include "sonar/no_fma.h"

namespace pipescan::core::detail {

namespace {
// numpy's PW_BLOCKSIZE: below it the sum uses 8 interleaved accumulators, above it recursion.
constexpr std::size_t kPairwiseBlock = 128;
constexpr std::size_t kUnroll = 8;
}  // namespace

double numpy_pairwise_sum(std::span<const double> v) {
  const std::size_t n = v.size();
  if (n < kUnroll) {
    double res = 0.0;
    for (const double x : v) res += x;
    return res;
  }
  if (n <= kPairwiseBlock) {
    double r[kUnroll];
    for (std::size_t j = 0; j < kUnroll; ++j) r[j] = v[j];
    std::size_t i = kUnroll;
    for (; i < n - (n % kUnroll); i += kUnroll) {
      for (std::size_t j = 0; j < kUnroll; ++j) r[j] += v[i + j];
    }
    double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) res += v[i];
    return res;
  }
  std::size_t n2 = n / 2;
  n2 -= n2 % kUnroll;
  return numpy_pairwise_sum(v.first(n2)) + numpy_pairwise_sum(v.subspan(n2));
}

int scipy_gaussian_radius(double sigma, double truncate) { return static_cast<int>(truncate * sigma + 0.5); }

std::vector<double> scipy_gaussian_half_weights(double sigma, double truncate) {
  const int r = scipy_gaussian_radius(sigma, truncate);
  const double scale = -0.5 / (sigma * sigma);
  std::vector<double> phi(static_cast<std::size_t>(2 * r + 1));
  for (int x = -r; x <= r; ++x) {
    phi[static_cast<std::size_t>(x + r)] = std::exp(rounded_product(scale, static_cast<double>(x * x)));
  }
  const double total = numpy_pairwise_sum(phi);
  std::vector<double> half(static_cast<std::size_t>(r + 1));
  for (int j = 0; j <= r; ++j)
    half[static_cast<std::size_t>(j)] = phi[static_cast<std::size_t>(r + j)] / total;
  return half;
}

std::vector<double> numpy_linspace_one_to_minus_one(int n) {
  std::vector<double> y(static_cast<std::size_t>(n));
  if (n == 1) {
    y[0] = 1.0;
    return y;
  }
  const double step = (-1.0 - 1.0) / static_cast<double>(n - 1);
  for (int i = 0; i < n; ++i)
    y[static_cast<std::size_t>(i)] = rounded_product(static_cast<double>(i), step) + 1.0;
  y.back() = -1.0;
  return y;
}

}  // namespace pipescan::core::detail
