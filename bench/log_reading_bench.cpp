// Ping Viewer log reading throughput (MB/s of file bytes) on the real recordings, from memory so
// that parsing, not the disk, is measured. Baseline in the same run: a plain byte sum over the same
// buffer (memory bandwidth), so the figure can be read as a ratio on any machine.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>
#include <vector>

#include "pipescan/io/ping_protocol/stream_parser.h"
#include "pipescan/io/pingviewer/log_reader.h"

namespace {

// Every real recording concatenated as separate files: each is read as its own log.
struct Recordings {
  std::vector<std::vector<std::uint8_t>> files;
  std::size_t total = 0;
  Recordings() {
    const std::filesystem::path dir = std::filesystem::path(PIPESCAN_SHARED_DIR) / "datasets" / "public";
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
      if (entry.path().extension() != ".bin") continue;
      std::ifstream in(entry.path(), std::ios::binary);
      files.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      total += files.back().size();
    }
  }
};

const Recordings& recordings() {
  static const Recordings r;
  return r;
}

std::vector<std::uint8_t> all_recordings() {
  std::vector<std::uint8_t> bytes;
  for (const auto& file : recordings().files) bytes.insert(bytes.end(), file.begin(), file.end());
  return bytes;
}

void BM_ReadLogsDecodeAll(benchmark::State& state) {
  const auto& r = recordings();
  std::uint64_t messages = 0;
  for (auto _ : state) {
    for (const auto& file : r.files) {
      auto reader = pipescan::io::pingviewer::LogReader::open_memory(file);
      while (auto item = (*reader)->next()) messages += item->has_value();
    }
  }
  benchmark::DoNotOptimize(messages);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * r.total));
}
BENCHMARK(BM_ReadLogsDecodeAll)->Unit(benchmark::kMillisecond);

void BM_StreamParserOnly(benchmark::State& state) {
  // The frame parser alone over the concatenated raw files (records included, so it resyncs often).
  static const std::vector<std::uint8_t> bytes = all_recordings();
  std::uint64_t frames = 0;
  for (auto _ : state) {
    pipescan::io::ping::StreamParser parser;
    for (std::size_t at = 0; at < bytes.size(); at += 1 << 16) {
      parser.feed(std::span(bytes).subspan(at, std::min<std::size_t>(1 << 16, bytes.size() - at)));
      while (auto e = parser.next()) frames += e->frame.has_value();
    }
  }
  benchmark::DoNotOptimize(frames);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_StreamParserOnly)->Unit(benchmark::kMillisecond);

void BM_BaselineByteSum(benchmark::State& state) {
  static const std::vector<std::uint8_t> bytes = all_recordings();
  for (auto _ : state) {
    benchmark::DoNotOptimize(std::accumulate(bytes.begin(), bytes.end(), std::uint64_t{0}));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_BaselineByteSum)->Unit(benchmark::kMillisecond);

}  // namespace
