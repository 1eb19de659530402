#pragma once
// Private: the few Qt QDataStream encodings a Ping Viewer log uses (big-endian u32, UTF-16BE
// QString with a byte-length prefix), and locale-digit normalisation for the time strings.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace pipescan::io::pingviewer::detail {

inline constexpr std::uint32_t kNullLength = 0xFFFFFFFFu;  // a null QString / QByteArray

inline std::uint32_t read_u32_be(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

// UTF-16BE bytes (even length) to UTF-8; unpaired surrogates become U+FFFD.
std::string utf16be_to_utf8(std::span<const std::uint8_t> bytes);
// UTF-8 to UTF-16BE bytes.
std::string utf8_to_utf16be(std::string_view utf8);

// Value 0-9 of a Unicode decimal digit from any of the common scripts (ASCII, Arabic-Indic,
// Extended Arabic-Indic (Persian), Devanagari, Bengali, ..., fullwidth), or nullopt.
// ASCII inline (every record's time string is read with it), the other scripts out of line.
std::optional<int> non_ascii_digit_value(char32_t c);
inline std::optional<int> unicode_digit_value(char32_t c) {
  if (c < 0x80) return c >= U'0' && c <= U'9' ? std::optional<int>(static_cast<int>(c - U'0')) : std::nullopt;
  return non_ascii_digit_value(c);
}
// Decodes UTF-8 into code points (invalid bytes become U+FFFD).
std::u32string utf8_to_u32(std::string_view utf8);

// "hh:mm:ss.zzz" (any script's digits) to seconds, or nullopt.
std::optional<double> parse_elapsed(std::u32string_view text);

}  // namespace pipescan::io::pingviewer::detail
