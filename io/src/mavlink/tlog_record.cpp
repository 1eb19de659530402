#include "pipescan/io/mavlink/tlog_record.h"

#include <cmath>
#include <stdexcept>

namespace pipescan::io::mavlink {

void append_tlog_record(std::vector<std::uint8_t>& out, std::uint64_t timestamp_us,
                        std::span<const std::uint8_t> frame) {
  if (frame.empty() || !is_magic(frame[0])) {
    throw std::invalid_argument("mavlink::append_tlog_record: bytes do not start with a MAVLink magic byte");
  }
  for (int i = 7; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(timestamp_us >> (8 * i)));
  out.insert(out.end(), frame.begin(), frame.end());
}

std::uint64_t tlog_timestamp_us(double t_s) {
  if (!std::isfinite(t_s) || t_s < 0.0)
    throw std::invalid_argument("mavlink::tlog_timestamp_us: t_s must be >= 0");
  return static_cast<std::uint64_t>(std::llround(t_s * 1e6));
}

std::uint64_t read_tlog_timestamp(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < kTlogTimestampSize; ++i) v = (v << 8) | p[i];
  return v;
}

}  // namespace pipescan::io::mavlink
