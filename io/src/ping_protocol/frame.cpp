#include "pipescan/io/ping_protocol/frame.h"

#include <numeric>

namespace pipescan::io::ping {

std::uint16_t checksum(std::span<const std::uint8_t> bytes) {
  // A 32-bit accumulator cannot overflow for any frame (<= 10240 * 255), and the loop vectorises.
  std::uint32_t sum = 0;
  for (std::uint8_t b : bytes) sum += b;
  return static_cast<std::uint16_t>(sum & 0xFFFFu);
}

void append_frame(std::vector<std::uint8_t>& out, std::uint16_t message_id,
                  std::span<const std::uint8_t> payload, std::uint8_t src_device_id,
                  std::uint8_t dst_device_id) {
  const std::size_t start = out.size();
  const auto length = static_cast<std::uint16_t>(payload.size());
  out.push_back(kStart1);
  out.push_back(kStart2);
  out.push_back(static_cast<std::uint8_t>(length & 0xFF));
  out.push_back(static_cast<std::uint8_t>(length >> 8));
  out.push_back(static_cast<std::uint8_t>(message_id & 0xFF));
  out.push_back(static_cast<std::uint8_t>(message_id >> 8));
  out.push_back(src_device_id);
  out.push_back(dst_device_id);
  out.insert(out.end(), payload.begin(), payload.end());
  const std::uint16_t sum = checksum(std::span<const std::uint8_t>(out).subspan(start));
  out.push_back(static_cast<std::uint8_t>(sum & 0xFF));
  out.push_back(static_cast<std::uint8_t>(sum >> 8));
}

}  // namespace pipescan::io::ping
