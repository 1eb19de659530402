#pragma once
// A command's table output: a file (through io::OutputFile, so a failed run leaves no partial file)
// or "-" for standard output (checked by main() after the command).
#include <iostream>
#include <optional>
#include <string>

#include "pipescan/io/output/output_file.h"

namespace pipescan::app {

class OutputTarget {
 public:
  static io::Result<OutputTarget> open(const std::string& path) {
    OutputTarget t;
    if (path == "-") return t;
    auto file = io::OutputFile::create(path);
    if (!file) return tl::unexpected(file.error());
    t.file_.emplace(std::move(*file));
    return t;
  }
  std::ostream& stream() { return file_ ? file_->stream() : std::cout; }
  io::Result<void> commit() {
    if (file_) return file_->commit();
    return {};
  }

 private:
  std::optional<io::OutputFile> file_;
};

}  // namespace pipescan::app
