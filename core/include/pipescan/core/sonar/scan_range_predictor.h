#pragma once
// The wall range expected at a head angle from the ranges of the last turn. Seen from inside a
// near-round pipe, the range over the head angle theta is smooth and nearly sinusoidal:
// r(theta) = a + b1 sin(theta) + c1 cos(theta) (the vehicle's offset from the axis) + b2 sin(2 theta)
// + c2 cos(2 theta) (second-order terms of the offset, an oval section, a tilted scan plane). Fitted
// by least squares (ridge on the harmonics, one pass dropping points past 3 sigma) over the
// confirmed ranges of the last full turn; usable only when they cover three quadrants of the turn
// and fit within max_rms_m (else: not a pipe here, or not enough turn yet). Fixed capacity, no
// allocation; not thread-safe.
#include <array>
#include <cstddef>
#include <optional>

namespace pipescan::core {

struct ScanRangePredictorOptions {
  // Fewest points in the last turn for a prediction. 6 (the model has 5 terms) .. kCapacity.
  std::size_t min_points = 12;
  // Residual rms (m) above which the points are not one smooth wall (open water, a bend, a
  // junction): no prediction. > 0.
  double max_rms_m = 0.015;
  // Prior standard deviations of the first and second harmonics (m): they keep the fit defined over
  // a partial turn; far above the values a pipe gives (offset <= 0.1 m, oval terms <= 0.02 m). > 0.
  double first_harmonic_sd_m = 0.1;
  double second_harmonic_sd_m = 0.02;
  // The range noise the priors are relative to (m). > 0.
  double range_sd_m = 0.005;
};

// The fitted r(theta) of the last turn.
struct ScanRangeFit {
  std::array<double, 5> coefficients{};  // a, b1, c1, b2, c2 (m)
  double rms_m = 0.0;                    // of the residuals of the points kept
  std::size_t points = 0;
  double at(double angle_rad) const;  // r(theta), m
};

class ScanRangePredictor {
 public:
  static constexpr std::size_t kCapacity = 64;
  explicit ScanRangePredictor(const ScanRangePredictorOptions& options = {}) : options_(options) {}

  // A confirmed range at a head angle (rad, any zero and sense, as long as it is the same for all).
  void add(double angle_rad, double range_m);
  // The fit of the points of the last full turn, when they allow one.
  std::optional<ScanRangeFit> fit() const;
  void reset();
  std::size_t size() const { return count_; }

 private:
  struct Point {
    double turn_rad = 0.0;  // accumulated head rotation when it was added
    double range_m = 0.0;
    std::array<double, 5> terms{};  // 1, sin, cos, sin 2, cos 2 of the angle (computed once)
  };
  ScanRangePredictorOptions options_;
  std::array<Point, kCapacity> ring_{};
  std::size_t head_ = 0, count_ = 0;
  double turn_rad_ = 0.0;  // accumulated |head rotation| over the points added
  std::optional<double> last_angle_rad_;
};

}  // namespace pipescan::core
