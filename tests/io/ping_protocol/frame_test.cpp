// The Ping protocol frame: checksum and framing, against the spec's worked example
// (ping-protocol docs/index.md, quoted in shared/research/ping-formats.md §1) and the first real
// device_data of robosub-ros/10meterdata.bin.
#include "pipescan/io/ping_protocol/frame.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <vector>

namespace pipescan::io::ping {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(Checksum, IsTheSixteenBitSumOfTheBytes) {
  EXPECT_EQ(checksum(Bytes{}), 0);
  EXPECT_EQ(checksum(Bytes{0x42, 0x52, 0x02, 0x00, 0x06, 0x00, 0x00, 0x00, 0x05, 0x00}), 0x00a1);
  // 300 * 255 = 76500 = 0x12AD4: only the low 16 bits are kept.
  EXPECT_EQ(checksum(Bytes(300, 0xFF)), 0x2AD4);
  // The largest frame Ping Viewer accepts cannot overflow the accumulator.
  EXPECT_EQ(checksum(Bytes(kMaxPayloadSize + kHeaderSize, 0xFF)),
            static_cast<std::uint16_t>((kMaxPayloadSize + kHeaderSize) * 255u));
}

TEST(AppendFrame, ReproducesTheSpecWorkedExample) {
  // general_request for protocol_version (id 5): 42 52 02 00 06 00 00 00 05 00 a1 00.
  Bytes out;
  append_frame(out, 6, Bytes{0x05, 0x00});
  EXPECT_EQ(out, (Bytes{0x42, 0x52, 0x02, 0x00, 0x06, 0x00, 0x00, 0x00, 0x05, 0x00, 0xa1, 0x00}));
}

TEST(AppendFrame, EmptyPayloadIsTheTenByteMinimum) {
  Bytes out;
  append_frame(out, 2903, {});  // motor_off: 0x42+0x52+0x57+0x0b = 0xf6
  EXPECT_EQ(out, (Bytes{0x42, 0x52, 0x00, 0x00, 0x57, 0x0b, 0x00, 0x00, 0xf6, 0x00}));
  EXPECT_EQ(out.size(), kFrameOverhead);
}

TEST(AppendFrame, WritesLengthIdAndDeviceIdsLittleEndianAndAppends) {
  Bytes out{0xAA};  // existing bytes are kept and not summed into the checksum
  Bytes payload(0x0102, 0x01);
  append_frame(out, 0x0A0B, payload, 2, 7);
  ASSERT_EQ(out.size(), 1 + payload.size() + kFrameOverhead);
  EXPECT_EQ(out[0], 0xAA);
  EXPECT_EQ(out[1], 0x42);
  EXPECT_EQ(out[2], 0x52);
  EXPECT_EQ(out[3], 0x02);  // length 0x0102, low byte first
  EXPECT_EQ(out[4], 0x01);
  EXPECT_EQ(out[5], 0x0B);  // id 0x0A0B
  EXPECT_EQ(out[6], 0x0A);
  EXPECT_EQ(out[7], 2);
  EXPECT_EQ(out[8], 7);
  const unsigned sum = 0x42 + 0x52 + 0x02 + 0x01 + 0x0B + 0x0A + 2 + 7 + 0x0102;
  EXPECT_EQ(out[out.size() - 2], sum & 0xFF);
  EXPECT_EQ(out[out.size() - 1], (sum >> 8) & 0xFF);
}

TEST(AppendFrame, MatchesTheHeaderOfTheFirstRealDeviceData) {
  // robosub-ros/10meterdata.bin: 42 52 be 04 fc 08 02 00 | 01 00 c9 00 0b 00 58 00 ee 02 b0 04 b0 04 ...
  Bytes payload{0x01, 0x00, 0xc9, 0x00, 0x0b, 0x00, 0x58, 0x00, 0xee, 0x02, 0xb0, 0x04, 0xb0, 0x04};
  payload.resize(14 + 1200, 0x10);
  Bytes out;
  append_frame(out, 2300, payload, 2, 0);
  ASSERT_EQ(out.size(), 1224u);
  const Bytes head(out.begin(), out.begin() + 22);
  EXPECT_EQ(head, (Bytes{0x42, 0x52, 0xbe, 0x04, 0xfc, 0x08, 0x02, 0x00, 0x01, 0x00, 0xc9,
                         0x00, 0x0b, 0x00, 0x58, 0x00, 0xee, 0x02, 0xb0, 0x04, 0xb0, 0x04}));
  EXPECT_EQ(checksum(std::span<const std::uint8_t>(out).first(out.size() - 2)),
            out[out.size() - 2] | (out[out.size() - 1] << 8));
}

TEST(FrameView, SizeIsPayloadPlusTenBytes) {
  const Bytes payload(17, 0);
  FrameView f;
  f.payload = payload;
  EXPECT_EQ(f.size(), 27u);
}

}  // namespace
}  // namespace pipescan::io::ping
