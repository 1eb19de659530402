#pragma once
// The wall in 3D: every ping's wall point at its station (pipe frame: x starboard, z up, y along
// the pipe), coloured by its deviation from the nominal radius, the cursor's section highlighted.
// Drawn with QPainter under an orbit camera (drag to orbit, wheel to zoom): it renders the same on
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
  Document& document_;
  std::vector<Point> points_;
  double yaw_rad_ = 0.6, pitch_rad_ = 0.35, zoom_ = 1.0;
  QPointF drag_from_;
};

}  // namespace pipescan::view
