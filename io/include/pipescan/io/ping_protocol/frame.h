#pragma once
// The Ping protocol frame shared by every Blue Robotics Ping device:
//   'B' 'R' | u16 payload_length | u16 message_id | u8 src | u8 dst | payload | u16 checksum
// little-endian; the checksum is the 16-bit sum of every byte before it. A frame is
// payload_length + 10 bytes. Pure functions, thread-safe.
#include <cstdint>
#include <span>
#include <vector>

namespace pipescan::io::ping {

inline constexpr std::uint8_t kStart1 = 0x42;  // 'B'
inline constexpr std::uint8_t kStart2 = 0x52;  // 'R'
inline constexpr std::size_t kHeaderSize = 8;
inline constexpr std::size_t kChecksumSize = 2;
inline constexpr std::size_t kFrameOverhead = kHeaderSize + kChecksumSize;
// Ping Viewer's parser buffer is 10240 bytes, so no device sends a larger payload; the largest
// real one is a 1200-sample Ping360 device_data (1214 bytes).
inline constexpr std::size_t kMaxPayloadSize = 10230;

// A frame found in a byte stream; payload borrows the parser's buffer.
struct FrameView {
  std::uint16_t message_id = 0;
  std::uint8_t src_device_id = 0;
  std::uint8_t dst_device_id = 0;
  std::span<const std::uint8_t> payload;
  std::uint64_t offset = 0;  // stream offset of the 'B'
  std::size_t size() const { return payload.size() + kFrameOverhead; }
};

// 16-bit sum of the bytes.
std::uint16_t checksum(std::span<const std::uint8_t> bytes);

// Appends one complete frame to out.
void append_frame(std::vector<std::uint8_t>& out, std::uint16_t message_id,
                  std::span<const std::uint8_t> payload, std::uint8_t src_device_id = 0,
                  std::uint8_t dst_device_id = 0);

}  // namespace pipescan::io::ping
