#pragma once
// Test support: a copy of a Ping Viewer log with every Ping360 device_data (2300) re-encoded as the
// auto_device_data (2301) that auto-transmit firmware (>= 3.3) sends, the same samples and header.
// Returns the number of profiles converted (0 when the log cannot be read or written).
#include <filesystem>
#include <vector>

#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/pingviewer/log_reader.h"
#include "pipescan/io/pingviewer/log_writer.h"

namespace pipescan::test {

inline std::size_t write_auto_transmit_copy(const std::filesystem::path& from,
                                            const std::filesystem::path& to) {
  auto reader = io::pingviewer::LogReader::open(from);
  if (!reader) return 0;
  auto writer = io::pingviewer::LogWriter::create(to, (*reader)->header());
  if (!writer) return 0;
  std::size_t converted = 0;
  while (auto item = (*reader)->next()) {
    if (!*item) continue;
    const auto& m = (*item)->message;
    std::vector<std::uint8_t> bytes;
    if (const auto* d = std::get_if<io::ping::Ping360DeviceData>(&m)) {
      io::ping::Ping360AutoDeviceData a;
      a.mode = d->mode;
      a.gain_setting = d->gain_setting;
      a.angle = d->angle;
      a.transmit_duration = d->transmit_duration;
      a.sample_period = d->sample_period;
      a.transmit_frequency = d->transmit_frequency;
      a.start_angle = 0;
      a.stop_angle = 399;
      a.num_steps = 1;
      a.number_of_samples = d->number_of_samples;
      a.data = d->data;
      bytes = io::ping::encode(a);
      ++converted;
    } else {
      bytes = io::ping::encode(m);
    }
    if (!writer->write_record((*item)->t_s, bytes)) return 0;
  }
  return writer->close() ? converted : 0;
}

}  // namespace pipescan::test
