#include "pipescan/viz/sonar_fan.h"

#include <QPainter>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "pipescan/core/options_check.h"
#include "pipescan/viz/plot.h"

namespace pipescan::viz {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kRadPerClockHour = kTwoPi / 12.0;
constexpr double kPointRadiusPx = 3.0;
constexpr double kLabelMarginPx = 4.0;
// Where a ring's label may sit, clockwise from 12 o'clock (deg): the first clear of every marker.
constexpr double kLabelClockDeg[] = {0.0, 45.0, -45.0, 90.0, -90.0, 135.0, -135.0, 180.0};

// Just inside the ring at one of kLabelClockDeg, clear of the markers (and their radius); none: no label.
std::optional<QRectF> free_label_box(QPointF centre, double r_px, QSizeF text,
                                     const std::vector<QPointF>& markers) {
  for (const double deg : kLabelClockDeg) {
    const double a = deg * std::numbers::pi / 180.0;
    const double inside = r_px - kLabelMarginPx - 0.5 * std::hypot(text.width(), text.height());
    if (inside <= 0.0) return std::nullopt;
    const QPointF at(centre.x() + inside * std::sin(a), centre.y() - inside * std::cos(a));
    const QRectF box(at.x() - 0.5 * text.width(), at.y() - 0.5 * text.height(), text.width(), text.height());
    const QRectF keep_out = box.adjusted(-kPointRadiusPx, -kPointRadiusPx, kPointRadiusPx, kPointRadiusPx);
    if (std::none_of(markers.begin(), markers.end(), [&](const QPointF& p) { return keep_out.contains(p); }))
      return box;
  }
  return std::nullopt;
}

}  // namespace

std::vector<std::string> validate(const SonarFanOptions& o) {
  std::vector<std::string> errors;
  if (o.size_px < 32 || o.size_px > 16384)
    errors.push_back("SonarFanOptions::size_px = " + std::to_string(o.size_px) + ": must be in [32, 16384]");
  if (!(o.max_range_m >= 0.0))
    errors.push_back("SonarFanOptions::max_range_m = " + std::to_string(o.max_range_m) + ": must be >= 0");
  if (o.angle_bins < 8)
    errors.push_back("SonarFanOptions::angle_bins = " + std::to_string(o.angle_bins) + ": must be >= 8");
  if (o.range_bins < 8)
    errors.push_back("SonarFanOptions::range_bins = " + std::to_string(o.range_bins) + ": must be >= 8");
  if (o.ring_count < 0)
    errors.push_back("SonarFanOptions::ring_count = " + std::to_string(o.ring_count) + ": must be >= 0");
  return errors;
}

struct SonarFan::Impl {
  SonarFanOptions options;
  // Polar grid: intensity per (angle bin, range bin), with the range step each angle bin was drawn at.
  struct Ray {
    std::vector<std::uint8_t> intensity;
    double range_step_m = 0.0;
    bool filled = false;
  };
  std::vector<Ray> rays;
  double largest_range_m = 0.0;
  struct Point {
    double angle_rad, range_m;
    QColor colour;
  };
  std::vector<Point> points;
  struct Circle {
    double x_m, z_m, radius_m;
    QColor colour;
  };
  std::vector<Circle> circles;
  mutable std::vector<QRectF> label_boxes;  // render()'s, for ring_label_boxes()
  // Each pixel's polar bin and range (m; negative outside the disc), for the range limit they were
  // made at: the atan2 and hypot of a pixel are paid once, not per render.
  std::vector<std::uint32_t> pixel_bin;
  std::vector<double> pixel_range_m;
  double pixel_limit_m = -1.0;
  void map_pixels(double limit);

  double range_limit() const { return options.max_range_m > 0.0 ? options.max_range_m : largest_range_m; }
  // Clock angle (clockwise from up, rad) of a head angle.
  double clock_angle(double angle_rad) const {
    const double zero = options.zero_clock_hour * kRadPerClockHour;
    return options.clockwise ? zero + angle_rad : zero - angle_rad;
  }
};

void SonarFan::Impl::map_pixels(double limit) {
  if (limit == pixel_limit_m) return;
  const int size = options.size_px;
  const double half = size / 2.0;
  const double m_per_px = limit / half;
  pixel_bin.resize(static_cast<std::size_t>(size) * size);
  pixel_range_m.resize(pixel_bin.size());
  for (int row = 0; row < size; ++row) {
    for (int col = 0; col < size; ++col) {
      const auto i = static_cast<std::size_t>(row) * size + col;
      const double x = (col + 0.5 - half) * m_per_px;
      const double z = (half - row - 0.5) * m_per_px;
      const double r = std::hypot(x, z);
      double phi = std::atan2(x, z);
      if (phi < 0) phi += kTwoPi;
      pixel_bin[i] = static_cast<std::uint32_t>(
          std::min<double>(phi / kTwoPi * options.angle_bins, options.angle_bins - 1));
      pixel_range_m[i] = r > limit ? -1.0 : r;
    }
  }
  pixel_limit_m = limit;
}

void SonarFan::clear() {
  for (auto& ray : impl_->rays) ray.filled = false;
  impl_->points.clear();
  impl_->circles.clear();
  impl_->largest_range_m = 0.0;
}

SonarFan::SonarFan(const SonarFanOptions& options) : impl_(std::make_unique<Impl>()) {
  core::detail::throw_if_invalid(validate(options));
  impl_->options = options;
  impl_->rays.resize(static_cast<std::size_t>(options.angle_bins));
}
SonarFan::~SonarFan() = default;
SonarFan::SonarFan(SonarFan&&) noexcept = default;
SonarFan& SonarFan::operator=(SonarFan&&) noexcept = default;

double SonarFan::max_range_m() const { return impl_->range_limit(); }

void SonarFan::add_profile(const core::SonarProfile& profile, double angle_width_rad) {
  if (profile.intensity.empty()) return;
  impl_->largest_range_m = std::max(impl_->largest_range_m, profile.max_range_m());
  const int bins = impl_->options.angle_bins;
  const double centre = impl_->clock_angle(profile.angle_rad);
  const double half = std::max(angle_width_rad, kTwoPi / bins) / 2.0;
  const int first = static_cast<int>(std::floor((centre - half) / kTwoPi * bins));
  const int last = static_cast<int>(std::ceil((centre + half) / kTwoPi * bins));
  for (int b = first; b < last; ++b) {
    Impl::Ray& ray = impl_->rays[static_cast<std::size_t>(((b % bins) + bins) % bins)];
    ray.intensity.assign(profile.intensity.begin(), profile.intensity.end());
    ray.range_step_m = profile.range_step_m();
    ray.filled = true;
  }
}

void SonarFan::add_point(double angle_rad, double range_m, QColor colour) {
  impl_->points.push_back({angle_rad, range_m, colour});
}

void SonarFan::add_circle(double x_m, double z_m, double radius_m, QColor colour) {
  impl_->circles.push_back({x_m, z_m, radius_m, colour});
}

void SonarFan::to_display(double angle_rad, double range_m, double& x_m, double& z_m) const {
  const double phi = impl_->clock_angle(angle_rad);
  x_m = range_m * std::sin(phi);
  z_m = range_m * std::cos(phi);
}

void SonarFan::to_pixel(double x_m, double z_m, double& column, double& row) const {
  const double half = impl_->options.size_px / 2.0;
  const double scale = impl_->range_limit() > 0.0 ? half / impl_->range_limit() : 0.0;
  column = half + x_m * scale;
  row = half - z_m * scale;
}

QImage SonarFan::render() const {
  const SonarFanOptions& o = impl_->options;
  QImage image(o.size_px, o.size_px, QImage::Format_RGB32);
  const ColourTable& table = colour_table(o.colour_map);
  image.fill(QColor(0, 0, 0));
  const double limit = impl_->range_limit();
  if (limit > 0.0) {
    // Inverse mapping: each pixel looks up its polar bin (nearest), so no holes at any size.
    impl_->map_pixels(limit);
    for (int row = 0; row < o.size_px; ++row) {
      auto* line = reinterpret_cast<QRgb*>(image.scanLine(row));
      const std::size_t first = static_cast<std::size_t>(row) * o.size_px;
      for (int col = 0; col < o.size_px; ++col) {
        const double r = impl_->pixel_range_m[first + col];
        if (r < 0.0) continue;
        const Impl::Ray& ray = impl_->rays[impl_->pixel_bin[first + col]];
        if (!ray.filled || ray.range_step_m <= 0.0) continue;
        const auto sample = static_cast<std::size_t>(r / ray.range_step_m);
        if (sample < ray.intensity.size()) line[col] = table[ray.intensity[sample]];
      }
    }
  }
  QPainter painter(&image);
  painter.setRenderHint(QPainter::Antialiasing);
  double cx = 0, cy = 0;
  to_pixel(0, 0, cx, cy);
  // The markers' pixels first: a ring's label goes where none of them is.
  std::vector<QPointF> marker_px;
  for (const auto& p : impl_->points) {
    double x = 0, z = 0, px = 0, py = 0;
    to_display(p.angle_rad, p.range_m, x, z);
    to_pixel(x, z, px, py);
    marker_px.emplace_back(px, py);
  }
  impl_->label_boxes.clear();
  if (limit > 0.0 && o.ring_count > 0) {
    painter.setPen(QPen(QColor(255, 255, 255, 110), 1.0));
    QFont font = painter.font();
    font.setPixelSize(std::max(10, o.size_px / 48));
    painter.setFont(font);
    const QFontMetricsF metrics(font);
    // Rings at round ranges (1, 2, 5 x 10^k m), about ring_count of them.
    for (const double r_m : nice_ticks(0.0, limit, o.ring_count)) {
      if (r_m <= 0.0) continue;
      const double r_px = (o.size_px / 2.0) * r_m / limit;
      painter.drawEllipse(QPointF(cx, cy), r_px, r_px);
      const QString text = QString::number(r_m, 'g', 3) + " m";
      if (const auto box =
              free_label_box(QPointF(cx, cy), r_px, metrics.boundingRect(text).size(), marker_px)) {
        painter.drawText(*box, Qt::AlignCenter, text);
        impl_->label_boxes.push_back(*box);
      }
    }
  }
  for (const auto& c : impl_->circles) {
    double px = 0, py = 0;
    to_pixel(c.x_m, c.z_m, px, py);
    const double r_px = limit > 0.0 ? c.radius_m * (o.size_px / 2.0) / limit : 0.0;
    painter.setPen(QPen(c.colour, 2.0));
    painter.setBrush(Qt::NoBrush);
    painter.drawEllipse(QPointF(px, py), r_px, r_px);
  }
  painter.setPen(Qt::NoPen);
  for (std::size_t k = 0; k < impl_->points.size(); ++k) {
    painter.setBrush(impl_->points[k].colour);
    painter.drawEllipse(marker_px[k], kPointRadiusPx, kPointRadiusPx);
  }
  return image;
}

const std::vector<QRectF>& SonarFan::ring_label_boxes() const { return impl_->label_boxes; }

}  // namespace pipescan::viz
