#include "pipescan/pipeline/options_json.h"

#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace pipescan::pipeline {
namespace {

using nlohmann::json;

// Writes each field under its key; a nested table as a nested object.
class JsonWriter {
 public:
  explicit JsonWriter(json& out) : out_(out) {}
  template <class T>
  void operator()(std::string_view key, T& field) {
    out_[std::string(key)] = value(field);
  }
  template <class T>
  void derived(std::string_view key, T& field) {
    (*this)(key, field);
  }
  template <class S>
  void table(std::string_view name, S& nested) {
    json& sub = out_[std::string(name)];
    sub = json::object();
    JsonWriter w(sub);
    visit_fields(w, nested);
  }

 private:
  template <class T>
  static json value(const T& field) {
    if constexpr (std::is_enum_v<T>) {
      return std::string(core::to_string(field));
    } else if constexpr (std::is_same_v<T, std::optional<double>>) {
      return field ? json(*field) : json(nullptr);
    } else {
      return field;
    }
  }
  json& out_;
};

template <class S>
json table_json(S options) {
  json j = json::object();
  JsonWriter w(j);
  visit_fields(w, options);
  return j;
}

std::string path_text(const std::optional<std::filesystem::path>& p) {
  return p ? p->string() : std::string();
}

json inputs_json(const InspectionOptions& o) {
  std::vector<std::string> logs;
  for (const auto& log : o.timeline.logs) logs.push_back(log.string());
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  return json{{"radius_m", o.radius_m},
              {"estimator", core::to_string(o.estimator)},
              {"track_range", o.track_range == TrackRange::Raw ? "raw" : "filtered"},
              {"track_only", o.track_only},
              {"hidden_wall_warning_fraction", o.hidden_wall_warning_fraction},
              {"config", o.config ? o.config->file().string() : std::string()},
              {"station",
               {{"kind", core::to_string(o.station.kind)},
                {"speed_m_s", o.station.speed_m_s},
                {"length_m", o.station.length_m},
                {"entry_time_s", o.station.entry_time_s},
                {"exit_time_s", o.station.exit_time_s},
                {"table", o.station.table.string()}}},
              {"timeline",
               {{"logs", logs},
                {"ping1d", path_text(o.timeline.ping1d)},
                {"telemetry", path_text(o.timeline.telemetry)},
                {"telemetry_offset_s", opt(o.timeline.telemetry_offset_s)},
                {"start_time_unix_s", opt(o.timeline.start_time_unix_s)},
                {"ping1d_time_offset_s", opt(o.timeline.ping1d_time_offset_s)},
                {"speed_of_sound_m_s", o.timeline.speed_of_sound_m_s}}}};
}

}  // namespace

json options_json(const InspectionOptions& o) {
  const auto r = resolve(o, TelemetryFacts{o.timeline.telemetry.has_value(), std::nullopt});
  if (r) return options_json(o, *r);
  return json{{"inputs", inputs_json(o)}, {"error", io::to_string(r.error())}};
}

json options_json(const InspectionOptions& o, const ResolvedOptions& resolved) {
  json j{{"inputs", inputs_json(o)}};
  json track = table_json(resolved.tracker);
  const json nav = table_json(o.timeline.nav);  // [track] holds the interpolation's keys too
  for (const auto& [key, value] : nav.items()) track[key] = value;
  j["stages"] = {{"ranges", table_json(resolved.ranges)},
                 {"track", track},
                 {"inspect",
                  {{"centre_smoothing", table_json(resolved.centre_smoothing)},
                   {"sections", table_json(resolved.sections)},
                   {"section_fit", table_json(resolved.fit)},
                   {"base_diameter", table_json(resolved.base)},
                   {"defects", table_json(resolved.defects)}}}};
  return j;
}

}  // namespace pipescan::pipeline
