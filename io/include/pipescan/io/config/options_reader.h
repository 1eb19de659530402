#pragma once
// Reads an options struct from the config through its field list (visit_fields beside the struct):
// each field is the key of its name in the table, each nested struct a [table.name] of its own, and a
// table without nested ones is checked by its struct's validate(). Derived fields (the pipe's
// diameter, the estimator's method) are not keys. Every problem is collected, as ConfigSection does.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "pipescan/core/sonar/bin_mapping.h"
#include "pipescan/core/sonar/range_extractor.h"
#include "pipescan/io/config/config_file.h"

namespace pipescan::io {

template <class S>
concept HasValidate = requires(const S& s) {
  validate(s);
};

class OptionsReader {
 public:
  // check: whether this table's and its nested tables' validate() rules are applied here.
  OptionsReader(const ConfigFile& file, std::string table, bool check = true)
      : file_(file), section_(file.section(table)), table_(table), check_(check) {}

  template <class T>
  void operator()(std::string_view key, T& field) {
    if constexpr (std::is_same_v<T, core::Detector>) {
      section_.read_enum(key,
                         [&](std::string_view name) { return assign(field, core::parse_detector(name)); });
    } else if constexpr (std::is_same_v<T, core::BinMapping>) {
      section_.read_enum(key,
                         [&](std::string_view name) { return assign(field, core::parse_bin_mapping(name)); });
    } else if constexpr (std::is_same_v<T, std::optional<double>>) {
      read_optional(key, field);
    } else if constexpr (requires { std::tuple_size<T>::value; }) {
      read_array(key, field);
    } else {
      section_.read(key, field);
    }
  }
  template <class T>
  void derived(std::string_view, T&) {}
  template <class S>
  void table(std::string_view name, S& nested) {
    nested_ = true;
    read_table(file_, table_ + "." + std::string(name), nested, nested_errors_, check_);
  }

  // The table's own problems (validate()'s too, for a table without nested ones), then the nested
  // tables', appended to errors.
  template <class S>
  void finish(const S& options, std::vector<std::string>& errors) {
    if constexpr (HasValidate<S>) {
      if (check_ && !nested_) section_.add_errors(validate(options));
    }
    section_.append_errors_to(errors);
    for (auto& e : nested_errors_) errors.push_back(std::move(e));
  }

  template <class S>
  static void read_table(const ConfigFile& file, const std::string& table, S& options,
                         std::vector<std::string>& errors, bool check = true) {
    OptionsReader reader(file, table, check);
    visit_fields(reader, options);
    reader.finish(options, errors);
  }

 private:
  template <class E>
  static bool assign(E& field, const std::optional<E>& value) {
    if (value) field = *value;
    return value.has_value();
  }
  // A number sets it; 0 turns it off (nullopt). A negative one is kept for validate() to refuse.
  void read_optional(std::string_view key, std::optional<double>& field) {
    double value = field.value_or(0.0);
    section_.read(key, value);
    field = value != 0.0 ? std::optional<double>(value) : std::nullopt;
  }
  template <std::size_t N>
  void read_array(std::string_view key, std::array<double, N>& field) {
    std::vector<double> values(field.begin(), field.end());
    section_.read(key, values);
    if (values.size() == N) {
      std::copy(values.begin(), values.end(), field.begin());
    } else {
      section_.add_errors({std::string(key) + ": " + std::to_string(values.size()) + " values, expected " +
                           std::to_string(N)});
    }
  }

  const ConfigFile& file_;
  ConfigSection section_;
  std::string table_;
  bool check_ = true;
  bool nested_ = false;
  std::vector<std::string> nested_errors_;
};

// Every table name the field list of S defines under `table` (S's own included).
class TableCollector {
 public:
  TableCollector(std::string prefix, std::vector<std::string>& names)
      : prefix_(std::move(prefix)), names_(names) {}
  template <class T>
  void operator()(std::string_view, T&) {}
  template <class T>
  void derived(std::string_view, T&) {}
  template <class N>
  void table(std::string_view name, N& nested) {
    collect(prefix_ + "." + std::string(name), nested, names_);
  }
  template <class S>
  static void collect(const std::string& table, S& options, std::vector<std::string>& names) {
    names.push_back(table);
    TableCollector c(table, names);
    visit_fields(c, options);
  }

 private:
  std::string prefix_;
  std::vector<std::string>& names_;
};

template <class S>
void collect_tables(const std::string& table, S& options, std::vector<std::string>& out) {
  TableCollector::collect(table, options, out);
}

}  // namespace pipescan::io
