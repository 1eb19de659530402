// MAVLink framing: v2 trimming, v1 base-only payloads, signatures, caller mistakes.
#include "pipescan/io/mavlink/frame.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "pipescan/io/mavlink/crc.h"

namespace pipescan::io::mavlink {
namespace {

TEST(MavlinkFrame, TrimmingDropsTrailingZerosButKeepsOneByte) {
  const std::vector<std::uint8_t> a = {1, 0, 2, 0, 0};
  EXPECT_EQ(trimmed_length(a), 3U);  // the inner zero stays
  const std::vector<std::uint8_t> zeros(9, 0);
  EXPECT_EQ(trimmed_length(zeros), 1U);
  const std::vector<std::uint8_t> full = {0, 0, 7};
  EXPECT_EQ(trimmed_length(full), 3U);
}

TEST(MavlinkFrame, AllZeroPayloadGoesOutAsOneByte) {
  std::vector<std::uint8_t> out;
  FrameHeader h;
  const std::vector<std::uint8_t> payload(9, 0);
  append_frame(out, h, 0, 50, payload, 9);
  ASSERT_EQ(out.size(), kHeaderSizeV2 + 1 + kChecksumSize);
  EXPECT_EQ(out[1], 1);
  EXPECT_EQ(out[10], 0);
}

TEST(MavlinkFrame, V1SendsExactlyTheBasePartUntrimmed) {
  std::vector<std::uint8_t> out;
  FrameHeader h;
  h.version = Version::V1;
  const std::vector<std::uint8_t> payload = {0, 0, 0, 0, 5, 6, 7};  // 4 base zero bytes then extensions
  append_frame(out, h, 3, 0, payload, 4);
  ASSERT_EQ(out.size(), kHeaderSizeV1 + 4 + kChecksumSize);
  EXPECT_EQ(out[0], kMagicV1);
  EXPECT_EQ(out[1], 4);
  EXPECT_EQ(out[5], 3);
}

TEST(MavlinkFrame, CrcCoversHeaderAfterMagicPayloadAndCrcExtra) {
  std::vector<std::uint8_t> out;
  FrameHeader h;
  const std::vector<std::uint8_t> payload = {1, 2, 3};
  append_frame(out, h, 0x123456, 77, payload, 3);
  ASSERT_EQ(out.size(), 15U);
  EXPECT_EQ(out[7], 0x56);  // msgid low byte first
  EXPECT_EQ(out[8], 0x34);
  EXPECT_EQ(out[9], 0x12);
  std::uint16_t crc = crc_accumulate(std::span<const std::uint8_t>(out.data() + 1, 12), kCrcInit);
  crc = crc_accumulate(std::uint8_t{77}, crc);
  EXPECT_EQ(out[13], crc & 0xFF);
  EXPECT_EQ(out[14], crc >> 8);
}

TEST(MavlinkFrame, SignatureIsAppendedWithTheSignedFlagAndOutsideTheCrc) {
  std::vector<std::uint8_t> plain, signed_frame;
  FrameHeader h;
  const std::vector<std::uint8_t> payload = {9, 8, 7};
  append_frame(plain, h, 30, 39, payload, 3);
  std::array<std::uint8_t, kSignatureSize> sig{};
  for (std::size_t i = 0; i < sig.size(); ++i) sig[i] = static_cast<std::uint8_t>(0xA0 + i);
  h.signature = sig;
  append_frame(signed_frame, h, 30, 39, payload, 3);
  ASSERT_EQ(signed_frame.size(), plain.size() + kSignatureSize);
  EXPECT_EQ(signed_frame[2], kIncompatSigned);
  // The CRC differs only because the incompat byte it covers differs.
  std::uint16_t crc = crc_accumulate(std::span<const std::uint8_t>(signed_frame.data() + 1, 12), kCrcInit);
  crc = crc_accumulate(std::uint8_t{39}, crc);
  EXPECT_EQ(signed_frame[13], crc & 0xFF);
  EXPECT_EQ(signed_frame[14], crc >> 8);
  EXPECT_EQ(signed_frame[15], 0xA0);
  EXPECT_EQ(signed_frame.back(), 0xAC);
}

TEST(MavlinkFrame, CallerMistakesThrow) {
  std::vector<std::uint8_t> out;
  FrameHeader v1;
  v1.version = Version::V1;
  const std::vector<std::uint8_t> payload = {1};
  EXPECT_THROW(append_frame(out, v1, 300, 0, payload, 1), std::invalid_argument);
  const std::vector<std::uint8_t> huge(256, 1);
  EXPECT_THROW(append_frame(out, FrameHeader{}, 1, 0, huge, 256), std::invalid_argument);
  EXPECT_THROW(append_frame(out, FrameHeader{}, 1 << 24, 0, payload, 1), std::invalid_argument);
  EXPECT_THROW(append_frame(out, FrameHeader{}, 1, 0, payload, 2), std::invalid_argument);
  EXPECT_TRUE(out.empty());
}

TEST(MavlinkFrame, LargestFrameIs280Bytes) {
  std::vector<std::uint8_t> out;
  FrameHeader h;
  h.signature = std::array<std::uint8_t, kSignatureSize>{};
  const std::vector<std::uint8_t> payload(255, 1);
  append_frame(out, h, 1, 0, payload, 255);
  EXPECT_EQ(out.size(), kMaxFrameSize);
  EXPECT_EQ(kMaxFrameSize, 280U);
}

}  // namespace
}  // namespace pipescan::io::mavlink
