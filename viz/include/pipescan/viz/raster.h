#pragma once
// Colours a grid of values (row-major, rows x columns; NaN = no data) into an image with a colour
// map over [low, high]: the raster of a waterfall or of an unrolled deviation map (plot.h draws it
// with axes and a colour bar). Values outside the range are clamped; no-data cells get `empty`.
#include <QColor>
#include <QImage>
#include <span>

#include "pipescan/viz/colour_map.h"

namespace pipescan::viz {

QImage colourise(std::span<const double> values, int rows, int columns, ColourMap map, double low, double high,
                 QColor empty = QColor(255, 255, 255));

}  // namespace pipescan::viz
