#pragma once
// MAVLink's checksum, CRC-16/MCRF4XX ("X.25" in MAVLink's naming): reflected polynomial 0x1021,
// initial value 0xFFFF, no final XOR; check value 0x6F91 for ASCII "123456789". A frame's CRC covers
// the header after the magic, the payload as sent, then the message's CRC_EXTRA byte.
// CRC_EXTRA itself is this CRC over the message name and its base fields, folded to 8 bits
// (live-control.md §1.3); crc_extra() recomputes it so tests can check every table entry.
// Pure functions, constexpr where possible, thread-safe.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace pipescan::io::mavlink {

inline constexpr std::uint16_t kCrcInit = 0xFFFF;

// Folds one byte into crc (the C library's crc_accumulate).
constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t t = static_cast<std::uint8_t>(byte ^ (crc & 0xFF));
  t = static_cast<std::uint8_t>(t ^ (t << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4));
}

namespace detail {
// crc_accumulate(b, crc) = (crc >> 8) ^ T[(crc ^ b) & 0xFF] with T[x] = crc_accumulate(x, 0): the
// byte's part depends on the low byte of crc ^ b alone. Half the operations per byte of the shifts.
// The CRC is linear over GF(2), so four bytes fold at once (slicing-by-4): with x0, x1 the first two
// bytes XOR the CRC and x2, x3 the next two, crc' = T3[x0] ^ T2[x1] ^ T1[x2] ^ T0[x3], where Tk[x] is
// byte x followed by k zero bytes: Tk[x] = (Tk-1[x] >> 8) ^ T0[Tk-1[x] & 0xFF]. Four independent
// lookups instead of a chain of four.
using CrcTables = std::array<std::array<std::uint16_t, 256>, 4>;
inline constexpr CrcTables kCrcTables = [] {
  CrcTables t{};
  for (std::size_t x = 0; x < 256; ++x) t[0][x] = crc_accumulate(static_cast<std::uint8_t>(x), 0);
  for (std::size_t k = 1; k < t.size(); ++k)
    for (std::size_t x = 0; x < 256; ++x)
      t[k][x] = static_cast<std::uint16_t>((t[k - 1][x] >> 8) ^ t[0][t[k - 1][x] & 0xFF]);
  return t;
}();
}  // namespace detail

constexpr std::uint16_t crc_accumulate(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  const auto& t = detail::kCrcTables;
  std::size_t i = 0;
  for (; i + 4 <= bytes.size(); i += 4) {
    const auto x0 = static_cast<std::uint8_t>(crc ^ bytes[i]);
    const auto x1 = static_cast<std::uint8_t>((crc >> 8) ^ bytes[i + 1]);
    crc = static_cast<std::uint16_t>(t[3][x0] ^ t[2][x1] ^ t[1][bytes[i + 2]] ^ t[0][bytes[i + 3]]);
  }
  for (; i < bytes.size(); ++i) crc = static_cast<std::uint16_t>((crc >> 8) ^ t[0][(crc ^ bytes[i]) & 0xFF]);
  return crc;
}

constexpr std::uint16_t crc_accumulate(std::string_view text, std::uint16_t crc) {
  for (const char c : text) crc = crc_accumulate(static_cast<std::uint8_t>(c), crc);
  return crc;
}

// CRC-16/MCRF4XX of bytes from the initial value.
constexpr std::uint16_t crc16_mcrf4xx(std::span<const std::uint8_t> bytes) {
  return crc_accumulate(bytes, kCrcInit);
}

// One base field as it enters CRC_EXTRA: the C type name ("uint8_t", "float", "char"; the XML's
// "uint8_t_mavlink_version" is spelled "uint8_t") and the wire name; array_length 0 for a scalar.
struct CrcField {
  std::string_view type_name;
  std::string_view name;
  std::size_t array_length = 0;
};

// CRC_EXTRA of a message from its name and its base fields in wire order (extensions excluded):
// CRC over "NAME ", then per field "type " "name " and, for an array, one byte of its length;
// result folded as low XOR high.
constexpr std::uint8_t crc_extra(std::string_view message_name,
                                 std::span<const CrcField> base_fields_wire_order) {
  std::uint16_t crc = crc_accumulate(message_name, kCrcInit);
  crc = crc_accumulate(std::uint8_t{' '}, crc);
  for (const CrcField& f : base_fields_wire_order) {
    crc = crc_accumulate(f.type_name, crc);
    crc = crc_accumulate(std::uint8_t{' '}, crc);
    crc = crc_accumulate(f.name, crc);
    crc = crc_accumulate(std::uint8_t{' '}, crc);
    if (f.array_length > 0) crc = crc_accumulate(static_cast<std::uint8_t>(f.array_length), crc);
  }
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

}  // namespace pipescan::io::mavlink
