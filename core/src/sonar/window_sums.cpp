#include "sonar/window_sums.h"

namespace pipescan::core::detail {
namespace {

// Four doubles; GCC and Clang lower it to two SSE2 registers in the default clone.
using V4 = double __attribute__((vector_size(32)));
constexpr std::size_t kLanes = 4;

// a becomes the inclusive prefix sum of its four lanes plus the carry: {c+a0, c+a0+a1, ...}. Two
// shifted adds. (By reference: a 32-byte vector passed by value would change the default clone's ABI.)
inline void scan(V4& a, double carry) {
  const V4 zero = {0.0, 0.0, 0.0, 0.0};
  a += __builtin_shufflevector(zero, a, 0, 4, 5, 6);
  a += __builtin_shufflevector(zero, a, 0, 1, 4, 5);
  a += carry;
}

// The cloned function is file-local, called through the plain one below: a target_clones function
// called from another file through a declaration without the attribute does not link with every
// compiler (Clang before 18 names its dispatcher differently).
__attribute__((target_clones("avx2", "default"))) void smooth_and_prefix_sums_cloned(
    const double* __restrict window_sum, const double* __restrict index, double inv_w, std::size_t n,
    double* __restrict y, double* __restrict sum, double* __restrict sum_sq, double* __restrict sum_ky) {
  double s = 0.0, s_sq = 0.0, s_ky = 0.0;
  sum[0] = sum_sq[0] = sum_ky[0] = 0.0;
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    V4 w, k;
    __builtin_memcpy(&w, window_sum + i, sizeof w);
    __builtin_memcpy(&k, index + i, sizeof k);
    const V4 smoothed = w * inv_w;
    V4 a = w, b = w * w, c = k * w;
    scan(a, s);
    scan(b, s_sq);
    scan(c, s_ky);
    __builtin_memcpy(y + i, &smoothed, sizeof smoothed);
    __builtin_memcpy(sum + i + 1, &a, sizeof a);
    __builtin_memcpy(sum_sq + i + 1, &b, sizeof b);
    __builtin_memcpy(sum_ky + i + 1, &c, sizeof c);
    s = a[kLanes - 1];
    s_sq = b[kLanes - 1];
    s_ky = c[kLanes - 1];
  }
  for (; i < n; ++i) {
    const double w = window_sum[i];
    y[i] = w * inv_w;
    s += w;
    s_sq += w * w;
    s_ky += index[i] * w;
    sum[i + 1] = s;
    sum_sq[i + 1] = s_sq;
    sum_ky[i + 1] = s_ky;
  }
}

}  // namespace

void smooth_and_prefix_sums(const double* window_sum, const double* index, double inv_w, std::size_t n,
                            double* y, double* sum, double* sum_sq, double* sum_ky) {
  smooth_and_prefix_sums_cloned(window_sum, index, inv_w, n, y, sum, sum_sq, sum_ky);
}

}  // namespace pipescan::core::detail
