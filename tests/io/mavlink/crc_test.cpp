// CRC-16/MCRF4XX and CRC_EXTRA. Reference values: the CRC catalogue's check value for
// CRC-16/MCRF4XX (0x6F91 over "123456789", also in live-control.md §1.3), and the CRC_EXTRA / length
// table of live-control.md §1.7, which matches c_library_v2@7e16bc08's generated defines.
#include "pipescan/io/mavlink/crc.h"

#include <gtest/gtest.h>

#include <string_view>
#include <vector>

#include "pipescan/io/mavlink/messages.h"

namespace pipescan::io::mavlink {
namespace {

std::span<const std::uint8_t> bytes_of(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(MavlinkCrc, CheckValueOf123456789Is0x6F91) { EXPECT_EQ(crc16_mcrf4xx(bytes_of("123456789")), 0x6F91); }

TEST(MavlinkCrc, EmptyInputLeavesTheInitialValue) { EXPECT_EQ(crc16_mcrf4xx({}), 0xFFFF); }

TEST(MavlinkCrc, AccumulatingInPiecesEqualsOnePass) {
  const auto whole = crc16_mcrf4xx(bytes_of("123456789"));
  const auto split = crc_accumulate(bytes_of("6789"), crc_accumulate(bytes_of("12345"), kCrcInit));
  EXPECT_EQ(whole, split);
}

// The span form runs from a table; the byte form is the C library's shifts: every byte value from
// many CRC states gives the same result both ways.
TEST(MavlinkCrc, TheTableFormEqualsTheBytewiseFormForEveryByte) {
  std::uint16_t state = kCrcInit;
  for (int round = 0; round < 64; ++round) {
    for (int b = 0; b < 256; ++b) {
      const auto byte = static_cast<std::uint8_t>(b);
      ASSERT_EQ(crc_accumulate(std::span<const std::uint8_t>(&byte, 1), state), crc_accumulate(byte, state))
          << "byte " << b << " from state " << state;
    }
    state = crc_accumulate(static_cast<std::uint8_t>(round * 37 + 11), state);
  }
}

// The span form folds four bytes at a time, then the rest one by one: every length 0..40 (each tail
// of 0..3 bytes) of varied bytes from several states equals the C library's byte-by-byte shifts.
TEST(MavlinkCrc, TheFourByteFormEqualsTheBytewiseFormAtEveryLength) {
  std::vector<std::uint8_t> bytes(40);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(i * 151 + 7);
  for (const std::uint16_t state : {std::uint16_t{0xFFFF}, std::uint16_t{0x0000}, std::uint16_t{0x1D0F}}) {
    for (std::size_t n = 0; n <= bytes.size(); ++n) {
      std::uint16_t bytewise = state;
      for (std::size_t i = 0; i < n; ++i) bytewise = crc_accumulate(bytes[i], bytewise);
      ASSERT_EQ(crc_accumulate(std::span<const std::uint8_t>(bytes.data(), n), state), bytewise)
          << "length " << n << " from state " << state;
    }
  }
}

TEST(MavlinkCrc, IsUsableAtCompileTime) {
  constexpr std::uint8_t data[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  static_assert(crc16_mcrf4xx(data) == 0x6F91);
}

// Table §1.7: for every message pipescan decodes, CRC_EXTRA recomputed from the fields in our
// visit() (name, C type, wire order, array length) equals the published value, and the lengths
// summed from those fields equal min/max. This checks field names, types and order at once.
TEST(MavlinkCrcExtra, EveryDecodedMessageMatchesTheTableFromItsOwnFields) {
  int decoded = 0;
  for (const MessageInfo& info : known_messages()) {
    if (!info.decoded) continue;
    ++decoded;
    const auto fields = wire_fields(info.msgid);
    ASSERT_FALSE(fields.empty()) << info.name;
    std::vector<CrcField> base;
    std::size_t min_length = 0, max_length = 0;
    for (const auto& f : fields) {
      max_length += f.size;
      if (f.extension) continue;
      min_length += f.size;
      base.push_back({f.type_name, f.name, f.array_length});
    }
    EXPECT_EQ(crc_extra(info.name, base), info.crc_extra) << info.name;
    EXPECT_EQ(min_length, info.min_length) << info.name;
    EXPECT_EQ(max_length, info.max_length) << info.name;
  }
  EXPECT_EQ(decoded, 20);
}

TEST(MavlinkCrcExtra, TableValuesAreThePublishedOnes) {
  // Transcribed from live-control.md §1.7 (and SCALED_PRESSURE3 from its "useful extras" line);
  // PARAM_REQUEST_LIST, PARAM_SET and AUTOPILOT_VERSION from common.xml as pymavlink 2.4.49 has them.
  const std::pair<std::uint32_t, int> expected[] = {{0, 50},   {1, 124},  {11, 89},   {27, 144},  {29, 115},
                                                    {30, 39},  {69, 243}, {70, 124},  {74, 20},   {76, 152},
                                                    {77, 143}, {116, 76}, {137, 195}, {143, 131}, {253, 83},
                                                    {21, 159}, {23, 168}, {148, 178}};
  for (const auto& [id, crc] : expected) {
    const MessageInfo* info = find_message(id);
    ASSERT_NE(info, nullptr) << id;
    EXPECT_EQ(info->crc_extra, crc) << info->name;
  }
}

TEST(MavlinkCrcExtra, WireOrderSortsBaseFieldsBySizeAndKeepsExtensionsInXmlOrder) {
  // HEARTBEAT's XML order is type, autopilot, base_mode, custom_mode, ...; custom_mode (u32) goes first.
  const auto hb = wire_fields(msgid::kHeartbeat);
  ASSERT_EQ(hb.size(), 6U);
  EXPECT_EQ(hb[0].name, "custom_mode");
  EXPECT_EQ(hb[0].offset, 0U);
  EXPECT_EQ(hb[1].name, "type");
  EXPECT_EQ(hb[1].offset, 4U);
  // COMMAND_ACK: extension result_param2 (i32) stays after progress (u8).
  const auto ack = wire_fields(msgid::kCommandAck);
  ASSERT_EQ(ack.size(), 6U);
  EXPECT_EQ(ack[2].name, "progress");
  EXPECT_TRUE(ack[2].extension);
  EXPECT_EQ(ack[3].name, "result_param2");
  EXPECT_EQ(ack[3].offset, 4U);
  // STATUSTEXT: text is char[50] and enters CRC_EXTRA with its length.
  const auto st = wire_fields(msgid::kStatustext);
  EXPECT_EQ(st[1].type_name, "char");
  EXPECT_EQ(st[1].array_length, 50U);
}

// The §1.7 "useful extras" that the framing CRC-checks without decoding: their CRC_EXTRA recomputed
// from the base field lists of mavlink/mavlink common.xml (written out here in wire order), which
// also confirms the base lengths in our table. GLOBAL_POSITION_INT's value (104) is not in §1.7.
TEST(MavlinkCrcExtra, CrcOnlyExtrasMatchTheirXmlFieldLists) {
  struct Extra {
    std::uint32_t id;
    std::vector<CrcField> fields;
  };
  const std::vector<Extra> extras = {
      {msgid::kSystemTime, {{"uint64_t", "time_unix_usec"}, {"uint32_t", "time_boot_ms"}}},
      {msgid::kLocalPositionNed,
       {{"uint32_t", "time_boot_ms"},
        {"float", "x"},
        {"float", "y"},
        {"float", "z"},
        {"float", "vx"},
        {"float", "vy"},
        {"float", "vz"}}},
      {msgid::kGlobalPositionInt,
       {{"uint32_t", "time_boot_ms"},
        {"int32_t", "lat"},
        {"int32_t", "lon"},
        {"int32_t", "alt"},
        {"int32_t", "relative_alt"},
        {"int16_t", "vx"},
        {"int16_t", "vy"},
        {"int16_t", "vz"},
        {"uint16_t", "hdg"}}},
      {msgid::kRequestDataStream,
       {{"uint16_t", "req_message_rate"},
        {"uint8_t", "target_system"},
        {"uint8_t", "target_component"},
        {"uint8_t", "req_stream_id"},
        {"uint8_t", "start_stop"}}},
      {msgid::kSetAttitudeTarget,
       {{"uint32_t", "time_boot_ms"},
        {"float", "q", 4},
        {"float", "body_roll_rate"},
        {"float", "body_pitch_rate"},
        {"float", "body_yaw_rate"},
        {"float", "thrust"},
        {"uint8_t", "target_system"},
        {"uint8_t", "target_component"},
        {"uint8_t", "type_mask"}}},
      {msgid::kSetPositionTargetLocalNed,
       {{"uint32_t", "time_boot_ms"},
        {"float", "x"},
        {"float", "y"},
        {"float", "z"},
        {"float", "vx"},
        {"float", "vy"},
        {"float", "vz"},
        {"float", "afx"},
        {"float", "afy"},
        {"float", "afz"},
        {"float", "yaw"},
        {"float", "yaw_rate"},
        {"uint16_t", "type_mask"},
        {"uint8_t", "target_system"},
        {"uint8_t", "target_component"},
        {"uint8_t", "coordinate_frame"}}},
      {msgid::kTimesync, {{"int64_t", "tc1"}, {"int64_t", "ts1"}}},
      {msgid::kDistanceSensor,
       {{"uint32_t", "time_boot_ms"},
        {"uint16_t", "min_distance"},
        {"uint16_t", "max_distance"},
        {"uint16_t", "current_distance"},
        {"uint8_t", "type"},
        {"uint8_t", "id"},
        {"uint8_t", "orientation"},
        {"uint8_t", "covariance"}}},
      {msgid::kNamedValueFloat, {{"uint32_t", "time_boot_ms"}, {"float", "value"}, {"char", "name", 10}}},
  };
  auto size_of = [](std::string_view type) -> std::size_t {
    if (type == "uint64_t" || type == "int64_t" || type == "double") return 8;
    if (type == "uint32_t" || type == "int32_t" || type == "float") return 4;
    if (type == "uint16_t" || type == "int16_t") return 2;
    return 1;
  };
  for (const auto& e : extras) {
    const MessageInfo* info = find_message(e.id);
    ASSERT_NE(info, nullptr) << e.id;
    EXPECT_FALSE(info->decoded) << info->name;
    EXPECT_EQ(crc_extra(info->name, e.fields), info->crc_extra) << info->name;
    std::size_t length = 0;
    for (const auto& f : e.fields) length += size_of(f.type_name) * std::max<std::size_t>(1, f.array_length);
    EXPECT_EQ(length, info->min_length) << info->name;
  }
}

}  // namespace
}  // namespace pipescan::io::mavlink
