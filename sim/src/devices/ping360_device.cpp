#include "pipescan/sim/devices/ping360_device.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pipescan/core/options_check.h"
#include "pipescan/io/ping_protocol/ping360_device.h"
#include "pipescan/io/ping_protocol/ping360_units.h"

namespace pipescan::sim {
namespace {

namespace ping = io::ping;

using ping::kGradPerTurn;
using Limits = ping::Ping360Limits;
constexpr double kMaxDelay_s = Limits::kMaxAutoDelay_ms * 1e-3;
constexpr double kRayMargin_m = 0.1;
constexpr std::uint64_t kModelStream = 0x9e3779b97f4a7c15ULL;
constexpr std::uint64_t kBlindStream = 361;
constexpr std::uint64_t kBlindNoiseLevels = 12;  // a blind profile: intensities 0-11, no echo
const ping::ProtocolVersion kProtocolVersion{1, 1, 0, 0};
constexpr std::uint8_t kDeviceId = 2;  // what real Ping360s send as src_device_id

}  // namespace

std::vector<std::string> validate(const Ping360DeviceOptions& o) {
  core::detail::OptionsCheck check("Ping360DeviceOptions");
  check.add(validate(o.acoustic));
  check.rule("motor_s_per_grad", o.motor_s_per_grad,
             std::isfinite(o.motor_s_per_grad) && o.motor_s_per_grad >= 0.0 && o.motor_s_per_grad < 0.1,
             "in [0, 0.1)");
  check.rule("overhead_s", o.overhead_s,
             std::isfinite(o.overhead_s) && o.overhead_s >= 0.0 && o.overhead_s < 1.0, "in [0, 1)");
  check.rule("response_s", o.response_s,
             std::isfinite(o.response_s) && o.response_s >= 0.0 && o.response_s < 1.0, "in [0, 1)");
  check.rule("max_queued_requests", o.max_queued_requests, o.max_queued_requests >= 1, ">= 1");
  return check.messages();
}

Ping360Device::Ping360Device(const Ping360DeviceOptions& options, double speed_of_sound_m_s,
                             std::uint64_t seed)
    : options_(options),
      speed_of_sound_m_s_(speed_of_sound_m_s),
      seed_(seed),
      blind_noise_(seed, kBlindStream) {
  core::detail::throw_if_invalid(validate(options));
  use_settings(Settings{});  // the firmware's boot defaults
}

void Ping360Device::use_settings(const Settings& s) {
  if (model_ && s == model_settings_) return;
  Ping360Options o = options_.acoustic;
  o.number_of_samples = std::clamp<int>(s.samples, Limits::kMinSamples, Limits::kMaxSamples);
  o.sample_period_ticks =
      std::clamp<int>(s.sample_period_ticks, Limits::kMinSamplePeriodTicks, Limits::kMaxSamplePeriodTicks);
  o.transmit_duration_us =
      std::clamp<int>(s.transmit_duration_us, Limits::kMinTransmit_us, Limits::kMaxTransmit_us);
  o.gain_setting = std::clamp<int>(s.gain, 0, Limits::kMaxGain);
  o.transmit_frequency_khz =
      std::clamp<int>(s.frequency_khz, Limits::kMinFrequency_kHz, Limits::kMaxFrequency_kHz);
  const double listen_range_m = ping::ping360_range_m(static_cast<std::uint16_t>(o.number_of_samples),
                                                      static_cast<std::uint16_t>(o.sample_period_ticks),
                                                      speed_of_sound_m_s_);
  o.max_ray_range_m = std::max(o.max_ray_range_m, listen_range_m + kRayMargin_m);
  model_.emplace(o, speed_of_sound_m_s_, seed_ + kModelStream * ++model_builds_);
  model_settings_ = s;
  data_.assign(static_cast<std::size_t>(o.number_of_samples), 0);
  scratch_.assign(data_.size(), 0);
}

void Ping360Device::stop_all() {
  auto_.reset();
  queue_.clear();
  pending_.reset();
}

void Ping360Device::receive(const ping::Message& message, double t_s) {
  if (const auto* t = std::get_if<ping::Ping360Transducer>(&message)) {
    auto_.reset();  // a host that asks for pings has left auto-transmit
    if (queue_.size() < options_.max_queued_requests) queue_.push_back(*t);
    if (!pending_) start_next(t_s);
  } else if (const auto* a = std::get_if<ping::Ping360AutoTransmit>(&message)) {
    stop_all();
    auto_ = *a;
    auto_direction_ = 1;
    auto_first_ = true;
    start_next(t_s);
  } else if (std::holds_alternative<ping::Ping360MotorOff>(message)) {
    stop_all();
    reply(t_s + options_.response_s, ping::Ack{ping::id::kPing360MotorOff}, immediate_);
  } else if (const auto* r = std::get_if<ping::GeneralRequest>(&message)) {
    answer_request(r->requested_id, t_s);
  } else if (std::holds_alternative<ping::Ping360Reset>(message)) {
    stop_all();
    head_angle_grad_ = 0;
    reply(t_s + options_.response_s, ping::Ack{ping::id::kPing360Reset}, immediate_);
  } else {
    reply(t_s + options_.response_s, ping::Nack{ping::message_id(message), "unsupported"}, immediate_);
  }
}

bool Ping360Device::answers(std::uint16_t id) {
  return id == ping::id::kDeviceInformation || id == ping::id::kProtocolVersion ||
         id == ping::id::kPing360DeviceData || id == ping::id::kPing360AutoDeviceData;
}

void Ping360Device::answer_request(std::uint16_t id, double t_s) {
  const double at = t_s + options_.response_s;
  if (id == ping::id::kDeviceInformation) return reply(at, options_.identity, immediate_);
  if (id == ping::id::kProtocolVersion) return reply(at, kProtocolVersion, immediate_);
  if (id == ping::id::kPing360DeviceData) {
    // Before any host-asked ping (a fresh device, or one that only auto-transmits): the settings in
    // force at the head's angle, with no samples, as brping's initialize() needs to learn them.
    const Settings& now = model_settings_;
    ping::Ping360DeviceData d =
        last_.value_or(ping::Ping360DeviceData{1,
                                               now.gain,
                                               static_cast<std::uint16_t>(head_angle_grad_),
                                               now.transmit_duration_us,
                                               now.sample_period_ticks,
                                               now.frequency_khz,
                                               now.samples,
                                               {}});
    if (last_) d.data = last_data_;
    return reply(at, d, immediate_);
  }
  if (id == ping::id::kPing360AutoDeviceData && last_auto_) {  // the last profile of a sweep
    ping::Ping360AutoDeviceData d = *last_auto_;
    d.data = last_auto_data_;
    return reply(at, d, immediate_);
  }
  reply(at, ping::Nack{id, "unsupported request"}, immediate_);
}

void Ping360Device::start_next(double t_s) {
  const double start = std::max(t_s, busy_until_s_);
  if (auto_) {
    const Settings s{auto_->gain_setting, auto_->transmit_duration, auto_->sample_period,
                     auto_->transmit_frequency, auto_->number_of_samples};
    const double delay_s = auto_first_ ? 0.0 : std::min(kMaxDelay_s, auto_->delay * 1e-3);
    return schedule(s, next_auto_angle(), true, start + delay_s);
  }
  if (queue_.empty()) return;
  const ping::Ping360Transducer t = queue_.front();
  queue_.pop_front();
  const Settings s{t.gain_setting, t.transmit_duration, t.sample_period, t.transmit_frequency,
                   t.number_of_samples};
  schedule(s, t.angle % kGradPerTurn, t.transmit != 0, start);
}

int Ping360Device::next_auto_angle() {
  ping::SweepState sweep{head_angle_grad_, auto_direction_, auto_first_};
  const int a = ping::next_sweep_angle_grad(ping::SweepRule::Firmware, auto_->start_angle, auto_->stop_angle, auto_->num_steps, sweep);
  auto_direction_ = sweep.direction;
  auto_first_ = sweep.first;
  return a;
}

void Ping360Device::schedule(const Settings& s, int angle_grad, bool transmit, double start_s) {
  PendingPing p;
  p.settings = s;
  p.angle_grad = angle_grad;
  p.transmit = transmit;
  p.transmit_s = start_s + ping::head_step_grad(head_angle_grad_, angle_grad) * options_.motor_s_per_grad;
  const double listen_s =
      transmit ? std::clamp<int>(s.samples, Limits::kMinSamples, Limits::kMaxSamples) *
                     ping::sample_period_s(static_cast<std::uint16_t>(std::clamp<int>(
                         s.sample_period_ticks, Limits::kMinSamplePeriodTicks, Limits::kMaxSamplePeriodTicks)))
               : 0.0;
  p.done_s = p.transmit_s + listen_s + options_.overhead_s;
  pending_ = p;
}

double Ping360Device::next_event_s() const {
  return pending_ ? pending_->transmit_s : std::numeric_limits<double>::infinity();
}

void Ping360Device::advance(double t_s, const PipeModel& pipe, const VehiclePose& pose,
                            std::vector<DeviceReply>& out, std::vector<Ping360Ping>& pings) {
  for (DeviceReply& r : immediate_) out.push_back(std::move(r));
  immediate_.clear();
  while (pending_ && pending_->transmit_s <= t_s) complete(pipe, pose, out, pings);
}

void Ping360Device::complete(const PipeModel& pipe, const VehiclePose& pose, std::vector<DeviceReply>& out,
                             std::vector<Ping360Ping>& pings) {
  const PendingPing p = *pending_;
  pending_.reset();
  use_settings(p.settings);
  head_angle_grad_ = p.angle_grad;
  busy_until_s_ = p.done_s;
  const Ping360Settings& used = model_->settings();
  std::span<const std::uint8_t> data;
  if (p.transmit) {
    Ping360Truth truth = model_->render(pipe, pose, p.angle_grad, scratch_);
    if (blind_)
      for (std::uint8_t& v : scratch_)
        v = static_cast<std::uint8_t>(blind_noise_.next_u64() % kBlindNoiseLevels);
    if (!frozen_) data_ = scratch_;
    data = data_;
    pings.push_back({p.transmit_s, p.done_s, p.angle_grad, truth, pose});
  }
  const auto u16 = [](int v) { return static_cast<std::uint16_t>(v); };
  if (auto_) {
    ping::Ping360AutoDeviceData d{1,
                                  static_cast<std::uint8_t>(used.gain_setting),
                                  u16(p.angle_grad),
                                  u16(used.transmit_duration_us),
                                  u16(used.sample_period_ticks),
                                  u16(used.transmit_frequency_khz),
                                  auto_->start_angle,
                                  auto_->stop_angle,
                                  auto_->num_steps,
                                  auto_->delay,
                                  u16(used.number_of_samples),
                                  data};
    last_auto_ = d;
    last_auto_data_.assign(data.begin(), data.end());  // its own samples: data_ moves on
    last_auto_->data = {};
    reply(p.done_s, d, out);
  } else {
    last_ = ping::Ping360DeviceData{1,
                                    static_cast<std::uint8_t>(used.gain_setting),
                                    u16(p.angle_grad),
                                    u16(used.transmit_duration_us),
                                    u16(used.sample_period_ticks),
                                    u16(used.transmit_frequency_khz),
                                    u16(used.number_of_samples),
                                    data};
    last_data_.assign(data.begin(), data.end());
    reply(p.done_s, *last_, out);
    last_->data = {};
  }
  start_next(p.done_s);
}

void Ping360Device::reply(double t_s, const ping::Message& message, std::vector<DeviceReply>& out) const {
  out.push_back({t_s, ping::encode(message, kDeviceId, 0)});
}

}  // namespace pipescan::sim
