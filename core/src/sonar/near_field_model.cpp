#include "pipescan/core/sonar/near_field_model.h"

#include <algorithm>
#include <cmath>

#include "pipescan/core/options_check.h"

namespace pipescan::core {

std::vector<std::string> validate(const NearFieldModelOptions& o) {
  detail::OptionsCheck check("NearFieldModelOptions");
  check.rule("extent_m", o.extent_m, std::isfinite(o.extent_m) && o.extent_m > 0.0, "> 0");
  check.rule("ring_down_factor", o.ring_down_factor,
             std::isfinite(o.ring_down_factor) && o.ring_down_factor >= 1.0, ">= 1");
  check.rule("quantile", o.quantile, o.quantile > 0.5 && o.quantile < 1.0, "in (0.5, 1)");
  check.rule("margin_counts", o.margin_counts, std::isfinite(o.margin_counts) && o.margin_counts >= 0.0,
             ">= 0");
  check.rule("gate_margin_counts", o.gate_margin_counts,
             std::isfinite(o.gate_margin_counts) && o.gate_margin_counts >= 0.0, ">= 0");
  check.rule("warm_up_pings", o.warm_up_pings, o.warm_up_pings >= 1, ">= 1");
  check.rule("gate_warm_up_pings", o.gate_warm_up_pings, o.gate_warm_up_pings >= 1, ">= 1");
  // Two half-lives of a cell's samples must fit its 16-bit counts.
  check.rule("half_life_pings", o.half_life_pings, o.half_life_pings >= 8 && o.half_life_pings <= 8000,
             "in [8, 8000]");
  return check.messages();
}

namespace {

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

}  // namespace

bool NearFieldModel::Setting::matches(const SonarProfile& p) const {
  return samples == p.intensity.size() && gain == p.gain_setting && same(sample_period_s, p.sample_period_s) &&
         same(transmit_s, p.transmit_duration_s) && same(frequency_hz, p.frequency_hz);
}

NearFieldModel::NearFieldModel(const NearFieldModelOptions& options)
    : options_(options),
      counts_(kSettings * kMaxCells * kLevels, 0),
      totals_(kSettings * kMaxCells, 0),
      tail_(kMaxCells, 0.0),
      quantile_(kSettings * kMaxCells, 0.0) {}

void NearFieldModel::reset() {
  std::fill(counts_.begin(), counts_.end(), 0);
  std::fill(totals_.begin(), totals_.end(), 0);
  settings_ = {};
  active_bins_ = 0;
  clock_ = 0;
}

void NearFieldModel::begin(const SonarProfile& profile, std::size_t ring_down_end) {
  active_bins_ = 0;
  if (!options_.enabled) return;
  ++clock_;
  std::size_t s = 0;
  while (s < kSettings && !settings_[s].matches(profile)) ++s;
  if (s == kSettings) {
    s = 0;
    for (std::size_t k = 1; k < kSettings; ++k)
      if (settings_[k].last_used < settings_[s].last_used) s = k;
    std::fill_n(&counts_[s * kMaxCells * kLevels], kMaxCells * kLevels, 0);
    std::fill_n(&totals_[s * kMaxCells], kMaxCells, 0);
    Setting& fresh = settings_[s];
    fresh = Setting{};
    fresh.samples = profile.intensity.size();
    fresh.sample_period_s = profile.sample_period_s;
    fresh.transmit_s = profile.transmit_duration_s;
    fresh.frequency_hz = profile.frequency_hz;
    fresh.gain = profile.gain_setting;
  }
  current_ = s;
  Setting& set = settings_[s];
  set.last_used = clock_;
  const double step = profile.range_step_m();
  const double extent_m =
      std::max(options_.extent_m, options_.ring_down_factor * static_cast<double>(ring_down_end) * step);
  set.bins = std::min({kMaxBins, profile.intensity.size(),
                       static_cast<std::size_t>(std::ceil(extent_m / step))});
  if (set.pings < options_.warm_up_pings) return;
  double* q = &quantile_[s * kMaxCells];
  if (set.since_refresh >= kRefreshPings) {
    for (std::size_t c = 0; c * kCellBins < set.bins; ++c) q[c] = quantile_level(s, c);
    set.since_refresh = 0;
  }
  // The running minimum outward, cell by cell: the tail only ever falls, so a rise (a wall) is never
  // modelled.
  first_bin_ = std::min(ring_down_end, set.bins);
  double lowest = 255.0;
  for (std::size_t c = first_bin_ / kCellBins; c * kCellBins < set.bins; ++c) {
    lowest = std::min(lowest, q[c]);
    tail_[c] = lowest;
  }
  active_bins_ = set.bins;
}

double NearFieldModel::quantile_level(std::size_t s, std::size_t cell) const {
  const std::uint16_t* c = &counts_[(s * kMaxCells + cell) * kLevels];
  const double total = totals_[s * kMaxCells + cell];
  if (total <= 0.0) return 0.0;
  // From the top: the class holding the (1 - quantile) share of the samples above it.
  const double above = (1.0 - options_.quantile) * total;
  double seen = 0.0;
  for (int k = kLevels - 1; k > 0; --k) {
    seen += c[k];
    if (seen > above) return (k + 1) * kCountsPerLevel;
  }
  return kCountsPerLevel;
}

void NearFieldModel::learn(std::span<const double> smoothed, std::size_t skip_from, std::size_t skip_to) {
  if (!options_.enabled) return;
  Setting& set = settings_[current_];
  const std::size_t n = std::min(set.bins, smoothed.size());
  std::uint16_t* totals = &totals_[current_ * kMaxCells];
  std::uint16_t* counts0 = counts(current_, 0);
  const auto add = [&](std::size_t from, std::size_t to) {
    for (std::size_t b = from; b < to; ++b) {
      // kCountsPerLevel is a power of two: the product is the quotient exactly.
      const auto k = std::clamp(static_cast<int>(smoothed[b] * (1.0 / kCountsPerLevel)), 0, kLevels - 1);
      const std::size_t c = b / kCellBins;
      ++counts0[c * kLevels + static_cast<std::size_t>(k)];
      ++totals[c];
    }
  };
  add(0, std::min(n, skip_from));
  add(std::min(n, std::max(skip_from, skip_to)), n);
  ++set.pings;
  ++set.since_refresh;
  if (++set.since_halving >= options_.half_life_pings) halve(current_);
}

void NearFieldModel::halve(std::size_t s) {
  std::uint16_t* totals = &totals_[s * kMaxCells];
  for (std::size_t b = 0; b < kMaxCells; ++b) {
    std::uint16_t* c = counts(s, b);
    std::uint16_t sum = 0;
    for (int k = 0; k < kLevels; ++k) {
      c[k] = static_cast<std::uint16_t>(c[k] / 2);
      sum = static_cast<std::uint16_t>(sum + c[k]);
    }
    totals[b] = sum;
  }
  settings_[s].since_halving = 0;
}

}  // namespace pipescan::core
