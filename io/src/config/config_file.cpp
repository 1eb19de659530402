#include "pipescan/io/config/config_file.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

namespace pipescan::io {

struct ConfigFile::Impl {
  toml::table root;
  std::filesystem::path file;
};

namespace {

std::string line_of(const toml::node& node) { return std::to_string(node.source().begin.line); }

}  // namespace

ConfigFile::ConfigFile() : impl_(std::make_shared<Impl>()) {}
ConfigFile::~ConfigFile() = default;
ConfigFile::ConfigFile(const ConfigFile&) = default;
ConfigFile& ConfigFile::operator=(const ConfigFile&) = default;

Result<ConfigFile> ConfigFile::parse(std::string_view text, const std::filesystem::path& name) {
  auto impl = std::make_shared<Impl>();
  impl->file = name;
  try {
    impl->root = toml::parse(text, name.string());
  } catch (const toml::parse_error& e) {
    IoError error;
    error.file = name;
    error.offset = e.source().begin.line;
    error.field = "config line " + std::to_string(e.source().begin.line);
    error.what = std::string(e.description());
    return tl::unexpected(error);
  }
  ConfigFile config;
  config.impl_ = impl;
  return config;
}

Result<ConfigFile> ConfigFile::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    return tl::unexpected(file_error(file, "config", "cannot open the file", errno));
  }
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), file);
}

bool ConfigFile::has_section(std::string_view dotted_name) const {
  return impl_->root.at_path(dotted_name).is_table();
}

ConfigSection ConfigFile::section(std::string_view dotted_name) const {
  return ConfigSection(impl_, std::string(dotted_name));
}

const std::filesystem::path& ConfigFile::file() const { return impl_->file; }

std::vector<ConfigFile::Table> ConfigFile::tables_with_keys() const {
  std::vector<Table> out;
  auto visit = [&](auto&& self, const toml::table& t, const std::string& name) -> void {
    std::optional<std::size_t> first_key_line;
    for (const auto& [key, node] : t) {
      if (const toml::table* sub = node.as_table()) {
        self(self, *sub, name.empty() ? std::string(key.str()) : name + "." + std::string(key.str()));
      } else if (!first_key_line || node.source().begin.line < *first_key_line) {
        first_key_line = node.source().begin.line;
      }
    }
    if (first_key_line) out.push_back({name, *first_key_line});
  };
  visit(visit, impl_->root, "");
  return out;
}

std::vector<std::string> ConfigFile::unknown_tables(const std::vector<std::string>& known) const {
  std::vector<std::string> errors;
  for (const auto& t : tables_with_keys()) {
    if (std::find(known.begin(), known.end(), t.name) != known.end()) continue;
    std::string names;
    for (const auto& k : known) names += (names.empty() ? "" : ", ") + k;
    errors.push_back(file().string() + ":" + std::to_string(t.line) + ": [" +
                     (t.name.empty() ? std::string("top level") : t.name) + "]: unknown table (known: " + names +
                     ")");
  }
  return errors;
}

ConfigSection::ConfigSection(std::shared_ptr<const ConfigFile::Impl> impl, std::string name)
    : impl_(std::move(impl)), name_(std::move(name)) {}

std::string ConfigSection::where(std::string_view key) const {
  const toml::node* node = impl_->root.at_path(name_ + "." + std::string(key)).node();
  std::string text = impl_->file.string();
  if (node) text += ":" + line_of(*node);
  return text + ": " + name_ + "." + std::string(key);
}

namespace {

template <class Fn>
void read_node(const toml::table& root, const std::string& path, Fn&& fn) {
  if (const toml::node* node = root.at_path(path).node()) fn(*node);
}

}  // namespace

void ConfigSection::read(std::string_view key, double& value) {
  read_keys_.emplace_back(key);
  read_node(impl_->root, name_ + "." + std::string(key), [&](const toml::node& node) {
    if (node.is_number()) {
      value = node.value<double>().value_or(value);
    } else {
      errors_.push_back(where(key) + ": expected a number");
    }
  });
}

void ConfigSection::read(std::string_view key, std::optional<double>& value) {
  read_keys_.emplace_back(key);
  read_node(impl_->root, name_ + "." + std::string(key), [&](const toml::node& node) {
    if (node.is_number()) {
      value = node.value<double>();
    } else {
      errors_.push_back(where(key) + ": expected a number");
    }
  });
}

void ConfigSection::read(std::string_view key, int& value) {
  read_keys_.emplace_back(key);
  read_node(impl_->root, name_ + "." + std::string(key), [&](const toml::node& node) {
    if (node.is_integer()) {
      const auto v = node.value<std::int64_t>().value_or(value);
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
        errors_.push_back(where(key) + " = " + std::to_string(v) + ": out of the integer range");
      } else {
        value = static_cast<int>(v);
      }
    } else {
      errors_.push_back(where(key) + ": expected an integer");
    }
  });
}

void ConfigSection::read(std::string_view key, std::size_t& value) {
  read_keys_.emplace_back(key);
  read_node(impl_->root, name_ + "." + std::string(key), [&](const toml::node& node) {
    const auto v = node.value<std::int64_t>();
    if (!node.is_integer() || !v) {
      errors_.push_back(where(key) + ": expected a non-negative integer");
    } else if (*v < 0) {
      errors_.push_back(where(key) + " = " + std::to_string(*v) + ": expected a non-negative integer");
    } else {
      value = static_cast<std::size_t>(*v);
    }
  });
}

void ConfigSection::read(std::string_view key, bool& value) {
  read_keys_.emplace_back(key);
  read_node(impl_->root, name_ + "." + std::string(key), [&](const toml::node& node) {
    if (node.is_boolean()) {
      value = node.value<bool>().value_or(value);
    } else {
      errors_.push_back(where(key) + ": expected true or false");
    }
  });
}

void ConfigSection::read(std::string_view key, std::string& value) {
  read_keys_.emplace_back(key);
  read_node(impl_->root, name_ + "." + std::string(key), [&](const toml::node& node) {
    if (node.is_string()) {
      value = node.value<std::string>().value_or(value);
    } else {
      errors_.push_back(where(key) + ": expected a string");
    }
  });
}

void ConfigSection::read(std::string_view key, std::vector<double>& value) {
  read_keys_.emplace_back(key);
  read_node(impl_->root, name_ + "." + std::string(key), [&](const toml::node& node) {
    const toml::array* array = node.as_array();
    if (!array) {
      errors_.push_back(where(key) + ": expected an array of numbers");
      return;
    }
    std::vector<double> out;
    for (const toml::node& item : *array) {
      if (!item.is_number()) {
        errors_.push_back(where(key) + ": expected an array of numbers");
        return;
      }
      out.push_back(item.value<double>().value_or(0.0));
    }
    value = std::move(out);
  });
}

void ConfigSection::read_enum(std::string_view key, const std::function<bool(std::string_view)>& parse) {
  std::string text;
  const bool present = impl_->root.at_path(name_ + "." + std::string(key)).node() != nullptr;
  read(key, text);
  if (present && !text.empty() && !parse(text)) {
    errors_.push_back(where(key) + " = \"" + text + "\": not one of the known names");
  }
}

void ConfigSection::add_errors(const std::vector<std::string>& messages) {
  for (const std::string& m : messages) errors_.push_back(impl_->file.string() + ": [" + name_ + "] " + m);
}

void ConfigSection::append_errors_to(std::vector<std::string>& all) const {
  for (auto& e : errors()) all.push_back(std::move(e));
}

void ConfigSection::accept(std::string_view key) { read_keys_.emplace_back(key); }

std::vector<std::string> ConfigSection::errors() const {
  std::vector<std::string> all = errors_;
  if (const toml::table* table = impl_->root.at_path(name_).as_table()) {
    for (const auto& [key, node] : *table) {
      if (node.is_table()) continue;  // a sub-section, read through its own ConfigSection
      const std::string k(key.str());
      if (std::find(read_keys_.begin(), read_keys_.end(), k) == read_keys_.end()) {
        all.push_back(impl_->file.string() + ":" + line_of(node) + ": " + name_ + "." + k + ": unknown key");
      }
    }
  }
  return all;
}

}  // namespace pipescan::io
