#pragma once
// Errors from outside input (files, wire, configs): where it was wrong and why.
// Readers return Result<T>; a stream that hits an IoError has resynchronised and may go on.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <tl/expected.hpp>

namespace pipescan::io {

inline constexpr std::uint64_t kWholeFile = UINT64_MAX;  // an offset that is not printed

struct IoError {
  std::filesystem::path file;                      // empty for an in-memory source or a wire
  std::uint64_t offset = 0;                        // first byte that was wrong, or kWholeFile
  std::optional<std::size_t> record;               // record index in the file, when past the header
  std::string field;                               // e.g. "pingviewer.record.time"
  std::string what;                                // e.g. "length 4294967000 exceeds the 3172 bytes left"
  std::optional<std::size_t> line = std::nullopt;  // 1-based line of a text file (CSV, TOML); offset unused
};

template <class T>
using Result = tl::expected<T, IoError>;

// The machine failed under a run (a scratch file that cannot be read back): neither the input's
// fault nor the caller's. The commands report it and exit 1, as for unreadable input.
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An error about a whole file (open, write, rename), with errno's text when errno_value is not 0.
IoError file_error(const std::filesystem::path& file, std::string field, std::string what,
                   int errno_value = 0);

// What a path is that is no regular file or folder ("a FIFO", "a character device"), for messages.
std::string file_type_text(std::filesystem::file_type type);
// errno's text when the file cannot be opened for reading ("Permission denied"), else empty. Never
// blocks (a FIFO with no writer opens at once).
std::string unreadable_reason(const std::filesystem::path& file);

// A config reader's message, which names its file and line itself.
inline IoError located_message(std::string what) {
  return IoError{{}, kWholeFile, std::nullopt, {}, std::move(what)};
}

// "dive3.bin @ 0x1a2f0 (record 812): field: what", or "table.csv:12: field: what" for a line"
std::string to_string(const IoError& error);

}  // namespace pipescan::io
