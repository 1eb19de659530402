#include "qdatastream.h"

#include <array>

namespace pipescan::io::pingviewer::detail {
namespace {

void append_utf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out.push_back(static_cast<char>(c));
  } else if (c < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (c >> 6)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else if (c < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (c >> 12)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (c >> 18)));
    out.push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  }
}

constexpr char32_t kReplacement = 0xFFFD;

// First code point (the digit zero) of each Unicode decimal-digit block we accept.
constexpr std::array<char32_t, 20> kDigitZeros = {0x0030, 0x0660, 0x06F0, 0x07C0, 0x0966, 0x09E6, 0x0A66,
                                                  0x0AE6, 0x0B66, 0x0BE6, 0x0C66, 0x0CE6, 0x0D66, 0x0E50,
                                                  0x0ED0, 0x0F20, 0x1040, 0x17E0, 0x1810, 0xFF10};

}  // namespace

std::string utf16be_to_utf8(std::span<const std::uint8_t> bytes) {
  std::string out;
  out.reserve(bytes.size() / 2);
  for (std::size_t i = 0; i + 1 < bytes.size(); i += 2) {
    char32_t unit = static_cast<char32_t>((bytes[i] << 8) | bytes[i + 1]);
    if (unit >= 0xD800 && unit < 0xDC00 && i + 3 < bytes.size()) {
      const char32_t low = static_cast<char32_t>((bytes[i + 2] << 8) | bytes[i + 3]);
      if (low >= 0xDC00 && low < 0xE000) {
        append_utf8(out, 0x10000 + ((unit - 0xD800) << 10) + (low - 0xDC00));
        i += 2;
        continue;
      }
    }
    if (unit >= 0xD800 && unit < 0xE000) unit = kReplacement;
    append_utf8(out, unit);
  }
  return out;
}

std::u32string utf8_to_u32(std::string_view s) {
  std::u32string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    int extra = b < 0x80 ? 0 : (b >> 5) == 0x6 ? 1 : (b >> 4) == 0xE ? 2 : (b >> 3) == 0x1E ? 3 : -1;
    if (extra < 0 || i + static_cast<std::size_t>(extra) >= s.size()) {
      out.push_back(kReplacement);
      ++i;
      continue;
    }
    char32_t c = extra == 0 ? b : (b & (0x3F >> extra));
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const auto cont = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if ((cont & 0xC0) != 0x80) ok = false;
      c = (c << 6) | (cont & 0x3F);
    }
    out.push_back(ok ? c : kReplacement);
    i += ok ? static_cast<std::size_t>(extra) + 1 : 1;
  }
  return out;
}

std::string utf8_to_utf16be(std::string_view utf8) {
  std::string out;
  for (char32_t c : utf8_to_u32(utf8)) {
    auto put = [&](char32_t unit) {
      out.push_back(static_cast<char>((unit >> 8) & 0xFF));
      out.push_back(static_cast<char>(unit & 0xFF));
    };
    if (c >= 0x10000) {
      c -= 0x10000;
      put(0xD800 + (c >> 10));
      put(0xDC00 + (c & 0x3FF));
    } else {
      put(c);
    }
  }
  return out;
}

std::optional<int> non_ascii_digit_value(char32_t c) {
  for (char32_t zero : kDigitZeros) {
    if (c >= zero && c <= zero + 9) return static_cast<int>(c - zero);
  }
  return std::nullopt;
}

std::optional<double> parse_elapsed(std::u32string_view text) {
  // Exactly hh:mm:ss.zzz (12 characters), as QTime::toString("hh:mm:ss.zzz") writes it.
  if (text.size() != 12 || text[2] != U':' || text[5] != U':' || text[8] != U'.') return std::nullopt;
  auto number = [&](std::size_t at, std::size_t n) -> std::optional<int> {
    int v = 0;
    for (std::size_t i = at; i < at + n; ++i) {
      const auto d = unicode_digit_value(text[i]);
      if (!d) return std::nullopt;
      v = v * 10 + *d;
    }
    return v;
  };
  const auto h = number(0, 2), m = number(3, 2), s = number(6, 2), ms = number(9, 3);
  if (!h || !m || !s || !ms || *m > 59 || *s > 59) return std::nullopt;
  return *h * 3600.0 + *m * 60.0 + *s + *ms / 1000.0;
}

}  // namespace pipescan::io::pingviewer::detail
