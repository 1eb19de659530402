#pragma once
// Ping protocol messages in device units (the wire's own fields and names), encode and decode.
// Common: ack 1, nack 2, ascii_text 3, device_information 4, protocol_version 5, general_request 6.
// Ping1D: set_* 1000-1006, the get replies 1200-1215 (firmware_version ... ping_enable), profile 1300,
//         continuous_start 1400, continuous_stop 1401.
// Ping360: device_data 2300, auto_device_data 2301, reset 2600, transducer 2601, auto_transmit 2602,
//          motor_off 2903.
// Variable-length arrays carry their own u16 count inside the payload; decode checks that it agrees
// with the payload length. Decoded arrays and strings borrow the frame's bytes (valid as long as
// the frame is). Unknown ids decode to Unknown, never to an error. Thread-safe, no globals.
#include <cstdint>
#include <span>
#include <string_view>
#include <variant>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/ping_protocol/frame.h"

namespace pipescan::io::ping {

namespace id {
inline constexpr std::uint16_t kAck = 1;
inline constexpr std::uint16_t kNack = 2;
inline constexpr std::uint16_t kAsciiText = 3;
inline constexpr std::uint16_t kDeviceInformation = 4;
inline constexpr std::uint16_t kProtocolVersion = 5;
inline constexpr std::uint16_t kGeneralRequest = 6;
inline constexpr std::uint16_t kPing1dSetDeviceId = 1000;
inline constexpr std::uint16_t kPing1dSetRange = 1001;
inline constexpr std::uint16_t kPing1dSetSpeedOfSound = 1002;
inline constexpr std::uint16_t kPing1dSetModeAuto = 1003;
inline constexpr std::uint16_t kPing1dSetPingInterval = 1004;
inline constexpr std::uint16_t kPing1dSetGainSetting = 1005;
inline constexpr std::uint16_t kPing1dSetPingEnable = 1006;
inline constexpr std::uint16_t kPing1dFirmwareVersion = 1200;
inline constexpr std::uint16_t kPing1dDeviceId = 1201;
inline constexpr std::uint16_t kPing1dVoltage5 = 1202;
inline constexpr std::uint16_t kPing1dSpeedOfSound = 1203;
inline constexpr std::uint16_t kPing1dRange = 1204;
inline constexpr std::uint16_t kPing1dModeAuto = 1205;
inline constexpr std::uint16_t kPing1dPingInterval = 1206;
inline constexpr std::uint16_t kPing1dGainSetting = 1207;
inline constexpr std::uint16_t kPing1dTransmitDuration = 1208;
inline constexpr std::uint16_t kPing1dGeneralInfo = 1210;
inline constexpr std::uint16_t kPing1dDistanceSimple = 1211;
inline constexpr std::uint16_t kPing1dDistance = 1212;
inline constexpr std::uint16_t kPing1dProcessorTemperature = 1213;
inline constexpr std::uint16_t kPing1dPcbTemperature = 1214;
inline constexpr std::uint16_t kPing1dPingEnable = 1215;
inline constexpr std::uint16_t kPing1dProfile = 1300;
inline constexpr std::uint16_t kPing1dContinuousStart = 1400;
inline constexpr std::uint16_t kPing1dContinuousStop = 1401;
inline constexpr std::uint16_t kPing360DeviceData = 2300;
inline constexpr std::uint16_t kPing360AutoDeviceData = 2301;
inline constexpr std::uint16_t kPing360Reset = 2600;
inline constexpr std::uint16_t kPing360Transducer = 2601;
inline constexpr std::uint16_t kPing360AutoTransmit = 2602;
inline constexpr std::uint16_t kPing360MotorOff = 2903;
}  // namespace id

// "device_data", or "id 1234" for an id this file does not know.
std::string message_name(std::uint16_t message_id);

struct Ack { std::uint16_t acked_id = 0; };
struct Nack { std::uint16_t nacked_id = 0; std::string_view nack_message; };
struct AsciiText { std::string_view ascii_message; };
struct DeviceInformation {
  std::uint8_t device_type = 0;  // 1 Ping1D, 2 Ping360
  std::uint8_t device_revision = 0;
  std::uint8_t firmware_version_major = 0;
  std::uint8_t firmware_version_minor = 0;
  std::uint8_t firmware_version_patch = 0;
  std::uint8_t reserved = 0;
};
struct ProtocolVersion {
  std::uint8_t version_major = 0, version_minor = 0, version_patch = 0, reserved = 0;
};
struct GeneralRequest { std::uint16_t requested_id = 0; };

// Ping1D (all distances in mm, computed by the device with its own speed of sound).
struct Ping1dSetDeviceId { std::uint8_t device_id = 0; };
struct Ping1dSetRange { std::uint32_t scan_start = 0, scan_length = 0; };
struct Ping1dSetSpeedOfSound { std::uint32_t speed_of_sound = 0; };  // mm/s
struct Ping1dSetModeAuto { std::uint8_t mode_auto = 0; };
struct Ping1dSetPingInterval { std::uint16_t ping_interval = 0; };  // ms
struct Ping1dSetGainSetting { std::uint8_t gain_setting = 0; };
struct Ping1dSetPingEnable { std::uint8_t ping_enabled = 0; };
struct Ping1dFirmwareVersion {
  std::uint8_t device_type = 0, device_model = 0;
  std::uint16_t firmware_version_major = 0, firmware_version_minor = 0;
};
struct Ping1dDeviceId { std::uint8_t device_id = 0; };
struct Ping1dVoltage5 { std::uint16_t voltage_5 = 0; };  // mV
struct Ping1dSpeedOfSound { std::uint32_t speed_of_sound = 0; };  // mm/s
struct Ping1dRange { std::uint32_t scan_start = 0, scan_length = 0; };  // mm
struct Ping1dModeAuto { std::uint8_t mode_auto = 0; };
struct Ping1dPingInterval { std::uint16_t ping_interval = 0; };  // ms
struct Ping1dGainSetting { std::uint32_t gain_setting = 0; };  // a u32 here, a u8 in set_gain_setting
struct Ping1dTransmitDuration { std::uint16_t transmit_duration = 0; };  // us
struct Ping1dGeneralInfo {
  std::uint16_t firmware_version_major = 0, firmware_version_minor = 0;
  std::uint16_t voltage_5 = 0;      // mV
  std::uint16_t ping_interval = 0;  // ms
  std::uint8_t gain_setting = 0, mode_auto = 0;
};
struct Ping1dProcessorTemperature { std::uint16_t processor_temperature = 0; };  // cdegC
struct Ping1dPcbTemperature { std::uint16_t pcb_temperature = 0; };  // cdegC
struct Ping1dPingEnable { std::uint8_t ping_enabled = 0; };
struct Ping1dDistanceSimple { std::uint32_t distance = 0; std::uint8_t confidence = 0; };
struct Ping1dDistance {
  std::uint32_t distance = 0;         // mm
  std::uint16_t confidence = 0;       // %
  std::uint16_t transmit_duration = 0;  // us
  std::uint32_t ping_number = 0;
  std::uint32_t scan_start = 0;       // mm
  std::uint32_t scan_length = 0;      // mm
  std::uint32_t gain_setting = 0;
};
struct Ping1dProfile {
  Ping1dDistance distance;  // the same 24 leading bytes as 1212
  std::span<const std::uint8_t> profile_data;
};
struct Ping1dContinuousStart { std::uint16_t id = 0; };
struct Ping1dContinuousStop { std::uint16_t id = 0; };

// Ping360 (angle in gradians 0..399, sample_period in 25 ns ticks, durations in us, kHz).
struct Ping360DeviceData {
  std::uint8_t mode = 1;
  std::uint8_t gain_setting = 0;
  std::uint16_t angle = 0;
  std::uint16_t transmit_duration = 0;
  std::uint16_t sample_period = 0;
  std::uint16_t transmit_frequency = 0;
  std::uint16_t number_of_samples = 0;
  std::span<const std::uint8_t> data;  // data_length on the wire = data.size()
};
struct Ping360AutoDeviceData {
  std::uint8_t mode = 1;
  std::uint8_t gain_setting = 0;
  std::uint16_t angle = 0;
  std::uint16_t transmit_duration = 0;
  std::uint16_t sample_period = 0;
  std::uint16_t transmit_frequency = 0;
  std::uint16_t start_angle = 0;
  std::uint16_t stop_angle = 0;
  std::uint8_t num_steps = 1;
  std::uint8_t delay = 0;
  std::uint16_t number_of_samples = 0;
  std::span<const std::uint8_t> data;
};
struct Ping360Reset { std::uint8_t bootloader = 0; std::uint8_t reserved = 0; };
struct Ping360Transducer {
  std::uint8_t mode = 1;
  std::uint8_t gain_setting = 0;
  std::uint16_t angle = 0;
  std::uint16_t transmit_duration = 0;
  std::uint16_t sample_period = 0;
  std::uint16_t transmit_frequency = 0;
  std::uint16_t number_of_samples = 0;
  std::uint8_t transmit = 1;
  std::uint8_t reserved = 0;
};
struct Ping360AutoTransmit {
  std::uint8_t mode = 1;
  std::uint8_t gain_setting = 0;
  std::uint16_t transmit_duration = 0;
  std::uint16_t sample_period = 0;
  std::uint16_t transmit_frequency = 0;
  std::uint16_t number_of_samples = 0;
  std::uint16_t start_angle = 0;
  std::uint16_t stop_angle = 399;
  std::uint8_t num_steps = 1;
  std::uint8_t delay = 0;
};
struct Ping360MotorOff {};
// A frame whose id this file does not decode; its payload borrows the frame.
struct Unknown { std::uint16_t message_id = 0; std::span<const std::uint8_t> payload; };

using Message =
    std::variant<Ack, Nack, AsciiText, DeviceInformation, ProtocolVersion, GeneralRequest,
                 Ping1dSetDeviceId, Ping1dSetRange, Ping1dSetSpeedOfSound, Ping1dSetModeAuto,
                 Ping1dSetPingInterval, Ping1dSetGainSetting, Ping1dSetPingEnable, Ping1dFirmwareVersion,
                 Ping1dDeviceId, Ping1dVoltage5, Ping1dSpeedOfSound, Ping1dRange, Ping1dModeAuto,
                 Ping1dPingInterval, Ping1dGainSetting, Ping1dTransmitDuration, Ping1dGeneralInfo,
                 Ping1dDistanceSimple, Ping1dDistance, Ping1dProcessorTemperature, Ping1dPcbTemperature,
                 Ping1dPingEnable, Ping1dProfile, Ping1dContinuousStart,
                 Ping1dContinuousStop, Ping360DeviceData, Ping360AutoDeviceData, Ping360Reset,
                 Ping360Transducer, Ping360AutoTransmit, Ping360MotorOff, Unknown>;

// The message id of a message value.
std::uint16_t message_id(const Message& message);

// Decodes a frame's payload. Fails (naming the field, offset relative to the frame start) when the
// payload is shorter than the message's static part or its array count disagrees with the length.
Result<Message> decode(const FrameView& frame);

// Appends the complete frame for message to out.
void append_encoded(std::vector<std::uint8_t>& out, const Message& message, std::uint8_t src_device_id = 0,
                    std::uint8_t dst_device_id = 0);
std::vector<std::uint8_t> encode(const Message& message, std::uint8_t src_device_id = 0,
                                 std::uint8_t dst_device_id = 0);

}  // namespace pipescan::io::ping
