#pragma once
// The time controls under the views: play/pause, the time slider with the defects marked on it, the
// speed, the time readout and a jump field ("12.5" seconds, or "3.2 m" a station).
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSlider>
#include <QWidget>

#include "document.h"
#include "playback.h"

namespace pipescan::view {

class TimelineBar : public QWidget {
  Q_OBJECT
 public:
  TimelineBar(Document& document, Playback& playback, QWidget* parent = nullptr);
  // "12.5" (s) or "3.2 m" (station) -> the cursor; false when it cannot be read.
  bool jump(const QString& text);

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  void sync();
  Document& document_;
  Playback& playback_;
  QPushButton* play_;
  QSlider* slider_;
  QDoubleSpinBox* speed_;
  QLabel* time_;
  QLineEdit* jump_;
};

}  // namespace pipescan::view
