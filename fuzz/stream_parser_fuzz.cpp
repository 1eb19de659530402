// Fuzzes the Ping protocol stream parser. The input's first byte picks the payload limit and its
// next 8 bytes the sizes of the chunks the rest is fed in (cycled), so chunk boundaries move with
// the input. Invariants checked (abort on failure):
//   - after finish(), bytes_in = bytes of delivered frames + bytes skipped, and the problems' lengths
//     sum to bytes skipped; frames and problems come in stream order and never overlap;
//   - every frame is exactly the input bytes at its offset, with a valid checksum;
//   - a frame that decodes re-encodes to the same bytes;
//   - the parser ends: no more events than input bytes plus one.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "pipescan/io/ping_protocol/frame.h"
#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/ping_protocol/stream_parser.h"

namespace {

using namespace pipescan::io::ping;

#define FUZZ_CHECK(cond) \
  do {                   \
    if (!(cond)) std::abort(); \
  } while (0)

struct Checker {
  std::span<const std::uint8_t> stream;
  std::uint64_t next_offset = 0;  // no event may start before this
  std::uint64_t frame_bytes = 0, problem_bytes = 0, events = 0;
  std::vector<std::uint8_t> scratch;

  void drain(StreamParser& parser) {
    while (auto event = parser.next()) {
      FUZZ_CHECK(++events <= stream.size() + 1);
      FUZZ_CHECK(event->frame.has_value() != event->problem.has_value());
      if (event->frame) {
        const FrameView& f = *event->frame;
        FUZZ_CHECK(f.offset >= next_offset && f.offset + f.size() <= stream.size());
        FUZZ_CHECK(f.payload.size() <= parser.stats().bytes_in);
        scratch.clear();
        append_frame(scratch, f.message_id, f.payload, f.src_device_id, f.dst_device_id);
        FUZZ_CHECK(std::memcmp(scratch.data(), stream.data() + f.offset, scratch.size()) == 0);
        if (auto decoded = decode(f)) FUZZ_CHECK(encode(*decoded, f.src_device_id, f.dst_device_id) == scratch);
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 9) return 0;
  StreamParserOptions options;
  if (data[0] & 1) options.max_payload_size = data[0];  // a small limit: more length failures
  std::size_t chunks[8];
  for (int i = 0; i < 8; ++i) chunks[i] = 1 + (data[1 + i] % 4 == 0 ? data[1 + i] * 16 : data[1 + i] % 64);
  const std::span<const std::uint8_t> stream(data + 9, size - 9);

  StreamParser parser(options);
  Checker checker;
  checker.stream = stream;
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
  return 0;
}
