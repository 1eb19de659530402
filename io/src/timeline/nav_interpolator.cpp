#include "pipescan/io/timeline/nav_interpolator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/options_check.h"

namespace pipescan::io::timeline {

namespace {
constexpr double kCausalTolerance_s = 1e-6;  // a tlog stamps in microseconds
}  // namespace

namespace {

using core::detail::add_error;

const NavInterpolatorOptions& checked(const NavInterpolatorOptions& options) {
  const auto errors = validate(options);
  core::detail::throw_if_invalid(errors);
  return options;
}

// a + f (b - a) on the circle: the short way round, so yaw 359 deg -> 1 deg passes through 0.
double lerp_angle(double a, double b, double f) {
  const double d = std::remainder(b - a, 2.0 * std::numbers::pi);
  return std::remainder(a + f * d, 2.0 * std::numbers::pi);
}

}  // namespace

std::vector<std::string> validate(const NavInterpolatorOptions& options) {
  std::vector<std::string> errors;
  if (!(std::isfinite(options.max_interpolation_gap_s) && options.max_interpolation_gap_s > 0.0))
    add_error(errors, "NavInterpolatorOptions", "max_interpolation_gap_s", options.max_interpolation_gap_s,
              "must be finite and > 0");
  if (!(std::isfinite(options.hold_limit_s) && options.hold_limit_s >= 0.0))
    add_error(errors, "NavInterpolatorOptions", "hold_limit_s", options.hold_limit_s,
              "must be finite and >= 0");
  if (options.capacity < 4)
    add_error(errors, "NavInterpolatorOptions", "capacity", options.capacity, "must be >= 4");
  return errors;
}

std::string_view to_string(SampleStatus status) {
  switch (status) {
    case SampleStatus::Interpolated:
      return "interpolated";
    case SampleStatus::Held:
      return "held";
    case SampleStatus::Missing:
      return "missing";
  }
  return "unknown";
}

const NavInterpolator::Sample& NavInterpolator::Ring::operator[](std::size_t i) const {
  return data[(head + data.size() - count + i) % data.size()];
}

void NavInterpolator::Ring::push(const Sample& s) {
  data[head] = s;
  head = (head + 1) % data.size();
  count = std::min(count + 1, data.size());
}

void NavInterpolator::Ring::pop_front() {
  if (count > 0) --count;
}

NavInterpolator::NavInterpolator(const NavInterpolatorOptions& options) : options_(checked(options)) {
  for (Ring* r : {&depth_, &attitude_, &accel_}) r->data.resize(options_.capacity);
}

void NavInterpolator::reset() {
  for (Ring* r : {&depth_, &attitude_, &accel_}) r->head = r->count = 0;
  accel_instance_.reset();
  last_accel_.reset();
  dropped_ = 0;
}

bool NavInterpolator::push(Ring& ring, const Sample& s) {
  const bool finite =
      std::isfinite(s.t_s) && std::all_of(s.v.begin(), s.v.end(), [](double v) { return std::isfinite(v); });
  if (!finite || (ring.count > 0 && s.t_s < ring[ring.count - 1].t_s)) {
    ++dropped_;
    return false;
  }
  ring.push(s);
  return true;
}

bool NavInterpolator::push_depth(double t_s, double depth_m) {
  return push(depth_, Sample{t_s, {depth_m, 0, 0}});
}

bool NavInterpolator::push_attitude(double t_s, const AttitudeRad& a) {
  return push(attitude_, Sample{t_s, {a.roll_rad, a.pitch_rad, a.yaw_rad}});
}

bool NavInterpolator::push_accel(double t_s, int instance, const std::array<double, 3>& f) {
  if (accel_instance_ && *accel_instance_ != instance) return false;
  const Sample raw{t_s, f};
  std::array<double, 3> integral{};
  if (accel_.count > 0) {
    integral = accel_[accel_.count - 1].v;
    const double dt = t_s - last_accel_->t_s;
    // Across a gap the integral stands still: no interval spanning it is interpolated.
    if (dt > 0.0 && dt <= options_.max_interpolation_gap_s)
      for (std::size_t k = 0; k < 3; ++k) integral[k] += 0.5 * (last_accel_->v[k] + f[k]) * dt;
  }
  const bool finite = std::all_of(f.begin(), f.end(), [](double v) { return std::isfinite(v); });
  if (!finite || !push(accel_, Sample{t_s, integral})) return false;
  accel_instance_ = instance;
  last_accel_ = raw;
  return true;
}

const NavInterpolator::Ring& NavInterpolator::ring(NavChannel channel) const {
  switch (channel) {
    case NavChannel::Depth:
      return depth_;
    case NavChannel::Attitude:
      return attitude_;
    case NavChannel::Accel:
      return accel_;
  }
  return depth_;
}

std::optional<double> NavInterpolator::newest_t_s(NavChannel channel) const {
  const Ring& r = ring(channel);
  if (r.count == 0) return std::nullopt;
  return r[r.count - 1].t_s;
}

bool NavInterpolator::covers(NavChannel channel, double t_s) const {
  const auto newest = newest_t_s(channel);
  return newest.has_value() && *newest >= t_s;
}

double NavInterpolator::look_ahead_s() const {
  return std::max(options_.max_interpolation_gap_s, options_.hold_limit_s);
}

void NavInterpolator::discard_before(double t_s) {
  for (Ring* ring : {&depth_, &attitude_, &accel_}) {
    // Keep the newest sample before t_s: it is the left neighbour of t_s.
    while (ring->count >= 2 && (*ring)[1].t_s <= t_s) ring->pop_front();
  }
}

SampleStatus NavInterpolator::lookup(const Ring& ring, double t_s, bool angles, std::array<double, 3>& value,
                                     double& age_s) const {
  age_s = 0.0;
  if (ring.count == 0 || !std::isfinite(t_s)) return SampleStatus::Missing;
  // First sample at or after t_s (binary search over the ring's logical order).
  std::size_t lo = 0, hi = ring.count;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (ring[mid].t_s < t_s) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  if (options_.causal) return lookup_causal(ring, t_s, lo, value, age_s);
  const Sample* after = lo < ring.count ? &ring[lo] : nullptr;
  const Sample* before = lo > 0 ? &ring[lo - 1] : nullptr;
  if (after != nullptr && after->t_s == t_s) {
    value = after->v;
    return SampleStatus::Interpolated;
  }
  if (before != nullptr && after != nullptr && after->t_s - before->t_s <= options_.max_interpolation_gap_s) {
    const double f = (t_s - before->t_s) / (after->t_s - before->t_s);
    for (std::size_t k = 0; k < 3; ++k)
      value[k] =
          angles ? lerp_angle(before->v[k], after->v[k], f) : before->v[k] + f * (after->v[k] - before->v[k]);
    return SampleStatus::Interpolated;
  }
  // No interval: hold the nearer neighbour if it is close enough.
  const Sample* nearest = before;
  if (nearest == nullptr || (after != nullptr && after->t_s - t_s < t_s - before->t_s)) nearest = after;
  if (nearest == nullptr) return SampleStatus::Missing;
  if (std::abs(nearest->t_s - t_s) > options_.hold_limit_s) return SampleStatus::Missing;
  value = nearest->v;
  age_s = nearest->t_s - t_s;
  return SampleStatus::Held;
}

// The newest sample at or before t (one within a tlog's resolution of t is at t), held.
SampleStatus NavInterpolator::lookup_causal(const Ring& ring, double t_s, std::size_t first_at_or_after,
                                            std::array<double, 3>& value, double& age_s) const {
  std::size_t n = first_at_or_after;
  while (n < ring.count && ring[n].t_s <= t_s + kCausalTolerance_s) ++n;
  if (n == 0) return SampleStatus::Missing;
  const Sample& s = ring[n - 1];
  value = s.v;
  if (std::abs(s.t_s - t_s) <= kCausalTolerance_s) return SampleStatus::Interpolated;
  if (t_s - s.t_s > options_.hold_limit_s) return SampleStatus::Missing;
  age_s = s.t_s - t_s;
  return SampleStatus::Held;
}

NavAtTime NavInterpolator::at(double t_s) const {
  NavAtTime out;
  out.t_s = t_s;
  std::array<double, 3> v{};
  out.depth_status = lookup(depth_, t_s, false, v, out.depth_age_s);
  if (out.depth_status != SampleStatus::Missing) out.depth_m = v[0];
  out.attitude_status = lookup(attitude_, t_s, true, v, out.attitude_age_s);
  if (out.attitude_status != SampleStatus::Missing) out.attitude = AttitudeRad{v[0], v[1], v[2]};
  double accel_age_s = 0.0;
  if (lookup(accel_, t_s, false, v, accel_age_s) == SampleStatus::Interpolated)
    out.accel_integral_frd_m_s = v;
  return out;
}

}  // namespace pipescan::io::timeline
