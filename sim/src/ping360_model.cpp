#include "pipescan/sim/ping360_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "detail/option_text.h"
#include "pipescan/core/options_check.h"
#include "pipescan/io/ping_protocol/ping360_device.h"
#include "pipescan/io/ping_protocol/ping360_units.h"

namespace pipescan::sim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTick_s = io::ping::kSamplePeriodTick_s;
using Limits = io::ping::Ping360Limits;
constexpr int kMaxSamples = Limits::kMaxSamples;
constexpr int kMinSamplePeriodTicks = Limits::kMinSamplePeriodTicks;
// Ping Viewer's automatic transmit duration (research/ping-formats.md §4).
constexpr int kMinTransmit_us = 5;
constexpr int kMaxTransmit_us = 500;
// Ring-down rise: sample 0 is already at 20 % of the envelope (real logs start at ~70 counts).
constexpr double kRingdownStartFraction = 0.2;
// Rays start this far from the transducer face so a sonar touching the wall still sees it.
constexpr double kRayStart_m = 1e-4;
// A ray reflected on to the far wall starts this far off the first wall.
constexpr double kReflectStart_m = 1e-3;
// Receiver-response tails are cut at this many sigmas.
constexpr double kTailSigmas = 4.0;

double pulse(double t, double duration_s, double sigma_s) {
  const double k = 1.0 / (std::sqrt(2.0) * sigma_s);
  return 0.5 * (std::erf(t * k) - std::erf((t - duration_s) * k));
}

}  // namespace

Ping360Settings ping360_settings_for_range(double range_m, double c) {
  Ping360Settings s;
  int n = kMaxSamples;
  auto period_for = [&](int samples) {
    return static_cast<int>(std::floor(2.0 * range_m / (samples * c * kTick_s)));
  };
  int period = period_for(n);
  while (period < kMinSamplePeriodTicks && n > 1) period = period_for(--n);
  s.number_of_samples = n;
  s.sample_period_ticks = period;
  const double period_us = period * kTick_s * 1e6;
  double transmit_us = std::round(8000.0 * range_m / c);
  transmit_us = std::max(transmit_us, 2.5 * period_us);
  transmit_us = std::clamp(transmit_us, static_cast<double>(kMinTransmit_us),
                           std::min(static_cast<double>(kMaxTransmit_us), 64.0 * period_us));
  s.transmit_duration_us = static_cast<int>(std::round(transmit_us));
  return s;
}

Ping360Settings ping360_settings(const Ping360Options& o) {
  Ping360Settings s = ping360_settings_for_range(o.range_m, o.assumed_speed_of_sound_m_s);
  if (o.number_of_samples > 0) s.number_of_samples = o.number_of_samples;
  if (o.sample_period_ticks > 0) s.sample_period_ticks = o.sample_period_ticks;
  if (o.transmit_duration_us > 0) s.transmit_duration_us = o.transmit_duration_us;
  s.gain_setting = o.gain_setting;
  s.transmit_frequency_khz = o.transmit_frequency_khz;
  return s;
}

std::vector<std::string> validate(const Ping360Options& o) {
  using detail::rule;
  std::vector<std::string> e;
  const std::string p = "Ping360Options::";
  auto need = [&](bool ok, const char* field, double v, const char* text) {
    if (!ok) e.push_back(rule(p + field, v, text));
  };
  need(o.range_m > 0.0 && o.range_m <= 100.0, "range_m", o.range_m, "must be in (0, 100]");
  need(o.number_of_samples == 0 ||
           (o.number_of_samples >= Limits::kMinSamples && o.number_of_samples <= Limits::kMaxSamples),
       "number_of_samples", o.number_of_samples, "must be 0 (auto) or in [200, 1200]");
  need(o.sample_period_ticks == 0 || (o.sample_period_ticks >= Limits::kMinSamplePeriodTicks &&
                                      o.sample_period_ticks <= Limits::kMaxSamplePeriodTicks),
       "sample_period_ticks", o.sample_period_ticks, "must be 0 (auto) or in [80, 40000]");
  need(o.transmit_duration_us >= 0 && o.transmit_duration_us <= Limits::kMaxTransmit_us, "transmit_duration_us",
       o.transmit_duration_us, "must be 0 (auto) or in [1, 1000]");
  need(o.gain_setting >= 0 && o.gain_setting <= Limits::kMaxGain, "gain_setting", o.gain_setting,
       "must be 0, 1 or 2");
  need(o.transmit_frequency_khz >= Limits::kMinFrequency_kHz && o.transmit_frequency_khz <= Limits::kMaxFrequency_kHz,
       "transmit_frequency_khz", o.transmit_frequency_khz, "must be in [500, 1000]");
  need(o.assumed_speed_of_sound_m_s >= 1300.0 && o.assumed_speed_of_sound_m_s <= 1700.0,
       "assumed_speed_of_sound_m_s", o.assumed_speed_of_sound_m_s, "must be in [1300, 1700]");
  need(o.step_grad >= 1 && o.step_grad <= 200, "step_grad", o.step_grad, "must be in [1, 200]");
  need(o.start_angle_grad >= 0 && o.start_angle_grad <= Limits::kMaxAngleGrad, "start_angle_grad",
       o.start_angle_grad, "must be in [0, 399]");
  need(o.stop_angle_grad > o.start_angle_grad && o.stop_angle_grad <= Limits::kMaxAngleGrad, "stop_angle_grad",
       o.stop_angle_grad, "must be in (start_angle_grad, 399]");
  need(o.ping_rate_hz > 0.0 && o.ping_rate_hz <= 50.0, "ping_rate_hz", o.ping_rate_hz, "must be in (0, 50]");
  need(o.head_zero_clock_h >= 0.0 && o.head_zero_clock_h <= 12.0, "head_zero_clock_h", o.head_zero_clock_h,
       "must be in [0, 12]");
  need(o.beam_width_in_plane_rad > 0.0 && o.beam_width_in_plane_rad < 0.5, "beam_width_in_plane_rad",
       o.beam_width_in_plane_rad, "must be in (0, 0.5)");
  need(o.beam_width_out_of_plane_rad > 0.0 && o.beam_width_out_of_plane_rad < 1.2,
       "beam_width_out_of_plane_rad", o.beam_width_out_of_plane_rad, "must be in (0, 1.2)");
  need(o.rays_in_plane >= 1 && o.rays_in_plane <= 15, "rays_in_plane", o.rays_in_plane, "must be in [1, 15]");
  need(o.rays_out_of_plane >= 1 && o.rays_out_of_plane <= 31, "rays_out_of_plane", o.rays_out_of_plane,
       "must be in [1, 31]");
  need(o.max_ray_range_m > 0.0, "max_ray_range_m", o.max_ray_range_m, "must be > 0");
  need(o.echo_level >= 0.0, "echo_level", o.echo_level, "must be >= 0");
  need(o.spreading_exponent >= 0.0 && o.spreading_exponent <= 3.0, "spreading_exponent", o.spreading_exponent,
       "must be in [0, 3]");
  need(o.absorption_db_per_m >= 0.0, "absorption_db_per_m", o.absorption_db_per_m, "must be >= 0");
  need(o.lambert_weight >= 0.0, "lambert_weight", o.lambert_weight, "must be >= 0");
  need(o.specular_weight >= 0.0, "specular_weight", o.specular_weight, "must be >= 0");
  need(o.specular_width_rad > 0.0, "specular_width_rad", o.specular_width_rad, "must be > 0");
  need(o.receiver_sigma_s > 0.0, "receiver_sigma_s", o.receiver_sigma_s, "must be > 0");
  need(o.vehicle_multipath_gain >= 0.0 && o.vehicle_multipath_gain < 1.0, "vehicle_multipath_gain",
       o.vehicle_multipath_gain, "must be in [0, 1)");
  need(o.wall_reflection_coefficient >= 0.0 && o.wall_reflection_coefficient <= 1.0,
       "wall_reflection_coefficient", o.wall_reflection_coefficient, "must be in [0, 1]");
  need(o.ringdown_amplitude >= 0.0, "ringdown_amplitude", o.ringdown_amplitude, "must be >= 0");
  need(o.ringdown_tau_s > 0.0, "ringdown_tau_s", o.ringdown_tau_s, "must be > 0");
  need(o.ringdown_rise_s > 0.0, "ringdown_rise_s", o.ringdown_rise_s, "must be > 0");
  need(o.noise_sigma >= 0.0, "noise_sigma", o.noise_sigma, "must be >= 0");
  need(o.baseline_offset >= 0.0, "baseline_offset", o.baseline_offset, "must be >= 0");
  need(o.gain_1_scale > 0.0, "gain_1_scale", o.gain_1_scale, "must be > 0");
  need(o.gain_2_scale > 0.0, "gain_2_scale", o.gain_2_scale, "must be > 0");
  need(o.speckle >= 0.0 && o.speckle <= 1.0, "speckle", o.speckle, "must be in [0, 1]");
  need(o.speckle_correlation_samples >= 1.0 && o.speckle_correlation_samples <= 50.0,
       "speckle_correlation_samples", o.speckle_correlation_samples, "must be in [1, 50]");
  need(o.dropout_rate >= 0.0 && o.dropout_rate <= 1.0, "dropout_rate", o.dropout_rate, "must be in [0, 1]");
  need(o.interference_rate >= 0.0 && o.interference_rate <= 1.0, "interference_rate", o.interference_rate,
       "must be in [0, 1]");
  need(o.interference_spikes >= 1 && o.interference_spikes <= 200, "interference_spikes",
       o.interference_spikes, "must be in [1, 200]");
  if (e.empty()) {
    const Ping360Settings s = ping360_settings(o);
    if (s.number_of_samples < Limits::kMinSamples || s.sample_period_ticks < kMinSamplePeriodTicks)
      e.push_back(
          rule(p + "range_m", o.range_m, "too short for the device (fewer than 200 samples at 80 ticks)"));
    if (s.sample_period_ticks > Limits::kMaxSamplePeriodTicks)
      e.push_back(rule(p + "range_m", o.range_m, "too long for the device (sample period > 40000 ticks)"));
  }
  return e;
}

Ping360Model::Ping360Model(const Ping360Options& options, double speed_of_sound_m_s, std::uint64_t seed)
    : options_(options), speed_of_sound_m_s_(speed_of_sound_m_s), rng_(seed, kStreamPing360) {
  const std::vector<std::string> errors = validate(options);
  core::detail::throw_if_invalid(errors);
  if (!(speed_of_sound_m_s > 0.0))
    throw std::invalid_argument("Ping360Model: speed_of_sound_m_s must be > 0");
  settings_ = ping360_settings(options);
  // Rays over +-1 beamwidth each way with the two-way Gaussian pattern (-3 dB at +-width/2),
  // weights normalised to 1 so echo_level is the full-beam level.
  auto spread = [](int n, double width, int i) { return n == 1 ? 0.0 : width * (-1.0 + 2.0 * i / (n - 1)); };
  double total = 0.0;
  for (int i = 0; i < options.rays_in_plane; ++i) {
    for (int j = 0; j < options.rays_out_of_plane; ++j) {
      const double a = spread(options.rays_in_plane, options.beam_width_in_plane_rad, i);
      const double b = spread(options.rays_out_of_plane, options.beam_width_out_of_plane_rad, j);
      const double w = std::exp(-4.0 * std::log(2.0) *
                                (std::pow(a / options.beam_width_in_plane_rad, 2) +
                                 std::pow(b / options.beam_width_out_of_plane_rad, 2)));
      rays_.push_back({a, b, w});
      total += w;
    }
  }
  for (Ray& r : rays_) r.weight /= total;
  const auto n = static_cast<std::size_t>(settings_.number_of_samples);
  envelope_.assign(n, 0.0);
  speckle_i_.assign(n, 0.0);
  speckle_q_.assign(n, 0.0);
  white_i_.assign(n, 0.0);
  white_q_.assign(n, 0.0);
}

double Ping360Model::head_to_body_clock_rad(double angle_grad) const {
  const double sense = options_.head_clockwise ? 1.0 : -1.0;
  return clock_to_rad(options_.head_zero_clock_h) + sense * io::ping::grad_to_rad(angle_grad);
}

Eigen::Vector3d Ping360Model::beam_body(double angle_grad) const {
  const double phi = head_to_body_clock_rad(angle_grad);
  return {std::sin(phi), 0.0, std::cos(phi)};
}

void Ping360Model::add_echo(double delay_s, double amplitude) {
  if (amplitude <= 0.0) return;
  const double ts = settings_.sample_period_s();
  const double td = settings_.transmit_duration_us * 1e-6;
  const double sigma = options_.receiver_sigma_s;
  const double peak = pulse(0.5 * td, td, sigma);
  const double first = (delay_s - kTailSigmas * sigma) / ts;
  const double last = (delay_s + td + kTailSigmas * sigma) / ts;
  const auto n = static_cast<long>(envelope_.size());
  const long i0 = std::max(0L, static_cast<long>(std::ceil(first)));
  const long i1 = std::min(n - 1, static_cast<long>(std::floor(last)));
  for (long i = i0; i <= i1; ++i)
    envelope_[static_cast<std::size_t>(i)] += amplitude * pulse(i * ts - delay_s, td, sigma) / peak;
}

Ping360Truth Ping360Model::render(const PipeModel& pipe, const VehiclePose& pose, int angle_grad,
                                  std::span<std::uint8_t> out) {
  if (out.size() != envelope_.size())
    throw std::invalid_argument("Ping360Model::render: out.size() must equal number_of_samples");
  const Ping360Options& o = options_;
  const Eigen::Matrix3d r_wb = pose.body_to_world();
  const double c = speed_of_sound_m_s_;

  Ping360Truth truth;
  truth.sonar_world_m = pose.body_point_to_world({o.mount_x_m, o.mount_y_m, o.mount_z_m});
  truth.beam_body_clock_rad = std::remainder(head_to_body_clock_rad(angle_grad), 2.0 * kPi);
  if (truth.beam_body_clock_rad < 0.0) truth.beam_body_clock_rad += 2.0 * kPi;
  truth.beam_world = r_wb * beam_body(angle_grad);
  if (const auto hit =
          pipe.intersect(truth.sonar_world_m, truth.beam_world, o.max_ray_range_m, kRayStart_m)) {
    truth.wall_range_m = hit->range_m;
    truth.incidence_rad = std::acos(std::clamp(truth.beam_world.dot(hit->normal), -1.0, 1.0));
  }
  // Every ping draws the same number of random values whatever happens, so a dropout or a
  // geometry change in one ping never shifts the noise of the following ones.
  truth.dropout = rng_.bernoulli(o.dropout_rate);
  truth.interference = rng_.bernoulli(o.interference_rate);

  std::fill(envelope_.begin(), envelope_.end(), 0.0);
  const double phi0 = head_to_body_clock_rad(angle_grad);
  auto loss = [&](double range_m) {
    return std::pow(std::max(range_m, 0.01), -o.spreading_exponent) *
           std::pow(10.0, -o.absorption_db_per_m * 2.0 * range_m / 20.0);
  };
  auto specular = [&](double incidence) {
    return o.specular_weight * std::exp(-std::pow(incidence / o.specular_width_rad, 2));
  };
  // Lambert's law (mu cos^2 in intensity) is cos in amplitude; the specular lobe is an amplitude law.
  auto backscatter = [&](double incidence) {
    return o.lambert_weight * std::max(0.0, std::cos(incidence)) + specular(incidence);
  };
  if (!truth.dropout) {
    for (const Ray& ray : rays_) {
      const double phi = phi0 + ray.in_plane_rad;
      const Eigen::Vector3d in_plane(std::sin(phi), 0.0, std::cos(phi));
      const Eigen::Vector3d dir_body = std::cos(ray.out_of_plane_rad) * in_plane +
                                       std::sin(ray.out_of_plane_rad) * Eigen::Vector3d::UnitY();
      const Eigen::Vector3d dir = r_wb * dir_body;
      const auto hit = pipe.intersect(truth.sonar_world_m, dir, o.max_ray_range_m, kRayStart_m);
      if (!hit) continue;
      const double r = hit->range_m;
      const double incidence = std::acos(std::clamp(dir.dot(hit->normal), -1.0, 1.0));
      const double base = o.echo_level * ray.weight;
      add_echo(2.0 * r / c, base * backscatter(incidence) * loss(r));
      // Wall -> vehicle -> wall: the specular return comes back off the vehicle's front and
      // repeats at 2 r and, squared, at 3 r.
      if (o.vehicle_multipath_gain > 0.0) {
        const double spec = base * specular(incidence);
        add_echo(4.0 * r / c, o.vehicle_multipath_gain * spec * loss(2.0 * r));
        add_echo(6.0 * r / c, o.vehicle_multipath_gain * o.vehicle_multipath_gain * spec * loss(3.0 * r));
      }
      // Specular bounce on to the far wall, backscatter there, and the same way back.
      if (o.wall_reflection_coefficient > 0.0) {
        const Eigen::Vector3d reflected = dir - 2.0 * dir.dot(hit->normal) * hit->normal;
        const auto far = pipe.intersect(hit->point_m, reflected, o.max_ray_range_m, kReflectStart_m);
        if (far) {
          const double incidence2 = std::acos(std::clamp(reflected.dot(far->normal), -1.0, 1.0));
          const double path = r + far->range_m;
          add_echo(2.0 * path / c, base * o.wall_reflection_coefficient * o.wall_reflection_coefficient *
                                       backscatter(incidence2) * loss(path));
        }
      }
    }
  }

  // Correlated complex speckle: box-filtered complex white noise, unit mean power.
  const std::size_t n = envelope_.size();
  for (std::size_t i = 0; i < n; ++i) {
    white_i_[i] = rng_.normal();
    white_q_[i] = rng_.normal();
  }
  const std::size_t m =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(o.speckle_correlation_samples)));
  const double box_norm = 1.0 / std::sqrt(2.0 * static_cast<double>(m));  // E|z|^2 = 1
  double acc_i = 0.0, acc_q = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    acc_i += white_i_[i];
    acc_q += white_q_[i];
    if (i >= m) {
      acc_i -= white_i_[i - m];
      acc_q -= white_q_[i - m];
    }
    speckle_i_[i] = acc_i * box_norm;
    speckle_q_[i] = acc_q * box_norm;
  }
  const double s = o.speckle;
  const double speckle_norm = 1.0 / std::sqrt((1.0 - s) * (1.0 - s) + s * s);
  const double gain = o.gain_setting == 0 ? 1.0 : o.gain_setting == 1 ? o.gain_1_scale : o.gain_2_scale;
  const double ts = settings_.sample_period_s();
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * ts;
    const double ringdown = o.ringdown_amplitude * std::exp(-t / o.ringdown_tau_s) *
                            (1.0 - (1.0 - kRingdownStartFraction) * std::exp(-t / o.ringdown_rise_s));
    const double e = envelope_[i] * speckle_norm;
    const double re = ringdown + e * ((1.0 - s) + s * speckle_i_[i]) + o.noise_sigma * rng_.normal();
    const double im = e * s * speckle_q_[i] + o.noise_sigma * rng_.normal();
    const double value = gain * (std::hypot(re, im) - o.baseline_offset);
    out[i] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
  }
  // Interference: narrow spikes of random height at random places (another acoustic source).
  for (int k = 0; k < o.interference_spikes; ++k) {
    const auto at = static_cast<std::size_t>(rng_.uniform() * static_cast<double>(n));
    const int width = 1 + static_cast<int>(rng_.uniform() * 3.0);
    const auto height = static_cast<std::uint8_t>(80 + static_cast<int>(rng_.uniform() * 176.0));
    if (!truth.interference) continue;
    for (std::size_t i = at; i < std::min(n, at + static_cast<std::size_t>(width)); ++i)
      out[i] = std::max(out[i], height);
  }
  return truth;
}

}  // namespace pipescan::sim
