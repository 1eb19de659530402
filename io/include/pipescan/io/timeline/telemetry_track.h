#pragma once
// A .tlog's navigation samples (depth, attitude, accelerometer) decoded once, in file order, on the tlog's
// own clock (Unix s), held on a record spool (io/spool: flat memory, the samples go to a scratch file): the
// clock alignment's depth series and the timeline's navigation then read the same decoded samples
// instead of parsing the file twice. complete() is false when the file had damage (an IoError from
// the reader): the timeline then reads the file itself, so that the damage is reported where it is.
// Move-only; a const track may be read by several cursors at once.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/mavlink/telemetry_units.h"
#include "pipescan/io/spool/record_spool.h"
#include "pipescan/io/timeline/nav_interpolator.h"

namespace pipescan::io::timeline {

// Depth, attitude or the accelerometer at a time; none for a record that only moves the latest time
// read on.
struct NavTrackSample {
  double t_s = 0.0;  // the tlog's clock
  std::optional<double> depth_m;
  std::optional<AttitudeRad> attitude;
  std::optional<std::array<double, 3>> accel_frd_m_s2;  // specific force
  int imu_instance = 0;
};

// The navigation part of a converted message, or nullopt when it carries none of the three.
std::optional<NavTrackSample> nav_track_sample(const mavlink::TelemetrySample& sample);

class TelemetryTrack {
  struct Packed {  // a sample as spooled (trivially copyable)
    double t_s, depth_m, roll_rad, pitch_rad, yaw_rad;
    std::array<double, 3> accel_frd_m_s2;
    std::uint8_t has_depth, has_attitude, has_accel, imu_instance;
  };

 public:
  // Reads and converts every message of the file with these units. Fails only when it cannot be opened.
  static Result<TelemetryTrack> read(const std::filesystem::path& tlog,
                                     const mavlink::TelemetryUnitsOptions& units);

  const std::filesystem::path& file() const { return file_; }
  const mavlink::TelemetryUnitsOptions& units() const { return units_; }
  bool complete() const { return complete_; }
  std::size_t size() const { return spool_.size(); }

  // Reads the samples in order, a block at a time.
  class Cursor {
   public:
    explicit Cursor(const TelemetryTrack& track) : reader_(track.spool_) {}
    std::optional<NavTrackSample> next();

   private:
    SpoolReader<Packed> reader_;
  };

 private:
  TelemetryTrack(std::filesystem::path file, const mavlink::TelemetryUnitsOptions& units)
      : file_(std::move(file)), units_(units) {}
  static Packed time_only_sample(double t_s);  // a record that only moves the time on

  std::filesystem::path file_;
  mavlink::TelemetryUnitsOptions units_;
  Spool<Packed> spool_;
  bool complete_ = true;
};

}  // namespace pipescan::io::timeline
