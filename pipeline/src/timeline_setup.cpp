#include "pipescan/pipeline/timeline_setup.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>

#include "pipescan/core/nav/wander_period.h"
#include "pipescan/io/pingviewer/log_reader.h"
#include "pipescan/io/session/session_folder.h"
#include "pipescan/io/timeline/clock_alignment.h"

namespace pipescan::pipeline {
namespace {

constexpr double kSeriesBin_s = 0.1;  // alignment series are averaged into 0.1 s bins

// The wander period of a binned depth series (bins without samples leave it uneven: taken as even).
std::optional<double> wander_period_of(const std::vector<io::timeline::TimedValue>& depth) {
  std::vector<double> values(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) values[i] = depth[i].value;
  return core::wander_period_s(values, kSeriesBin_s);
}
constexpr double kSecondsPerDay = 86400.0;

std::string seconds(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", v);
  return text;
}

// First and last Ping360 profile times of a log (for the span fallback).
std::optional<std::pair<double, double>> ping360_span(const std::filesystem::path& log) {
  auto reader = io::pingviewer::LogReader::open(log);
  if (!reader) return std::nullopt;
  std::optional<double> first, last;
  while (auto item = (*reader)->next()) {
    if (!*item) continue;
    const auto& m = (*item)->message;
    if (!std::holds_alternative<io::ping::Ping360DeviceData>(m) &&
        !std::holds_alternative<io::ping::Ping360AutoDeviceData>(m)) {
      continue;
    }
    if (!first) first = (*item)->t_s;
    last = (*item)->t_s;
  }
  if (!first) return std::nullopt;
  return std::pair{*first, *last};
}

}  // namespace

std::optional<double> parse_start_time(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() && *end == '\0') return v;
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double s = 0;
  if (std::sscanf(text.c_str(), "%d-%d-%dT%d:%d:%lf", &y, &mo, &d, &h, &mi, &s) != 6) return std::nullopt;
  const std::chrono::year_month_day ymd{std::chrono::year{y}, std::chrono::month{static_cast<unsigned>(mo)},
                                        std::chrono::day{static_cast<unsigned>(d)}};
  if (!ymd.ok()) return std::nullopt;
  return static_cast<double>(std::chrono::sys_days{ymd}.time_since_epoch().count()) * kSecondsPerDay +
         h * 3600.0 + mi * 60.0 + s;
}

io::Result<TimelineSetup> set_up_timeline(const TimelineInputs& in) {
  TimelineSetup setup;
  std::vector<std::filesystem::path> ping360, ping1d;
  for (const auto& log : in.logs) {
    switch (io::recording_kind(log)) {
      case io::RecordingKind::Ping360Log:
        ping360.push_back(log);
        break;
      case io::RecordingKind::Ping1dLog:
        ping1d.push_back(log);
        break;
      default: {
        auto reader = io::pingviewer::LogReader::open(log);  // its error says why, when it has one
        if (!reader) return tl::unexpected(reader.error());
        return tl::unexpected(io::file_error(log, "inputs", "neither a Ping360 nor a Ping1D log"));
      }
    }
  }
  if (in.ping1d) {
    if (io::recording_kind(*in.ping1d) != io::RecordingKind::Ping1dLog)
      return tl::unexpected(io::file_error(*in.ping1d, "--ping1d", "not a Ping1D log"));
    ping1d.push_back(*in.ping1d);
  }
  if (ping360.empty())
    return tl::unexpected(io::IoError{{}, 0, std::nullopt, "inputs", "no Ping360 log among the inputs"});
  setup.ping360_logs = ping360.size();

  for (const auto& log : ping360) {
    double offset = 0.0;
    if (log != ping360.front()) {
      const auto d = io::timeline::name_start_difference_s(ping360.front(), log);
      if (!d)
        setup.notes.push_back(log.string() + ": no start time in its name; taken as starting with " +
                              ping360.front().string());
      offset = d.value_or(0.0);
    }
    setup.sonar.push_back({log, offset});
  }
  for (const auto& log : ping1d) {
    double offset = 0.0;
    if (in.ping1d_time_offset_s) {
      offset = *in.ping1d_time_offset_s;
    } else if (const auto d = io::timeline::name_start_difference_s(ping360.front(), log)) {
      offset = *d;
      setup.notes.push_back(log.string() + ": clock offset " + seconds(offset) + " from the file names");
    } else {
      setup.notes.push_back(log.string() +
                            ": no start times in the file names; taken as recorded with the Ping360");
    }
    setup.sonar.push_back({log, offset});
  }
  if (!in.telemetry) {
    setup.notes.push_back("no telemetry: no depth or roll compensation");
    return setup;
  }
  io::timeline::TelemetryInput t{*in.telemetry, 0.0};
  // Decoded once: the main pass reads these samples instead of the file (TelemetryInput::decoded).
  auto track = io::timeline::TelemetryTrack::read(t.file, in.telemetry_units);
  if (!track) return tl::unexpected(track.error());
  t.decoded = std::make_shared<const io::timeline::TelemetryTrack>(std::move(*track));
  const auto depth = io::timeline::depth_series(*t.decoded, kSeriesBin_s);
  setup.wander_period_s = wander_period_of(depth);
  if (setup.wander_period_s)
    setup.notes.push_back("wander period from the depth: " + seconds(*setup.wander_period_s));
  if (in.telemetry_offset_s) {
    t.offset_s = *in.telemetry_offset_s;
    setup.notes.push_back("telemetry offset " + seconds(t.offset_s) + " (given)");
  } else if (in.start_time_unix_s) {
    t.offset_s = -*in.start_time_unix_s;
    setup.notes.push_back("telemetry offset " + seconds(t.offset_s) + " (from the given start time)");
  } else {
    std::vector<io::timeline::TimedValue> down;
    for (std::size_t i = setup.ping360_logs; i < setup.sonar.size(); ++i) {
      // Decoded once, like the telemetry: the main pass reads these readings (SonarLogInput::decoded).
      auto readings = io::timeline::Ping1dTrack::read(setup.sonar[i].file);
      if (!readings) continue;
      setup.sonar[i].decoded = std::make_shared<const io::timeline::Ping1dTrack>(std::move(*readings));
      for (auto v : io::timeline::ping1d_series(*setup.sonar[i].decoded, in.speed_of_sound_m_s, kSeriesBin_s))
        down.push_back({v.t_s + setup.sonar[i].offset_s, v.value});
    }
    std::sort(down.begin(), down.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
    io::timeline::AlignmentResult a;
    if (!down.empty() && !depth.empty()) {
      a = io::timeline::align_telemetry_by_depth(depth, down,
                                                 io::timeline::name_start_local_s(ping360.front()));
      setup.notes.push_back("alignment by depth: " + a.message);
    }
    if (a.method == io::timeline::AlignmentMethod::None && !depth.empty()) {
      if (const auto span = ping360_span(ping360.front())) {
        a = io::timeline::align_by_span(depth.front().t_s, depth.back().t_s, span->first, span->second);
        setup.notes.push_back("alignment by span: " + a.message);
      }
    }
    if (a.method == io::timeline::AlignmentMethod::None) {
      return tl::unexpected(
          io::IoError{t.file, io::kWholeFile, std::nullopt, "telemetry",
                      "cannot align it with the sonar logs: give a telemetry offset or a start time"});
    }
    t.offset_s = a.offset_s;
    setup.notes.push_back("telemetry offset " + seconds(t.offset_s) + " (" +
                          std::string(io::timeline::to_string(a.method)) + ")");
  }
  setup.telemetry = t;
  return setup;
}

}  // namespace pipescan::pipeline
