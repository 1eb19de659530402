#include "pipescan/io/mavlink/messages.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace pipescan::io::mavlink {
namespace {

// Wire order of every message, written once: the same visit() drives decode, encode and the
// field description that CRC_EXTRA is recomputed from. v(name, field) handles a scalar or a
// std::array; v.extensions() marks where the extension fields begin.
template <class V>
void visit(V& v, Heartbeat& m) {
  v("custom_mode", m.custom_mode);
  v("type", m.type);
  v("autopilot", m.autopilot);
  v("base_mode", m.base_mode);
  v("system_status", m.system_status);
  v("mavlink_version", m.mavlink_version);  // XML type uint8_t_mavlink_version, "uint8_t" for CRC_EXTRA
}
template <class V>
void visit(V& v, SysStatus& m) {
  v("onboard_control_sensors_present", m.onboard_control_sensors_present);
  v("onboard_control_sensors_enabled", m.onboard_control_sensors_enabled);
  v("onboard_control_sensors_health", m.onboard_control_sensors_health);
  v("load", m.load);
  v("voltage_battery", m.voltage_battery);
  v("current_battery", m.current_battery);
  v("drop_rate_comm", m.drop_rate_comm);
  v("errors_comm", m.errors_comm);
  v("errors_count1", m.errors_count1);
  v("errors_count2", m.errors_count2);
  v("errors_count3", m.errors_count3);
  v("errors_count4", m.errors_count4);
  v("battery_remaining", m.battery_remaining);
  v.extensions();
  v("onboard_control_sensors_present_extended", m.onboard_control_sensors_present_extended);
  v("onboard_control_sensors_enabled_extended", m.onboard_control_sensors_enabled_extended);
  v("onboard_control_sensors_health_extended", m.onboard_control_sensors_health_extended);
}
template <class V>
void visit(V& v, SetMode& m) {
  v("custom_mode", m.custom_mode);
  v("target_system", m.target_system);
  v("base_mode", m.base_mode);
}
template <class V>
void visit(V& v, RawImu& m) {
  v("time_usec", m.time_usec);
  v("xacc", m.xacc);
  v("yacc", m.yacc);
  v("zacc", m.zacc);
  v("xgyro", m.xgyro);
  v("ygyro", m.ygyro);
  v("zgyro", m.zgyro);
  v("xmag", m.xmag);
  v("ymag", m.ymag);
  v("zmag", m.zmag);
  v.extensions();
  v("id", m.id);
  v("temperature", m.temperature);
}
template <class V>
void visit(V& v, ScaledPressure& m) {
  v("time_boot_ms", m.time_boot_ms);
  v("press_abs", m.press_abs);
  v("press_diff", m.press_diff);
  v("temperature", m.temperature);
  v.extensions();
  v("temperature_press_diff", m.temperature_press_diff);
}
template <class V>
void visit(V& v, ScaledPressure2& m) {
  visit(v, static_cast<ScaledPressure&>(m));
}
template <class V>
void visit(V& v, ScaledPressure3& m) {
  visit(v, static_cast<ScaledPressure&>(m));
}
template <class V>
void visit(V& v, Attitude& m) {
  v("time_boot_ms", m.time_boot_ms);
  v("roll", m.roll);
  v("pitch", m.pitch);
  v("yaw", m.yaw);
  v("rollspeed", m.rollspeed);
  v("pitchspeed", m.pitchspeed);
  v("yawspeed", m.yawspeed);
}
template <class V>
void visit(V& v, ManualControl& m) {
  v("x", m.x);
  v("y", m.y);
  v("z", m.z);
  v("r", m.r);
  v("buttons", m.buttons);
  v("target", m.target);
  v.extensions();
  v("buttons2", m.buttons2);
  v("enabled_extensions", m.enabled_extensions);
  v("s", m.s);
  v("t", m.t);
  v("aux1", m.aux1);
  v("aux2", m.aux2);
  v("aux3", m.aux3);
  v("aux4", m.aux4);
  v("aux5", m.aux5);
  v("aux6", m.aux6);
}
template <class V>
void visit(V& v, RcChannelsOverride& m) {
  v("chan1_raw", m.chan1_raw);
  v("chan2_raw", m.chan2_raw);
  v("chan3_raw", m.chan3_raw);
  v("chan4_raw", m.chan4_raw);
  v("chan5_raw", m.chan5_raw);
  v("chan6_raw", m.chan6_raw);
  v("chan7_raw", m.chan7_raw);
  v("chan8_raw", m.chan8_raw);
  v("target_system", m.target_system);
  v("target_component", m.target_component);
  v.extensions();
  v("chan9_raw", m.chan9_raw);
  v("chan10_raw", m.chan10_raw);
  v("chan11_raw", m.chan11_raw);
  v("chan12_raw", m.chan12_raw);
  v("chan13_raw", m.chan13_raw);
  v("chan14_raw", m.chan14_raw);
  v("chan15_raw", m.chan15_raw);
  v("chan16_raw", m.chan16_raw);
  v("chan17_raw", m.chan17_raw);
  v("chan18_raw", m.chan18_raw);
}
template <class V>
void visit(V& v, VfrHud& m) {
  v("airspeed", m.airspeed);
  v("groundspeed", m.groundspeed);
  v("alt", m.alt);
  v("climb", m.climb);
  v("heading", m.heading);
  v("throttle", m.throttle);
}
template <class V>
void visit(V& v, CommandLong& m) {
  v("param1", m.param1);
  v("param2", m.param2);
  v("param3", m.param3);
  v("param4", m.param4);
  v("param5", m.param5);
  v("param6", m.param6);
  v("param7", m.param7);
  v("command", m.command);
  v("target_system", m.target_system);
  v("target_component", m.target_component);
  v("confirmation", m.confirmation);
}
template <class V>
void visit(V& v, CommandAck& m) {
  v("command", m.command);
  v("result", m.result);
  v.extensions();
  v("progress", m.progress);
  v("result_param2", m.result_param2);
  v("target_system", m.target_system);
  v("target_component", m.target_component);
}
template <class V>
void visit(V& v, ScaledImu2& m) {
  v("time_boot_ms", m.time_boot_ms);
  v("xacc", m.xacc);
  v("yacc", m.yacc);
  v("zacc", m.zacc);
  v("xgyro", m.xgyro);
  v("ygyro", m.ygyro);
  v("zgyro", m.zgyro);
  v("xmag", m.xmag);
  v("ymag", m.ymag);
  v("zmag", m.zmag);
  v.extensions();
  v("temperature", m.temperature);
}
template <class V>
void visit(V& v, Statustext& m) {
  v("severity", m.severity);
  v("text", m.text);
  v.extensions();
  v("id", m.id);
  v("chunk_seq", m.chunk_seq);
}

template <class V>
void visit(V& v, ParamRequestRead& m) {
  v("param_index", m.param_index);
  v("target_system", m.target_system);
  v("target_component", m.target_component);
  v("param_id", m.param_id);
}
template <class V>
void visit(V& v, ParamRequestList& m) {
  v("target_system", m.target_system);
  v("target_component", m.target_component);
}
template <class V>
void visit(V& v, ParamSet& m) {
  v("param_value", m.param_value);
  v("target_system", m.target_system);
  v("target_component", m.target_component);
  v("param_id", m.param_id);
  v("param_type", m.param_type);
}
template <class V>
void visit(V& v, AutopilotVersion& m) {
  v("capabilities", m.capabilities);
  v("uid", m.uid);
  v("flight_sw_version", m.flight_sw_version);
  v("middleware_sw_version", m.middleware_sw_version);
  v("os_sw_version", m.os_sw_version);
  v("board_version", m.board_version);
  v("vendor_id", m.vendor_id);
  v("product_id", m.product_id);
  v("flight_custom_version", m.flight_custom_version);
  v("middleware_custom_version", m.middleware_custom_version);
  v("os_custom_version", m.os_custom_version);
  v.extensions();
  v("uid2", m.uid2);
}
template <class V>
void visit(V& v, ParamValue& m) {
  v("param_value", m.param_value);
  v("param_count", m.param_count);
  v("param_index", m.param_index);
  v("param_id", m.param_id);
  v("param_type", m.param_type);
}

template <class T>
struct Info;
#define PIPESCAN_MAVLINK_INFO(Type, Id)     \
  template <>                               \
  struct Info<Type> {                       \
    static constexpr std::uint32_t id = Id; \
  };
PIPESCAN_MAVLINK_INFO(Heartbeat, msgid::kHeartbeat)
PIPESCAN_MAVLINK_INFO(SysStatus, msgid::kSysStatus)
PIPESCAN_MAVLINK_INFO(SetMode, msgid::kSetMode)
PIPESCAN_MAVLINK_INFO(RawImu, msgid::kRawImu)
PIPESCAN_MAVLINK_INFO(ScaledPressure, msgid::kScaledPressure)
PIPESCAN_MAVLINK_INFO(ScaledPressure2, msgid::kScaledPressure2)
PIPESCAN_MAVLINK_INFO(ScaledPressure3, msgid::kScaledPressure3)
PIPESCAN_MAVLINK_INFO(Attitude, msgid::kAttitude)
PIPESCAN_MAVLINK_INFO(ManualControl, msgid::kManualControl)
PIPESCAN_MAVLINK_INFO(RcChannelsOverride, msgid::kRcChannelsOverride)
PIPESCAN_MAVLINK_INFO(VfrHud, msgid::kVfrHud)
PIPESCAN_MAVLINK_INFO(CommandLong, msgid::kCommandLong)
PIPESCAN_MAVLINK_INFO(CommandAck, msgid::kCommandAck)
PIPESCAN_MAVLINK_INFO(ScaledImu2, msgid::kScaledImu2)
PIPESCAN_MAVLINK_INFO(Statustext, msgid::kStatustext)
PIPESCAN_MAVLINK_INFO(ParamRequestRead, msgid::kParamRequestRead)
PIPESCAN_MAVLINK_INFO(ParamRequestList, msgid::kParamRequestList)
PIPESCAN_MAVLINK_INFO(ParamValue, msgid::kParamValue)
PIPESCAN_MAVLINK_INFO(ParamSet, msgid::kParamSet)
PIPESCAN_MAVLINK_INFO(AutopilotVersion, msgid::kAutopilotVersion)
#undef PIPESCAN_MAVLINK_INFO

// §1.7 of live-control.md (CRC_EXTRA, min/max length), sorted by id. "decoded" rows have a struct
// above; the others let the framing check their CRC. Lengths of the extras without a length in
// §1.7 come from their XML field lists, confirmed by recomputing their CRC_EXTRA (crc_test.cpp).
constexpr MessageInfo kMessages[] = {
    {msgid::kHeartbeat, "HEARTBEAT", 50, 9, 9, true},
    {msgid::kSysStatus, "SYS_STATUS", 124, 31, 43, true},
    {msgid::kSystemTime, "SYSTEM_TIME", 137, 12, 12, false},
    {msgid::kSetMode, "SET_MODE", 89, 6, 6, true},
    {msgid::kParamRequestRead, "PARAM_REQUEST_READ", 214, 20, 20, true},
    {msgid::kParamRequestList, "PARAM_REQUEST_LIST", 159, 2, 2, true},
    {msgid::kParamValue, "PARAM_VALUE", 220, 25, 25, true},
    {msgid::kParamSet, "PARAM_SET", 168, 23, 23, true},
    {msgid::kRawImu, "RAW_IMU", 144, 26, 29, true},
    {msgid::kScaledPressure, "SCALED_PRESSURE", 115, 14, 16, true},
    {msgid::kAttitude, "ATTITUDE", 39, 28, 28, true},
    {msgid::kLocalPositionNed, "LOCAL_POSITION_NED", 185, 28, 28, false},
    // CRC_EXTRA not in §1.7: recomputed from the XML fields (crc_test.cpp).
    {msgid::kGlobalPositionInt, "GLOBAL_POSITION_INT", 104, 28, 28, false},
    {msgid::kRequestDataStream, "REQUEST_DATA_STREAM", 148, 6, 6, false},
    {msgid::kManualControl, "MANUAL_CONTROL", 243, 11, 30, true},
    {msgid::kRcChannelsOverride, "RC_CHANNELS_OVERRIDE", 124, 18, 38, true},
    {msgid::kVfrHud, "VFR_HUD", 20, 20, 20, true},
    {msgid::kCommandLong, "COMMAND_LONG", 152, 33, 33, true},
    {msgid::kCommandAck, "COMMAND_ACK", 143, 3, 10, true},
    {msgid::kSetAttitudeTarget, "SET_ATTITUDE_TARGET", 49, 39, 51, false},
    {msgid::kSetPositionTargetLocalNed, "SET_POSITION_TARGET_LOCAL_NED", 143, 53, 53, false},
    {msgid::kTimesync, "TIMESYNC", 34, 16, 18, false},
    {msgid::kScaledImu2, "SCALED_IMU2", 76, 22, 24, true},
    {msgid::kDistanceSensor, "DISTANCE_SENSOR", 85, 14, 39, false},
    {msgid::kScaledPressure2, "SCALED_PRESSURE2", 195, 14, 16, true},
    {msgid::kScaledPressure3, "SCALED_PRESSURE3", 131, 14, 16, true},
    {msgid::kAutopilotVersion, "AUTOPILOT_VERSION", 178, 60, 78, true},
    {msgid::kNamedValueFloat, "NAMED_VALUE_FLOAT", 170, 18, 18, false},
    {msgid::kStatustext, "STATUSTEXT", 83, 51, 54, true},
};

template <class T>
constexpr std::string_view type_name() {
  if constexpr (std::is_same_v<T, char>)
    return "char";
  else if constexpr (std::is_same_v<T, float>)
    return "float";
  else if constexpr (std::is_same_v<T, double>)
    return "double";
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return "uint8_t";
  else if constexpr (std::is_same_v<T, std::int8_t>)
    return "int8_t";
  else if constexpr (std::is_same_v<T, std::uint16_t>)
    return "uint16_t";
  else if constexpr (std::is_same_v<T, std::int16_t>)
    return "int16_t";
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return "uint32_t";
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return "int32_t";
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return "uint64_t";
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return "int64_t";
  else
    static_assert(sizeof(T) == 0, "not a MAVLink wire type");
}

// The unsigned integer of a wire scalar's bits.
template <class T>
auto to_bits(T value) {
  if constexpr (std::is_same_v<T, float>)
    return std::bit_cast<std::uint32_t>(value);
  else if constexpr (std::is_same_v<T, double>)
    return std::bit_cast<std::uint64_t>(value);
  else
    return static_cast<std::make_unsigned_t<T>>(value);
}
template <class T, class U>
T from_bits(U bits) {
  if constexpr (std::is_floating_point_v<T>)
    return std::bit_cast<T>(bits);
  else
    return static_cast<T>(bits);
}
template <class T>
using BitsOf = decltype(to_bits(T{}));

class Writer {
 public:
  template <class T>
  void operator()(const char*, const T& value) {
    if constexpr (requires { value.size(); }) {
      for (const auto& element : value) put(element);
    } else {
      put(value);
    }
  }
  void extensions() { base_ = size_; }
  std::span<const std::uint8_t> bytes() const { return {buffer_.data(), size_}; }
  std::size_t base_length() const { return base_.value_or(size_); }

 private:
  template <class T>
  void put(T value) {
    auto bits = to_bits(value);
    for (std::size_t i = 0; i < sizeof(T); ++i) buffer_[size_++] = static_cast<std::uint8_t>(bits >> (8 * i));
  }
  std::array<std::uint8_t, kMaxPayloadSize> buffer_{};
  std::size_t size_ = 0;
  std::optional<std::size_t> base_;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> payload) {
    const std::size_t n = std::min(payload.size(), buffer_.size());
    std::memcpy(buffer_.data(), payload.data(), n);  // the rest stays zero: v2 zero-extension
  }
  template <class T>
  void operator()(const char*, T& value) {
    if constexpr (requires { value.size(); }) {
      for (auto& element : value) element = get<std::remove_reference_t<decltype(element)>>();
    } else {
      value = get<T>();
    }
  }
  void extensions() {}

 private:
  template <class T>
  T get() {
    BitsOf<T> bits = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      bits = static_cast<BitsOf<T>>(bits | (BitsOf<T>{buffer_[pos_++]} << (8 * i)));
    return from_bits<T>(bits);
  }
  std::array<std::uint8_t, kMaxPayloadSize> buffer_{};
  std::size_t pos_ = 0;
};

class Describer {
 public:
  template <class T>
  void operator()(const char* name, const T& value) {
    WireField f;
    f.name = name;
    f.offset = offset_;
    f.extension = extension_;
    if constexpr (requires { value.size(); }) {
      using E = std::remove_cvref_t<decltype(value[0])>;
      f.type_name = type_name<E>();
      f.array_length = value.size();
      f.size = sizeof(E) * value.size();
    } else {
      f.type_name = type_name<T>();
      f.size = sizeof(T);
    }
    offset_ += f.size;
    fields.push_back(f);
  }
  void extensions() { extension_ = true; }
  std::vector<WireField> fields;

 private:
  std::size_t offset_ = 0;
  bool extension_ = false;
};

template <class T>
constexpr bool kDecoded = !std::is_same_v<T, UnknownMessage>;

// Calls f with a default-constructed message of type msgid; false if none. (Plain recursion: clang
// 14 crashes on the equivalent fold over a templated lambda.)
template <std::size_t I = 0, class F>
bool with_type(std::uint32_t id, F&& f) {
  if constexpr (I == std::variant_size_v<Message>) {
    return false;
  } else {
    using T = std::variant_alternative_t<I, Message>;
    if constexpr (kDecoded<T>) {
      if (Info<T>::id == id) {
        T m{};
        f(m);
        return true;
      }
    }
    return with_type<I + 1>(id, std::forward<F>(f));
  }
}

}  // namespace

std::array<char, 16> to_param_id(std::string_view name) {
  std::array<char, 16> id{};
  std::copy_n(name.begin(), std::min(name.size(), id.size()), id.begin());
  return id;
}

std::string_view param_name(const std::array<char, 16>& id) {
  const auto end = std::find(id.begin(), id.end(), '\0');
  return {id.data(), static_cast<std::size_t>(end - id.begin())};
}

std::string_view Statustext::text_view() const {
  const auto end = std::find(text.begin(), text.end(), '\0');
  return {text.data(), static_cast<std::size_t>(end - text.begin())};
}

void Statustext::set_text(std::string_view s) {
  text.fill('\0');
  std::copy_n(s.begin(), std::min(s.size(), text.size()), text.begin());
}

std::span<const MessageInfo> known_messages() { return kMessages; }

const MessageInfo* find_message(std::uint32_t id) {
  const auto it = std::lower_bound(std::begin(kMessages), std::end(kMessages), id,
                                   [](const MessageInfo& m, std::uint32_t i) { return m.msgid < i; });
  return it != std::end(kMessages) && it->msgid == id ? &*it : nullptr;
}

std::string message_name(std::uint32_t id) {
  if (const MessageInfo* info = find_message(id)) return std::string(info->name);
  return "msgid " + std::to_string(id);
}

std::uint32_t message_id(const Message& message) {
  return std::visit(
      [](const auto& m) -> std::uint32_t {
        using T = std::decay_t<decltype(m)>;
        if constexpr (kDecoded<T>)
          return Info<T>::id;
        else
          return m.msgid;
      },
      message);
}

std::vector<WireField> wire_fields(std::uint32_t id) {
  Describer d;
  with_type(id, [&](auto& m) { visit(d, m); });
  return std::move(d.fields);
}

Message decode(const FrameView& frame) {
  const MessageInfo* info = find_message(frame.msgid);
  if (!frame.crc_checked || info == nullptr || !info->decoded)
    return UnknownMessage{frame.msgid, frame.payload};
  Message out = UnknownMessage{frame.msgid, frame.payload};
  with_type(frame.msgid, [&](auto& m) {
    Reader r(frame.payload);
    visit(r, m);
    out = m;
  });
  return out;
}

std::vector<std::uint8_t> serialize_payload(const Message& message) {
  return std::visit(
      [](const auto& m) -> std::vector<std::uint8_t> {
        using T = std::decay_t<decltype(m)>;
        if constexpr (kDecoded<T>) {
          Writer w;
          T copy = m;
          visit(w, copy);
          return {w.bytes().begin(), w.bytes().end()};
        } else {
          return {m.payload.begin(), m.payload.end()};
        }
      },
      message);
}

void append_encoded(std::vector<std::uint8_t>& out, const Message& message, const FrameHeader& header) {
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (kDecoded<T>) {
          Writer w;
          T copy = m;
          visit(w, copy);
          const MessageInfo* info = find_message(Info<T>::id);
          append_frame(out, header, Info<T>::id, info->crc_extra, w.bytes(), w.base_length());
        } else {
          throw std::invalid_argument("mavlink::append_encoded: UnknownMessage (msgid " +
                                      std::to_string(m.msgid) +
                                      ") has no CRC_EXTRA; frame it with append_frame()");
        }
      },
      message);
}

std::vector<std::uint8_t> encode(const Message& message, const FrameHeader& header) {
  std::vector<std::uint8_t> out;
  out.reserve(kMaxFrameSize);
  append_encoded(out, message, header);
  return out;
}

}  // namespace pipescan::io::mavlink
