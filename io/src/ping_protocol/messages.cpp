#include "pipescan/io/ping_protocol/messages.h"

#include <array>
#include <string>
#include <type_traits>
#include <utility>

namespace pipescan::io::ping {
namespace {

// Wire order of every message, written once: the same visit() drives decoding and encoding.
// v(name, field) handles one little-endian integer; v.array(name, span) a u16 count and its bytes;
// v.rest(name, text) a char array that runs to the end of the payload.
template <class V> void visit(V& v, Ack& m) { v("acked_id", m.acked_id); }
template <class V> void visit(V& v, Nack& m) { v("nacked_id", m.nacked_id); v.rest("nack_message", m.nack_message); }
template <class V> void visit(V& v, AsciiText& m) { v.rest("ascii_message", m.ascii_message); }
template <class V> void visit(V& v, DeviceInformation& m) {
  v("device_type", m.device_type);
  v("device_revision", m.device_revision);
  v("firmware_version_major", m.firmware_version_major);
  v("firmware_version_minor", m.firmware_version_minor);
  v("firmware_version_patch", m.firmware_version_patch);
  v("reserved", m.reserved);
}
template <class V> void visit(V& v, ProtocolVersion& m) {
  v("version_major", m.version_major);
  v("version_minor", m.version_minor);
  v("version_patch", m.version_patch);
  v("reserved", m.reserved);
}
template <class V> void visit(V& v, GeneralRequest& m) { v("requested_id", m.requested_id); }
template <class V> void visit(V& v, Ping1dSetDeviceId& m) { v("device_id", m.device_id); }
template <class V> void visit(V& v, Ping1dSetRange& m) { v("scan_start", m.scan_start); v("scan_length", m.scan_length); }
template <class V> void visit(V& v, Ping1dSetSpeedOfSound& m) { v("speed_of_sound", m.speed_of_sound); }
template <class V> void visit(V& v, Ping1dSetModeAuto& m) { v("mode_auto", m.mode_auto); }
template <class V> void visit(V& v, Ping1dSetPingInterval& m) { v("ping_interval", m.ping_interval); }
template <class V> void visit(V& v, Ping1dSetGainSetting& m) { v("gain_setting", m.gain_setting); }
template <class V> void visit(V& v, Ping1dSetPingEnable& m) { v("ping_enabled", m.ping_enabled); }
template <class V> void visit(V& v, Ping1dFirmwareVersion& m) {
  v("device_type", m.device_type);
  v("device_model", m.device_model);
  v("firmware_version_major", m.firmware_version_major);
  v("firmware_version_minor", m.firmware_version_minor);
}
template <class V> void visit(V& v, Ping1dDeviceId& m) { v("device_id", m.device_id); }
template <class V> void visit(V& v, Ping1dVoltage5& m) { v("voltage_5", m.voltage_5); }
template <class V> void visit(V& v, Ping1dSpeedOfSound& m) { v("speed_of_sound", m.speed_of_sound); }
template <class V> void visit(V& v, Ping1dRange& m) { v("scan_start", m.scan_start); v("scan_length", m.scan_length); }
template <class V> void visit(V& v, Ping1dModeAuto& m) { v("mode_auto", m.mode_auto); }
template <class V> void visit(V& v, Ping1dPingInterval& m) { v("ping_interval", m.ping_interval); }
template <class V> void visit(V& v, Ping1dGainSetting& m) { v("gain_setting", m.gain_setting); }
template <class V> void visit(V& v, Ping1dTransmitDuration& m) { v("transmit_duration", m.transmit_duration); }
template <class V> void visit(V& v, Ping1dGeneralInfo& m) {
  v("firmware_version_major", m.firmware_version_major);
  v("firmware_version_minor", m.firmware_version_minor);
  v("voltage_5", m.voltage_5);
  v("ping_interval", m.ping_interval);
  v("gain_setting", m.gain_setting);
  v("mode_auto", m.mode_auto);
}
template <class V> void visit(V& v, Ping1dProcessorTemperature& m) { v("processor_temperature", m.processor_temperature); }
template <class V> void visit(V& v, Ping1dPcbTemperature& m) { v("pcb_temperature", m.pcb_temperature); }
template <class V> void visit(V& v, Ping1dPingEnable& m) { v("ping_enabled", m.ping_enabled); }
template <class V> void visit(V& v, Ping1dDistanceSimple& m) { v("distance", m.distance); v("confidence", m.confidence); }
template <class V> void visit(V& v, Ping1dDistance& m) {
  v("distance", m.distance);
  v("confidence", m.confidence);
  v("transmit_duration", m.transmit_duration);
  v("ping_number", m.ping_number);
  v("scan_start", m.scan_start);
  v("scan_length", m.scan_length);
  v("gain_setting", m.gain_setting);
}
template <class V> void visit(V& v, Ping1dProfile& m) { visit(v, m.distance); v.array("profile_data", m.profile_data); }
template <class V> void visit(V& v, Ping1dContinuousStart& m) { v("id", m.id); }
template <class V> void visit(V& v, Ping1dContinuousStop& m) { v("id", m.id); }
template <class V> void visit(V& v, Ping360DeviceData& m) {
  v("mode", m.mode);
  v("gain_setting", m.gain_setting);
  v("angle", m.angle);
  v("transmit_duration", m.transmit_duration);
  v("sample_period", m.sample_period);
  v("transmit_frequency", m.transmit_frequency);
  v("number_of_samples", m.number_of_samples);
  v.array("data", m.data);
}
template <class V> void visit(V& v, Ping360AutoDeviceData& m) {
  v("mode", m.mode);
  v("gain_setting", m.gain_setting);
  v("angle", m.angle);
  v("transmit_duration", m.transmit_duration);
  v("sample_period", m.sample_period);
  v("transmit_frequency", m.transmit_frequency);
  v("start_angle", m.start_angle);
  v("stop_angle", m.stop_angle);
  v("num_steps", m.num_steps);
  v("delay", m.delay);
  v("number_of_samples", m.number_of_samples);
  v.array("data", m.data);
}
template <class V> void visit(V& v, Ping360Reset& m) { v("bootloader", m.bootloader); v("reserved", m.reserved); }
template <class V> void visit(V& v, Ping360Transducer& m) {
  v("mode", m.mode);
  v("gain_setting", m.gain_setting);
  v("angle", m.angle);
  v("transmit_duration", m.transmit_duration);
  v("sample_period", m.sample_period);
  v("transmit_frequency", m.transmit_frequency);
  v("number_of_samples", m.number_of_samples);
  v("transmit", m.transmit);
  v("reserved", m.reserved);
}
template <class V> void visit(V& v, Ping360AutoTransmit& m) {
  v("mode", m.mode);
  v("gain_setting", m.gain_setting);
  v("transmit_duration", m.transmit_duration);
  v("sample_period", m.sample_period);
  v("transmit_frequency", m.transmit_frequency);
  v("number_of_samples", m.number_of_samples);
  v("start_angle", m.start_angle);
  v("stop_angle", m.stop_angle);
  v("num_steps", m.num_steps);
  v("delay", m.delay);
}
template <class V> void visit(V&, Ping360MotorOff&) {}

// Id and wire name of each message type.
template <class T> struct Info;
#define PIPESCAN_PING_INFO(Type, Id, Name) \
  template <> struct Info<Type> { static constexpr std::uint16_t id = Id; static constexpr const char* name = Name; };
PIPESCAN_PING_INFO(Ack, id::kAck, "ack")
PIPESCAN_PING_INFO(Nack, id::kNack, "nack")
PIPESCAN_PING_INFO(AsciiText, id::kAsciiText, "ascii_text")
PIPESCAN_PING_INFO(DeviceInformation, id::kDeviceInformation, "device_information")
PIPESCAN_PING_INFO(ProtocolVersion, id::kProtocolVersion, "protocol_version")
PIPESCAN_PING_INFO(GeneralRequest, id::kGeneralRequest, "general_request")
PIPESCAN_PING_INFO(Ping1dSetDeviceId, id::kPing1dSetDeviceId, "ping1d.set_device_id")
PIPESCAN_PING_INFO(Ping1dSetRange, id::kPing1dSetRange, "ping1d.set_range")
PIPESCAN_PING_INFO(Ping1dSetSpeedOfSound, id::kPing1dSetSpeedOfSound, "ping1d.set_speed_of_sound")
PIPESCAN_PING_INFO(Ping1dSetModeAuto, id::kPing1dSetModeAuto, "ping1d.set_mode_auto")
PIPESCAN_PING_INFO(Ping1dSetPingInterval, id::kPing1dSetPingInterval, "ping1d.set_ping_interval")
PIPESCAN_PING_INFO(Ping1dSetGainSetting, id::kPing1dSetGainSetting, "ping1d.set_gain_setting")
PIPESCAN_PING_INFO(Ping1dSetPingEnable, id::kPing1dSetPingEnable, "ping1d.set_ping_enable")
PIPESCAN_PING_INFO(Ping1dFirmwareVersion, id::kPing1dFirmwareVersion, "ping1d.firmware_version")
PIPESCAN_PING_INFO(Ping1dDeviceId, id::kPing1dDeviceId, "ping1d.device_id")
PIPESCAN_PING_INFO(Ping1dVoltage5, id::kPing1dVoltage5, "ping1d.voltage_5")
PIPESCAN_PING_INFO(Ping1dSpeedOfSound, id::kPing1dSpeedOfSound, "ping1d.speed_of_sound")
PIPESCAN_PING_INFO(Ping1dRange, id::kPing1dRange, "ping1d.range")
PIPESCAN_PING_INFO(Ping1dModeAuto, id::kPing1dModeAuto, "ping1d.mode_auto")
PIPESCAN_PING_INFO(Ping1dPingInterval, id::kPing1dPingInterval, "ping1d.ping_interval")
PIPESCAN_PING_INFO(Ping1dGainSetting, id::kPing1dGainSetting, "ping1d.gain_setting")
PIPESCAN_PING_INFO(Ping1dTransmitDuration, id::kPing1dTransmitDuration, "ping1d.transmit_duration")
PIPESCAN_PING_INFO(Ping1dGeneralInfo, id::kPing1dGeneralInfo, "ping1d.general_info")
PIPESCAN_PING_INFO(Ping1dDistanceSimple, id::kPing1dDistanceSimple, "ping1d.distance_simple")
PIPESCAN_PING_INFO(Ping1dDistance, id::kPing1dDistance, "ping1d.distance")
PIPESCAN_PING_INFO(Ping1dProcessorTemperature, id::kPing1dProcessorTemperature, "ping1d.processor_temperature")
PIPESCAN_PING_INFO(Ping1dPcbTemperature, id::kPing1dPcbTemperature, "ping1d.pcb_temperature")
PIPESCAN_PING_INFO(Ping1dPingEnable, id::kPing1dPingEnable, "ping1d.ping_enable")
PIPESCAN_PING_INFO(Ping1dProfile, id::kPing1dProfile, "ping1d.profile")
PIPESCAN_PING_INFO(Ping1dContinuousStart, id::kPing1dContinuousStart, "ping1d.continuous_start")
PIPESCAN_PING_INFO(Ping1dContinuousStop, id::kPing1dContinuousStop, "ping1d.continuous_stop")
PIPESCAN_PING_INFO(Ping360DeviceData, id::kPing360DeviceData, "ping360.device_data")
PIPESCAN_PING_INFO(Ping360AutoDeviceData, id::kPing360AutoDeviceData, "ping360.auto_device_data")
PIPESCAN_PING_INFO(Ping360Reset, id::kPing360Reset, "ping360.reset")
PIPESCAN_PING_INFO(Ping360Transducer, id::kPing360Transducer, "ping360.transducer")
PIPESCAN_PING_INFO(Ping360AutoTransmit, id::kPing360AutoTransmit, "ping360.auto_transmit")
PIPESCAN_PING_INFO(Ping360MotorOff, id::kPing360MotorOff, "ping360.motor_off")
#undef PIPESCAN_PING_INFO

constexpr std::size_t kKnownTypes = std::variant_size_v<Message> - 1;  // all but Unknown

class Decoder {
 public:
  Decoder(std::span<const std::uint8_t> payload, const char* message) : payload_(payload), message_(message) {}

  template <class T>
  void operator()(const char* name, T& value) {
    static_assert(std::is_unsigned_v<T>);
    if (!need(name, sizeof(T))) return;
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= std::uint64_t{payload_[pos_ + i]} << (8 * i);
    value = static_cast<T>(v);
    pos_ += sizeof(T);
  }
  void array(const char* name, std::span<const std::uint8_t>& value) {
    std::uint16_t count = 0;
    const std::size_t count_pos = pos_;
    (*this)(name, count);
    if (failed()) return;
    if (pos_ + count > payload_.size()) {
      fail(name, count_pos, std::string("_length = ") + std::to_string(count) + " but only " +
                                std::to_string(payload_.size() - pos_) + " bytes follow");
      return;
    }
    value = payload_.subspan(pos_, count);
    pos_ += count;
    last_array_ = {name, count_pos, count, pos_};
  }
  void rest(const char*, std::string_view& value) {
    if (failed()) return;
    value = std::string_view(reinterpret_cast<const char*>(payload_.data()) + pos_, payload_.size() - pos_);
    pos_ = payload_.size();
  }
  void finish() {
    // A count smaller than the bytes left after it disagrees with the payload length: name the array.
    if (!failed() && pos_ != payload_.size() && last_array_.name && last_array_.end == pos_) {
      fail(last_array_.name, last_array_.count_pos,
           std::string("_length = ") + std::to_string(last_array_.count) + " but " +
               std::to_string(payload_.size() - last_array_.count_pos - 2) + " bytes follow");
    }
    if (!failed() && pos_ != payload_.size()) {
      fail("payload_length", pos_, "payload has " + std::to_string(payload_.size()) + " bytes, message takes " +
                                       std::to_string(pos_));
    }
  }
  bool failed() const { return !field_.empty(); }
  const std::string& field() const { return field_; }
  const std::string& what() const { return what_; }
  std::size_t error_pos() const { return error_pos_; }

 private:
  bool need(const char* name, std::size_t n) {
    if (failed()) return false;
    if (pos_ + n > payload_.size()) {
      fail(name, pos_, "payload ends after " + std::to_string(payload_.size()) + " bytes");
      return false;
    }
    return true;
  }
  void fail(const char* name, std::size_t pos, std::string what) {
    field_ = std::string(message_) + "." + name;
    what_ = std::move(what);
    error_pos_ = pos;
  }
  struct LastArray {
    const char* name = nullptr;
    std::size_t count_pos = 0;
    std::size_t count = 0;
    std::size_t end = 0;  // payload offset just after the array
  };
  std::span<const std::uint8_t> payload_;
  const char* message_;
  LastArray last_array_;
  std::size_t pos_ = 0;
  std::size_t error_pos_ = 0;
  std::string field_;
  std::string what_;
};

class Encoder {
 public:
  explicit Encoder(std::vector<std::uint8_t>& out) : out_(out) {}
  template <class T>
  void operator()(const char*, T value) {
    static_assert(std::is_unsigned_v<T>);
    for (std::size_t i = 0; i < sizeof(T); ++i) out_.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
  }
  void array(const char* name, std::span<const std::uint8_t> value) {
    (*this)(name, static_cast<std::uint16_t>(value.size()));
    out_.insert(out_.end(), value.begin(), value.end());
  }
  void rest(const char*, std::string_view value) { out_.insert(out_.end(), value.begin(), value.end()); }

 private:
  std::vector<std::uint8_t>& out_;
};

template <std::size_t I = 0>
Result<Message> decode_as(const FrameView& frame) {
  if constexpr (I == kKnownTypes) {
    return Message{Unknown{frame.message_id, frame.payload}};
  } else {
    using T = std::variant_alternative_t<I, Message>;
    if (frame.message_id != Info<T>::id) return decode_as<I + 1>(frame);
    T message{};
    Decoder decoder(frame.payload, Info<T>::name);
    visit(decoder, message);
    decoder.finish();
    if (decoder.failed()) {
      return tl::unexpected(IoError{{}, frame.offset + kHeaderSize + decoder.error_pos(), std::nullopt,
                                    decoder.field(), decoder.what()});
    }
    return Message{message};
  }
}

template <std::size_t I = 0>
const char* name_of(std::uint16_t message_id) {
  if constexpr (I == kKnownTypes) {
    return nullptr;
  } else {
    using T = std::variant_alternative_t<I, Message>;
    return message_id == Info<T>::id ? Info<T>::name : name_of<I + 1>(message_id);
  }
}

}  // namespace

std::string message_name(std::uint16_t message_id) {
  const char* name = name_of(message_id);
  return name ? std::string(name) : "id " + std::to_string(message_id);
}

std::uint16_t message_id(const Message& message) {
  return std::visit(
      [](const auto& m) -> std::uint16_t {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, Unknown>) {
          return m.message_id;
        } else {
          return Info<T>::id;
        }
      },
      message);
}

Result<Message> decode(const FrameView& frame) { return decode_as(frame); }

void append_encoded(std::vector<std::uint8_t>& out, const Message& message, std::uint8_t src_device_id,
                    std::uint8_t dst_device_id) {
  std::vector<std::uint8_t> payload;
  std::visit(
      [&](auto m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, Unknown>) {
          payload.assign(m.payload.begin(), m.payload.end());
        } else {
          Encoder encoder(payload);
          visit(encoder, m);
        }
      },
      message);
  append_frame(out, message_id(message), payload, src_device_id, dst_device_id);
}

std::vector<std::uint8_t> encode(const Message& message, std::uint8_t src_device_id, std::uint8_t dst_device_id) {
  std::vector<std::uint8_t> out;
  append_encoded(out, message, src_device_id, dst_device_id);
  return out;
}

}  // namespace pipescan::io::ping
