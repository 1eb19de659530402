#pragma once
// Everything one inspection's outputs are made from, filled by the analysis (inspection_analysis.h)
// and read by the file writers (inspection_files.h), the figures (report_figures.h) and the PDF
// (report_pdf.h). Memory does not grow with the log's length: the per-ping records and the sections'
// per-bin profiles are spooled to an unnamed scratch file (io/spool/record_spool.h) past a 64 KiB
// chunk, only the sections' scalar summaries stay in memory (~0.5 KB per section, 2.5 MB an hour);
// the raw profiles of a few sweeps are kept for the polar images, and the waterfall is accumulated
// into a fixed-size grid while the log streams.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/core/inspect/section_fit.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/session/session_folder.h"
#include "pipescan/io/spool/record_spool.h"

namespace pipescan::reports {

struct PingRecord {
  double t_s = 0.0;
  float angle_rad = 0.0f;       // head angle (device zero and sense)
  float beam_clock_rad = 0.0f;  // beam direction in the body section (mounting)
  float range_m = NAN;          // wall range (filtered, when the filter is on); NaN = no return
  float raw_range_m = NAN;      // this ping's own detection, before the filter
  float confidence = 0.0f;
  float strength = 0.0f;   // the detector's score at the pick, in its own units
  float intensity = 0.0f;  // echo strength at the detected bin
  float station_m = 0.0f;
  float e_x_m = NAN, e_z_m = NAN;  // pipe centre in the body frame (NaN before the first estimate)
  float var_x_m2 = NAN, var_z_m2 = NAN;
  float w_x = 0.0f, w_z = 0.0f;
  float roll_rad = 0.0f;
  // The wall point in the pipe frame (level, origin = the track's centre; core::body_to_level), m.
  float pipe_x_m = NAN, pipe_z_m = NAN;
  std::uint32_t track_flags = 0;
};

// A section as the outputs need it: the fit's metrics and, from InspectionResult::section(k), its
// radial profile. In InspectionResult::sections the profile is left out (fit.bins = 0, per-bin
// vectors empty); it is in the spooled SectionProfiles.
struct SectionRecord {
  core::SectionFit fit;
  core::SectionVerdict verdict;
};

// The per-bin arrays of every section (radius, bin station, local deviation, deviation: 4 x bins
// doubles a section), spooled in section order.
class SectionProfiles {
 public:
  explicit SectionProfiles(std::size_t bins = 72);
  std::size_t bins() const { return bins_; }
  std::size_t size() const { return spool_.size(); }
  bool on_disk() const { return spool_.on_disk(); }
  // Appends fit's arrays (fit.bins == bins(), or 0 for zeros) and releases them from fit (bins = 0).
  void take(core::SectionFit& fit);
  // Section `index`'s arrays into fit (fit.bins = bins()).
  void read(std::size_t index, core::SectionFit& fit) const;

 private:
  std::size_t bins_;
  io::RecordSpool spool_;
  static constexpr std::size_t kArrays = 4;
  std::vector<double> buffer_;  // take()'s record
};

// The profiles of one head turn, for a polar image: intensities copied, in ping order.
struct SweepSnapshot {
  double t_start_s = 0.0, t_end_s = 0.0;
  double station_m = 0.0;
  struct Profile {
    float angle_rad = 0.0f;
    float width_rad = 0.0f;
    float range_step_m = 0.0f;
    float range_m = NAN;  // detection
    std::vector<std::uint8_t> intensity;
  };
  std::vector<Profile> profiles;
  Eigen::Vector2d centre_body_m = Eigen::Vector2d::Zero();  // track at the sweep's end
  std::optional<std::size_t> section;                       // index into sections, if one matches
};

// Echo intensity over time and range, max-pooled into a fixed grid.
struct Waterfall {
  static constexpr int kTimeBins = 900;
  static constexpr int kRangeBins = 300;
  double t0_s = 0.0, t1_s = 1.0;
  double max_range_m = 1.0;
  std::vector<float> cells =
      std::vector<float>(static_cast<std::size_t>(kTimeBins) * kRangeBins, NAN);  // [range][time]
};

// What the scan resolves: the pipe one head turn covers (a feature shorter than it can fall between
// the passes at its clock) and the head step (a dent narrower than two beams is not measured).
struct ScanResolution {
  double helix_pitch_m = 0.0;     // median station span of the sections, each one turn long
  double angular_step_rad = 0.0;  // median head step between consecutive pings
};

// The report's note on it: what falls between the passes, what is too narrow to measure.
std::string resolution_note(const ScanResolution& resolution);

struct InspectionResult {
  std::string id;
  io::Session session;  // inputs and metadata (metadata may be empty for a bare log)
  // Settings that shape the numbers, for every output's header.
  double radius_m = 0.23;
  double speed_of_sound_m_s = io::ping::kDefaultSpeedOfSound_m_s;
  std::string detector, estimator, station_source;
  bool stations_assumed = false;      // a constant speed gave the stations: every distance is an assumption
  nlohmann::json options;             // every parameter it was made with (pipeline/options_json.h)
  std::vector<std::string> warnings;  // parse problems and tracker episodes, with times/offsets
  std::size_t parse_problems = 0;

  io::Spool<PingRecord> pings;          // in ping order (spooled)
  std::vector<SectionRecord> sections;  // summaries, without their profiles (see SectionRecord)
  SectionProfiles section_profiles;     // the profiles, index for index
  std::vector<core::Defect> defects;
  core::SectionBase base;  // final base (applied to every section)
  std::size_t section_bins = 72;
  std::vector<SweepSnapshot> sweeps;
  Waterfall waterfall;
  ScanResolution resolution;
  // What the offline estimate used: Ping360 pings with depth, attitude and the IMU, the wander period
  // and where it came from ("depth" or "option").
  std::size_t pings_with_depth = 0, pings_with_attitude = 0, pings_with_imu = 0;
  bool imu_used = false;
  double wander_period_s = 0.0;
  std::string wander_period_from;

  double length_m() const;                             // station span covered by sections (or pings)
  SectionRecord section(std::size_t k) const;          // sections[k] with its profile
  std::vector<std::size_t> reliable_sections() const;  // indices into sections, in order
  // Why nothing was measured ("no reliable section: 3 of 3 too_few_points"), or empty when a
  // section is reliable: such an inspection has failed, whatever it wrote.
  std::string measured_nothing() const;
  // The largest value of a section metric over the reliable sections (0 when there are none).
  double worst_reliable(double core::SectionFit::*field) const;
  // The reliable section holding that largest value (nullptr when none is above 0).
  const SectionRecord* worst_reliable_section(double core::SectionFit::*field) const;
  // The flagged deposits: how many, their volume in all (sd in quadrature) and the largest height.
  struct DepositTotals {
    std::size_t count = 0;
    double volume_m3 = 0.0, volume_sd_m3 = 0.0, largest_height_pct = 0.0;
  };
  DepositTotals deposit_totals() const;
};

}  // namespace pipescan::reports
