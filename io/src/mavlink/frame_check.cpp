#include "frame_check.h"

#include <algorithm>
#include <cstdio>

#include "pipescan/io/mavlink/messages.h"

namespace pipescan::io::mavlink::detail {
namespace {

std::string hex16(std::uint16_t v) {
  char text[8];
  std::snprintf(text, sizeof text, "0x%04x", v);
  return text;
}

FrameCheck need_more_or_truncated(std::size_t have, std::size_t need, bool at_end, std::size_t claimed) {
  FrameCheck c;
  c.claimed_size = claimed;
  if (!at_end) return c;
  c.outcome = FrameCheck::Outcome::Failed;
  c.kind = StreamProblem::Kind::TruncatedTail;
  c.what = "stream ends " + std::to_string(have) + " bytes into a " +
           (claimed > 0 ? std::to_string(claimed) + "-byte frame"
                        : "frame header (" + std::to_string(need) + " bytes)");
  return c;
}

FrameCheck failed(StreamProblem::Kind kind, std::string what, std::size_t claimed) {
  FrameCheck c;
  c.outcome = FrameCheck::Outcome::Failed;
  c.kind = kind;
  c.what = std::move(what);
  c.claimed_size = claimed;
  return c;
}

}  // namespace

void sort_by_msgid(std::vector<CrcExtraEntry>& entries) {
  std::sort(entries.begin(), entries.end(),
            [](const CrcExtraEntry& a, const CrcExtraEntry& b) { return a.msgid < b.msgid; });
}

std::optional<CrcExtraEntry> CrcLookup::find(std::uint32_t msgid) const {
  if (const MessageInfo* info = find_message(msgid))
    return CrcExtraEntry{msgid, info->crc_extra, info->min_length};
  const auto it = std::lower_bound(additional_.begin(), additional_.end(), msgid,
                                   [](const CrcExtraEntry& e, std::uint32_t id) { return e.msgid < id; });
  if (it != additional_.end() && it->msgid == msgid) return *it;
  return std::nullopt;
}

FrameCheck check_frame(std::span<const std::uint8_t> bytes, bool at_end, const CrcLookup& lookup,
                       std::size_t follow_gap, bool accept_unknown) {
  const std::size_t have = bytes.size();
  const bool v2 = bytes[0] == kMagicV2;
  const std::size_t header_size = v2 ? kHeaderSizeV2 : kHeaderSizeV1;
  FrameView f;
  f.version = v2 ? Version::V2 : Version::V1;
  if (v2) {
    // The incompat byte alone can rule a candidate out: decide as soon as it is here.
    if (have < 3) return need_more_or_truncated(have, header_size, at_end, 0);
    f.incompat_flags = bytes[2];
    if ((f.incompat_flags & ~kSupportedIncompatFlags) != 0) {
      char text[64];
      std::snprintf(text, sizeof text, "incompat_flags 0x%02x has bits other than 0x01 (signed)",
                    f.incompat_flags);
      return failed(StreamProblem::Kind::IncompatFlags, text, 0);
    }
  }
  if (have < header_size) return need_more_or_truncated(have, header_size, at_end, 0);
  const std::size_t len = bytes[1];
  if (v2) {
    f.compat_flags = bytes[3];
    f.seq = bytes[4];
    f.sysid = bytes[5];
    f.compid = bytes[6];
    f.msgid = std::uint32_t{bytes[7]} | (std::uint32_t{bytes[8]} << 8) | (std::uint32_t{bytes[9]} << 16);
  } else {
    f.seq = bytes[2];
    f.sysid = bytes[3];
    f.compid = bytes[4];
    f.msgid = bytes[5];
  }
  const std::size_t total = header_size + len + kChecksumSize + (f.is_signed() ? kSignatureSize : 0);
  const auto known = lookup.find(f.msgid);
  if (!v2 && known && known->min_length != 0 && len != known->min_length) {
    return failed(StreamProblem::Kind::Length,
                  "v1 frame of " + message_name(f.msgid) + " has len " + std::to_string(len) +
                      ", its base length is " + std::to_string(known->min_length),
                  total);
  }
  if (have < total) return need_more_or_truncated(have, header_size, at_end, total);
  f.payload = bytes.subspan(header_size, len);
  f.checksum = static_cast<std::uint16_t>(bytes[header_size + len] | (bytes[header_size + len + 1] << 8));
  if (f.is_signed()) f.signature = bytes.subspan(header_size + len + kChecksumSize, kSignatureSize);
  f.bytes = bytes.first(total);
  if (known) {
    const std::uint16_t actual = frame_crc(bytes.subspan(1, header_size - 1), f.payload, known->crc_extra);
    if (actual != f.checksum) {
      return failed(StreamProblem::Kind::Crc,
                    "CRC " + hex16(f.checksum) + " in the frame, " + hex16(actual) + " computed (" +
                        (v2 ? "v2" : "v1") + " " + message_name(f.msgid) + ", " + std::to_string(total) +
                        " bytes)",
                    total);
    }
    f.crc_checked = true;
  } else {
    const auto reject = [&] {
      return failed(StreamProblem::Kind::UnknownId,
                    "msgid " + std::to_string(f.msgid) + " is unknown (CRC not checkable) and the " +
                        std::to_string(total) + "-byte frame it claims is not followed by a frame",
                    total);
    };
    if (!accept_unknown) {
      return failed(StreamProblem::Kind::UnknownId,
                    "msgid " + std::to_string(f.msgid) + " is unknown; its CRC cannot be checked", total);
    }
    const std::size_t follow = total + follow_gap;
    if (have > follow) {
      if (!is_magic(bytes[follow])) return reject();
    } else if (!at_end) {
      FrameCheck c;
      c.claimed_size = total;
      return c;  // wait for the byte that decides
    }
    // Never let an unverified frame swallow a CRC-checked one: if a known frame starts anywhere in
    // the bytes this one would consume (its timestamp gap included), this one is not a frame.
    const std::size_t span_end = std::min(follow, have);
    for (std::size_t q = 1; q < span_end; ++q) {
      if (!is_magic(bytes[q])) continue;
      const FrameCheck inner = check_frame(bytes.subspan(q), at_end, lookup, follow_gap, false);
      if (inner.outcome == FrameCheck::Outcome::NeedMore) {
        FrameCheck c;
        c.claimed_size = total;
        return c;
      }
      if (inner.outcome == FrameCheck::Outcome::Frame) {
        return failed(StreamProblem::Kind::UnknownId,
                      "msgid " + std::to_string(f.msgid) + " is unknown (CRC not checkable) and the " +
                          std::to_string(total) + "-byte frame it claims overlaps a CRC-checked " +
                          message_name(inner.frame.msgid) + " at +" + std::to_string(q),
                      total);
      }
    }
    f.crc_checked = false;
  }
  FrameCheck c;
  c.outcome = FrameCheck::Outcome::Frame;
  c.frame = f;
  c.claimed_size = total;
  return c;
}

std::uint64_t count_seq_loss(std::map<std::uint16_t, std::uint8_t>& last_seq, const FrameView& frame) {
  const auto key = static_cast<std::uint16_t>((frame.sysid << 8) | frame.compid);
  const auto [it, first] = last_seq.try_emplace(key, frame.seq);
  if (first) return 0;
  const auto gap = static_cast<std::uint8_t>(frame.seq - it->second - 1);
  const bool repeat = frame.seq == it->second;
  it->second = frame.seq;
  return repeat ? 0 : gap;
}

}  // namespace pipescan::io::mavlink::detail
