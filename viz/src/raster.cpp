#include "pipescan/viz/raster.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pipescan::viz {

QImage colourise(std::span<const double> values, int rows, int columns, ColourMap map, double low, double high,
                 QColor empty) {
  if (rows <= 0 || columns <= 0 || values.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(columns)) {
    throw std::invalid_argument("colourise: values.size() must be rows * columns, both > 0");
  }
  if (!(high > low)) throw std::invalid_argument("colourise: high must be above low");
  const ColourTable& table = colour_table(map);
  QImage image(columns, rows, QImage::Format_RGB32);
  for (int r = 0; r < rows; ++r) {
    auto* line = reinterpret_cast<QRgb*>(image.scanLine(r));
    for (int c = 0; c < columns; ++c) {
      const double v = values[static_cast<std::size_t>(r) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(c)];
      if (!std::isfinite(v)) {
        line[c] = empty.rgb();
        continue;
      }
      const double t = std::clamp((v - low) / (high - low), 0.0, 1.0);
      line[c] = table[static_cast<std::size_t>(std::lround(t * 255.0))];
    }
  }
  return image;
}

}  // namespace pipescan::viz
