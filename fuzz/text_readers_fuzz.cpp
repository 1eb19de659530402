// Fuzzes the readers of the files people write by hand: configs (every stage's tables), session.toml,
// station tables and range labels. The first byte picks the reader, the rest is the file. Invariants
// (abort on failure): every reader returns, never throws; what a table reader accepts is finite and
// within its documented bounds (stations, times strictly increasing, label ranges and angles).
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "pipescan/io/config/config_file.h"
#include "pipescan/io/config/inspect_options_file.h"
#include "pipescan/io/config/pipeline_config.h"
#include "pipescan/io/labels/range_labels.h"
#include "pipescan/io/session/session_folder.h"
#include "pipescan/io/session/station_table.h"

#define FUZZ_CHECK(cond)       \
  do {                         \
    if (!(cond)) std::abort(); \
  } while (0)

namespace {

namespace fs = std::filesystem;

const fs::path& scratch() {
  static const fs::path dir = [] {
    auto d = fs::temp_directory_path() / ("pipescan-fuzz-text-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

fs::path write(const std::string& name, std::string_view text) {
  const auto file = scratch() / name;
  std::ofstream(file, std::ios::binary).write(text.data(), static_cast<std::streamsize>(text.size()));
  return file;
}

void config(std::string_view text) {
  auto file = pipescan::io::ConfigFile::parse(text, "fuzz.toml");
  if (!file) return;
  pipescan::core::RangeExtractorOptions ranges;
  pipescan::core::CentreTrackerOptions tracker;
  pipescan::io::timeline::NavInterpolatorOptions nav;
  (void)pipescan::io::read_pipeline_options(*file, ranges, tracker, nav);
  pipescan::core::CentreSmootherOptions smoothing;
  pipescan::core::SectionBuilderOptions sections;
  pipescan::core::SectionFitOptions fit;
  pipescan::core::BaseDiameterOptions base;
  pipescan::core::DefectDetectorOptions defects;
  (void)pipescan::io::read_inspect_options(*file, {smoothing, sections, fit, base, defects}, 0.46);
}

void session(std::string_view text) {
  write("session.toml", text);
  auto s = pipescan::io::read_session(scratch());
  if (s) FUZZ_CHECK(!s->metadata.nominal_diameter_m || std::isfinite(*s->metadata.nominal_diameter_m));
}

void stations(std::string_view text) {
  const auto rows = pipescan::io::read_station_table(write("t.csv", text), {"t_s", "time_s"},
                                                     {"distance_m", "payout_m", "y_m", "station_m"});
  if (!rows) return;
  FUZZ_CHECK(rows->size() >= 2);
  for (std::size_t k = 0; k < rows->size(); ++k) {
    FUZZ_CHECK(std::isfinite((*rows)[k].t_s) && std::isfinite((*rows)[k].distance_m));
    FUZZ_CHECK(std::abs((*rows)[k].distance_m) <= 1e6);
    FUZZ_CHECK(k == 0 || (*rows)[k].t_s > (*rows)[k - 1].t_s);
  }
}

void labels(std::string_view text) {
  const auto rows = pipescan::io::read_range_labels(write("labels.csv", text));
  if (!rows) return;
  for (const auto& l : *rows) {
    FUZZ_CHECK(l.angle_grad >= 0.0 && l.angle_grad < 400.0);
    FUZZ_CHECK(!l.range_m || (*l.range_m >= 0.0 && *l.range_m <= pipescan::io::kMaxLabelRange_m));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  switch (data[0] % 4) {
    case 0:
      config(text);
      break;
    case 1:
      session(text);
      break;
    case 2:
      stations(text);
      break;
    default:
      labels(text);
  }
  return 0;
}
