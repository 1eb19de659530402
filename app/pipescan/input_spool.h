#pragma once
// Logs from a pipe: "-" (standard input), a FIFO or a character device is copied once into a private
// temporary folder, under its own name (Ping Viewer names carry the start time), and read from there;
// a regular file or a folder is read where it is. A copy is bounded in size, total time and idle time,
// and goes with the spool, at a signal too; a killed run's copy is removed by the next spool.
// A block device is refused: a disk is no log.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "pipescan/io/io_error.h"

namespace pipescan::app {

// Bounds on one copy. An hour's Ping360 log is about 50 MB; a day-long dive fits the defaults.
struct SpoolLimits {
  double max_mb = 16384.0;  // a copy past this is an endless device, not a log
  double max_s = 4 * 3600.0;
  double idle_s = 60.0;  // no byte for this long: a FIFO with no writer, a silent device
};
void add_spool_options(CLI::App& cli, SpoolLimits& limits);

class InputSpool {
 public:
  explicit InputSpool(SpoolLimits limits = {}) : limits_(limits) {}
  InputSpool(const InputSpool&) = delete;
  InputSpool& operator=(const InputSpool&) = delete;
  ~InputSpool();

  io::Result<std::filesystem::path> take(const std::string& input);
  // take() with the input replaced by what to read; false (the error printed after `who`) on failure.
  bool take_in_place(std::string& input, const std::string& who);
  bool take_all(std::vector<std::string>& inputs, const std::string& who);

 private:
  io::Result<void> make_folder();
  io::Result<void> copy(int fd, const std::string& input, const std::string& what,
                        const std::filesystem::path& copy);
  SpoolLimits limits_;
  std::filesystem::path folder_;  // created on the first copy, flocked while this spool lives
  int lock_fd_ = -1;
  int copies_ = 0;
};

inline constexpr const char* kStandardInput = "-";
inline constexpr const char* kSpoolFolderPrefix = "pipescan-input-";

}  // namespace pipescan::app
