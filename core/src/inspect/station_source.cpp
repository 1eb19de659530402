#include "pipescan/core/inspect/station_source.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pipescan::core {

std::string_view to_string(StationSourceKind kind) {
  switch (kind) {
    case StationSourceKind::ConstantSpeed:
      return "constant_speed";
    case StationSourceKind::KnownLength:
      return "known_length";
    case StationSourceKind::Odometer:
      return "odometer";
    case StationSourceKind::Truth:
      return "truth";
  }
  return "unknown";
}

bool parse(std::string_view text, StationSourceKind& kind) {
  for (auto k : {StationSourceKind::ConstantSpeed, StationSourceKind::KnownLength,
                 StationSourceKind::Odometer, StationSourceKind::Truth}) {
    if (text == to_string(k)) {
      kind = k;
      return true;
    }
  }
  return false;
}

std::string_view to_string(StationStatus status) {
  switch (status) {
    case StationStatus::Ok:
      return "ok";
    case StationStatus::Extrapolated:
      return "extrapolated";
    case StationStatus::OutsideTable:
      return "outside_table";
    case StationStatus::NoData:
      return "no_data";
  }
  return "unknown";
}

StationSource StationSource::constant_speed(double speed_m_s, double start_time_s, double start_station_m) {
  if (!std::isfinite(speed_m_s) || !std::isfinite(start_time_s) || !std::isfinite(start_station_m))
    throw std::invalid_argument(
        "StationSource::constant_speed: speed, start time and start station must be finite");
  StationSource s;
  s.kind_ = StationSourceKind::ConstantSpeed;
  s.speed_m_s_ = speed_m_s;
  s.start_time_s_ = start_time_s;
  s.start_station_m_ = start_station_m;
  return s;
}

StationSource StationSource::known_length(double length_m, double entry_time_s, double exit_time_s) {
  if (!(length_m > 0.0) || !std::isfinite(length_m) || !std::isfinite(entry_time_s) ||
      !std::isfinite(exit_time_s) || !(exit_time_s > entry_time_s))
    throw std::invalid_argument(
        "StationSource::known_length: need length_m > 0 and exit_time_s > entry_time_s");
  StationSource s;
  s.kind_ = StationSourceKind::KnownLength;
  s.length_m_ = length_m;
  s.entry_time_s_ = entry_time_s;
  s.exit_time_s_ = exit_time_s;
  return s;
}

namespace {
void check_table(const std::vector<DistanceSample>& table, const char* who) {
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (!std::isfinite(table[i].t_s) || !std::isfinite(table[i].distance_m)) {
      std::ostringstream m;
      m << who << ": row " << i << " is not finite";
      throw std::invalid_argument(m.str());
    }
    if (i > 0 && !(table[i].t_s > table[i - 1].t_s)) {
      std::ostringstream m;
      m << who << ": row " << i << " t_s = " << table[i].t_s << ": must be > the previous row's "
        << table[i - 1].t_s;
      throw std::invalid_argument(m.str());
    }
  }
}
}  // namespace

StationSource StationSource::odometer(std::vector<DistanceSample> table) {
  check_table(table, "StationSource::odometer");
  StationSource s;
  s.kind_ = StationSourceKind::Odometer;
  s.table_ = std::move(table);
  return s;
}

StationSource StationSource::truth(std::vector<DistanceSample> table) {
  check_table(table, "StationSource::truth");
  StationSource s;
  s.kind_ = StationSourceKind::Truth;
  s.table_ = std::move(table);
  return s;
}

Station StationSource::at(double t_s) const {
  switch (kind_) {
    case StationSourceKind::ConstantSpeed: {
      const double s = start_station_m_ + speed_m_s_ * (t_s - start_time_s_);
      return {s, t_s < start_time_s_ ? StationStatus::Extrapolated : StationStatus::Ok};
    }
    case StationSourceKind::KnownLength: {
      const double s = length_m_ * (t_s - entry_time_s_) / (exit_time_s_ - entry_time_s_);
      const bool inside = t_s >= entry_time_s_ && t_s <= exit_time_s_;
      return {s, inside ? StationStatus::Ok : StationStatus::Extrapolated};
    }
    case StationSourceKind::Odometer:
    case StationSourceKind::Truth: {
      if (table_.empty()) return {0.0, StationStatus::NoData};
      if (t_s < table_.front().t_s) return {table_.front().distance_m, StationStatus::OutsideTable};
      if (t_s > table_.back().t_s) return {table_.back().distance_m, StationStatus::OutsideTable};
      const auto it = std::upper_bound(table_.begin(), table_.end(), t_s,
                                       [](double t, const DistanceSample& r) { return t < r.t_s; });
      if (it == table_.end()) return {table_.back().distance_m, StationStatus::Ok};  // t == last t
      const auto& b = *it;
      const auto& a = *(it - 1);
      const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
      return {a.distance_m + u * (b.distance_m - a.distance_m), StationStatus::Ok};
    }
  }
  return {};
}

std::string StationSource::description() const {
  std::ostringstream out;
  out << to_string(kind_) << ": ";
  switch (kind_) {
    case StationSourceKind::ConstantSpeed:
      out << speed_m_s_ << " m/s from t = " << start_time_s_ << " s (station " << start_station_m_ << " m)";
      break;
    case StationSourceKind::KnownLength:
      out << length_m_ << " m between t = " << entry_time_s_ << " s and t = " << exit_time_s_ << " s";
      break;
    case StationSourceKind::Odometer:
    case StationSourceKind::Truth:
      out << table_.size() << " samples";
      if (!table_.empty()) out << ", t = " << table_.front().t_s << " .. " << table_.back().t_s << " s";
      out << ", linear interpolation, end values held outside";
      break;
  }
  return out.str();
}

}  // namespace pipescan::core
