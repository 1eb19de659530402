#pragma once
// Colour maps for sonar intensities (0..255) and signed deviations, as 256-entry RGB lookup tables.
// Sonar views use Ping Viewer's look by default (dark blue to yellow-white, "Ocean"-like); deviation
// maps are diverging (blue inward, white zero, red outward) so that the sign reads at a glance.
// Pure values, thread-safe.
#include <QColor>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace pipescan::viz {

// Ocean (Ping Viewer's default look), Thermal (black-red-yellow-white, like its thermal palettes),
// the perceptual Viridis and Inferno, Gray, and Diverging for signed deviations.
enum class ColourMap { Ocean, Viridis, Gray, Diverging, Thermal, Inferno };
inline constexpr ColourMap kSonarColourMaps[] = {ColourMap::Ocean, ColourMap::Thermal, ColourMap::Viridis,
                                                 ColourMap::Inferno, ColourMap::Gray};
std::string to_string(ColourMap map);
bool parse(std::string_view name, ColourMap& map);

using ColourTable = std::array<QRgb, 256>;
// The 256-entry table of a map (OpenCV's COLORMAP tables for Ocean and Viridis).
const ColourTable& colour_table(ColourMap map);

}  // namespace pipescan::viz
