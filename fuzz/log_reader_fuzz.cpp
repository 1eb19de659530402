// Fuzzes the Ping Viewer .bin reader from memory (LogReader::open_memory + drain). The chunk size
// follows the input size, so window refills land everywhere. Invariants checked (abort on failure):
//   - a file that opens is one that recognises() accepts, or one whose damaged header the first item
//     reports (the reader scans past it);
//   - every byte is accounted for: header + framing + stream + unread bytes = the input's size;
//   - every message's file offset holds a 'B' inside the input, errors name offsets inside it;
//   - the reader ends within a bounded number of steps (no hang) and counts what it delivered.
#include <cstdint>
#include <cstdlib>
#include <span>

#include "pipescan/io/pingviewer/log_reader.h"

#define FUZZ_CHECK(cond) \
  do {                   \
    if (!(cond)) std::abort(); \
  } while (0)

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pipescan::io::pingviewer;
  const std::span<const std::uint8_t> bytes(data, size);
  LogReaderOptions options;
  options.chunk_size = 1 + size % 257;
  options.max_record_size = 1 << 16;
  auto reader = LogReader::open_memory(bytes, "fuzz.bin", options);
  if (!reader) {
    FUZZ_CHECK(reader.error().offset <= size);
    return 0;
  }
  // An intact start, or a damaged header recovered: then the first item reports the damage.
  const bool intact = LogReader::recognises(bytes);
  std::uint64_t frames = 0, steps = 0;
  bool first = true;
  while (auto item = (*reader)->next()) {
    FUZZ_CHECK(intact || !first || !*item);
    first = false;
    FUZZ_CHECK(++steps <= 4 * size + 16);
    if (*item) {
      const LogMessage& m = **item;
      FUZZ_CHECK(m.file_offset < size && data[m.file_offset] == 0x42);
      // A record time is < 100 h; each clock reset continues from the last time, adding at most that.
      FUZZ_CHECK(m.t_s >= 0.0 && m.t_s < 100.0 * 3600.0 * static_cast<double>((*reader)->stats().time_resets + 1));
      ++frames;
    } else {
      FUZZ_CHECK(item->error().offset <= size);
    }
  }
  FUZZ_CHECK(!(*reader)->next());  // stays at the end
  const LogReaderStats& s = (*reader)->stats();
  std::uint64_t counted = 0;
  for (const auto& [id, n] : s.frames_by_id) counted += n;
  FUZZ_CHECK(counted == frames + s.decode_failures);
  FUZZ_CHECK(s.header_bytes + s.framing_bytes + s.stream_bytes + s.unread_bytes == size);
  FUZZ_CHECK(s.file_size == size && s.stream_bytes <= size);
  return 0;
}
