#pragma once
// Station (m along the pipe) of each ping from one chosen source: constant speed from a start time,
// a known pipe length between entry and exit times, an odometer / tether-payout table (t, distance)
// interpolated linearly, or the simulator's ground truth (same table form). Out: a Station with a
// status; times outside what the source knows are flagged (Extrapolated / OutsideTable), never
// silent. name() and description() go into every output. Immutable after construction, thread-safe.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace pipescan::core {

enum class StationSourceKind { ConstantSpeed, KnownLength, Odometer, Truth };

std::string_view to_string(StationSourceKind kind);  // "constant_speed", "known_length", "odometer", "truth"
bool parse(std::string_view text, StationSourceKind& kind);

enum class StationStatus {
  Ok,
  Extrapolated,  // constant speed before its start time, or known length outside [entry, exit]:
                 // the linear model was continued; trust it less
  OutsideTable,  // odometer / truth before the first or after the last sample: the end value is held
  NoData,        // a table source with an empty table: station 0
};

std::string_view to_string(StationStatus status);

struct Station {
  double station_m = 0.0;
  StationStatus status = StationStatus::NoData;
  bool ok() const { return status == StationStatus::Ok; }
};

// One row of an odometer, tether-payout or truth table.
struct DistanceSample {
  double t_s = 0.0;
  double distance_m = 0.0;
};

class StationSource {
 public:
  // Station = start_station_m + speed_m_s (t - start_time_s); start_time_s is the first ping's time.
  // Throws std::invalid_argument unless speed_m_s is finite (negative = reversing) and times finite.
  static StationSource constant_speed(double speed_m_s, double start_time_s, double start_station_m = 0.0);
  // Station grows linearly from 0 at entry_time_s to length_m at exit_time_s.
  // Throws unless exit_time_s > entry_time_s and length_m > 0.
  static StationSource known_length(double length_m, double entry_time_s, double exit_time_s);
  // Linear interpolation in a table sorted by strictly increasing t_s (distance may fall: payout can
  // be reeled in). Throws std::invalid_argument on unsorted or non-finite rows; an empty table is
  // allowed and gives NoData.
  static StationSource odometer(std::vector<DistanceSample> table);
  static StationSource truth(std::vector<DistanceSample> table);  // the same, named "truth"

  // Station at t_s; allocation-free (binary search for tables).
  Station at(double t_s) const;

  StationSourceKind kind() const { return kind_; }
  std::string_view name() const { return to_string(kind_); }
  // Human-readable parameters for output headers, e.g. "constant_speed: 0.25 m/s from t = 12.3 s".
  std::string description() const;

 private:
  StationSource() = default;
  StationSourceKind kind_ = StationSourceKind::ConstantSpeed;
  double speed_m_s_ = 0.0;
  double start_time_s_ = 0.0;
  double start_station_m_ = 0.0;
  double length_m_ = 0.0;
  double entry_time_s_ = 0.0;
  double exit_time_s_ = 0.0;
  std::vector<DistanceSample> table_;
};

}  // namespace pipescan::core
