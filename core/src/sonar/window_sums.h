#pragma once
// The first-return detector's smoothing and the prefix sums its floor windows read (prepare).
// Given the window sums W_i of an 8-bit profile (integers, W_i <= 63 * 255) for i < n <= 2^20:
//   y[i] = W_i * inv_w, sum[i + 1] = sum_{k<=i} W_k, sum_sq[i + 1] = sum W_k^2, sum_ky[i + 1] = sum k W_k,
// with sum[0] = sum_sq[0] = sum_ky[0] = 0. Every partial sum is an integer below 2^53, so doubles hold
// it exactly and the blocked (SIMD) summation order gives the same bits as a serial loop.
#include <cstddef>

namespace pipescan::core::detail {

void smooth_and_prefix_sums(const double* window_sum, const double* index, double inv_w, std::size_t n,
                            double* y, double* sum, double* sum_sq, double* sum_ky);

}  // namespace pipescan::core::detail
