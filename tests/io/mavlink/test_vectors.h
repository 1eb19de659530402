#pragma once
// The MAVLink test vectors of live-control.md §1.9 (produced by c_library_v2@7e16bc08 and an
// independent encoder), with the message and header each encodes. Shared by the mavlink tests.
#include <cctype>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/io/mavlink/frame.h"
#include "pipescan/io/mavlink/messages.h"

namespace pipescan::io::mavlink::testing {

// "FD 09 00" -> bytes; "24x00" expands to 24 zero bytes.
inline std::vector<std::uint8_t> hex(std::string_view text) {
  std::vector<std::uint8_t> out;
  std::size_t i = 0;
  auto nibble = [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : std::toupper(c) - 'A' + 10;
  };
  while (i < text.size()) {
    if (text[i] == ' ') {
      ++i;
      continue;
    }
    const std::size_t x = text.find('x', i);
    const std::size_t sp = text.find(' ', i);
    if (x != std::string_view::npos && (sp == std::string_view::npos || x < sp)) {
      const int count = std::stoi(std::string(text.substr(i, x - i)));
      const auto byte = static_cast<std::uint8_t>(nibble(text[x + 1]) * 16 + nibble(text[x + 2]));
      out.insert(out.end(), static_cast<std::size_t>(count), byte);
      i = x + 3;
      continue;
    }
    out.push_back(static_cast<std::uint8_t>(nibble(text[i]) * 16 + nibble(text[i + 1])));
    i += 2;
  }
  return out;
}

struct Vector {
  const char* name;
  FrameHeader header;
  Message message;
  std::vector<std::uint8_t> bytes;
};

inline FrameHeader gcs(std::uint8_t seq, Version version = Version::V2) {
  FrameHeader h;
  h.version = version;
  h.seq = seq;
  h.sysid = 255;
  h.compid = 190;
  return h;
}
inline FrameHeader vehicle(std::uint8_t seq) {
  FrameHeader h;
  h.seq = seq;
  h.sysid = 1;
  h.compid = 1;
  return h;
}

inline std::vector<Vector> section_1_9_vectors() {
  Heartbeat gcs_heartbeat;
  gcs_heartbeat.type = mav_type::kGcs;
  gcs_heartbeat.autopilot = mav_autopilot::kInvalid;
  gcs_heartbeat.system_status = mav_state::kActive;
  Heartbeat sub_heartbeat;
  sub_heartbeat.custom_mode = sub_mode::kAltHold;
  sub_heartbeat.type = mav_type::kSubmarine;
  sub_heartbeat.autopilot = mav_autopilot::kArdupilotmega;
  sub_heartbeat.base_mode = 0xD1;
  sub_heartbeat.system_status = mav_state::kActive;
  ManualControl neutral;
  neutral.z = 500;
  neutral.target = 1;
  ManualControl moving;
  moving.x = 300;
  moving.y = -200;
  moving.z = 600;
  moving.r = 100;
  moving.target = 1;
  CommandLong arm;
  arm.param1 = 1.0F;
  arm.command = mav_cmd::kComponentArmDisarm;
  arm.target_system = 1;
  arm.target_component = 1;
  CommandLong set_mode_cmd;
  set_mode_cmd.param1 = 1.0F;
  set_mode_cmd.param2 = 2.0F;
  set_mode_cmd.command = mav_cmd::kDoSetMode;
  set_mode_cmd.target_system = 1;
  set_mode_cmd.target_component = 1;
  SetMode set_mode;
  set_mode.custom_mode = sub_mode::kManual;
  set_mode.target_system = 1;
  set_mode.base_mode = mav_mode_flag::kCustomModeEnabled;
  CommandAck ack;
  ack.command = mav_cmd::kComponentArmDisarm;
  ack.result = mav_result::kAccepted;
  ack.target_system = 255;
  ack.target_component = 190;
  Attitude attitude;
  attitude.time_boot_ms = 123456;
  attitude.roll = 0.01F;
  attitude.pitch = -0.02F;
  attitude.yaw = 1.5708F;
  ScaledPressure2 pressure;
  pressure.time_boot_ms = 123456;
  pressure.press_abs = 1113.25F;
  pressure.temperature = 1850;
  VfrHud hud;
  hud.heading = 90;
  hud.alt = -1.234F;
  Statustext hello;
  hello.severity = mav_severity::kInfo;
  hello.set_text("Hello");

  return {
      {"heartbeat_gcs", gcs(0), gcs_heartbeat,
       hex("FD 09 00 00 00 FF BE 00 00 00 00 00 00 00 06 08 00 04 03 3D 48")},
      {"heartbeat_ardusub", vehicle(1), sub_heartbeat,
       hex("FD 09 00 00 01 01 01 00 00 00 02 00 00 00 0C 03 D1 04 03 75 DC")},
      {"manual_control_neutral", gcs(2), neutral,
       hex("FD 0B 00 00 02 FF BE 45 00 00 00 00 00 00 F4 01 00 00 00 00 01 7A 4A")},
      {"manual_control_moving", gcs(3), moving,
       hex("FD 0B 00 00 03 FF BE 45 00 00 2C 01 38 FF 58 02 64 00 00 00 01 DA 11")},
      {"command_long_arm", gcs(4), arm,
       hex("FD 20 00 00 04 FF BE 4C 00 00 00 00 80 3F 24x00 90 01 01 01 37 6D")},
      {"command_long_do_set_mode", gcs(5), set_mode_cmd,
       hex("FD 20 00 00 05 FF BE 4C 00 00 00 00 80 3F 00 00 00 40 20x00 B0 00 01 01 E1 9C")},
      {"set_mode_manual", gcs(6), set_mode, hex("FD 06 00 00 06 FF BE 0B 00 00 13 00 00 00 01 01 F9 FA")},
      {"command_ack_arm", vehicle(7), ack,
       hex("FD 0A 00 00 07 01 01 4D 00 00 90 01 00 00 00 00 00 00 FF BE 47 23")},
      {"attitude", vehicle(8), attitude,
       hex("FD 10 00 00 08 01 01 1E 00 00 40 E2 01 00 0A D7 23 3C 0A D7 A3 BC F9 0F C9 3F 3B 7F")},
      {"scaled_pressure2", vehicle(9), pressure,
       hex("FD 0E 00 00 09 01 01 89 00 00 40 E2 01 00 00 28 8B 44 00 00 00 00 3A 07 FE 9F")},
      {"vfr_hud", vehicle(10), hud,
       hex("FD 11 00 00 0A 01 01 4A 00 00 00 00 00 00 00 00 00 00 B6 F3 9D BF 00 00 00 00 5A F2 75")},
      {"statustext_hello", vehicle(11), hello, hex("FD 06 00 00 0B 01 01 FD 00 00 06 48 65 6C 6C 6F B8 33")},
      {"heartbeat_v1", gcs(12, Version::V1), gcs_heartbeat,
       hex("FE 09 0C FF BE 00 00 00 00 00 06 08 00 04 03 93 3D")},
      {"manual_control_v1", gcs(13, Version::V1), neutral,
       hex("FE 0B 0D FF BE 45 00 00 00 00 F4 01 00 00 00 00 01 DF E9")},
  };
}

// All §1.9 vectors back to back, as a vehicle link would carry them.
inline std::vector<std::uint8_t> vector_stream() {
  std::vector<std::uint8_t> out;
  for (const auto& v : section_1_9_vectors()) out.insert(out.end(), v.bytes.begin(), v.bytes.end());
  return out;
}

}  // namespace pipescan::io::mavlink::testing
