#pragma once
// The float64 arithmetic of the released code, operation for operation, so that uint8 truncation,
// ties and threshold tests come out as in numpy 1.24 / scipy 1.10:
//  * gaussian weights: scipy _gaussian_kernel1d: phi = exp(-0.5 / sigma^2 * x^2), x = -r..r,
//    phi / phi.sum() with numpy's pairwise summation (8 accumulators below 128 terms);
//  * scipy ndimage correlate1d, symmetric branch: t = x0 w0; for j = r..1: t += (x-j + xj) wj;
//  * numpy linspace(1, -1, L): i * step + 1, last = -1; convolve = sequential dot (netlib ddot).
// exp comes from the C library (glibc: correctly rounded here). numpy >= 1.22 on AVX-512 CPUs uses
// its own exp, 1 ulp off for 10 of the 25 weights; see docs/range-extraction.md.
// Products go through rounded_product (no_fma.h): a fused multiply-add would change the rounding.
#include <cstddef>
#include <span>
#include <vector>

namespace pipescan::core::detail {

// numpy's pairwise sum of a float64 array (numpy/core/src/umath/loops_utils.h.src).
double numpy_pairwise_sum(std::span<const double> v);

// Half of scipy's Gaussian kernel: w[0] centre, w[j] at offset +-j, j = 0..radius.
std::vector<double> scipy_gaussian_half_weights(double sigma, double truncate);
int scipy_gaussian_radius(double sigma, double truncate);

// numpy.linspace(1.0, -1.0, n).
std::vector<double> numpy_linspace_one_to_minus_one(int n);

}  // namespace pipescan::core::detail
