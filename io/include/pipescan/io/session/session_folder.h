#pragma once
// A session folder: one inspection's recordings in one directory, as pipescan's live module records
// it and as the simulator writes it, described by `session.toml`:
//   [session]            format_version = 1, pipe_id, nominal_diameter_m, material, date, location, notes
//   [session.files]      ping360, ping1d, telemetry: file names relative to the folder
//   [session.sonar]      speed_of_sound_m_s (optional; the Ping360 logs do not hold it)
//   [session.clock]      start_unix_s (optional): the Unix time of the Ping Viewer logs' zero
//   [session.stations]   table, source (optional): stations by time, and what they are
// A folder without session.toml is still a session: its files are found by content (magic bytes,
// never the extension: Ping Viewer logs by their header and sensor type, MAVLink .tlog by its
// records) and the metadata stays empty. Errors name the file and the line.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/io/io_error.h"

namespace pipescan::io {

inline constexpr const char* kSessionFileName = "session.toml";
inline constexpr int kSessionFormatVersion = 1;

// The pipes pipescan inspects: a diver-sized culvert down to a small drain (a radius of 1 cm to 10 m).
inline constexpr double kMinPipeDiameter_m = 0.02, kMaxPipeDiameter_m = 20.0;

struct SessionMetadata {
  std::string pipe_id;
  std::optional<double> nominal_diameter_m;
  std::string material;
  std::string date;  // ISO 8601 date of the inspection
  std::string location;
  std::string notes;
  std::optional<double> speed_of_sound_m_s;
  std::optional<double> start_unix_s;  // what the logs' elapsed times count from, when known
};

struct Session {
  std::filesystem::path folder;
  bool described = false;  // true when session.toml was there
  SessionMetadata metadata;
  std::optional<std::filesystem::path> ping360, ping1d, telemetry;  // absolute paths
  // [session.stations]: a table of (time_s, distance_m) the session knows its stations from, and
  // what they are (a live run's dead reckoning: an estimate).
  std::optional<std::filesystem::path> station_table;
  std::string station_note;
  std::vector<std::string> warnings;  // what the reader noticed but could work with
};

// What kind of recording a file is: a Ping Viewer log's sensor from its header, or (headerless or
// damaged) from its first messages; a .tlog from its first records. Not a regular file: Unknown.
enum class RecordingKind { Unknown, Ping360Log, Ping1dLog, PingViewerLogOtherSensor, Tlog };
RecordingKind recording_kind(const std::filesystem::path& file);

// Reads a folder as a session (session.toml if present, otherwise by content).
Result<Session> read_session(const std::filesystem::path& folder);
// Writes session.toml for the session's metadata and files (file names relative to the folder).
Result<void> write_session(const Session& session);

}  // namespace pipescan::io
