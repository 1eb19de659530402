#pragma once
// Private: the basis 1, sin t, cos t, sin 2t, cos 2t of an angle t given by its sine and cosine (the
// second harmonic from the double-angle identities: no further trigonometry). The section fit's
// taper regression and the scan range predictor's r(theta) both use it.
#include <Eigen/Core>

namespace pipescan::core::detail {

using Harmonics = Eigen::Matrix<double, 5, 1>;

inline Harmonics harmonics(double sin_t, double cos_t) {
  return Harmonics(1.0, sin_t, cos_t, 2.0 * sin_t * cos_t, cos_t * cos_t - sin_t * sin_t);
}

}  // namespace pipescan::core::detail
