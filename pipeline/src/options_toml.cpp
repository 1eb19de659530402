#include "pipescan/pipeline/options_toml.h"

#include <toml++/toml.h>

#include <optional>
#include <sstream>
#include <string_view>
#include <type_traits>

namespace pipescan::pipeline {
namespace {

// Writes each field under its key, a nested table as a subtable unless it is left out; derived
// fields are not keys.
class TomlWriter {
 public:
  TomlWriter(toml::table& out, bool nested) : out_(out), nested_(nested) {}
  template <class T>
  void operator()(std::string_view key, T& field) {
    if constexpr (std::is_enum_v<T>) {
      out_.insert_or_assign(key, std::string(core::to_string(field)));
    } else if constexpr (std::is_same_v<T, std::optional<double>>) {
      out_.insert_or_assign(key, field.value_or(0.0));  // 0 = off
    } else if constexpr (std::is_same_v<T, bool>) {
      out_.insert_or_assign(key, field);
    } else if constexpr (std::is_integral_v<T>) {
      out_.insert_or_assign(key, static_cast<std::int64_t>(field));
    } else if constexpr (std::is_floating_point_v<T>) {
      out_.insert_or_assign(key, static_cast<double>(field));
    } else {
      toml::array a;
      for (const auto& v : field) a.push_back(v);
      out_.insert_or_assign(key, std::move(a));
    }
  }
  template <class T>
  void derived(std::string_view, T&) {}
  template <class S>
  void table(std::string_view name, S& nested) {
    if (!nested_) return;
    toml::table sub;
    TomlWriter w(sub, true);
    visit_fields(w, nested);
    out_.insert_or_assign(name, std::move(sub));
  }

 private:
  toml::table& out_;
  bool nested_;
};

template <class S>
toml::table table_of(S options, bool nested) {
  toml::table t;
  TomlWriter w(t, nested);
  visit_fields(w, options);
  return t;
}

}  // namespace

std::string options_toml(const InspectionOptions& o) {
  toml::table track = table_of(o.tracker, false);
  for (auto&& [k, v] : table_of(o.timeline.nav, false)) track.insert_or_assign(k, v);
  toml::table inspect;
  inspect.insert_or_assign("centre_smoothing", table_of(o.centre_smoothing, true));
  inspect.insert_or_assign("sections", table_of(o.sections, true));
  inspect.insert_or_assign("section_fit", table_of(o.fit, true));
  inspect.insert_or_assign("base_diameter", table_of(o.base, true));
  inspect.insert_or_assign("defects", table_of(o.defects, true));
  toml::table root;
  root.insert_or_assign("ranges", table_of(o.ranges, true));
  root.insert_or_assign("track", std::move(track));
  root.insert_or_assign("inspect", std::move(inspect));
  std::ostringstream out;
  out << "# pipescan pipeline config (docs/formats.md, \"Config files\")\n"
      << toml::toml_formatter(root) << "\n";
  return out.str();
}

}  // namespace pipescan::pipeline
