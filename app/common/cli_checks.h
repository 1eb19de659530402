#pragma once
// Numeric option checks: a value must be a finite number within bounds. CLI::Range alone lets NaN
// through (every comparison with NaN is false), so every numeric option uses these.
#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace pipescan::app {

inline constexpr double kHoursOnTheClock = 12.0;  // a clock-hour option lies in [0, 12]

inline CLI::Validator finite_in(double low, double high) {
  std::ostringstream description;
  description << "FINITE in [" << low << ", " << high << "]";
  return CLI::Validator(
      [low, high, text = description.str()](std::string& value) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(value, v)) return "'" + value + "' is not a number";
        if (!std::isfinite(v) || v < low || v > high) return value + " is not " + text;
        return {};
      },
      description.str());
}

// A log argument: an existing path, or "-" for standard input (input_spool.h).
inline CLI::Validator log_input() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        if (value == "-") return {};
        return CLI::ExistingPath(value);
      },
      "PATH or -");
}

inline CLI::Validator finite() {
  return finite_in(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
}

}  // namespace pipescan::app
