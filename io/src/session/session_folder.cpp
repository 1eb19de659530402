#include "pipescan/io/session/session_folder.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <variant>

#include "pipescan/io/config/config_file.h"
#include "pipescan/io/mavlink/tlog_reader.h"
#include "pipescan/io/output/output_file.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::io {
namespace {

constexpr std::size_t kHeadBytes = 512;  // enough for a Ping Viewer header and a few tlog records
constexpr int kSniffItems = 256;         // messages (or problems) read to tell a headerless log's sensor

std::vector<std::uint8_t> head_of(const std::filesystem::path& file) {
  std::vector<std::uint8_t> head(kHeadBytes);
  std::ifstream in(file, std::ios::binary);
  in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out.push_back('\\');
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out.push_back(c);
  }
  return out + "\"";
}

// A value outside [low, high] (NaN included) is an error naming the key.
void check_range(ConfigSection& section, const char* key, const std::optional<double>& value, double low,
                 double high, const char* unit) {
  if (!value || (*value >= low && *value <= high)) return;
  std::ostringstream what;
  what << key << " = " << *value << ": must lie in [" << low << ", " << high << "] " << unit;
  section.add_errors({what.str()});
}

// A log without a readable header is known by the sensor its first messages come from.
RecordingKind kind_by_content(pingviewer::LogReader& reader) {
  for (int k = 0; k < kSniffItems; ++k) {
    auto item = reader.next();
    if (!item) break;
    if (!*item) continue;
    const ping::Message& m = (*item)->message;
    if (std::holds_alternative<ping::Ping360DeviceData>(m) ||
        std::holds_alternative<ping::Ping360AutoDeviceData>(m))
      return RecordingKind::Ping360Log;
    if (std::holds_alternative<ping::Ping1dDistanceSimple>(m) ||
        std::holds_alternative<ping::Ping1dDistance>(m) || std::holds_alternative<ping::Ping1dProfile>(m))
      return RecordingKind::Ping1dLog;
  }
  return RecordingKind::PingViewerLogOtherSensor;
}

}  // namespace

RecordingKind recording_kind(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return RecordingKind::Unknown;
  const auto head = head_of(file);
  const bool intact_start = pingviewer::LogReader::recognises(head);
  if (!intact_start && mavlink::TlogReader::recognises(head)) return RecordingKind::Tlog;
  auto reader = pingviewer::LogReader::open(file);  // a damaged header is searched past
  if (!reader) return RecordingKind::Unknown;
  switch ((*reader)->header().sensor_type) {
    case pingviewer::SensorType::Ping360:
      return RecordingKind::Ping360Log;
    case pingviewer::SensorType::Ping1D:
      return RecordingKind::Ping1dLog;
    default:
      return kind_by_content(**reader);
  }
}

Result<Session> read_session(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    return tl::unexpected(file_error(folder, "session", "not a folder"));
  }
  Session session;
  session.folder = std::filesystem::absolute(folder);
  const auto described = folder / kSessionFileName;
  if (std::filesystem::exists(described)) {
    auto config = ConfigFile::load(described);
    if (!config) return tl::unexpected(config.error());
    session.described = true;
    ConfigSection s = config->section("session");
    int version = kSessionFormatVersion;
    s.read("format_version", version);
    if (version != kSessionFormatVersion) {
      return tl::unexpected(IoError{described, kWholeFile, std::nullopt, "session.format_version",
                                    "= " + std::to_string(version) + ", this reader knows version 1"});
    }
    s.read("pipe_id", session.metadata.pipe_id);
    s.read("nominal_diameter_m", session.metadata.nominal_diameter_m);
    s.read("material", session.metadata.material);
    s.read("date", session.metadata.date);
    s.read("location", session.metadata.location);
    s.read("notes", session.metadata.notes);
    check_range(s, "nominal_diameter_m", session.metadata.nominal_diameter_m, kMinPipeDiameter_m,
                kMaxPipeDiameter_m, "m");
    ConfigSection files = config->section("session.files");
    std::string ping360, ping1d, telemetry;
    files.read("ping360", ping360);
    files.read("ping1d", ping1d);
    files.read("telemetry", telemetry);
    ConfigSection sonar = config->section("session.sonar");
    sonar.read("speed_of_sound_m_s", session.metadata.speed_of_sound_m_s);
    check_range(sonar, "speed_of_sound_m_s", session.metadata.speed_of_sound_m_s, ping::kMinSpeedOfSound_m_s,
                ping::kMaxSpeedOfSound_m_s, "m/s");
    ConfigSection clock = config->section("session.clock");
    clock.read("start_unix_s", session.metadata.start_unix_s);
    if (session.metadata.start_unix_s && !(*session.metadata.start_unix_s >= 0.0))
      clock.add_errors({"session.clock.start_unix_s = " + std::to_string(*session.metadata.start_unix_s) +
                        ": must be a Unix time >= 0"});
    ConfigSection stations = config->section("session.stations");
    std::string station_table;
    stations.read("table", station_table);
    stations.read("source", session.station_note);
    std::vector<std::string> errors = config->unknown_tables(
        {"session", "session.files", "session.sonar", "session.clock", "session.stations"});  // [Session]
    for (const ConfigSection* section : {&s, &files, &sonar, &clock, &stations}) {
      for (auto& e : section->errors()) errors.push_back(std::move(e));
    }
    if (!errors.empty()) return tl::unexpected(located_message(errors.front()));
    auto resolve = [&](const std::string& name, std::optional<std::filesystem::path>& out,
                       const char* field) -> Result<void> {
      if (name.empty()) return {};
      const auto path = session.folder / name;
      if (!std::filesystem::exists(path)) {
        return tl::unexpected(IoError{described, kWholeFile, std::nullopt,
                                      std::string("session.") + field,
                                      "\"" + name + "\" does not exist in the folder"});
      }
      out = path;
      return {};
    };
    if (auto ok = resolve(ping360, session.ping360, "files.ping360"); !ok) return tl::unexpected(ok.error());
    if (auto ok = resolve(ping1d, session.ping1d, "files.ping1d"); !ok) return tl::unexpected(ok.error());
    if (auto ok = resolve(telemetry, session.telemetry, "files.telemetry"); !ok) return tl::unexpected(ok.error());
    if (auto ok = resolve(station_table, session.station_table, "stations.table"); !ok) return tl::unexpected(ok.error());
    if (session.ping360) return session;
  }
  // By content, in name order so that the choice is reproducible.
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    std::error_code dangling;  // a broken link is no log, and no reason to fail
    if (entry.is_regular_file(dangling)) files.push_back(entry.path());
  }
  if (ec) return tl::unexpected(file_error(folder, "session", "cannot read the folder", ec.value()));
  std::sort(files.begin(), files.end());
  // Two logs for one role are an error: which one was meant is the user's choice, never ours. A role
  // that session.toml names is that choice: other logs of its kind are not contested.
  std::string twice;
  struct Role {
    std::optional<std::filesystem::path>& slot;
    const char* what;
    bool named;  // by session.toml
  };
  std::array<Role, 3> roles{{{session.ping360, "Ping360", session.ping360.has_value()},
                             {session.ping1d, "Ping1D", session.ping1d.has_value()},
                             {session.telemetry, "telemetry", session.telemetry.has_value()}}};
  auto take = [&](Role& role, const std::filesystem::path& file) {
    if (role.named) return;
    if (!role.slot) {
      role.slot = std::filesystem::absolute(file);
    } else if (twice.empty()) {
      twice = std::string("two ") + role.what + " logs, " + role.slot->filename().string() + " and " +
              file.filename().string() + ": name one in session.toml's [session.files], or give the logs";
    }
  };
  for (const auto& file : files) {
    if (file.filename() == kSessionFileName) continue;
    switch (recording_kind(file)) {
      case RecordingKind::Ping360Log:
        take(roles[0], file);
        break;
      case RecordingKind::Ping1dLog:
        take(roles[1], file);
        break;
      case RecordingKind::Tlog:
        take(roles[2], file);
        break;
      default:  // a log may hide behind its rights
        if (const std::string why = unreadable_reason(file); !why.empty())
          session.warnings.push_back(file.filename().string() + " cannot be read: " + why);
        break;
    }
  }
  if (!twice.empty()) return tl::unexpected(file_error(folder, "session", twice));
  if (!session.ping360) {
    std::string why = "no Ping360 log in the folder";
    for (const auto& w : session.warnings) why += "; " + w;
    return tl::unexpected(file_error(folder, "session", why));
  }
  return session;
}

Result<void> write_session(const Session& session) {
  const SessionMetadata& m = session.metadata;
  auto rel = [&](const std::optional<std::filesystem::path>& p) {
    return p ? p->lexically_relative(session.folder).generic_string() : std::string();
  };
  return write_file_with(session.folder / kSessionFileName, [&](std::ostream& out) {
    out << "# pipescan session: one inspection's recordings (docs/formats.md, \"Session folders\").\n";
    out << "[session]\nformat_version = " << kSessionFormatVersion << "\n";
    out << "pipe_id = " << toml_string(m.pipe_id) << "\n";
    if (m.nominal_diameter_m) out << "nominal_diameter_m = " << *m.nominal_diameter_m << "\n";
    out << "material = " << toml_string(m.material) << "\ndate = " << toml_string(m.date) << "\n";
    out << "location = " << toml_string(m.location) << "\nnotes = " << toml_string(m.notes) << "\n";
    out << "\n[session.files]\n";
    if (session.ping360) out << "ping360 = " << toml_string(rel(session.ping360)) << "\n";
    if (session.ping1d) out << "ping1d = " << toml_string(rel(session.ping1d)) << "\n";
    if (session.telemetry) out << "telemetry = " << toml_string(rel(session.telemetry)) << "\n";
    if (m.speed_of_sound_m_s)
      out << "\n[session.sonar]\nspeed_of_sound_m_s = " << *m.speed_of_sound_m_s << "\n";
    if (m.start_unix_s) {
      char text[32];
      std::snprintf(text, sizeof text, "%.3f", *m.start_unix_s);
      out << "\n[session.clock]\nstart_unix_s = " << text << "\n";
    }
    if (session.station_table) {
      out << "\n[session.stations]\ntable = " << toml_string(rel(session.station_table)) << "\n";
      out << "source = " << toml_string(session.station_note) << "\n";
    }
  });
}

}  // namespace pipescan::io
