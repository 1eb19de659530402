#pragma once
// A pipeline config (--config of ranges, evaluate, track, inspect, report): the tables it may hold,
// and the one read of them every command makes. A table that is none of them is most likely misspelt
// ([track.estimator.circle_fit] for [track.circle_fit]): read as absent, it would silently keep the
// defaults. Top-level keys (the root table) are unknown too: every setting belongs to a stage.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/core/centre/centre_tracker.h"
#include "pipescan/core/sonar/range_extractor.h"
#include "pipescan/io/config/config_file.h"
#include "pipescan/io/timeline/nav_interpolator.h"

namespace pipescan::io {

// "file:line: [name]: unknown table (known: ...)" for each table with keys that no reader reads;
// also_known: the caller's own tables (pipescan-live's [live...]).
std::vector<std::string> unknown_pipeline_tables(const ConfigFile& file,
                                                 std::span<const std::string_view> also_known = {});

// The unknown tables, then the [ranges...] tables (read_range_options) and, with a tracker, the
// [track...] ones (read_track_options): every problem, in that order; empty = all read.
std::vector<std::string> read_pipeline_options(const ConfigFile& file, core::RangeExtractorOptions& ranges);
std::vector<std::string> read_pipeline_options(const ConfigFile& file, core::RangeExtractorOptions& ranges,
                                               core::CentreTrackerOptions& tracker,
                                               timeline::NavInterpolatorOptions& nav,
                                               std::span<const std::string_view> also_known = {});

}  // namespace pipescan::io
