#include "pipescan/io/mavlink/tlog_summary.h"

#include <algorithm>
#include <cmath>

namespace pipescan::io::mavlink {

Result<TlogSummary> summarize_tlog(const std::filesystem::path& file, const TlogSummaryOptions& options) {
  const auto unit_problems = validate(options.units);
  if (!unit_problems.empty()) {
    std::string what;
    for (const auto& p : unit_problems) what += (what.empty() ? "" : "; ") + p;
    return tl::unexpected(file_error(file, "options", what));
  }
  auto reader = TlogReader::open(file, options.reader);
  if (!reader) return tl::unexpected(reader.error());
  TelemetryConverter converter(options.units);
  TlogSummary s;
  s.file = file;
  double earliest_s = INFINITY, latest_s = -INFINITY;
  while (auto item = (*reader)->next()) {
    if (!*item) {
      s.problems_total++;
      if (s.problems.size() < options.max_problems) s.problems.push_back(item->error());
      continue;
    }
    const TlogRecord& r = **item;
    auto& count = s.messages[r.frame.msgid];
    if (count.count++ == 0) count.name = message_name(r.frame.msgid);
    s.sources[{r.frame.sysid, r.frame.compid}]++;
    if (!s.first_t_s) s.first_t_s = r.t_s;
    s.last_t_s = r.t_s;
    earliest_s = std::min(earliest_s, r.t_s), latest_s = std::max(latest_s, r.t_s);
    if (const auto* hb = std::get_if<Heartbeat>(&r.message)) {
      const bool from_source =
          (!options.units.source_sysid || r.frame.sysid == *options.units.source_sysid) &&
          (!options.units.source_compid || r.frame.compid == *options.units.source_compid);
      if (from_source && hb->autopilot != mav_autopilot::kInvalid) s.vehicle_heartbeat = *hb;
    } else if (const auto* text = std::get_if<Statustext>(&r.message)) {
      s.statustexts_total++;
      if (s.statustexts.size() < options.max_statustexts) {
        s.statustexts.push_back({r.t_s, text->severity, std::string(text->text_view())});
      }
    }
    if (const auto sample = converter.convert(r.frame, r.message, r.t_s)) {
      if (sample->depth_m) {
        s.depth_samples++;
        s.depth_min_m = std::min(s.depth_min_m.value_or(*sample->depth_m), *sample->depth_m);
        s.depth_max_m = std::max(s.depth_max_m.value_or(*sample->depth_m), *sample->depth_m);
      }
      if (sample->attitude) s.attitude_samples++;
    }
  }
  s.stats = (*reader)->stats();
  if (s.first_t_s) s.duration_s = latest_s - earliest_s;  // a clock that went back is a problem, not a span
  s.surface_pressure_pa = converter.surface_pressure_pa();
  return s;
}

}  // namespace pipescan::io::mavlink
