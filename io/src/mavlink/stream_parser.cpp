#include "pipescan/io/mavlink/stream_parser.h"

#include <algorithm>
#include <cstring>

#include "frame_check.h"

namespace pipescan::io::mavlink {

const char* to_string(StreamProblem::Kind kind) {
  switch (kind) {
    case StreamProblem::Kind::Crc:
      return "crc";
    case StreamProblem::Kind::Length:
      return "length";
    case StreamProblem::Kind::IncompatFlags:
      return "incompat_flags";
    case StreamProblem::Kind::UnknownId:
      return "unknown_id";
    case StreamProblem::Kind::Garbage:
      return "garbage";
    case StreamProblem::Kind::TruncatedTail:
      return "truncated_tail";
  }
  return "?";
}

namespace {
// Room for one whole frame plus a typical chunk, so feed() does not reallocate once warm.
constexpr std::size_t kInitialBuffer = kMaxFrameSize + (1 << 16);
}  // namespace

StreamParser::StreamParser(const StreamParserOptions& options) : options_(options) {
  detail::sort_by_msgid(options_.additional_crc_extras);
  buffer_.reserve(kInitialBuffer);
}

void StreamParser::reset() {
  stats_ = {};
  buffer_.clear();
  pos_ = 0;
  base_offset_ = 0;
  garbage_start_.reset();
  run_problem_.reset();
  last_seq_.clear();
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
  const detail::CrcLookup lookup(options_.additional_crc_extras);

  auto end_garbage = [&](std::uint64_t end, const char* until) {
    StreamProblem problem = run_problem_.value_or(StreamProblem{StreamProblem::Kind::Garbage, 0, 0, ""});
    problem.offset = *garbage_start_;
    problem.length = end - *garbage_start_;
    problem.what +=
        (problem.what.empty() ? "" : "; ") + std::to_string(problem.length) + " bytes skipped " + until;
    stats_.bytes_skipped += problem.length;
    garbage_start_.reset();
    run_problem_.reset();
    return StreamEvent{std::nullopt, problem};
  };
  auto skip_one = [&] {
    if (!garbage_start_) garbage_start_ = base_offset_ + pos_;
    ++pos_;
  };

  for (;;) {
    const std::size_t avail = buffer_.size() - pos_;
    if (avail == 0) {
      if (finished_ && garbage_start_) return end_garbage(base_offset_ + pos_, "to the end of the stream");
      return std::nullopt;
    }
    const std::uint8_t* start = buffer_.data() + pos_;
    if (!is_magic(*start)) {
      const std::uint8_t* end = start + avail;
      const std::uint8_t* magic = std::find_if(start, end, [](std::uint8_t b) { return is_magic(b); });
      if (!garbage_start_) garbage_start_ = base_offset_ + pos_;
      pos_ += static_cast<std::size_t>(magic - start);
      continue;
    }
    const detail::FrameCheck check =
        detail::check_frame({start, avail}, finished_, lookup, 0, options_.accept_unknown_ids);
    if (check.outcome == detail::FrameCheck::Outcome::NeedMore) return std::nullopt;
    if (check.outcome == detail::FrameCheck::Outcome::Failed) {
      switch (check.kind) {
        case StreamProblem::Kind::Crc:
          stats_.crc_failures++;
          break;
        case StreamProblem::Kind::Length:
          stats_.length_failures++;
          break;
        case StreamProblem::Kind::IncompatFlags:
          stats_.incompat_failures++;
          break;
        case StreamProblem::Kind::UnknownId:
          stats_.unknown_id_rejects++;
          break;
        case StreamProblem::Kind::TruncatedTail:
          stats_.truncated_tail++;
          break;
        case StreamProblem::Kind::Garbage:
          break;
      }
      if (!run_problem_)
        run_problem_ = StreamProblem{check.kind, base_offset_ + pos_, check.claimed_size, check.what};
      skip_one();  // rescan from the byte after the failed magic
      continue;
    }
    if (garbage_start_) return end_garbage(base_offset_ + pos_, "before the next frame");  // frame: next call
    FrameView frame = check.frame;
    frame.offset = base_offset_ + pos_;
    pos_ += frame.size();
    stats_.frames++;
    stats_.frame_bytes += frame.size();
    (frame.version == Version::V1 ? stats_.frames_v1 : stats_.frames_v2)++;
    if (frame.is_signed()) stats_.signed_frames++;
    if (frame.crc_checked) {
      stats_.seq_lost += detail::count_seq_loss(last_seq_, frame);
    } else {
      stats_.unknown_id_frames++;
    }
    return StreamEvent{frame, std::nullopt};
  }
}

}  // namespace pipescan::io::mavlink
