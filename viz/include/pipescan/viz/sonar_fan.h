#pragma once
// The Ping360 polar image ("fan"): profiles drawn at their head angles around the sonar, as Ping
// Viewer shows them, with optional overlays (wall points, a fitted circle, range rings and labels).
// Display frame: the sonar at the image centre, x to the right, z up; a head angle a is drawn at the
// clock angle zero + a (clockwise) or zero - a (counter-clockwise), zero given as a clock hour
// (12 = up). Each profile fills the sector of its angular width; the latest profile at an angle wins.
// Headless (QImage, no display). Not thread-safe.
#include <QColor>
#include <QImage>
#include <QRectF>
#include <memory>
#include <vector>

#include "pipescan/core/sonar/sonar_profile.h"
#include "pipescan/viz/colour_map.h"

namespace pipescan::viz {

struct SonarFanOptions {
  // Width and height of the square image (px).
  int size_px = 640;
  // Radius drawn at the image edge (m); 0 = the largest range among the profiles added.
  double max_range_m = 0.0;
  // Polar resolution: angle bins per turn and range bins along a radius.
  int angle_bins = 800;
  int range_bins = 600;
  ColourMap colour_map = ColourMap::Ocean;
  // Where head angle 0 is drawn (clock hour, 12 = up) and which way angles grow.
  double zero_clock_hour = 12.0;
  bool clockwise = true;
  // About this many range rings at round ranges (0 = none), drawn with their labels in metres.
  int ring_count = 4;
};
std::vector<std::string> validate(const SonarFanOptions& options);

class SonarFan {
 public:
  explicit SonarFan(const SonarFanOptions& options = {});  // throws std::invalid_argument
  ~SonarFan();
  SonarFan(SonarFan&&) noexcept;
  SonarFan& operator=(SonarFan&&) noexcept;

  // Forgets the profiles, points and circles, keeping the options and the pixel mapping (a viewer
  // draws a fan per frame with one SonarFan).
  void clear();
  // Draws the profile across [angle - width/2, angle + width/2].
  void add_profile(const core::SonarProfile& profile, double angle_width_rad);
  // A marker at head angle and range (a detected wall point).
  void add_point(double angle_rad, double range_m, QColor colour = QColor(255, 64, 64));
  // A circle in the display frame (centre x right, z up; m), e.g. a fitted pipe section.
  void add_circle(double centre_x_m, double centre_z_m, double radius_m, QColor colour = QColor(80, 255, 80));
  // Head angle and range to the display frame (x right, z up; m).
  void to_display(double angle_rad, double range_m, double& x_m, double& z_m) const;
  // The display point's pixel (column, row).
  void to_pixel(double x_m, double z_m, double& column, double& row) const;

  QImage render() const;
  double max_range_m() const;
  // Where the last render() put the rings' labels (pixels): clear of every marker, or left out.
  const std::vector<QRectF>& ring_label_boxes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipescan::viz
