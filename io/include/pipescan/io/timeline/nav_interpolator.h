#pragma once
// Depth, attitude and the accelerometer's integral at any time from time-ordered telemetry samples.
// In: TelemetrySample-like parts pushed in time order (depth m down; roll, pitch, yaw rad, NED). Out: each
// channel interpolated between the samples around t, or the nearest sample held when it lies within
// hold_limit_s (flagged Held), or Missing: never extrapolated. A fixed-capacity ring per channel, no
// allocation after construction; the caller prunes what it no longer needs. Not thread-safe.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pipescan::io::timeline {

struct NavInterpolatorOptions {
  // Two samples at most this far apart (s) are interpolated between. ArduSub streams depth and
  // attitude at 4-50 Hz (SR*_EXTRA/EXT_STAT); 0.5 s still interpolates a 2 Hz stream, a longer hole is
  // a gap. Raise it for slower telemetry; lower it to flag drop-outs sooner. > 0.
  double max_interpolation_gap_s = 0.5;
  // Outside an interpolation interval (before the first sample, after the last, inside a gap) the
  // nearest sample is held when it is at most this old or early (s), and flagged Held; beyond it the
  // channel is Missing. 1 s: the vehicle moves a few cm in depth in a second. >= 0.
  double hold_limit_s = 1.0;
  // Samples kept per channel: bounds memory (the caller prunes by time long before). >= 4.
  std::size_t capacity = 512;
  // Use only samples at or before t, the newest of them held: what a live loop has at a ping, so
  // `track` with this set reproduces pipescan-live's estimates from its recording.
  bool causal = false;
};

// The config keys ([track]; docs/formats.md): v(key, field) for each (config/options_reader.h).
template <class V>
void visit_fields(V& v, NavInterpolatorOptions& o) {
  v("max_interpolation_gap_s", o.max_interpolation_gap_s);
  v("hold_limit_s", o.hold_limit_s);
  v("causal", o.causal);
}
// Empty when valid; otherwise one "NavInterpolatorOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const NavInterpolatorOptions& options);

enum class NavChannel { Depth, Attitude, Accel };

enum class SampleStatus {
  Interpolated,  // between two samples at most max_interpolation_gap_s apart
  Held,          // the nearest sample, |age| <= hold_limit_s (a gap, or before/after the data)
  Missing,       // nothing usable
};
std::string_view to_string(SampleStatus status);  // "interpolated", "held", "missing"

struct AttitudeRad {
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
};

struct NavAtTime {
  double t_s = 0.0;
  SampleStatus depth_status = SampleStatus::Missing;
  std::optional<double> depth_m;  // set unless Missing
  // Held: signed distance (s) from t to the sample used (negative = the sample is older); 0 when
  // interpolated or missing.
  double depth_age_s = 0.0;
  SampleStatus attitude_status = SampleStatus::Missing;
  std::optional<AttitudeRad> attitude;
  double attitude_age_s = 0.0;
  // The accelerometer's specific force (FRD, m/s^2) integrated from its first sample, m/s: the mean over
  // an interval is the difference over its length. Interpolated only: held or missing is nullopt.
  std::optional<std::array<double, 3>> accel_integral_frd_m_s;
  // The mean specific force since the previous Ping360 ping (the timeline's), FRD, m/s^2.
  std::optional<std::array<double, 3>> accel_mean_frd_m_s2;
};

class NavInterpolator {
 public:
  // Throws std::invalid_argument when validate(options) is not empty.
  explicit NavInterpolator(const NavInterpolatorOptions& options = {});

  // Append a sample. One older than the channel's newest is dropped (false; counted): logs are time
  // ordered, and a late sample would make interpolation non-causal. A full ring drops its oldest.
  bool push_depth(double t_s, double depth_m);
  bool push_attitude(double t_s, const AttitudeRad& attitude);
  // One accelerometer (the first `instance` pushed; others are ignored, false): its specific force is
  // integrated (trapezoid) between samples at most max_interpolation_gap_s apart.
  bool push_accel(double t_s, int instance, const std::array<double, 3>& specific_force_frd_m_s2);

  // Newest sample time of a channel, or nullopt if it has none.
  std::optional<double> newest_t_s(NavChannel channel) const;
  // True when the channel has a sample at or after t_s, so that at(t_s) for it is final. Otherwise
  // a reader must push on until its stream passes t_s + look_ahead_s() or ends.
  bool covers(NavChannel channel, double t_s) const;
  // How far past t a sample can still change at(t): max(max_interpolation_gap_s, hold_limit_s).
  double look_ahead_s() const;

  NavAtTime at(double t_s) const;

  // Forget samples not needed for any time >= t_s (keeps the newest one before it).
  void discard_before(double t_s);
  void reset();

  std::size_t dropped_out_of_order() const { return dropped_; }
  std::size_t size() const { return depth_.count + attitude_.count + accel_.count; }  // samples held
  const NavInterpolatorOptions& options() const { return options_; }

 private:
  struct Sample {
    double t_s = 0.0;
    std::array<double, 3> v{};
  };
  struct Ring {
    std::vector<Sample> data;  // sized once to capacity
    std::size_t head = 0, count = 0;
    const Sample& operator[](std::size_t i) const;  // 0 = oldest
    void push(const Sample& s);
    void pop_front();
  };
  bool push(Ring& ring, const Sample& s);
  // Status, value, age of one channel at t_s; wrap marks angle components (interpolated on the circle).
  SampleStatus lookup(const Ring& ring, double t_s, bool angles, std::array<double, 3>& value,
                      double& age_s) const;
  SampleStatus lookup_causal(const Ring& ring, double t_s, std::size_t first_at_or_after,
                             std::array<double, 3>& value, double& age_s) const;

  const Ring& ring(NavChannel channel) const;

  NavInterpolatorOptions options_;
  Ring depth_, attitude_, accel_;  // accel_ holds the running integral
  std::optional<int> accel_instance_;
  std::optional<Sample> last_accel_;  // the raw specific force of the newest accel sample
  std::size_t dropped_ = 0;
};

}  // namespace pipescan::io::timeline
