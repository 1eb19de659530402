// pipescan info LOG...: what each Ping Viewer log holds, as text or JSON.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_checks.h"
#include "commands.h"
#include "input_spool.h"
#include "pipescan/io/mavlink/tlog_summary.h"
#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/pingviewer/log_reader.h"
#include "pipescan/io/pingviewer/log_summary.h"
#include "pipescan/io/session/session_folder.h"

namespace pipescan::app {
namespace {

using io::pingviewer::LogSummary;
using nlohmann::json;

constexpr double kTicksToUs = io::ping::kSamplePeriodTick_s * 1e6;

json histogram_json(const std::map<int, std::uint64_t>& h) {
  json out = json::object();
  for (const auto& [k, n] : h) out[std::to_string(k)] = n;
  return out;
}

std::string histogram_text(const std::map<int, std::uint64_t>& h, const std::string& unit = "") {
  std::ostringstream out;
  bool first = true;
  for (const auto& [k, n] : h) {
    out << (first ? "" : ", ") << k << unit << " (" << n << ")";
    first = false;
  }
  return first ? "-" : out.str();
}

json problem_json(const io::IoError& e) {
  json p{{"offset", e.offset}, {"field", e.field}, {"what", e.what}};
  if (e.record) p["record"] = *e.record;
  return p;
}

json summary_json(const LogSummary& s, double c) {
  json counts = json::object();
  json names = json::object();
  for (const auto& [id, n] : s.stats.frames_by_id) {
    counts[std::to_string(id)] = n;
    names[std::to_string(id)] = io::ping::message_name(id);
  }
  json j{{"file", s.file.string()},
         {"file_size", s.stats.file_size},
         {"format", s.header.present ? "Ping Viewer sensor log v1" : "Ping Viewer sensor log (headerless)"},
         {"counts", counts},
         {"message_names", names},
         {"records", s.stats.records},
         {"duration_s", s.duration_s},
         {"checksum_failures", s.stats.checksum_failures},
         {"decode_failures", s.stats.decode_failures},
         {"bytes_skipped", s.stats.bytes_skipped},
         {"bytes",
          {{"header", s.stats.header_bytes},
           {"framing", s.stats.framing_bytes},
           {"stream", s.stats.stream_bytes},
           {"unread", s.stats.unread_bytes}}},
         {"problems_total", s.problems_total}};
  if (s.header.present) {
    j["header"] = {{"version", s.header.version},
                   {"build_hash", s.header.build_hash},
                   {"build_date", s.header.build_date},
                   {"tag", s.header.tag},
                   {"os_name", s.header.os_name},
                   {"os_version", s.header.os_version},
                   {"sensor_family", s.header.sensor_family},
                   {"sensor_type", to_string(s.header.sensor_type)}};
  }
  if (s.start_time) j["start_time_local"] = s.start_time->iso8601();
  if (s.device) {
    j["device"] = {{"device_type", s.device->device_type},
                   {"device_revision", s.device->device_revision},
                   {"firmware", std::to_string(s.device->firmware_version_major) + "." +
                                    std::to_string(s.device->firmware_version_minor) + "." +
                                    std::to_string(s.device->firmware_version_patch)}};
  }
  if (s.ping360_profiles > 0 || s.ping360_bad_profiles > 0) {
    json p{{"profiles", s.ping360_profiles},
           {"bad_profiles", s.ping360_bad_profiles},
           {"distinct_angles", s.distinct_angles},
           {"angle_steps_grad", histogram_json(s.angle_steps_grad)},
           {"samples", histogram_json(s.samples)},
           {"sample_period_ticks", histogram_json(s.sample_period_ticks)},
           {"frequency_khz", histogram_json(s.frequency_khz)},
           {"gain_setting", histogram_json(s.gain_setting)},
           {"transmit_duration_us", histogram_json(s.transmit_duration_us)},
           {"range_mm", histogram_json(s.range_mm)},
           {"speed_of_sound_m_s", c}};
    p["full_turn"] = s.full_turn;
    if (s.sector_start_grad) p["sector_start_grad"] = *s.sector_start_grad;
    if (s.sector_end_grad) p["sector_end_grad"] = *s.sector_end_grad;
    if (s.typical_step_grad) p["typical_step_grad"] = *s.typical_step_grad;
    if (s.angle_min_grad) p["angle_min_grad"] = *s.angle_min_grad;
    if (s.angle_max_grad) p["angle_max_grad"] = *s.angle_max_grad;
    j["ping360"] = p;
  }
  if (s.ping1d_readings > 0) {
    json p{{"readings", s.ping1d_readings}, {"confidence_mean_pct", s.ping1d_confidence_mean_pct}};
    if (s.ping1d_distance_min_m) p["distance_min_m"] = *s.ping1d_distance_min_m;
    if (s.ping1d_distance_max_m) p["distance_max_m"] = *s.ping1d_distance_max_m;
    if (s.ping1d_speed_of_sound_m_s) p["speed_of_sound_m_s"] = *s.ping1d_speed_of_sound_m_s;
    j["ping1d"] = p;
  }
  json problems = json::array();
  for (const auto& e : s.problems) problems.push_back(problem_json(e));
  j["problems"] = problems;
  return j;
}

void print_text(std::ostream& out, const LogSummary& s, std::size_t max_problems) {
  out << s.file.string() << "\n";
  out << "  format      "
      << (s.header.present ? "Ping Viewer sensor log v1" : "Ping Viewer sensor log (headerless)") << ", "
      << s.stats.file_size << " bytes, " << s.stats.records << " records\n";
  if (s.header.present) {
    out << "  written by  Ping Viewer " << (s.header.tag.empty() ? "(untagged)" : s.header.tag) << " build "
        << s.header.build_hash << " (" << s.header.build_date << ") on " << s.header.os_name << " ["
        << s.header.os_version << "]\n";
    out << "  sensor      " << to_string(s.header.sensor_type) << " (family " << s.header.sensor_family
        << ")\n";
  }
  if (s.device) {
    out << "  device      type " << int{s.device->device_type} << " revision "
        << int{s.device->device_revision} << " firmware " << int{s.device->firmware_version_major} << "."
        << int{s.device->firmware_version_minor} << "." << int{s.device->firmware_version_patch} << "\n";
  }
  if (s.start_time)
    out << "  started     " << s.start_time->iso8601() << " (local time, from the file name)\n";
  out << "  duration    " << s.duration_s << " s\n";
  out << "  messages   ";
  for (const auto& [id, n] : s.stats.frames_by_id)
    out << " " << io::ping::message_name(id) << " [" << id << "]: " << n << ";";
  out << "\n";
  if (s.ping360_profiles > 0) {
    const auto step = s.typical_step_grad;
    out << "  ping360     " << s.ping360_profiles << " profiles";
    if (s.ping360_bad_profiles) out << " (+" << s.ping360_bad_profiles << " unusable)";
    if (s.full_turn) {
      out << ", full turns";
    } else {
      out << ", sector " << *s.sector_start_grad << ".." << *s.sector_end_grad << " grad";
    }
    out << " (" << s.distinct_angles << " of " << io::ping::kPing360GradPerTurn << " head positions)";
    if (step) out << ", step " << *step << " grad (" << std::abs(*step) * 0.9 << " deg)";
    out << "\n";
    out << "    steps            " << histogram_text(s.angle_steps_grad, " grad") << "\n";
    out << "    samples/ping     " << histogram_text(s.samples) << "\n";
    out << "    sample period    " << histogram_text(s.sample_period_ticks, " ticks")
        << "  (1 tick = " << kTicksToUs << " us)\n";
    out << "    frequency        " << histogram_text(s.frequency_khz, " kHz") << "\n";
    out << "    gain setting     " << histogram_text(s.gain_setting) << "\n";
    out << "    transmit         " << histogram_text(s.transmit_duration_us, " us") << "\n";
    out << "    implied range    " << histogram_text(s.range_mm, " mm") << "\n";
  }
  if (s.ping1d_readings > 0) {
    out << "  ping1d      " << s.ping1d_readings << " readings, distance " << *s.ping1d_distance_min_m << ".."
        << *s.ping1d_distance_max_m << " m, mean confidence " << s.ping1d_confidence_mean_pct << " %\n";
  }
  out << "  problems    " << s.problems_total << " (checksum failures " << s.stats.checksum_failures
      << ", undecodable frames " << s.stats.decode_failures << ", bytes skipped " << s.stats.bytes_skipped
      << ")\n";
  out << "  bytes       " << s.stats.header_bytes << " header, " << s.stats.framing_bytes
      << " record framing, " << s.stats.stream_bytes << " sensor data, " << s.stats.unread_bytes
      << " in no record\n";
  for (std::size_t i = 0; i < s.problems.size() && i < max_problems; ++i) {
    out << "    " << io::to_string(s.problems[i]) << "\n";
  }
  if (s.problems_total > max_problems)
    out << "    ... " << (s.problems_total - max_problems) << " more (use --json)\n";
}

json tlog_json(const io::mavlink::TlogSummary& s) {
  json counts = json::object(), names = json::object();
  for (const auto& [id, m] : s.messages) {
    counts[std::to_string(id)] = m.count;
    names[std::to_string(id)] = m.name;
  }
  json j{{"file", s.file.string()},
         {"format", "MAVLink telemetry log (.tlog)"},
         {"counts", counts},
         {"message_names", names},
         {"duration_s", s.duration_s},
         {"problems_total", s.problems_total},
         {"depth_samples", s.depth_samples},
         {"attitude_samples", s.attitude_samples}};
  if (s.first_t_s) j["first_unix_s"] = *s.first_t_s;
  if (s.last_t_s) j["last_unix_s"] = *s.last_t_s;
  if (s.depth_min_m) j["depth_min_m"] = *s.depth_min_m;
  if (s.depth_max_m) j["depth_max_m"] = *s.depth_max_m;
  json sources = json::array();
  for (const auto& [ids, n] : s.sources)
    sources.push_back({{"sysid", ids.first}, {"compid", ids.second}, {"frames", n}});
  j["sources"] = sources;
  json problems = json::array();
  for (const auto& e : s.problems) problems.push_back(problem_json(e));
  j["problems"] = problems;
  return j;
}

void print_tlog_text(std::ostream& out, const io::mavlink::TlogSummary& s, std::size_t max_problems) {
  out << s.file.string() << "\n";
  out << "  format      MAVLink telemetry log (.tlog)\n";
  out << "  duration    " << s.duration_s << " s";
  if (s.first_t_s)
    out << " from Unix time " << std::fixed << std::setprecision(3) << *s.first_t_s << std::defaultfloat;
  out << "\n  messages   ";
  for (const auto& [id, m] : s.messages) out << " " << m.name << " [" << id << "]: " << m.count << ";";
  out << "\n";
  if (s.depth_samples > 0) {
    out << "  depth       " << s.depth_samples << " samples, " << *s.depth_min_m << ".." << *s.depth_max_m
        << " m\n";
  }
  out << "  problems    " << s.problems_total << "\n";
  for (std::size_t i = 0; i < s.problems.size() && i < max_problems; ++i) {
    out << "    " << io::to_string(s.problems[i]) << "\n";
  }
}

// The recordings directly in a folder, by content, in name order.
std::vector<std::filesystem::path> recordings_in(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
    std::error_code link;
    if (e.is_regular_file(link) && io::recording_kind(e.path()) != io::RecordingKind::Unknown)
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

json session_json(const io::Session& s) {
  json j{{"folder", s.folder.string()},     {"format", "pipescan session folder"},
         {"described", s.described},        {"pipe_id", s.metadata.pipe_id},
         {"material", s.metadata.material}, {"date", s.metadata.date},
         {"location", s.metadata.location}, {"counts", json::object()},
         {"problems", json::array()}};
  if (s.metadata.nominal_diameter_m) j["nominal_diameter_m"] = *s.metadata.nominal_diameter_m;
  if (s.ping360) j["ping360"] = s.ping360->string();
  if (s.ping1d) j["ping1d"] = s.ping1d->string();
  if (s.telemetry) j["telemetry"] = s.telemetry->string();
  j["warnings"] = s.warnings;
  return j;
}

}  // namespace

Command add_info_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> logs;
    bool json = false;
    double speed_of_sound_m_s = io::ping::kDefaultSpeedOfSound_m_s;
    std::size_t max_problems = 20;
    SpoolLimits spool;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cli =
      app.add_subcommand("info",
                         "Summarise recordings: Ping Viewer sensor logs (.bin: header, message counts, "
                         "duration, Ping360 angles and\n"
                         "settings, Ping1D readings), MAVLink telemetry logs (.tlog) and session folders "
                         "(each of their files), with\n"
                         "every parse problem and its byte offset. Files are recognised by content, not by "
                         "extension. Exit status\n"
                         "0 when every input was readable, 1 when one was not (with a one-line reason).");
  cli->add_option("logs", args->logs, "Ping Viewer logs, .tlog files or session folders")
      ->required()
      ->check(log_input());
  cli->add_flag("--json", args->json, "Print a JSON array, one object per file");
  cli->add_option("--speed-of-sound", args->speed_of_sound_m_s,
                  "Speed of sound (m/s) for the implied Ping360 range; it is not in the log")
      ->capture_default_str()
      ->check(finite_in(io::ping::kMinSpeedOfSound_m_s, io::ping::kMaxSpeedOfSound_m_s));
  cli->add_option("--max-problems", args->max_problems, "Problems listed per file in the text output")
      ->capture_default_str();
  add_spool_options(*cli, args->spool);
  auto run = [args]() {
    InputSpool spool(args->spool);
    if (!spool.take_all(args->logs, "pipescan info: ")) return 1;
    int status = 0;
    json all = json::array();
    io::pingviewer::LogSummaryOptions options;
    options.speed_of_sound_m_s = args->speed_of_sound_m_s;
    auto fail = [&](const std::string& input, const io::IoError& error) {
      std::cerr << "pipescan info: " << input << ": " << io::to_string(error) << "\n";
      if (args->json) {
        all.push_back({{"file", input},
                       {"error", io::to_string(error)},
                       {"counts", json::object()},
                       {"problems", json::array({problem_json(error)})}});
      }
      status = 1;
    };
    // One file, by content: a Ping Viewer log, a .tlog, or neither.
    auto one_file = [&](const std::string& log) {
      if (io::recording_kind(log) == io::RecordingKind::Tlog) {
        auto summary = io::mavlink::summarize_tlog(log);
        if (!summary) return fail(log, summary.error());
        if (args->json) {
          all.push_back(tlog_json(*summary));
        } else {
          print_tlog_text(std::cout, *summary, args->max_problems);
        }
        return;
      }
      auto summary = io::pingviewer::summarize_log(log, options);
      if (!summary) return fail(log, summary.error());
      // Damage and not one intact message: a log nothing can use is a failure, not a description.
      const auto& st = summary->stats;
      if (st.frames_by_id.empty() && st.unread_bytes + st.bytes_skipped > 0) {
        std::cerr << "pipescan info: " << log << ": no intact message in " << st.file_size << " bytes\n";
        status = 1;
      }
      if (args->json) {
        all.push_back(summary_json(*summary, args->speed_of_sound_m_s));
      } else {
        print_text(std::cout, *summary, args->max_problems);
      }
    };
    for (const auto& input : args->logs) {
      if (!std::filesystem::is_directory(input)) {
        one_file(input);
        continue;
      }
      auto session = io::read_session(input);
      if (!session && !std::filesystem::exists(std::filesystem::path(input) / io::kSessionFileName)) {
        // Not one session (two Ping360 logs, none): say why, then describe each recording in it.
        std::cerr << "pipescan info: " << io::to_string(session.error()) << "; its recordings follow\n";
        for (const auto& file : recordings_in(input)) one_file(file.string());
        continue;
      }
      if (!session) {
        fail(input, session.error());
        continue;
      }
      if (args->json) {
        all.push_back(session_json(*session));
      } else {
        std::cout << session->folder.string() << "\n  session     "
                  << (session->described ? "described by session.toml"
                                         : "found by content (no session.toml)");
        if (!session->metadata.pipe_id.empty()) std::cout << ", pipe " << session->metadata.pipe_id;
        std::cout << "\n";
        for (const auto& w : session->warnings) std::cout << "  warning     " << w << "\n";
      }
      for (const auto& file : {session->ping360, session->ping1d, session->telemetry}) {
        if (file) one_file(file->string());
      }
    }
    if (args->json) std::cout << all.dump(2) << "\n";
    return status;
  };
  return {cli, run};
}

}  // namespace pipescan::app
