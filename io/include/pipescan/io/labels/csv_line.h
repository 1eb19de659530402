#pragma once
// One line of a CSV file (RFC 4180 quoting: "a ""b""", commas inside quotes) split into its cells,
// a trailing '\r' (CRLF files) dropped; a strict number parse of one cell; a cell quoted for writing.
// Pure, thread-safe.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pipescan::io {

std::vector<std::string> split_csv_line(std::string_view line);

// The whole cell as a finite double (surrounding blanks allowed), else nullopt: "1.5" yes, "1.5x",
// "", "nan" and "inf" no.
std::optional<double> parse_csv_number(std::string_view cell);

// text as one CSV cell: as it is, or quoted when it holds a comma, a quote or a line break.
std::string csv_cell(std::string_view text);

}  // namespace pipescan::io
