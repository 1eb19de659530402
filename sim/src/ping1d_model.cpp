#include "pipescan/sim/ping1d_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "detail/option_text.h"
#include "pipescan/core/options_check.h"

namespace pipescan::sim {

namespace {
constexpr double kRayStart_m = 1e-4;
}  // namespace

std::vector<std::string> validate(const Ping1dOptions& o) {
  using detail::rule;
  std::vector<std::string> e;
  const std::string p = "Ping1dOptions::";
  auto need = [&](bool ok, const char* field, double v, const char* text) {
    if (!ok) e.push_back(rule(p + field, v, text));
  };
  need(o.ping_rate_hz > 0.0 && o.ping_rate_hz <= 100.0, "ping_rate_hz", o.ping_rate_hz,
       "must be in (0, 100]");
  need(o.scan_start_m >= 0.0, "scan_start_m", o.scan_start_m, "must be >= 0");
  need(o.scan_length_m > 0.0 && o.scan_length_m <= 100.0, "scan_length_m", o.scan_length_m,
       "must be in (0, 100]");
  need(o.profile_samples >= 10 && o.profile_samples <= 2000, "profile_samples", o.profile_samples,
       "must be in [10, 2000]");
  need(o.transmit_duration_us >= 1 && o.transmit_duration_us <= 65535, "transmit_duration_us",
       o.transmit_duration_us, "must be in [1, 65535]");
  need(o.gain_setting >= 0 && o.gain_setting <= 6, "gain_setting", o.gain_setting, "must be in [0, 6]");
  need(o.device_speed_of_sound_m_s >= 1300.0 && o.device_speed_of_sound_m_s <= 1700.0,
       "device_speed_of_sound_m_s", o.device_speed_of_sound_m_s, "must be in [1300, 1700]");
  need(o.distance_noise_m >= 0.0, "distance_noise_m", o.distance_noise_m, "must be >= 0");
  need(o.zero_confidence_rate >= 0.0 && o.zero_confidence_rate <= 1.0, "zero_confidence_rate",
       o.zero_confidence_rate, "must be in [0, 1]");
  need(o.min_confidence >= 0 && o.min_confidence <= 100, "min_confidence", o.min_confidence,
       "must be in [0, 100]");
  need(o.echo_peak >= 0.0 && o.echo_peak <= 255.0, "echo_peak", o.echo_peak, "must be in [0, 255]");
  need(o.noise_floor >= 0.0 && o.noise_floor <= 255.0, "noise_floor", o.noise_floor, "must be in [0, 255]");
  need(o.ringdown_m >= 0.0, "ringdown_m", o.ringdown_m, "must be >= 0");
  need(o.max_ray_range_m > 0.0, "max_ray_range_m", o.max_ray_range_m, "must be > 0");
  return e;
}

Ping1dModel::Ping1dModel(const Ping1dOptions& options, double speed_of_sound_m_s, std::uint64_t seed)
    : options_(options), speed_of_sound_m_s_(speed_of_sound_m_s), rng_(seed, kStreamPing1d) {
  const std::vector<std::string> errors = validate(options);
  core::detail::throw_if_invalid(errors);
  if (!(speed_of_sound_m_s > 0.0)) throw std::invalid_argument("Ping1dModel: speed_of_sound_m_s must be > 0");
}

Ping1dTruth Ping1dModel::render(const PipeModel& pipe, const VehiclePose& pose,
                                io::ping::Ping1dDistance& reading, std::span<std::uint8_t> profile) {
  const Ping1dOptions& o = options_;
  if (profile.size() != static_cast<std::size_t>(o.profile_samples))
    throw std::invalid_argument("Ping1dModel::render: profile.size() must equal profile_samples");
  Ping1dTruth truth;
  const Eigen::Matrix3d r_wb = pose.body_to_world();
  truth.sonar_world_m = pose.body_point_to_world({o.mount_x_m, o.mount_y_m, o.mount_z_m});
  truth.beam_world = r_wb * -Eigen::Vector3d::UnitZ();
  if (const auto hit = pipe.intersect(truth.sonar_world_m, truth.beam_world, o.max_ray_range_m, kRayStart_m))
    truth.range_m = hit->range_m;

  // Fixed number of draws per reading (determinism under changing geometry).
  const double noise = rng_.normal(o.distance_noise_m);
  truth.zero_confidence = rng_.bernoulli(o.zero_confidence_rate) || !truth.range_m;
  const double garbage = rng_.uniform(o.scan_start_m, o.scan_start_m + o.scan_length_m);
  const double confidence = rng_.uniform(static_cast<double>(o.min_confidence), 100.0);
  const double echo_fade = rng_.uniform(0.6, 1.0);

  // The device measures time and converts with its own speed of sound.
  const double scale = o.device_speed_of_sound_m_s / speed_of_sound_m_s_;
  const double measured_m = truth.zero_confidence ? garbage : std::max(0.0, (*truth.range_m + noise) * scale);
  reading.distance = static_cast<std::uint32_t>(std::lround(measured_m * 1000.0));
  reading.confidence = truth.zero_confidence ? 0 : static_cast<std::uint16_t>(std::lround(confidence));
  reading.transmit_duration = static_cast<std::uint16_t>(o.transmit_duration_us);
  reading.ping_number = ping_number_++;
  reading.scan_start = static_cast<std::uint32_t>(std::lround(o.scan_start_m * 1000.0));
  reading.scan_length = static_cast<std::uint32_t>(std::lround(o.scan_length_m * 1000.0));
  reading.gain_setting = static_cast<std::uint32_t>(o.gain_setting);

  // Profile: near-field decay from saturation, a Gaussian echo as wide as the pulse (or one
  // bin), exponential-ish noise floor. Sample i covers scan_start + [i, i+1) * length / N.
  const auto n = profile.size();
  const double bin_m = o.scan_length_m / static_cast<double>(n);
  const double pulse_m = 0.5 * o.device_speed_of_sound_m_s * o.transmit_duration_us * 1e-6;
  const double sigma_m = std::max(pulse_m, bin_m);
  const double echo_m = truth.range_m ? *truth.range_m * scale : -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = o.scan_start_m + (static_cast<double>(i) + 0.5) * bin_m;
    double v = -o.noise_floor * std::log(1.0 - rng_.uniform());
    if (o.ringdown_m > 0.0) v += 255.0 * std::exp(-r / o.ringdown_m);
    if (echo_m >= 0.0 && !truth.zero_confidence)
      v += o.echo_peak * echo_fade * std::exp(-0.5 * std::pow((r - echo_m) / sigma_m, 2));
    profile[i] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }
  return truth;
}

}  // namespace pipescan::sim
