#include "pipescan/io/ping_protocol/stream_parser.h"

#include <cstring>

namespace pipescan::io::ping {
namespace {

std::uint16_t read_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

}  // namespace

StreamParser::StreamParser(const StreamParserOptions& options) : options_(options) {
  buffer_.reserve(options_.max_payload_size + kFrameOverhead + (1 << 16));
}

void StreamParser::reset() {
  stats_ = {};
  buffer_.clear();
  pos_ = 0;
  base_offset_ = 0;
  garbage_start_.reset();
  run_problem_.reset();
  finished_ = false;
}

void StreamParser::compact() {
  if (pos_ == 0) return;
  const std::size_t remaining = buffer_.size() - pos_;
  if (remaining > 0) std::memmove(buffer_.data(), buffer_.data() + pos_, remaining);
  buffer_.resize(remaining);
  base_offset_ += pos_;
  pos_ = 0;
}

void StreamParser::feed(std::span<const std::uint8_t> bytes) {
  compact();
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  stats_.bytes_in += bytes.size();
}

void StreamParser::finish() { finished_ = true; }

std::optional<StreamEvent> StreamParser::next() {
  // Ends a run of skipped bytes at stream offset `end` and reports it as one problem, named after
  // the first failed frame candidate in it (a damaged frame), or as plain garbage.
  auto end_garbage = [&](std::uint64_t end, const char* until) {
    StreamProblem problem = run_problem_.value_or(StreamProblem{StreamProblem::Kind::Garbage, 0, 0, ""});
    problem.offset = *garbage_start_;
    problem.length = end - *garbage_start_;
    problem.what += (problem.what.empty() ? "" : "; ") + std::to_string(problem.length) + " bytes skipped " + until;
    stats_.bytes_skipped += problem.length;
    garbage_start_.reset();
    run_problem_.reset();
    return StreamEvent{std::nullopt, problem};
  };
  // Marks the byte at pos_ as skipped and moves on by one.
  auto skip_one = [&] {
    if (!garbage_start_) garbage_start_ = base_offset_ + pos_;
    ++pos_;
  };
  auto candidate_failed = [&](StreamProblem::Kind kind, std::uint64_t claimed, std::string what) {
    if (!run_problem_) run_problem_ = StreamProblem{kind, base_offset_ + pos_, claimed, std::move(what)};
    skip_one();
  };

  for (;;) {
    const std::size_t avail = buffer_.size() - pos_;
    if (avail == 0) {
      if (finished_ && garbage_start_) return end_garbage(base_offset_ + pos_, "to the end of the stream");
      return std::nullopt;
    }
    const std::uint8_t* start = buffer_.data() + pos_;
    if (*start != kStart1) {
      const void* b = std::memchr(start, kStart1, avail);
      const std::size_t skip = b ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(b) - start) : avail;
      if (!garbage_start_) garbage_start_ = base_offset_ + pos_;
      pos_ += skip;
      continue;
    }
    if (avail < 2) {
      if (!finished_) return std::nullopt;
      skip_one();
      continue;
    }
    if (start[1] != kStart2) {
      skip_one();
      continue;
    }
    if (avail < kHeaderSize) {
      if (!finished_) return std::nullopt;
      stats_.truncated_tail++;
      candidate_failed(StreamProblem::Kind::TruncatedTail, kHeaderSize,
                               "stream ends " + std::to_string(avail) + " bytes into a frame header");
      continue;
    }
    const std::size_t payload_length = read_u16(start + 2);
    if (payload_length > options_.max_payload_size) {
      stats_.length_failures++;
      candidate_failed(StreamProblem::Kind::Length, payload_length + kFrameOverhead,
                               "payload_length " + std::to_string(payload_length) + " exceeds " +
                                   std::to_string(options_.max_payload_size));
      continue;
    }
    const std::size_t frame_size = payload_length + kFrameOverhead;
    if (avail < frame_size) {
      if (!finished_) return std::nullopt;
      stats_.truncated_tail++;
      candidate_failed(StreamProblem::Kind::TruncatedTail, frame_size,
                               "stream ends " + std::to_string(avail) + " bytes into a " +
                                   std::to_string(frame_size) + "-byte frame");
      continue;
    }
    const std::uint16_t expected = read_u16(start + kHeaderSize + payload_length);
    const std::uint16_t actual = checksum({start, kHeaderSize + payload_length});
    if (expected != actual) {
      stats_.checksum_failures++;
      candidate_failed(StreamProblem::Kind::Checksum, frame_size,
                               "checksum " + std::to_string(expected) + " in the frame, " +
                                   std::to_string(actual) + " computed (frame of " +
                                   std::to_string(frame_size) + " bytes, id " +
                                   std::to_string(read_u16(start + 4)) + ")");
      continue;
    }
    if (garbage_start_) return end_garbage(base_offset_ + pos_, "before the next intact frame");  // frame: next call
    FrameView frame;
    frame.message_id = read_u16(start + 4);
    frame.src_device_id = start[6];
    frame.dst_device_id = start[7];
    frame.payload = {start + kHeaderSize, payload_length};
    frame.offset = base_offset_ + pos_;
    pos_ += frame_size;
    stats_.frames++;
    return StreamEvent{frame, std::nullopt};
  }
}

}  // namespace pipescan::io::ping
