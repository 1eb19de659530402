#include "track_view.h"

#include "pipescan/reports/report_figures.h"

namespace pipescan::view {

std::optional<viz::Plot> TrackView::build() {
  const auto* r = document_.result();
  if (!r) return std::nullopt;
  return reports::centre_track_plot(*r);
}

QString TrackView::readout(QPointF at) const {
  const auto ping = document_.index().at_time(at.x());
  const auto rec = ping ? document_.record(*ping) : std::nullopt;
  if (!rec) return tr("time %1 s").arg(at.x(), 0, 'f', 2);
  return tr("time %1 s: e_x %2 mm, e_z %3 mm, w %4 / %5, flags 0x%6")
      .arg(rec->t_s, 0, 'f', 2)
      .arg(rec->e_x_m * 1e3, 0, 'f', 1)
      .arg(rec->e_z_m * 1e3, 0, 'f', 1)
      .arg(rec->w_x, 0, 'f', 2)
      .arg(rec->w_z, 0, 'f', 2)
      .arg(rec->track_flags, 0, 16);
}

}  // namespace pipescan::view
