#pragma once
// The project's one config format: TOML, one [section] per stage, keys = the Options field names.
// ConfigFile::load parses a file; section("ranges.paper") gives typed reads into an Options struct.
// Every problem (wrong type, unknown key, out-of-range value reported by a validator) is collected
// as "file:line: section.key = value: rule", so a user fixes a config in one pass.
// Not thread-safe; cheap to copy (shared parsed document).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/io/io_error.h"

namespace pipescan::io {

class ConfigSection;

class ConfigFile {
 public:
  // Parses a TOML file; a syntax error comes back with its line in IoError::offset.
  static Result<ConfigFile> load(const std::filesystem::path& file);
  static Result<ConfigFile> parse(std::string_view text, const std::filesystem::path& name = "<config>");
  // An empty config: every section reads nothing and keeps the defaults.
  ConfigFile();
  ~ConfigFile();
  ConfigFile(const ConfigFile&);
  ConfigFile& operator=(const ConfigFile&);

  // The table at a dotted path ("ranges.paper"); an absent table reads as empty.
  ConfigSection section(std::string_view dotted_name) const;
  bool has_section(std::string_view dotted_name) const;
  const std::filesystem::path& file() const;
  // Every table that holds a key itself (dotted name, line of its first key), in document order.
  struct Table {
    std::string name;
    std::size_t line = 0;
  };
  std::vector<Table> tables_with_keys() const;
  // "file:line: [name]: unknown table (known: ...)" for each table with keys not in `known` (keys at
  // the top level are the table "" and read as "top level"): a misspelt table would keep the defaults.
  std::vector<std::string> unknown_tables(const std::vector<std::string>& known) const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

class ConfigSection {
 public:
  // Each read leaves `value` unchanged when the key is absent, and records an error when the
  // key holds the wrong type. Integers read into double; doubles never read into int.
  void read(std::string_view key, double& value);
  void read(std::string_view key, std::optional<double>& value);  // set when the key is present
  void read(std::string_view key, int& value);
  void read(std::string_view key, std::size_t& value);  // a non-negative integer
  void read(std::string_view key, bool& value);
  void read(std::string_view key, std::string& value);
  void read(std::string_view key, std::vector<double>& value);
  // For enums: reads a string and hands it to parse, which returns false if it is not a known name.
  void read_enum(std::string_view key, const std::function<bool(std::string_view)>& parse);
  // Marks a key as read elsewhere (an array of tables read item by item through section("t.key[i]")),
  // so that errors() does not call it unknown.
  void accept(std::string_view key);
  // Adds validator messages ("Struct::field = v: rule") with this section's location.
  void add_errors(const std::vector<std::string>& messages);
  // Problems so far, plus one per key in the table that no read asked for (a typo guard).
  std::vector<std::string> errors() const;
  // Appends errors() to `all` (a reader of several sections collects them in one list).
  void append_errors_to(std::vector<std::string>& all) const;
  const std::string& name() const { return name_; }

 private:
  friend class ConfigFile;
  ConfigSection(std::shared_ptr<const ConfigFile::Impl> impl, std::string name);
  std::string where(std::string_view key) const;
  std::shared_ptr<const ConfigFile::Impl> impl_;
  std::string name_;
  std::vector<std::string> read_keys_;
  std::vector<std::string> errors_;
};

}  // namespace pipescan::io
