#include "pipescan/io/pingviewer/log_summary.h"

#include <array>
#include <cmath>

#include "pipescan/io/ping_protocol/ping360_units.h"

namespace pipescan::io::pingviewer {
namespace {

using ping::kGradPerTurn;
constexpr double kMmPerM = 1000.0;

class Ping360Accumulator {
 public:
  Ping360Accumulator(LogSummary& summary, double c) : s_(summary), c_(c) {}

  template <class M>
  void add(const M& m) {
    if (ping::ping360_profile_problem(m.angle, m.number_of_samples, m.data.size())) {
      s_.ping360_bad_profiles++;
      return;
    }
    const int angle = m.angle % kGradPerTurn;
    s_.ping360_profiles++;
    s_.angle_min_grad = std::min(s_.angle_min_grad.value_or(angle), angle);
    s_.angle_max_grad = std::max(s_.angle_max_grad.value_or(angle), angle);
    if (!seen_[static_cast<std::size_t>(angle)]) {
      seen_[static_cast<std::size_t>(angle)] = true;
      s_.distinct_angles++;
    }
    if (last_angle_) {
      const int step = ping::signed_head_step_grad(*last_angle_, angle);
      s_.angle_steps_grad[step]++;
    }
    last_angle_ = angle;
    s_.samples[m.number_of_samples]++;
    s_.sample_period_ticks[m.sample_period]++;
    s_.frequency_khz[m.transmit_frequency]++;
    s_.gain_setting[m.gain_setting]++;
    s_.transmit_duration_us[m.transmit_duration]++;
    const double range_m = ping::ping360_range_m(m.number_of_samples, m.sample_period, c_);
    s_.range_mm[static_cast<int>(std::lround(range_m * kMmPerM))]++;
  }

 private:
  LogSummary& s_;
  double c_;

 public:
  void finish() {
    std::uint64_t best_n = 0;
    for (const auto& [step, n] : s_.angle_steps_grad) {
      if (step != 0 && n > best_n) {
        s_.typical_step_grad = step;
        best_n = n;
      }
    }
    if (s_.distinct_angles == 0) return;
    // Largest circular gap between visited angles.
    int best_gap = 0, gap_after = 0;
    int first = -1, prev = -1;
    for (int a = 0; a < kGradPerTurn; ++a) {
      if (!seen_[static_cast<std::size_t>(a)]) continue;
      if (first < 0) first = a;
      if (prev >= 0 && a - prev > best_gap) {
        best_gap = a - prev;
        gap_after = prev;
      }
      prev = a;
    }
    const int wrap_gap = first + kGradPerTurn - prev;
    if (wrap_gap > best_gap) {
      best_gap = wrap_gap;
      gap_after = prev;
    }
    const int step = std::abs(s_.typical_step_grad.value_or(1));
    s_.full_turn = s_.distinct_angles > 1 && best_gap <= step;
    s_.sector_end_grad = gap_after;
    s_.sector_start_grad = (gap_after + best_gap) % kGradPerTurn;
  }

 private:
  std::array<bool, kGradPerTurn> seen_{};
  std::optional<int> last_angle_;
};

}  // namespace

Result<LogSummary> summarize_log(const std::filesystem::path& file, const LogSummaryOptions& options) {
  auto reader = LogReader::open(file);
  if (!reader) return tl::unexpected(reader.error());
  LogSummary s;
  s.file = file;
  s.header = (*reader)->header();
  s.start_time = parse_start_time_from_name(file.filename().string());
  Ping360Accumulator ping360(s, options.speed_of_sound_m_s);
  double confidence_sum = 0.0;
  auto add_ping1d = [&](const ping::Ping1dDistance& d) {
    const double m = d.distance / kMmPerM;
    s.ping1d_readings++;
    s.ping1d_distance_min_m = std::min(s.ping1d_distance_min_m.value_or(m), m);
    s.ping1d_distance_max_m = std::max(s.ping1d_distance_max_m.value_or(m), m);
    confidence_sum += d.confidence;
  };
  while (auto item = (*reader)->next()) {
    if (!*item) {
      s.problems_total++;
      if (s.problems.size() < options.max_problems) s.problems.push_back(item->error());
      continue;
    }
    std::visit(
        [&](const auto& m) {
          using T = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<T, ping::Ping360DeviceData> || std::is_same_v<T, ping::Ping360AutoDeviceData>) {
            ping360.add(m);
          } else if constexpr (std::is_same_v<T, ping::DeviceInformation>) {
            s.device = m;
          } else if constexpr (std::is_same_v<T, ping::Ping1dDistance>) {
            add_ping1d(m);
          } else if constexpr (std::is_same_v<T, ping::Ping1dProfile>) {
            add_ping1d(m.distance);
          } else if constexpr (std::is_same_v<T, ping::Ping1dDistanceSimple>) {
            add_ping1d(ping::Ping1dDistance{m.distance, m.confidence, 0, 0, 0, 0, 0});
          } else if constexpr (std::is_same_v<T, ping::Ping1dSpeedOfSound>) {
            s.ping1d_speed_of_sound_m_s = m.speed_of_sound / kMmPerM;
          }
        },
        (*item)->message);
  }
  ping360.finish();
  s.stats = (*reader)->stats();
  if (s.stats.first_t_s && s.stats.last_t_s) s.duration_s = *s.stats.last_t_s - *s.stats.first_t_s;
  if (s.ping1d_readings > 0) s.ping1d_confidence_mean_pct = confidence_sum / static_cast<double>(s.ping1d_readings);
  return s;
}

}  // namespace pipescan::io::pingviewer
