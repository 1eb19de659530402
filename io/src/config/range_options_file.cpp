#include "pipescan/io/config/range_options_file.h"

namespace pipescan::io {

std::vector<std::string> read_range_options(const ConfigFile& file, core::RangeExtractorOptions& options) {
  std::vector<std::string> errors;

  ConfigSection top = file.section("ranges");
  top.read_enum("detector", [&](std::string_view name) {
    const auto d = core::parse_detector(name);
    if (d) options.detector = *d;
    return d.has_value();
  });
  top.read_enum("mapping", [&](std::string_view name) {
    const auto m = core::parse_bin_mapping(name);
    if (m) options.mapping = *m;
    return m.has_value();
  });
  top.read("filter_enabled", options.filter_enabled);
  top.append_errors_to(errors);

  ConfigSection paper = file.section("ranges.paper");
  paper.read("first_bin", options.paper.first_bin);
  paper.read("gaussian_sigma_bins", options.paper.gaussian_sigma_bins);
  paper.read("gaussian_truncate", options.paper.gaussian_truncate);
  paper.read("edge_window_bins", options.paper.edge_window_bins);
  paper.read("edge_threshold", options.paper.edge_threshold);
  paper.add_errors(core::validate(options.paper));
  paper.append_errors_to(errors);

  ConfigSection cwt = file.section("ranges.cwt");
  cwt.read("widths_bins", options.cwt.widths_bins);
  cwt.read("max_distance_factor", options.cwt.max_distance_factor);
  cwt.read("gap_threshold", options.cwt.gap_threshold);
  cwt.read("min_length", options.cwt.min_length);
  cwt.read("min_snr", options.cwt.min_snr);
  cwt.read("noise_percentile", options.cwt.noise_percentile);
  cwt.read("window_size_bins", options.cwt.window_size_bins);
  cwt.add_errors(core::validate(options.cwt));
  cwt.append_errors_to(errors);

  ConfigSection threshold = file.section("ranges.threshold");
  threshold.read("threshold", options.threshold.threshold);
  threshold.read("min_range_m", options.threshold.min_range_m);
  threshold.add_errors(core::validate(options.threshold));
  threshold.append_errors_to(errors);

  ConfigSection strongest = file.section("ranges.strongest");
  strongest.read("min_range_m", options.strongest.min_range_m);
  strongest.read("min_intensity", options.strongest.min_intensity);
  strongest.add_errors(core::validate(options.strongest));
  strongest.append_errors_to(errors);

  ConfigSection first_return = file.section("ranges.first_return");
  auto& f = options.first_return;
  first_return.read("min_range_m", f.min_range_m);
  first_return.read("ring_down_level", f.ring_down_level);
  first_return.read("guard_bins", f.guard_bins);
  first_return.read("smoothing_bins", f.smoothing_bins);
  first_return.read("background_bins", f.background_bins);
  first_return.read("gap_bins", f.gap_bins);
  first_return.read("noise_floor_counts", f.noise_floor_counts);
  first_return.read("min_width_bins", f.min_width_bins);
  first_return.read("acquire_threshold", f.acquire_threshold);
  first_return.read("candidate_threshold", f.candidate_threshold);
  first_return.read("gated_threshold", f.gated_threshold);
  first_return.read("predicted_gated_threshold", f.predicted_gated_threshold);
  first_return.read("strong_threshold", f.strong_threshold);
  first_return.read("edge_fraction", f.edge_fraction);
  first_return.read("peak_window_bins", f.peak_window_bins);
  first_return.read("track", f.track);
  first_return.read("gate_m", f.gate_m);
  first_return.read("gate_growth_m", f.gate_growth_m);
  first_return.read("gate_prior_sd_m", f.gate_prior_sd_m);
  first_return.read("max_track_age", f.max_track_age);
  first_return.read("max_gap_s", f.max_gap_s);
  first_return.read("multipath_tolerance_m", f.multipath_tolerance_m);
  first_return.read("far_noise_sigmas", f.far_noise_sigmas);
  first_return.read("ring_down_trend", f.ring_down_trend);
  first_return.read("max_slope_m_per_rad", f.max_slope_m_per_rad);
  first_return.read("max_slope_span_rad", f.max_slope_span_rad);
  first_return.read("predict_along_scan", f.predict_along_scan);
  first_return.read("prediction_min_points", f.prediction_min_points);
  first_return.read("prediction_max_rms_m", f.prediction_max_rms_m);
  first_return.add_errors(core::validate(f));
  first_return.append_errors_to(errors);

  ConfigSection filter = file.section("ranges.filter");
  filter.read("measurement_variance_m2", options.filter.measurement_variance_m2);
  filter.read("process_variance_m2", options.filter.process_variance_m2);
  filter.read("initial_range_m", options.filter.initial_range_m);
  filter.read("initial_variance_m2", options.filter.initial_variance_m2);
  filter.add_errors(core::validate(options.filter));
  filter.append_errors_to(errors);

  return errors;
}

}  // namespace pipescan::io
