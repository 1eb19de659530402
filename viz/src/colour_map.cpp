#include "pipescan/viz/colour_map.h"

#include <opencv2/imgproc.hpp>

namespace pipescan::viz {
namespace {

ColourTable from_opencv(int cv_map) {
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  cv::Mat bgr;
  cv::applyColorMap(ramp, bgr, cv_map);
  ColourTable table{};
  for (int i = 0; i < 256; ++i) {
    const auto& p = bgr.at<cv::Vec3b>(0, i);
    table[static_cast<std::size_t>(i)] = qRgb(p[2], p[1], p[0]);
  }
  return table;
}

ColourTable diverging() {
  // Blue (-1) to white (0) to red (+1), linear in RGB.
  ColourTable table{};
  for (int i = 0; i < 256; ++i) {
    const double t = (i - 127.5) / 127.5;
    const int fade = static_cast<int>(255 * (1.0 - std::abs(t)));
    table[static_cast<std::size_t>(i)] = t < 0 ? qRgb(fade, fade, 255) : qRgb(255, fade, fade);
  }
  return table;
}

ColourTable gray() {
  ColourTable table{};
  for (int i = 0; i < 256; ++i) table[static_cast<std::size_t>(i)] = qRgb(i, i, i);
  return table;
}

}  // namespace

std::string to_string(ColourMap map) {
  switch (map) {
    case ColourMap::Ocean:
      return "ocean";
    case ColourMap::Viridis:
      return "viridis";
    case ColourMap::Gray:
      return "gray";
    case ColourMap::Diverging:
      return "diverging";
    case ColourMap::Thermal:
      return "thermal";
    case ColourMap::Inferno:
      return "inferno";
  }
  return "ocean";
}

bool parse(std::string_view name, ColourMap& map) {
  for (ColourMap m : {ColourMap::Ocean, ColourMap::Viridis, ColourMap::Gray, ColourMap::Diverging,
                      ColourMap::Thermal, ColourMap::Inferno}) {
    if (name == to_string(m)) {
      map = m;
      return true;
    }
  }
  return false;
}

const ColourTable& colour_table(ColourMap map) {
  static const ColourTable ocean = from_opencv(cv::COLORMAP_OCEAN);
  static const ColourTable viridis = from_opencv(cv::COLORMAP_VIRIDIS);
  static const ColourTable grays = gray();
  static const ColourTable div = diverging();
  static const ColourTable thermal = from_opencv(cv::COLORMAP_HOT);
  static const ColourTable inferno = from_opencv(cv::COLORMAP_INFERNO);
  switch (map) {
    case ColourMap::Ocean:
      return ocean;
    case ColourMap::Viridis:
      return viridis;
    case ColourMap::Gray:
      return grays;
    case ColourMap::Diverging:
      return div;
    case ColourMap::Thermal:
      return thermal;
    case ColourMap::Inferno:
      return inferno;
  }
  return ocean;
}

}  // namespace pipescan::viz
