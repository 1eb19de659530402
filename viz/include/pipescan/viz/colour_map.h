#pragma once
// Colour maps for sonar intensities (0..255) and signed deviations, as 256-entry RGB lookup tables.
// Sonar views use Ping Viewer's look by default (dark blue to yellow-white, "Ocean"-like); deviation
// maps are diverging (blue inward, white zero, red outward) so that the sign reads at a glance.
// Pure values, thread-safe.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include <QColor>

namespace pipescan::viz {

enum class ColourMap { Ocean, Viridis, Gray, Diverging };
std::string to_string(ColourMap map);
bool parse(std::string_view name, ColourMap& map);

using ColourTable = std::array<QRgb, 256>;
// The 256-entry table of a map (OpenCV's COLORMAP tables for Ocean and Viridis).
const ColourTable& colour_table(ColourMap map);

}  // namespace pipescan::viz
