#pragma once
// Logs from a pipe: "-" (standard input) or a FIFO is copied once into a private temporary folder,
// under the FIFO's own name (Ping Viewer names carry the start time), and read from there as often as
// the readers need; a regular file or a folder is read where it is. The copies go with the spool.
#include <filesystem>
#include <string>
#include <vector>

#include "pipescan/io/io_error.h"

namespace pipescan::app {

class InputSpool {
 public:
  InputSpool() = default;
  InputSpool(const InputSpool&) = delete;
  InputSpool& operator=(const InputSpool&) = delete;
  ~InputSpool();

  io::Result<std::filesystem::path> take(const std::string& input);
  // take() with the input replaced by what to read; false (the error printed after `who`) on failure.
  bool take_in_place(std::string& input, const std::string& who);
  bool take_all(std::vector<std::string>& inputs, const std::string& who);

 private:
  std::filesystem::path folder_;  // created on the first copy
};

inline constexpr const char* kStandardInput = "-";

}  // namespace pipescan::app
