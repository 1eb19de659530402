#pragma once
// The wall in 3D about the cursor: the sections' surface coloured by deviation, with a colour bar,
// the cursor's section ring and the defects (reports/pipe_surface.h); where no section is reliable,
// every ping's wall point. QPainter under an orbit camera (drag to orbit, wheel to zoom): the same on
// the offscreen platform, under Xvfb and on a desktop, with no OpenGL driver (docs/viewer.md).
#include <QImage>
#include <QWidget>
#include <vector>

#include "../document.h"

namespace pipescan::view {

class CloudView : public QWidget {
  Q_OBJECT
 public:
  explicit CloudView(Document& document, QWidget* parent = nullptr);
  QImage render_image(QSize size) const;
  std::size_t points() const { return points_.size(); }
  std::size_t patches() const { return surfaces_; }  // of the last surface drawn (0: the points)

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  struct Point {
    float x, y, z;      // m: starboard, along the pipe, up
    float deviation_m;  // radius - nominal
  };
  void reload();
  QImage render_points(QSize size) const;
  Document& document_;
  std::vector<Point> points_;
  double yaw_rad_ = 0.6, pitch_rad_ = 0.35, zoom_ = 1.0;
  QPointF drag_from_;
  mutable std::size_t surfaces_ = 0;
};

}  // namespace pipescan::view
