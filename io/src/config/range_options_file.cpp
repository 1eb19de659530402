#include "pipescan/io/config/range_options_file.h"

#include "pipescan/io/config/options_reader.h"

namespace pipescan::io {

std::vector<std::string> read_range_options(const ConfigFile& file, core::RangeExtractorOptions& options) {
  std::vector<std::string> errors;
  OptionsReader::read_table(file, "ranges", options, errors);
  return errors;
}

}  // namespace pipescan::io
