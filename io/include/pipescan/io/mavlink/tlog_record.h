#pragma once
// One .tlog record: an 8-byte big-endian timestamp (us since the Unix epoch, as MAVProxy and
// QGroundControl stamp it when the frame arrives), then one whole MAVLink frame. No file header,
// no record length: the frame's own header gives its size. Pure functions, thread-safe.
#include <cstdint>
#include <span>
#include <vector>

#include "pipescan/io/mavlink/frame.h"

namespace pipescan::io::mavlink {

inline constexpr std::size_t kTlogTimestampSize = 8;
inline constexpr std::size_t kTlogRecordMax = kTlogTimestampSize + kMaxFrameSize;  // 288

// Appends one record. Throws std::invalid_argument unless frame starts with a magic byte.
void append_tlog_record(std::vector<std::uint8_t>& out, std::uint64_t timestamp_us,
                        std::span<const std::uint8_t> frame);

// The big-endian timestamp at p (8 bytes).
std::uint64_t read_tlog_timestamp(const std::uint8_t* p);

// us since the Unix epoch for t_s seconds since it, rounded to the nearest us. Throws
// std::invalid_argument for a negative or non-finite t_s.
std::uint64_t tlog_timestamp_us(double t_s);

}  // namespace pipescan::io::mavlink
