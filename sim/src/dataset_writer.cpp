#include "pipescan/sim/dataset_writer.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <variant>

#include "detail/option_text.h"
#include "pipescan/io/mavlink/messages.h"
#include "pipescan/io/mavlink/telemetry_units.h"
#include "pipescan/io/mavlink/tlog_record.h"
#include "pipescan/io/mavlink/tlog_writer.h"
#include "pipescan/io/output/output_file.h"
#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/pingviewer/log_writer.h"
#include "pipescan/io/session/session_folder.h"
#include "pipescan/sim/simulation_config.h"
#include "pipescan/sim/truth_tables.h"
#include "pipescan/sim/vehicle/autopilot_telemetry.h"

namespace pipescan::sim {

namespace {

// Device ids and identities as the real sensors send them (research/ping-formats.md §1-2): every
// real Ping360 frame carries src 2 and device_information [2, 67, 3, 1, 1, 0]. No Ping1D log is
// public; we use src 1 and a Ping1D revision 1, firmware 3.29.0.
constexpr std::uint8_t kPing360SrcId = 2;
constexpr std::uint8_t kPing1dSrcId = 1;
constexpr io::ping::DeviceInformation kPing360Info{2, 67, 3, 1, 1, 0};
constexpr io::ping::DeviceInformation kPing1dInfo{1, 1, 3, 29, 0, 0};
// Ping Viewer's Ping1D session asks for speed_of_sound now and then; once a second here.
constexpr double kSpeedOfSoundInterval_s = 1.0;
// telemetry.tlog: ArduSub's vehicle ids (sysid 1, the autopilot compid 1, which TelemetryConverter
// listens to by default) and one HEARTBEAT a second, as the autopilot sends it.
constexpr std::uint8_t kVehicleSysId = 1;
constexpr double kHeartbeatInterval_s = 1.0;

std::string num(double v) { return truth_number(v); }

// The three messages ArduSub streams that the timeline uses, for one nav sample: SCALED_PRESSURE2
// (the Bar30, hPa), ATTITUDE (rad, NED) and RAW_IMU (ArduPilot's scaled mG and mrad/s, FRD: the
// specific force of the vehicle's motion with the accelerometer's noise and bias).
io::Result<void> write_nav_telemetry(io::mavlink::TlogWriter& tlog, std::uint8_t& seq,
                                     std::uint64_t timestamp_us, double t_s, const NavSample& s) {
  namespace mav = io::mavlink;
  auto header = [&]() {
    mav::FrameHeader h;
    h.seq = seq++;
    h.sysid = kVehicleSysId;
    h.compid = mav::mav_component::kAutopilot1;
    return h;
  };
  if (auto ok = tlog.write(timestamp_us, scaled_pressure2_of(t_s, s), header()); !ok) return ok;
  if (auto ok = tlog.write(timestamp_us, attitude_of(t_s, s), header()); !ok) return ok;
  return tlog.write(timestamp_us, raw_imu_of(t_s, s), header());
}

io::Result<void> write_heartbeat(io::mavlink::TlogWriter& tlog, std::uint8_t& seq,
                                 std::uint64_t timestamp_us) {
  namespace mav = io::mavlink;
  mav::Heartbeat hb;
  hb.type = mav::mav_type::kSubmarine;
  hb.autopilot = mav::mav_autopilot::kArdupilotmega;
  hb.base_mode = mav::mav_mode_flag::kCustomModeEnabled | mav::mav_mode_flag::kStabilizeEnabled |
                 mav::mav_mode_flag::kSafetyArmed;
  hb.custom_mode = mav::sub_mode::kAltHold;
  hb.system_status = mav::mav_state::kActive;
  mav::FrameHeader h;
  h.seq = seq++;
  h.sysid = kVehicleSysId;
  h.compid = mav::mav_component::kAutopilot1;
  return tlog.write(timestamp_us, hb, h);
}

// scenario.json: the options (to_json) plus where the recording sits on the Unix clock.
std::string scenario_json(const SimulationOptions& options) {
  auto root = nlohmann::ordered_json::parse(to_json(options));
  nlohmann::ordered_json recording;
  recording["start_unix_s"] = kRecordingStartUnix_s;
  recording["start_utc"] = kRecordingStartUtc;
  recording["ping_viewer_logs"] = "record times are seconds since start_unix_s";
  recording["telemetry"] = "telemetry.tlog: Unix time in us = (start_unix_s + t_s) * 1e6";
  root["recording"] = recording;
  return root.dump(2) + "\n";
}

// session.toml: the pipe's diameter, the clock and the true stations, so that inspect and report
// measure a simulated session as its own; the logs are found by content (a copy may drop one).
io::Result<void> write_session_file(const std::filesystem::path& out_dir, const SimulationOptions& options) {
  io::Session session;
  session.folder = out_dir;
  session.metadata.nominal_diameter_m = 2.0 * options.pipe.radius_m;
  session.metadata.notes = "simulated by pipescan simulate (scenario.json)";
  session.metadata.speed_of_sound_m_s = options.speed_of_sound_m_s;
  session.metadata.start_unix_s = kRecordingStartUnix_s;
  session.station_table = out_dir / "truth_pings.csv";
  session.station_note = "the simulator's ground truth: the vehicle's true along-pipe position";
  return io::write_session(session);
}

constexpr const char* kTruthNavHeader =
    "index,time_s,depth_m,pressure_pa,roll_rad,pitch_rad,yaw_rad,gyro_x_rad_s,gyro_y_rad_s,"
    "gyro_z_rad_s,true_depth_m,true_roll_rad,true_pitch_rad,true_yaw_rad,true_gyro_x_rad_s,"
    "true_gyro_y_rad_s,true_gyro_z_rad_s,x_m,y_m,z_m\n";

std::string ping360_row(const Ping360Event& p) {
  return truth_ping360_row(p.index, p.t_s, p.device.angle, p.truth, p.pose, p.centre_body_m);
}

std::string nav_row(const NavEvent& n) {
  const NavSample& s = n.sample;
  std::string row = std::to_string(n.index);
  for (double v :
       {n.t_s, s.depth_m, s.pressure_pa, s.roll_rad, s.pitch_rad, s.yaw_rad, s.gyro_frd_rad_s.x(),
        s.gyro_frd_rad_s.y(), s.gyro_frd_rad_s.z(), s.true_depth_m, n.pose.roll_rad, n.pose.pitch_rad,
        n.pose.yaw_rad, n.pose.rates_frd_rad_s.x(), n.pose.rates_frd_rad_s.y(), n.pose.rates_frd_rad_s.z(),
        n.pose.position_world_m.x(), n.pose.position_world_m.y(), n.pose.position_world_m.z()})
    row += "," + num(v);
  return row + "\n";
}

// The ground truth as CSV text, one table per sensor, filled event by event.
struct TruthTables {
  std::string pings = kTruthPingsHeader;
  std::string ping1d = kTruthPing1dHeader;
  std::string nav = kTruthNavHeader;
};

struct DatasetLogs {
  io::pingviewer::LogWriter ping360, ping1d;
  io::mavlink::TlogWriter tlog;
};

// Creates ping360.bin, ping1d.bin and telemetry.tlog in that order, adding each path to `files`.
io::Result<DatasetLogs> create_logs(const std::filesystem::path& out_dir,
                                    std::vector<std::filesystem::path>& files) {
  using io::pingviewer::LogWriter;
  using io::pingviewer::SensorType;
  const auto path = [&](const char* name) {
    files.push_back(out_dir / name);
    return files.back();
  };
  auto ping360_log = LogWriter::create(path("ping360.bin"), simulator_log_header(SensorType::Ping360));
  if (!ping360_log) return tl::unexpected(ping360_log.error());
  auto ping1d_log = LogWriter::create(path("ping1d.bin"), simulator_log_header(SensorType::Ping1D));
  if (!ping1d_log) return tl::unexpected(ping1d_log.error());
  auto tlog = io::mavlink::TlogWriter::create(path("telemetry.tlog"));
  if (!tlog) return tl::unexpected(tlog.error());
  return DatasetLogs{std::move(*ping360_log), std::move(*ping1d_log), std::move(*tlog)};
}

// Writes the events to the logs and the truth tables, keeping the schedules of the periodic
// messages (HEARTBEAT, the Ping1D's speed of sound) and the tlog's sequence number.
class EventRecorder {
 public:
  EventRecorder(DatasetLogs& logs, const SimulationOptions& options, const PipeModel& pipe,
                TruthTables& truth, DatasetSummary& summary)
      : logs_(logs),
        pipe_(pipe),
        truth_(truth),
        summary_(summary),
        device_c_mm_s_(
            static_cast<std::uint32_t>(std::lround(options.ping1d.device_speed_of_sound_m_s * 1000.0))) {
    frame_.reserve(2048);
  }

  // Each sensor's device_information, at t = 0 as on connection.
  io::Result<void> write_identities() {
    if (auto ok = write_message(logs_.ping360, 0.0, kPing360Info, kPing360SrcId); !ok) return ok;
    return write_message(logs_.ping1d, 0.0, kPing1dInfo, kPing1dSrcId);
  }

  io::Result<void> record(const SimEvent& event) {
    if (const auto* p = std::get_if<Ping360Event>(&event)) return record_ping360(*p);
    if (const auto* r = std::get_if<Ping1dEvent>(&event)) return record_ping1d(*r);
    if (const auto* n = std::get_if<NavEvent>(&event)) return record_nav(*n);
    return {};
  }

  io::Result<void> close() {
    if (auto ok = logs_.ping360.close(); !ok) return ok;
    if (auto ok = logs_.ping1d.close(); !ok) return ok;
    return logs_.tlog.close();
  }

 private:
  io::Result<void> write_message(io::pingviewer::LogWriter& log, double t_s, const io::ping::Message& m,
                                 std::uint8_t src) {
    frame_.clear();
    io::ping::append_encoded(frame_, m, src, 0);
    return log.write_record(t_s, frame_);
  }

  io::Result<void> record_ping360(const Ping360Event& p) {
    if (auto ok = write_message(logs_.ping360, p.t_s, p.device, kPing360SrcId); !ok) return ok;
    truth_.pings += ping360_row(p);
    ++summary_.ping360_pings;
    return {};
  }

  io::Result<void> record_ping1d(const Ping1dEvent& r) {
    if (r.t_s >= next_speed_of_sound_s_) {
      if (auto ok =
              write_message(logs_.ping1d, r.t_s, io::ping::Ping1dSpeedOfSound{device_c_mm_s_}, kPing1dSrcId);
          !ok)
        return ok;
      next_speed_of_sound_s_ += kSpeedOfSoundInterval_s;
    }
    if (auto ok = write_message(logs_.ping1d, r.t_s, r.device, kPing1dSrcId); !ok) return ok;
    truth_.ping1d += truth_ping1d_row(r.index, r.t_s, r.truth, r.device.distance, r.pose,
                                      centre_offset_body_m(pipe_, r.pose));
    ++summary_.ping1d_readings;
    return {};
  }

  io::Result<void> record_nav(const NavEvent& n) {
    truth_.nav += nav_row(n);
    ++summary_.nav_samples;
    const std::uint64_t stamp_us = io::mavlink::tlog_timestamp_us(kRecordingStartUnix_s + n.t_s);
    if (n.t_s >= next_heartbeat_s_) {
      if (auto ok = write_heartbeat(logs_.tlog, tlog_seq_, stamp_us); !ok) return ok;
      next_heartbeat_s_ += kHeartbeatInterval_s;
    }
    return write_nav_telemetry(logs_.tlog, tlog_seq_, stamp_us, n.t_s, n.sample);
  }

  DatasetLogs& logs_;
  const PipeModel& pipe_;
  TruthTables& truth_;
  DatasetSummary& summary_;
  const std::uint32_t device_c_mm_s_;  // the Ping1D's configured speed of sound, mm/s
  std::vector<std::uint8_t> frame_;    // one encoded message, reused
  std::uint8_t tlog_seq_ = 0;
  double next_heartbeat_s_ = 0.0;
  double next_speed_of_sound_s_ = 0.0;
};

}  // namespace

io::pingviewer::LogHeader simulator_log_header(io::pingviewer::SensorType sensor) {
  io::pingviewer::LogHeader h = io::pingviewer::pipescan_log_header(sensor, "sim");
  h.os_name = "pipescan simulator";  // as the bundled datasets were written
  return h;
}

io::Result<DatasetSummary> write_dataset(const SimulationOptions& options,
                                         const std::filesystem::path& out_dir) {
  Simulation sim(options);  // throws on invalid options
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec)
    return tl::unexpected(io::file_error(out_dir, "sim.dataset", "cannot create the folder", ec.value()));

  DatasetSummary summary;
  auto logs = create_logs(out_dir, summary.files);
  if (!logs) return tl::unexpected(logs.error());
  TruthTables truth;
  EventRecorder recorder(*logs, options, sim.pipe(), truth, summary);
  if (auto ok = recorder.write_identities(); !ok) return tl::unexpected(ok.error());
  while (auto event = sim.next()) {
    if (auto ok = recorder.record(*event); !ok) return tl::unexpected(ok.error());
  }
  if (auto ok = recorder.close(); !ok) return tl::unexpected(ok.error());

  const DefectFiles defects = defect_files(options.pipe, sim.pipe().defects());
  const std::pair<const char*, std::string> texts[] = {
      {"truth_pings.csv", truth.pings}, {"truth_ping1d.csv", truth.ping1d},
      {"truth_nav.csv", truth.nav},     {"defects.csv", defects.csv},
      {"defects.json", defects.json},   {"scenario.json", scenario_json(options)}};
  for (const auto& [name, text] : texts) {
    summary.files.push_back(out_dir / name);
    if (auto ok = io::write_file(summary.files.back(), text); !ok) return tl::unexpected(ok.error());
  }
  summary.files.push_back(out_dir / io::kSessionFileName);
  if (auto ok = write_session_file(out_dir, options); !ok) return tl::unexpected(ok.error());
  return summary;
}

}  // namespace pipescan::sim
