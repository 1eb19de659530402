#pragma once
// MAVLink messages pipescan speaks, in MAVLink units with the wire's field names; members are in wire
// order (base fields by type size, then extensions), the order one visit() per message gives for
// encode, decode and CRC_EXTRA. Ids, CRC_EXTRA, lengths: live-control.md §1.7, recomputed in tests.
// Decoding zero-extends a trimmed payload and ignores unknown trailing bytes, so it cannot fail; an id
// not decoded here, or a frame whose CRC was not checked, decodes to UnknownMessage. Thread-safe.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "pipescan/io/mavlink/frame.h"

namespace pipescan::io::mavlink {

namespace msgid {
inline constexpr std::uint32_t kHeartbeat = 0;
inline constexpr std::uint32_t kSysStatus = 1;
inline constexpr std::uint32_t kSystemTime = 2;
inline constexpr std::uint32_t kSetMode = 11;
inline constexpr std::uint32_t kParamRequestRead = 20;
inline constexpr std::uint32_t kParamRequestList = 21;
inline constexpr std::uint32_t kParamValue = 22;
inline constexpr std::uint32_t kParamSet = 23;
inline constexpr std::uint32_t kRawImu = 27;
inline constexpr std::uint32_t kScaledPressure = 29;
inline constexpr std::uint32_t kAttitude = 30;
inline constexpr std::uint32_t kLocalPositionNed = 32;
inline constexpr std::uint32_t kGlobalPositionInt = 33;
inline constexpr std::uint32_t kRequestDataStream = 66;
inline constexpr std::uint32_t kManualControl = 69;
inline constexpr std::uint32_t kRcChannelsOverride = 70;
inline constexpr std::uint32_t kVfrHud = 74;
inline constexpr std::uint32_t kCommandLong = 76;
inline constexpr std::uint32_t kCommandAck = 77;
inline constexpr std::uint32_t kSetAttitudeTarget = 82;
inline constexpr std::uint32_t kSetPositionTargetLocalNed = 84;
inline constexpr std::uint32_t kTimesync = 111;
inline constexpr std::uint32_t kScaledImu2 = 116;
inline constexpr std::uint32_t kDistanceSensor = 132;
inline constexpr std::uint32_t kScaledPressure2 = 137;
inline constexpr std::uint32_t kScaledPressure3 = 143;
inline constexpr std::uint32_t kAutopilotVersion = 148;
inline constexpr std::uint32_t kNamedValueFloat = 251;
inline constexpr std::uint32_t kStatustext = 253;
}  // namespace msgid

// Enum values used by pipescan (§1.8).
namespace mav_type {
inline constexpr std::uint8_t kGcs = 6, kSubmarine = 12, kOnboardController = 18;
}
namespace mav_autopilot {
inline constexpr std::uint8_t kArdupilotmega = 3, kInvalid = 8;
}
namespace mav_mode_flag {
inline constexpr std::uint8_t kCustomModeEnabled = 0x01, kTestEnabled = 0x02, kAutoEnabled = 0x04,
                              kGuidedEnabled = 0x08, kStabilizeEnabled = 0x10, kHilEnabled = 0x20,
                              kManualInputEnabled = 0x40, kSafetyArmed = 0x80;
}
namespace mav_state {
inline constexpr std::uint8_t kUninit = 0, kBoot = 1, kCalibrating = 2, kStandby = 3, kActive = 4,
                              kCritical = 5, kEmergency = 6, kPoweroff = 7;
}
namespace mav_result {
inline constexpr std::uint8_t kAccepted = 0, kTemporarilyRejected = 1, kDenied = 2, kUnsupported = 3,
                              kFailed = 4, kInProgress = 5, kCancelled = 6;
}
namespace mav_severity {
inline constexpr std::uint8_t kEmergency = 0, kAlert = 1, kCritical = 2, kError = 3, kWarning = 4,
                              kNotice = 5, kInfo = 6, kDebug = 7;
}
namespace mav_cmd {
inline constexpr std::uint16_t kDoSetMode = 176, kComponentArmDisarm = 400, kSetMessageInterval = 511,
                               kRequestMessage = 512, kRequestAutopilotCapabilities = 520;
}
namespace sub_mode {  // ArduSub custom_mode (ardupilotmega.xml SUB_MODE)
inline constexpr std::uint32_t kStabilize = 0, kAcro = 1, kAltHold = 2, kAuto = 3, kGuided = 4, kCircle = 7,
                               kSurface = 9, kPoshold = 16, kManual = 19, kMotorDetect = 20, kSurftrak = 21;
}
namespace mav_component {
inline constexpr std::uint8_t kAutopilot1 = 1, kMissionplanner = 190, kOnboardComputer = 191;
}

struct Heartbeat {                   // 0
  std::uint32_t custom_mode = 0;     // autopilot-specific (ArduSub: SUB_MODE)
  std::uint8_t type = 0;             // MAV_TYPE
  std::uint8_t autopilot = 0;        // MAV_AUTOPILOT
  std::uint8_t base_mode = 0;        // MAV_MODE_FLAG bits
  std::uint8_t system_status = 0;    // MAV_STATE
  std::uint8_t mavlink_version = 3;  // always 3 for MAVLink 1.0 and later

  bool operator==(const Heartbeat&) const = default;
};
struct SysStatus {  // 1
  std::uint32_t onboard_control_sensors_present = 0;
  std::uint32_t onboard_control_sensors_enabled = 0;
  std::uint32_t onboard_control_sensors_health = 0;
  std::uint16_t load = 0;             // d%: 1000 = 100 % of the main loop
  std::uint16_t voltage_battery = 0;  // mV; UINT16_MAX = unknown
  std::int16_t current_battery = 0;   // cA; -1 = unknown
  std::uint16_t drop_rate_comm = 0;   // c%
  std::uint16_t errors_comm = 0;
  std::uint16_t errors_count1 = 0;
  std::uint16_t errors_count2 = 0;
  std::uint16_t errors_count3 = 0;
  std::uint16_t errors_count4 = 0;
  std::int8_t battery_remaining = 0;  // %; -1 = unknown
  // extensions
  std::uint32_t onboard_control_sensors_present_extended = 0;
  std::uint32_t onboard_control_sensors_enabled_extended = 0;
  std::uint32_t onboard_control_sensors_health_extended = 0;

  bool operator==(const SysStatus&) const = default;
};
struct SetMode {  // 11
  std::uint32_t custom_mode = 0;
  std::uint8_t target_system = 0;
  std::uint8_t base_mode = 0;

  bool operator==(const SetMode&) const = default;
};
struct RawImu {                 // 27; ArduPilot sends scaled values here: mG, mrad/s, mgauss (§2.7)
  std::uint64_t time_usec = 0;  // us since boot or Unix epoch
  std::int16_t xacc = 0, yacc = 0, zacc = 0;
  std::int16_t xgyro = 0, ygyro = 0, zgyro = 0;
  std::int16_t xmag = 0, ymag = 0, zmag = 0;
  // extensions
  std::uint8_t id = 0;           // IMU instance
  std::int16_t temperature = 0;  // cdegC; 0 = unknown (send 1 for 0 degC)

  bool operator==(const RawImu&) const = default;
};
struct ScaledPressure {  // 29 (also the layout of 137 and 143)
  std::uint32_t time_boot_ms = 0;
  float press_abs = 0.0F;        // hPa
  float press_diff = 0.0F;       // hPa
  std::int16_t temperature = 0;  // cdegC
  // extensions
  std::int16_t temperature_press_diff = 0;  // cdegC; 0 = unknown

  bool operator==(const ScaledPressure&) const = default;
};
// 137: baro instance 1, the Bar30 on a BlueROV2 (§2.6).
struct ScaledPressure2 : ScaledPressure {
  bool operator==(const ScaledPressure2&) const = default;
};
// 143: baro instance 2 (ArduSub may put a temperature sensor here).
struct ScaledPressure3 : ScaledPressure {
  bool operator==(const ScaledPressure3&) const = default;
};
struct Attitude {  // 30: NED, yaw from north
  std::uint32_t time_boot_ms = 0;
  float roll = 0.0F, pitch = 0.0F, yaw = 0.0F;                 // rad
  float rollspeed = 0.0F, pitchspeed = 0.0F, yawspeed = 0.0F;  // rad/s

  bool operator==(const Attitude&) const = default;
};
struct ManualControl {  // 69; ArduSub semantics in live-control.md §2.4
  std::int16_t x = 0;   // -1000..1000 forward
  std::int16_t y = 0;   // -1000..1000 right
  std::int16_t z = 0;   // ArduSub: 0..1000, 500 = neutral
  std::int16_t r = 0;   // -1000..1000 yaw right
  std::uint16_t buttons = 0;
  std::uint8_t target = 0;
  // extensions
  std::uint16_t buttons2 = 0;
  std::uint8_t enabled_extensions = 0;
  std::int16_t s = 0, t = 0;
  std::int16_t aux1 = 0, aux2 = 0, aux3 = 0, aux4 = 0, aux5 = 0, aux6 = 0;

  bool operator==(const ManualControl&) const = default;
};
struct RcChannelsOverride {  // 70: us; 0 = release, UINT16_MAX = ignore (ch1-8)
  std::uint16_t chan1_raw = 0, chan2_raw = 0, chan3_raw = 0, chan4_raw = 0;
  std::uint16_t chan5_raw = 0, chan6_raw = 0, chan7_raw = 0, chan8_raw = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  // extensions
  std::uint16_t chan9_raw = 0, chan10_raw = 0, chan11_raw = 0, chan12_raw = 0, chan13_raw = 0;
  std::uint16_t chan14_raw = 0, chan15_raw = 0, chan16_raw = 0, chan17_raw = 0, chan18_raw = 0;

  bool operator==(const RcChannelsOverride&) const = default;
};
struct VfrHud {                // 74
  float airspeed = 0.0F;       // m/s
  float groundspeed = 0.0F;    // m/s
  float alt = 0.0F;            // m above MSL (ArduSub: -depth when the EKF origin is at the surface)
  float climb = 0.0F;          // m/s up
  std::int16_t heading = 0;    // deg 0..360
  std::uint16_t throttle = 0;  // %

  bool operator==(const VfrHud&) const = default;
};
struct CommandLong {  // 76
  float param1 = 0.0F, param2 = 0.0F, param3 = 0.0F, param4 = 0.0F, param5 = 0.0F, param6 = 0.0F,
        param7 = 0.0F;
  std::uint16_t command = 0;  // MAV_CMD
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t confirmation = 0;

  bool operator==(const CommandLong&) const = default;
};
struct CommandAck {  // 77; ArduPilot answers SET_MODE with command = 11 (§2.3)
  std::uint16_t command = 0;
  std::uint8_t result = 0;  // MAV_RESULT
  // extensions
  std::uint8_t progress = 0;
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;

  bool operator==(const CommandAck&) const = default;
};
struct ScaledImu2 {  // 116: second IMU
  std::uint32_t time_boot_ms = 0;
  std::int16_t xacc = 0, yacc = 0, zacc = 0;     // mG
  std::int16_t xgyro = 0, ygyro = 0, zgyro = 0;  // mrad/s
  std::int16_t xmag = 0, ymag = 0, zmag = 0;     // mgauss
  // extensions
  std::int16_t temperature = 0;  // cdegC; 0 = unknown

  bool operator==(const ScaledImu2&) const = default;
};
struct Statustext {             // 253
  std::uint8_t severity = 0;    // MAV_SEVERITY
  std::array<char, 50> text{};  // NUL-padded, not necessarily NUL-terminated
  // extensions
  std::uint16_t id = 0;  // groups chunks of one long message; 0 = single
  std::uint8_t chunk_seq = 0;

  // The text up to the first NUL (at most 50 characters).
  std::string_view text_view() const;
  // Sets text from s, truncated to 50 characters.
  void set_text(std::string_view s);

  bool operator==(const Statustext&) const = default;
};
struct ParamRequestRead {  // 20: one parameter by name (param_index -1) or by index
  std::int16_t param_index = -1;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::array<char, 16> param_id{};  // NUL-padded, not necessarily NUL-terminated

  bool operator==(const ParamRequestRead&) const = default;
};
struct ParamValue {  // 22: ArduPilot sends every parameter as a float
  float param_value = 0.0F;
  std::uint16_t param_count = 0;
  std::uint16_t param_index = 0;
  std::array<char, 16> param_id{};
  std::uint8_t param_type = 0;  // MAV_PARAM_TYPE

  bool operator==(const ParamValue&) const = default;
};
struct ParamRequestList {  // 21: every parameter, as PARAM_VALUEs with their index and count
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;

  bool operator==(const ParamRequestList&) const = default;
};
struct ParamSet {  // 23: the vehicle answers with the PARAM_VALUE it now holds
  float param_value = 0.0F;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::array<char, 16> param_id{};
  std::uint8_t param_type = 0;

  bool operator==(const ParamSet&) const = default;
};
struct AutopilotVersion {  // 148: what a ground station asks at connect
  std::uint64_t capabilities = 0;  // MAV_PROTOCOL_CAPABILITY bits
  std::uint64_t uid = 0;
  std::uint32_t flight_sw_version = 0;  // major << 24 | minor << 16 | patch << 8 | FIRMWARE_VERSION_TYPE
  std::uint32_t middleware_sw_version = 0;
  std::uint32_t os_sw_version = 0;
  std::uint32_t board_version = 0;
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::array<std::uint8_t, 8> flight_custom_version{};  // the git hash's first bytes
  std::array<std::uint8_t, 8> middleware_custom_version{};
  std::array<std::uint8_t, 8> os_custom_version{};
  // extensions
  std::array<std::uint8_t, 18> uid2{};

  bool operator==(const AutopilotVersion&) const = default;
};
// A parameter name as a param_id (at most 16 characters) and back.
std::array<char, 16> to_param_id(std::string_view name);
std::string_view param_name(const std::array<char, 16>& id);

// A frame this file does not decode (or whose CRC was not checked); payload borrows the frame.
struct UnknownMessage {
  std::uint32_t msgid = 0;
  std::span<const std::uint8_t> payload;

  bool operator==(const UnknownMessage& o) const {
    return msgid == o.msgid && std::equal(payload.begin(), payload.end(), o.payload.begin(), o.payload.end());
  }
};

using Message =
    std::variant<Heartbeat, SysStatus, SetMode, RawImu, ScaledPressure, ScaledPressure2, ScaledPressure3,
                 Attitude, ManualControl, RcChannelsOverride, VfrHud, CommandLong, CommandAck, ScaledImu2,
                 Statustext, ParamRequestRead, ParamRequestList, ParamValue, ParamSet, AutopilotVersion,
                 UnknownMessage>;

// What the framing needs to know of a message id.
struct MessageInfo {
  std::uint32_t msgid = 0;
  std::string_view name;  // "ATTITUDE"
  std::uint8_t crc_extra = 0;
  std::uint8_t min_length = 0;  // base payload = v1 length
  std::uint8_t max_length = 0;  // with extensions
  bool decoded = false;         // false: known for its CRC only, decodes to UnknownMessage
};

// Every message whose CRC this side can check: the decoded ones and the §1.7 extras, sorted by id.
std::span<const MessageInfo> known_messages();
// nullptr for an id not in known_messages().
const MessageInfo* find_message(std::uint32_t msgid);
// "ATTITUDE", or "msgid 12345" for an unknown id.
std::string message_name(std::uint32_t msgid);

// The message id of a message value.
std::uint32_t message_id(const Message& message);

// One field as laid out on the wire (for CRC_EXTRA recomputation, dumps and docs).
struct WireField {
  std::string_view name;
  std::string_view type_name;    // C type: "uint8_t" ... "double", "char"
  std::size_t offset = 0;        // in the untrimmed payload
  std::size_t size = 0;          // bytes, element size times array length
  std::size_t array_length = 0;  // 0 for a scalar
  bool extension = false;
};
// Fields of a decoded message id in wire order; empty for any other id.
std::vector<WireField> wire_fields(std::uint32_t msgid);

// Decodes a frame: zero-extends a trimmed payload, ignores bytes past the known fields.
Message decode(const FrameView& frame);

// The message's full payload (base fields then extensions, untrimmed).
std::vector<std::uint8_t> serialize_payload(const Message& message);

// Appends the complete frame (v2 trimmed, v1 base fields only). Throws std::invalid_argument for an
// UnknownMessage (no CRC_EXTRA to frame it with; use append_frame()).
void append_encoded(std::vector<std::uint8_t>& out, const Message& message, const FrameHeader& header = {});
std::vector<std::uint8_t> encode(const Message& message, const FrameHeader& header = {});

}  // namespace pipescan::io::mavlink
