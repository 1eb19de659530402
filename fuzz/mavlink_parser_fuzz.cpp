// Fuzzes the MAVLink stream parser and the .tlog reader on the same bytes. The input's first byte
// picks options (unknown ids accepted or not, an extra CRC_EXTRA entry, the tlog read window) and
// its next 8 bytes the sizes of the chunks the rest is fed in (cycled). Invariants (abort on failure):
//   parser - frames and problems come in stream order and never overlap; after finish(),
//     bytes_in = bytes of delivered frames + bytes skipped, and the problems' lengths sum to bytes
//     skipped; every frame is exactly the input bytes at its offset; a CRC-checked frame of a
//     decoded id whose payload is as pipescan would send it re-encodes to the same bytes; the
//     parser ends (no more events than input bytes plus one).
//   tlog reader - records and errors in file order without overlap (a time gone back names the
//     record it precedes); every record's frame is the input at its offset + 8; file_size = record
//     bytes + bytes skipped; it ends.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "pipescan/io/mavlink/frame.h"
#include "pipescan/io/mavlink/messages.h"
#include "pipescan/io/mavlink/stream_parser.h"
#include "pipescan/io/mavlink/tlog_reader.h"

namespace {

using namespace pipescan::io::mavlink;

#define FUZZ_CHECK(cond)       \
  do {                         \
    if (!(cond)) std::abort(); \
  } while (0)

// Whether pipescan's encoder would send exactly this payload for the frame's message.
bool canonical(const FrameView& f) {
  const MessageInfo* info = find_message(f.msgid);
  if (info == nullptr || !info->decoded || !f.crc_checked) return false;
  if (f.version == Version::V1) return f.payload.size() == info->min_length;
  if (f.payload.empty() || f.payload.size() > info->max_length) return false;
  return f.payload.size() == 1 || f.payload.back() != 0;
}

struct Checker {
  std::span<const std::uint8_t> stream;
  std::uint64_t next_offset = 0;
  std::uint64_t frame_bytes = 0, problem_bytes = 0, events = 0;

  void drain(StreamParser& parser) {
    while (auto event = parser.next()) {
      FUZZ_CHECK(++events <= stream.size() + 1);
      FUZZ_CHECK(event->frame.has_value() != event->problem.has_value());
      if (event->frame) {
        const FrameView& f = *event->frame;
        FUZZ_CHECK(f.offset >= next_offset && f.offset + f.size() <= stream.size());
        FUZZ_CHECK(std::memcmp(f.bytes.data(), stream.data() + f.offset, f.size()) == 0);
        FUZZ_CHECK(f.signature.size() == (f.is_signed() ? kSignatureSize : 0));
        const Message m = decode(f);
        if (canonical(f)) {
          FrameHeader h;
          h.version = f.version;
          h.seq = f.seq;
          h.sysid = f.sysid;
          h.compid = f.compid;
          h.compat_flags = f.compat_flags;
          if (f.is_signed()) {
            std::array<std::uint8_t, kSignatureSize> sig{};
            std::memcpy(sig.data(), f.signature.data(), kSignatureSize);
            h.signature = sig;
          }
          const auto again = encode(m, h);
          FUZZ_CHECK(again.size() == f.size() && std::memcmp(again.data(), f.bytes.data(), f.size()) == 0);
        }
        next_offset = f.offset + f.size();
        frame_bytes += f.size();
      } else {
        const StreamProblem& p = *event->problem;
        FUZZ_CHECK(p.offset >= next_offset && p.length > 0 && p.offset + p.length <= stream.size());
        next_offset = p.offset + p.length;
        problem_bytes += p.length;
      }
    }
  }
};

void fuzz_tlog(std::span<const std::uint8_t> bytes, TlogReaderOptions options) {
  auto reader = TlogReader::open_memory(bytes, "fuzz.tlog", options);
  FUZZ_CHECK(reader.has_value());
  std::uint64_t next_offset = 0, events = 0;
  while (auto item = (*reader)->next()) {
    FUZZ_CHECK(++events <= bytes.size() + 1);
    if (*item) {
      const TlogRecord& r = **item;
      FUZZ_CHECK(r.file_offset >= next_offset);
      FUZZ_CHECK(r.frame.offset == r.file_offset + kTlogTimestampSize);
      FUZZ_CHECK(r.frame.offset + r.frame.size() <= bytes.size());
      FUZZ_CHECK(std::memcmp(r.frame.bytes.data(), bytes.data() + r.frame.offset, r.frame.size()) == 0);
      next_offset = r.frame.offset + r.frame.size();
    } else if (item->error().field == "tlog.record.timestamp") {  // a time gone back: its record follows
      FUZZ_CHECK(item->error().offset >= next_offset && item->error().offset < bytes.size());
      next_offset = item->error().offset;
    } else {
      FUZZ_CHECK(item->error().offset >= next_offset && item->error().offset < bytes.size());
      next_offset = item->error().offset + 1;
    }
  }
  const TlogReaderStats& s = (*reader)->stats();
  FUZZ_CHECK(s.file_size == bytes.size());
  FUZZ_CHECK(s.file_size == s.record_bytes + s.bytes_skipped);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 9) return 0;
  StreamParserOptions options;
  options.accept_unknown_ids = (data[0] & 1) == 0;
  if (data[0] & 2)
    options.additional_crc_extras = {{data[0], data[1], static_cast<std::uint8_t>(data[2] % 8)}};
  std::size_t chunks[8];
  for (int i = 0; i < 8; ++i) chunks[i] = 1 + (data[1 + i] % 4 == 0 ? data[1 + i] * 16 : data[1 + i] % 64);
  const std::span<const std::uint8_t> stream(data + 9, size - 9);

  StreamParser parser(options);
  Checker checker{stream};
  std::size_t pos = 0;
  for (int i = 0; pos < stream.size(); ++i) {
    const std::size_t n = std::min(chunks[i % 8], stream.size() - pos);
    parser.feed(stream.subspan(pos, n));
    pos += n;
    FUZZ_CHECK(parser.stream_end() == pos);
    checker.drain(parser);
    FUZZ_CHECK(parser.oldest_pending_offset() <= pos);
  }
  parser.finish();
  checker.drain(parser);
  const StreamParserStats& s = parser.stats();
  FUZZ_CHECK(s.bytes_in == stream.size());
  FUZZ_CHECK(s.bytes_in == checker.frame_bytes + s.bytes_skipped);
  FUZZ_CHECK(s.bytes_skipped == checker.problem_bytes);
  FUZZ_CHECK(checker.next_offset == stream.size());

  TlogReaderOptions tlog;
  tlog.chunk_size = 512 + (data[0] >> 2) * 16;
  tlog.accept_unknown_ids = options.accept_unknown_ids;
  tlog.additional_crc_extras = options.additional_crc_extras;
  fuzz_tlog(stream, tlog);
  return 0;
}
