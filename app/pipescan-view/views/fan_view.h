#pragma once
// The Ping360 polar image of the head turn (or sector sweep) that ends at the cursor, as Ping Viewer
// draws it, with range rings, the detected wall points, the nominal circle and the fitted section's
// circle about the estimated centre, and the centre with its 2-sigma confidence ellipse. Palette,
// gain and contrast are settable; hover reads angle, range and intensity; a right-drag is a ruler.
#include <QImage>
#include <QMenu>
#include <QWidget>
#include <optional>

#include "../document.h"
#include "pipescan/viz/colour_map.h"
#include "pipescan/viz/sonar_fan.h"

namespace pipescan::view {

struct FanLook {
  viz::ColourMap palette = viz::ColourMap::Ocean;
  double gain = 1.0;      // intensity multiplier after the contrast offset
  double contrast = 0.0;  // counts taken off before the gain
  bool fit_pipe = false;  // show 2.5 pipe radii instead of the profiles' whole range
};

class FanView : public QWidget {
  Q_OBJECT
 public:
  explicit FanView(Document& document, QWidget* parent = nullptr);
  void set_look(const FanLook& look);
  // Labeling: a left click picks the range from the sonar to the point (rangePicked).
  void set_labeling(bool on) { labeling_ = on; }
  const FanLook& look() const { return look_; }
  QImage render_image(QSize size);
  // Where head angle and range land in an image of render_image(size) (tests, overlays).
  std::optional<QPointF> pixel_of(double angle_rad, double range_m, QSize size);
  double max_range_m();  // what the fan's edge shows

 signals:
  void hovered(const QString& readout);
  void rangePicked(double range_m);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;

 private:
  viz::SonarFan make_fan(int size_px);
  viz::SonarFan& frame_fan(int size_px);  // fan_, emptied, for this size and look
  QImage draw(int size_px);
  void draw_centre(QPainter& painter, const viz::SonarFan& fan, const reports::PingRecord& rec) const;
  QPointF offset(QSize size, int side) const;
  void build_look_menu();
  void tick_look_menu();  // checks the palette, gain, contrast and fit in use
  QString readout(QPointF display_m);
  Document& document_;
  FanLook look_;
  bool labeling_ = false;
  QImage cache_;
  std::optional<viz::SonarFan> fan_;  // kept between frames: its pixel mapping is made once
  int fan_side_px_ = 0;
  long long cache_key_ = -1;
  std::optional<QPointF> ruler_from_, ruler_to_;  // display metres
  QMenu* look_menu_ = nullptr;
};

}  // namespace pipescan::view
