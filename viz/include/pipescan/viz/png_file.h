#pragma once
// A QImage as a PNG file, written through io::OutputFile (atomic, every write checked).
#include <QImage>
#include <filesystem>

#include "pipescan/io/io_error.h"

namespace pipescan::viz {

io::Result<void> write_png(const QImage& image, const std::filesystem::path& file);

}  // namespace pipescan::viz
