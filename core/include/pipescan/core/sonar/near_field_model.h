#pragma once
// What the first metre of a profile holds ping after ping for one sonar setting: the ring-down's
// tail and the near field's diffuse backscatter, learnt from the log itself (docs/range-extraction.md).
// Per cell of 4 bins, a quantile of the smoothed intensity over the recent pings of that setting; the
// levels stand on its running minimum outward from the ring-down, so a wall (a rise) is never learnt.
// Deterministic; all memory is taken in the constructor.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "pipescan/core/sonar/sonar_profile.h"

namespace pipescan::core {

struct NearFieldModelOptions {
  // Learn the near field and judge near returns against it. false: no model.
  bool enabled = true;
  // Modelled range: at least this far (m), and at least ring_down_factor times the ring-down's end. > 0, >= 1.
  double extent_m = 1.0;
  double ring_down_factor = 4.0;
  // The level a bin of the near field stays under in this share of the pings. (0.5, 1).
  double quantile = 0.98;
  // A new near return must stand this far above the model's running minimum (counts), and a pick
  // inside a track's gate gate_margin_counts. >= 0 each.
  double margin_counts = 32.0;
  double gate_margin_counts = 16.0;
  // Pings of a setting before its model judges new returns, and before it judges a track's picks
  // inside the gate (a track that started meanwhile has had time to be held by a scan fit). >= 1.
  int warm_up_pings = 20;
  int gate_warm_up_pings = 30;
  // Pings after which the counts are halved: the memory of the model. 8..8000.
  int half_life_pings = 200;
};

template <class V>
void visit_fields(V& v, NearFieldModelOptions& o) {
  v("enabled", o.enabled);
  v("extent_m", o.extent_m);
  v("ring_down_factor", o.ring_down_factor);
  v("quantile", o.quantile);
  v("margin_counts", o.margin_counts);
  v("gate_margin_counts", o.gate_margin_counts);
  v("warm_up_pings", o.warm_up_pings);
  v("gate_warm_up_pings", o.gate_warm_up_pings);
  v("half_life_pings", o.half_life_pings);
}

std::vector<std::string> validate(const NearFieldModelOptions& options);  // empty = valid

class NearFieldModel {
 public:
  static constexpr std::size_t kMaxBins = 1024;  // the most bins modelled per setting
  // Bins pooled into one histogram: more samples per quantile, so the running minimum of noisy
  // quantiles is not biased low.
  static constexpr std::size_t kCellBins = 4;
  static constexpr std::size_t kMaxCells = kMaxBins / kCellBins;
  static constexpr std::size_t kSettings = 2;    // settings remembered at once (least recent replaced)
  static constexpr int kLevels = 32;             // intensity classes of the histograms
  // Pings between two computations of the cells' quantiles (the model moves slowly; the running
  // minimum from each ping's ring-down end is taken every ping).
  static constexpr int kRefreshPings = 8;
  static constexpr double kCountsPerLevel = 256.0 / kLevels;

  explicit NearFieldModel(const NearFieldModelOptions& options = {});

  // Selects this profile's setting (a new one replaces the least recent) and computes the running
  // minimum of bins ring_down_end..bins() (none while the setting warms up).
  void begin(const SonarProfile& profile, std::size_t ring_down_end);
  // Bins this profile's model covers (0 when the model is off or still warming up).
  std::size_t bins() const { return active_bins_; }
  // Pings learnt of the current setting.
  int pings() const { return settings_[current_].pings; }
  // What a new return peaking at `bin` must reach (counts), and a pick inside a gate (gate_level);
  // 0 where the model does not cover the profile.
  double level(std::size_t bin) const { return covers(bin) ? tail_[bin / kCellBins] + options_.margin_counts : 0.0; }
  double gate_level(std::size_t bin) const {
    return covers(bin) ? tail_[bin / kCellBins] + options_.gate_margin_counts : 0.0;
  }
  // Adds this ping's smoothed samples, except those in [skip_from, skip_to) (a wall the scan confirms).
  void learn(std::span<const double> smoothed, std::size_t skip_from, std::size_t skip_to);
  void reset();

 private:
  struct Setting {
    std::size_t samples = 0;
    double sample_period_s = 0.0, transmit_s = 0.0, frequency_hz = 0.0;
    int gain = -1;
    std::size_t bins = 0;   // bins modelled
    int pings = 0;          // pings learnt
    int since_halving = 0;  // pings since the counts were last halved
    int since_refresh = kRefreshPings;  // pings since quantile_ was computed
    std::uint64_t last_used = 0;
    bool matches(const SonarProfile& p) const;
  };
  // Histogram counts of cell c of setting s: counts_[(s * kMaxCells + c) * kLevels + level].
  std::uint16_t* counts(std::size_t s, std::size_t c) { return &counts_[(s * kMaxCells + c) * kLevels]; }
  void halve(std::size_t s);
  // The upper edge of the intensity class holding the quantile of cell c (counts).
  double quantile_level(std::size_t s, std::size_t c) const;
  bool covers(std::size_t bin) const { return bin < active_bins_ && bin >= first_bin_; }

  NearFieldModelOptions options_;
  std::vector<std::uint16_t> counts_;
  std::vector<std::uint16_t> totals_;  // per setting and cell
  std::vector<double> tail_;      // the running minimum, per cell of the current setting from first_bin_
  std::vector<double> quantile_;  // per setting and cell: quantile_level, refreshed every kRefreshPings
  std::array<Setting, kSettings> settings_{};
  std::size_t current_ = 0;
  std::size_t active_bins_ = 0;
  std::size_t first_bin_ = 0;  // this ping's ring-down end: no level before it
  std::uint64_t clock_ = 0;  // pings seen, for least-recent replacement
};

}  // namespace pipescan::core
