#pragma once
// The reconstructed pipe in 3D: the reliable sections' wall profiles joined into a surface, each
// patch coloured by its deviation from the base radius and shaded by its facing, with a colour bar,
// the cursor's section ring and the defects marked. Drawn with QPainter (no OpenGL): the viewer's
// 3D view and the report's picture are the same image. Along-pipe compression is stated in the title.
#include <QImage>
#include <optional>
#include <string>

#include "pipescan/reports/inspection_result.h"

namespace pipescan::reports {

struct PipeSurfaceView {
  double yaw_rad = 0.6, pitch_rad = 0.35;  // orbit camera: about the vertical, then the screen's horizontal
  double station_from_m = 0.0, station_to_m = 0.0;  // the stretch shown (from >= to: the whole pipe)
  double along_scale = 1.0;                         // along-pipe distance drawn at this fraction (<= 1)
  std::optional<double> cursor_station_m;           // its section's ring, yellow
  std::string title;                                // drawn at the top (empty: none)
};

// Patches drawn (0: no reliable section in the stretch, the image is the background and a note).
struct PipeSurfaceImage {
  QImage image;
  std::size_t patches = 0;
};
PipeSurfaceImage render_pipe_surface(const InspectionResult& r, const PipeSurfaceView& view, QSize size);

}  // namespace pipescan::reports
