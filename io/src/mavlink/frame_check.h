#pragma once
// Private: decides whether the bytes at a magic byte form a frame. Shared by the stream parser and
// the tlog reader so both apply exactly the same acceptance rules.
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pipescan/io/mavlink/frame.h"
#include "pipescan/io/mavlink/stream_parser.h"

namespace pipescan::io::mavlink::detail {

// Sorts entries by msgid, as CrcLookup needs them.
void sort_by_msgid(std::vector<CrcExtraEntry>& entries);

// CRC_EXTRA lookup: messages.h's table, then the caller's additional entries. A view: cheap to
// make, allocation-free; additional must be sorted by msgid and outlive the lookup.
class CrcLookup {
 public:
  explicit CrcLookup(std::span<const CrcExtraEntry> additional_sorted) : additional_(additional_sorted) {}
  std::optional<CrcExtraEntry> find(std::uint32_t msgid) const;

 private:
  std::span<const CrcExtraEntry> additional_;
};

struct FrameCheck {
  enum class Outcome { Frame, NeedMore, Failed };
  Outcome outcome = Outcome::NeedMore;
  FrameView frame;                                          // Frame: every field but offset
  StreamProblem::Kind kind = StreamProblem::Kind::Garbage;  // Failed
  std::string what;                                         // Failed
  std::size_t claimed_size = 0;                             // frame size the header claims, once known
};

// bytes run from a magic byte to the end of the data available; at_end: nothing will follow them.
// An unknown id is accepted only if accept_unknown, the byte at (frame end + follow_gap) is a
// magic byte or the data ends before it with at_end (stream: gap 0; tlog: gap 8, the timestamp),
// and no CRC-checked frame starts inside the bytes it would consume.
FrameCheck check_frame(std::span<const std::uint8_t> bytes, bool at_end, const CrcLookup& lookup,
                       std::size_t follow_gap, bool accept_unknown);

// Frames missing by seq since the previous frame of the same (sysid, compid), updating last_seq
// (key sysid << 8 | compid); 0 for a source's first frame and for a repeated seq.
std::uint64_t count_seq_loss(std::map<std::uint16_t, std::uint8_t>& last_seq, const FrameView& frame);

}  // namespace pipescan::io::mavlink::detail
