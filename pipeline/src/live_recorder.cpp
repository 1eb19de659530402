#include "pipescan/pipeline/live_recorder.h"

#include "pipescan/io/mavlink/tlog_record.h"
#include "pipescan/io/mavlink/tlog_writer.h"
#include "pipescan/io/output/output_file.h"
#include "pipescan/io/pingviewer/log_writer.h"
#include "pipescan/io/session/session_folder.h"

namespace pipescan::pipeline {
namespace {

constexpr double kSyncInterval_s = 1.0;
using io::WriteMode;
using io::pingviewer::LogWriter;
using io::pingviewer::SensorType;

}  // namespace

struct LiveRecorder::Impl {
  LiveRecordOptions options;
  std::optional<LogWriter> ping360, ping1d;
  std::optional<io::mavlink::TlogWriter> tlog;
  std::optional<io::OutputFile> controller;
  std::optional<io::IoError> failure;
  double last_sync_s = 0.0;

  bool ok() const { return !failure; }
  void keep(const io::Result<void>& r) {
    if (!r && !failure) failure = r.error();
  }
};

const char* LiveRecorder::controller_header() {
  return "time_s,state,reason,armed,mode,centre_valid,e_x_m,e_z_m,var_x_m2,var_z_m2,w_x,w_z,depth_m,"
         "height_target_m,forward_enabled,sway,surge,heave,yaw,stick_x,stick_y,stick_z,stick_r,sent,"
         "distance_m,ping360_age_s,ping1d_age_s,telemetry_age_s";
}

io::Result<std::unique_ptr<LiveRecorder>> LiveRecorder::create(const LiveRecordOptions& o) {
  std::error_code ec;
  std::filesystem::create_directories(o.folder, ec);
  if (ec)
    return tl::unexpected(io::file_error(o.folder, "live.record", "cannot create the folder", ec.value()));
  if (std::filesystem::exists(o.folder / io::kSessionFileName))
    return tl::unexpected(
        io::file_error(o.folder, "live.record", "already holds a session; record into a new folder"));
  io::Session s;
  s.folder = o.folder;
  s.metadata.pipe_id = "live";
  s.metadata.nominal_diameter_m = o.pipe_diameter_m;
  s.metadata.notes = "pipescan-live run; controller.csv holds every command cycle";
  // Its distance_m is the loop's dead reckoning: no odometer, but no motion invented either (a hold
  // is no distance). The offline tools take their stations from it.
  s.station_table = o.folder / "controller.csv";
  s.station_note = "pipescan-live's dead reckoning of its forward commands, holds at zero: an estimate";
  s.metadata.speed_of_sound_m_s = o.speed_of_sound_m_s;
  s.metadata.start_unix_s = o.start_unix_s;
  s.ping360 = o.folder / "ping360.bin";
  s.ping1d = o.folder / "ping1d.bin";
  s.telemetry = o.folder / "telemetry.tlog";
  auto impl = std::make_unique<Impl>();
  impl->options = o;
  auto p360 = LogWriter::create(*s.ping360, io::pingviewer::pipescan_log_header(SensorType::Ping360, "live"),
                                WriteMode::Growing);
  if (!p360) return tl::unexpected(p360.error());
  impl->ping360.emplace(std::move(*p360));
  auto p1d = LogWriter::create(*s.ping1d, io::pingviewer::pipescan_log_header(SensorType::Ping1D, "live"),
                               WriteMode::Growing);
  if (!p1d) return tl::unexpected(p1d.error());
  impl->ping1d.emplace(std::move(*p1d));
  auto tlog = io::mavlink::TlogWriter::create(*s.telemetry, WriteMode::Growing);
  if (!tlog) return tl::unexpected(tlog.error());
  impl->tlog.emplace(std::move(*tlog));
  auto csv = io::OutputFile::create_growing(o.folder / "controller.csv");
  if (!csv) return tl::unexpected(csv.error());
  impl->controller.emplace(std::move(*csv));
  impl->controller->stream() << controller_header() << "\n";
  if (auto ok = io::write_session(s); !ok) return tl::unexpected(ok.error());  // last: a session once whole
  return std::unique_ptr<LiveRecorder>(new LiveRecorder(std::move(impl)));
}

LiveRecorder::LiveRecorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LiveRecorder::~LiveRecorder() = default;

void LiveRecorder::ping360_frame(double t_s, std::span<const std::uint8_t> frame) {
  if (impl_->ok()) impl_->keep(impl_->ping360->write_record(t_s, frame));
}
void LiveRecorder::ping1d_frame(double t_s, std::span<const std::uint8_t> frame) {
  if (impl_->ok()) impl_->keep(impl_->ping1d->write_record(t_s, frame));
}
void LiveRecorder::mavlink_frame(double t_s, std::span<const std::uint8_t> frame) {
  if (impl_->ok())
    impl_->keep(
        impl_->tlog->write_frame(io::mavlink::tlog_timestamp_us(impl_->options.start_unix_s + t_s), frame));
}

void LiveRecorder::controller_row(const std::string& line) {
  if (!impl_->ok()) return;
  impl_->controller->stream() << line << "\n";
  if (!impl_->controller->stream())
    impl_->failure =
        io::file_error(impl_->controller->path(), "live.record", impl_->controller->write_failure());
}

void LiveRecorder::tick(double t_s) {
  Impl& s = *impl_;
  if (!s.ok() || t_s - s.last_sync_s < kSyncInterval_s) return;
  s.last_sync_s = t_s;
  for (auto* w : {&s.ping360, &s.ping1d}) s.keep((*w)->sync());
  s.keep(s.tlog->sync());
  s.keep(s.controller->sync());
}

io::Result<void> LiveRecorder::close() {
  Impl& s = *impl_;
  if (s.ok() && s.tlog) {
    for (auto* w : {&s.ping360, &s.ping1d}) s.keep((*w)->close());
    s.keep(s.tlog->close());
    s.keep(s.controller->commit());
    s.tlog.reset();
  }
  if (s.failure) return tl::unexpected(*s.failure);
  return {};
}

const std::optional<io::IoError>& LiveRecorder::failure() const { return impl_->failure; }

}  // namespace pipescan::pipeline
