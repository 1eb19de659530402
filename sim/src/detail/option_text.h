#pragma once
// Text helpers shared by the sim's validators and writers: locale-independent, deterministic
// number formatting (std::to_chars), and the "Struct::field = value: rule" message form.
#include <charconv>
#include <string>
#include <string_view>
#include <system_error>

namespace pipescan::sim::detail {

// Shortest text that reads back to the same double ("0.23", "1e-05").
inline std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return result.ec == std::errc() ? std::string(buffer, result.ptr) : std::string("nan");
}

// Fixed-point text with `decimals` digits ("0.230000"), the CSV form.
inline std::string format_fixed(double value, int decimals) {
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  std::string text = result.ec == std::errc() ? std::string(buffer, result.ptr) : std::string("nan");
  if (text.size() > 1 && text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos)
    text.erase(0, 1);
  return text;  // "-0.000000" becomes "0.000000" so signs of tiny noise never differ between runs
}

inline std::string rule(std::string_view field, double value, std::string_view text) {
  return std::string(field) + " = " + format_number(value) + ": " + std::string(text);
}

}  // namespace pipescan::sim::detail
