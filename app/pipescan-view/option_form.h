#pragma once
// A form of an options struct built from its field list (visit_fields): one editor per config key,
// under a heading per table, each with the field's header comment as its tooltip (option_docs.py).
// The editors are bound to the fields of options held by the caller: store() writes them there,
// load() shows them again. Tables listed in `skip` are left out.
#include <QFormLayout>
#include <QWidget>
#include <algorithm>
#include <array>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pipescan/core/sonar/range_extractor.h"

namespace pipescan::view {

class OptionForm : public QWidget {
  Q_OBJECT
 public:
  explicit OptionForm(QWidget* parent = nullptr);
  // A table of fields under its dotted config name ("ranges", "inspect.section_fit").
  template <class S>
  void add_table(const std::string& path, S& options, const std::set<std::string>& skip = {});
  // Editors -> fields; the keys whose text is not a valid value (those fields keep their value).
  std::vector<std::string> store();
  void load();  // fields -> editors
  // The config key of every editor, and its tooltip (tests).
  std::vector<std::pair<std::string, QString>> keys() const;
  QWidget* editor(const std::string& key) const;

  // One editor per field type (public for the builder below).
  void add(const std::string& key, double& field);
  void add(const std::string& key, int& field);
  void add(const std::string& key, std::size_t& field);
  void add(const std::string& key, bool& field);
  void add(const std::string& key, std::optional<double>& field);
  void add(const std::string& key, std::vector<double>& field);
  template <std::size_t N>
  void add(const std::string& key, std::array<double, N>& field);
  template <class E>
  requires std::is_enum_v<E>
  void add(const std::string& key, E& field);
  void heading(const std::string& path);

 private:
  void add_numbers(const std::string& key, std::function<std::vector<double>()> get,
                   std::function<bool(const std::vector<double>&)> set);
  void add_choice(const std::string& key, const std::vector<std::string>& names,
                  std::function<std::string()> get, std::function<void(const std::string&)> set);
  void row(const std::string& key, QWidget* editor, std::function<bool()> store, std::function<void()> load);
  template <class Box, class Field>
  void spin_row(const std::string& key, Box* box, Field& field);
  QFormLayout* layout_;
  struct Binding {
    std::string key;
    QWidget* editor;
    std::function<bool()> store;
    std::function<void()> load;
  };
  std::vector<Binding> bindings_;
};

// Visits an options struct into a form.
class FormBuilder {
 public:
  FormBuilder(OptionForm& form, std::string path, const std::set<std::string>& skip)
      : form_(form), path_(std::move(path)), skip_(skip) {}
  template <class T>
  void operator()(std::string_view key, T& field) {
    form_.add(path_ + "." + std::string(key), field);
  }
  template <class T>
  void derived(std::string_view, T&) {}
  template <class S>
  void table(std::string_view name, S& nested) {
    const std::string path = path_ + "." + std::string(name);
    if (skip_.count(path)) return;
    form_.heading(path);
    FormBuilder sub(form_, path, skip_);
    visit_fields(sub, nested);
  }

 private:
  OptionForm& form_;
  std::string path_;
  const std::set<std::string>& skip_;
};

template <class S>
void OptionForm::add_table(const std::string& path, S& options, const std::set<std::string>& skip) {
  heading(path);
  FormBuilder b(*this, path, skip);
  visit_fields(b, options);
}

template <std::size_t N>
void OptionForm::add(const std::string& key, std::array<double, N>& field) {
  add_numbers(
      key, [&field] { return std::vector<double>(field.begin(), field.end()); },
      [&field](const std::vector<double>& v) {
        if (v.size() != N) return false;
        std::copy(v.begin(), v.end(), field.begin());
        return true;
      });
}

// The values of each enum a field list holds (a new one fails to compile here until listed).
inline std::vector<core::Detector> enum_values(core::Detector) {
  return {std::begin(core::kAllDetectors), std::end(core::kAllDetectors)};
}
inline std::vector<core::BinMapping> enum_values(core::BinMapping) {
  return {core::BinMapping::Published, core::BinMapping::EdgeCentre};
}

template <class E>
requires std::is_enum_v<E>
void OptionForm::add(const std::string& key, E& field) {
  const std::vector<E> values = enum_values(E{});
  std::vector<std::string> names;
  for (E v : values) names.emplace_back(core::to_string(v));
  add_choice(
      key, names, [&field] { return std::string(core::to_string(field)); },
      [&field, values](const std::string& n) {
        for (E v : values)
          if (core::to_string(v) == n) field = v;
      });
}

}  // namespace pipescan::view
