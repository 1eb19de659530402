#include "pipescan/sim/devices/ping1d_device.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "pipescan/core/options_check.h"

namespace pipescan::sim {
namespace {

namespace ping = io::ping;

constexpr std::uint8_t kDeviceId = 1;
constexpr double kMmPerM = 1000.0;
// What the device reports of itself: a healthy 5 V rail and a board in water (real units: mV, cdegC).
constexpr std::uint16_t kVoltage5_mV = 5010, kProcessorTemperature_cC = 3350, kPcbTemperature_cC = 2870;
constexpr std::uint8_t kDeviceModel = 1;
constexpr double kMinInterval_s = 0.01;  // the firmware's fastest ping interval (assumed)
constexpr std::uint64_t kModelStream = 0xbf58476d1ce4e5b9ULL;
const ping::ProtocolVersion kProtocolVersion{1, 0, 0, 0};

}  // namespace

std::vector<std::string> validate(const Ping1dDeviceOptions& o) {
  core::detail::OptionsCheck check("Ping1dDeviceOptions");
  check.add(validate(o.acoustic));
  check.rule("response_s", o.response_s,
             std::isfinite(o.response_s) && o.response_s >= 0.0 && o.response_s < 1.0, "in [0, 1)");
  return check.messages();
}

Ping1dDevice::Ping1dDevice(const Ping1dDeviceOptions& options, double speed_of_sound_m_s, std::uint64_t seed)
    : options_(options), speed_of_sound_m_s_(speed_of_sound_m_s), seed_(seed) {
  core::detail::throw_if_invalid(validate(options));
  interval_s_ = 1.0 / options.acoustic.ping_rate_hz;
  rebuild_model();
}

void Ping1dDevice::rebuild_model() {
  model_.emplace(options_.acoustic, speed_of_sound_m_s_, seed_ + kModelStream * ++model_builds_);
  profile_.assign(static_cast<std::size_t>(options_.acoustic.profile_samples), 0);
  scratch_ = profile_;
}

void Ping1dDevice::ack(std::uint16_t id, double t_s) {
  immediate_.push_back({t_s + options_.response_s, ping::encode(ping::Ack{id}, kDeviceId, 0)});
}

void Ping1dDevice::receive(const ping::Message& message, double t_s) {
  Ping1dOptions& a = options_.acoustic;
  const std::uint16_t id = ping::message_id(message);
  if (const auto* r = std::get_if<ping::GeneralRequest>(&message)) {
    requests_.push_back({r->requested_id, t_s});
    return;
  }
  if (const auto* c = std::get_if<ping::Ping1dContinuousStart>(&message)) {
    continuous_id_ = c->id;
  } else if (std::holds_alternative<ping::Ping1dContinuousStop>(message)) {
    continuous_id_.reset();
  } else if (const auto* r = std::get_if<ping::Ping1dSetRange>(&message)) {
    a.scan_start_m = r->scan_start / kMmPerM;
    a.scan_length_m = std::max(1.0, static_cast<double>(r->scan_length)) / kMmPerM;
    rebuild_model();
  } else if (const auto* s = std::get_if<ping::Ping1dSetSpeedOfSound>(&message)) {
    a.device_speed_of_sound_m_s = std::clamp(s->speed_of_sound / kMmPerM, 1000.0, 2000.0);
    rebuild_model();
  } else if (const auto* i = std::get_if<ping::Ping1dSetPingInterval>(&message)) {
    interval_s_ = std::max(kMinInterval_s, i->ping_interval / kMmPerM);
  } else if (const auto* g = std::get_if<ping::Ping1dSetGainSetting>(&message)) {
    a.gain_setting = std::min<int>(g->gain_setting, 6);
  } else if (const auto* e = std::get_if<ping::Ping1dSetPingEnable>(&message)) {
    ping_enabled_ = e->ping_enabled != 0;
    next_measure_s_ = std::max(next_measure_s_, t_s);
  } else if (const auto* m = std::get_if<ping::Ping1dSetModeAuto>(&message)) {
    mode_auto_ = m->mode_auto != 0;
  } else if (const auto* d = std::get_if<ping::Ping1dSetDeviceId>(&message)) {
    device_id_ = d->device_id;
  } else {
    immediate_.push_back(
        {t_s + options_.response_s, ping::encode(ping::Nack{id, "unsupported"}, kDeviceId, 0)});
    return;
  }
  ack(id, t_s);
}

double Ping1dDevice::next_event_s() const {
  if (!requests_.empty() || !immediate_.empty()) return 0.0;
  return ping_enabled_ ? next_measure_s_ : std::numeric_limits<double>::infinity();
}

void Ping1dDevice::measure(double t_s, const PipeModel& pipe, const VehiclePose& pose,
                           std::vector<Ping1dReading>& readings) {
  ping::Ping1dDistance fresh;
  const Ping1dTruth truth = model_->render(pipe, pose, fresh, scratch_);
  if (!frozen_ || !measured_) {
    latest_ = fresh;
    profile_ = scratch_;
  }
  measured_ = true;
  readings.push_back({t_s, latest_, truth, pose});
}

void Ping1dDevice::advance(double t_s, const PipeModel& pipe, const VehiclePose& pose,
                           std::vector<DeviceReply>& out, std::vector<Ping1dReading>& readings) {
  for (DeviceReply& r : immediate_) out.push_back(std::move(r));
  immediate_.clear();
  while (ping_enabled_ && next_measure_s_ <= t_s) {
    measure(next_measure_s_, pipe, pose, readings);
    if (continuous_id_) answer(*continuous_id_, next_measure_s_, out);
    next_measure_s_ += interval_s_;
  }
  if (!requests_.empty() && !measured_) measure(t_s, pipe, pose, readings);
  for (const Request& r : requests_) answer(r.id, r.t_s + options_.response_s, out);
  requests_.clear();
}

bool Ping1dDevice::answers(std::uint16_t id) {
  namespace i = ping::id;
  static constexpr std::array kAnswered = {
      i::kDeviceInformation,    i::kProtocolVersion,        i::kPing1dFirmwareVersion,
      i::kPing1dDeviceId,       i::kPing1dVoltage5,         i::kPing1dSpeedOfSound,
      i::kPing1dRange,          i::kPing1dModeAuto,         i::kPing1dPingInterval,
      i::kPing1dGainSetting,    i::kPing1dTransmitDuration, i::kPing1dGeneralInfo,
      i::kPing1dDistanceSimple, i::kPing1dDistance,         i::kPing1dProcessorTemperature,
      i::kPing1dPcbTemperature, i::kPing1dPingEnable,       i::kPing1dProfile};
  return std::find(kAnswered.begin(), kAnswered.end(), id) != kAnswered.end();
}

void Ping1dDevice::answer(std::uint16_t id, double t_s, std::vector<DeviceReply>& out) {
  if (answer_setting(id, t_s, out)) return;
  auto send = [&](const ping::Message& m) { out.push_back({t_s, ping::encode(m, kDeviceId, 0)}); };
  switch (id) {
    case ping::id::kPing1dDistanceSimple:
      return send(
          ping::Ping1dDistanceSimple{latest_.distance, static_cast<std::uint8_t>(latest_.confidence)});
    case ping::id::kPing1dDistance:
      return send(latest_);
    case ping::id::kPing1dProfile:
      return send(ping::Ping1dProfile{latest_, profile_});
    case ping::id::kDeviceInformation:
      return send(options_.identity);
    case ping::id::kProtocolVersion:
      return send(kProtocolVersion);
    default:
      return send(ping::Nack{id, "unsupported request"});
  }
}

// The replies that report a setting or the device itself, not a measurement.
bool Ping1dDevice::answer_setting(std::uint16_t id, double t_s, std::vector<DeviceReply>& out) {
  const Ping1dOptions& a = options_.acoustic;
  const ping::DeviceInformation& me = options_.identity;
  const auto mm = [](double m) { return static_cast<std::uint32_t>(std::lround(m * kMmPerM)); };
  const auto interval_ms = static_cast<std::uint16_t>(std::lround(interval_s_ * kMmPerM));
  const auto gain = static_cast<std::uint8_t>(a.gain_setting);
  std::optional<ping::Message> m;
  switch (id) {
    case ping::id::kPing1dFirmwareVersion:
      m = ping::Ping1dFirmwareVersion{me.device_type, kDeviceModel, me.firmware_version_major,
                                      me.firmware_version_minor};
      break;
    case ping::id::kPing1dDeviceId:
      m = ping::Ping1dDeviceId{device_id_};
      break;
    case ping::id::kPing1dVoltage5:
      m = ping::Ping1dVoltage5{kVoltage5_mV};
      break;
    case ping::id::kPing1dSpeedOfSound:
      m = ping::Ping1dSpeedOfSound{mm(a.device_speed_of_sound_m_s)};
      break;
    case ping::id::kPing1dRange:
      m = ping::Ping1dRange{mm(a.scan_start_m), mm(a.scan_length_m)};
      break;
    case ping::id::kPing1dModeAuto:
      m = ping::Ping1dModeAuto{mode_auto_};
      break;
    case ping::id::kPing1dPingInterval:
      m = ping::Ping1dPingInterval{interval_ms};
      break;
    case ping::id::kPing1dGainSetting:
      m = ping::Ping1dGainSetting{gain};
      break;
    case ping::id::kPing1dTransmitDuration:
      m = ping::Ping1dTransmitDuration{latest_.transmit_duration};
      break;
    case ping::id::kPing1dGeneralInfo:
      m = ping::Ping1dGeneralInfo{
          me.firmware_version_major, me.firmware_version_minor, kVoltage5_mV, interval_ms, gain, mode_auto_};
      break;
    case ping::id::kPing1dProcessorTemperature:
      m = ping::Ping1dProcessorTemperature{kProcessorTemperature_cC};
      break;
    case ping::id::kPing1dPcbTemperature:
      m = ping::Ping1dPcbTemperature{kPcbTemperature_cC};
      break;
    case ping::id::kPing1dPingEnable:
      m = ping::Ping1dPingEnable{static_cast<std::uint8_t>(ping_enabled_)};
      break;
    default:
      return false;
  }
  out.push_back({t_s, ping::encode(*m, kDeviceId, 0)});
  return true;
}

}  // namespace pipescan::sim
