#pragma once
// One line of a CSV file (RFC 4180 quoting: "a ""b""", commas inside quotes) split into its cells,
// a trailing '\r' (CRLF files) dropped; and a strict number parse of one cell. Pure, thread-safe.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pipescan::io {

std::vector<std::string> split_csv_line(std::string_view line);

// The whole cell as a finite double (surrounding blanks allowed), else nullopt: "1.5" yes, "1.5x",
// "", "nan" and "inf" no.
std::optional<double> parse_csv_number(std::string_view cell);

}  // namespace pipescan::io
