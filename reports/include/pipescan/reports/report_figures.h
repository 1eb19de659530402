#pragma once
// The figures of one inspection's report, drawn from an InspectionResult (headless, QImage):
// polar sonar images of kept sweeps with wall points and the fitted section, the waterfall (range
// over time) with the detected ranges, ranges over time, the centre track with its confidence,
// cross-sections against the nominal circle, D_mean / ovality / area loss along distance with their
// threshold bands, and the unrolled deviation map (station x clock angle). Each figure is a Plot (or
// an image) so the PDF draws the same thing as the PNG.
#include <QImage>
#include <string>
#include <vector>

#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/reports/inspection_result.h"
#include "pipescan/viz/plot.h"

namespace pipescan::reports {

struct Figure {
  std::string file;     // PNG name, e.g. "waterfall.png"
  std::string caption;  // for the PDF
  QImage image;
};

QImage fan_figure(const InspectionResult& r, const SweepSnapshot& sweep, double zero_clock_hour,
                  bool clockwise);
viz::Plot waterfall_plot(const InspectionResult& r);
viz::Plot ranges_plot(const InspectionResult& r);
// The detected wall range by head angle over time (a cell per time and angle bin, the last ping's):
// an off-centre vehicle draws a sine along the angle axis, a deformation a band across it.
viz::Plot angle_waterfall_plot(const InspectionResult& r);
viz::Plot centre_track_plot(const InspectionResult& r);
viz::Plot confidence_plot(const InspectionResult& r);
viz::Plot section_plot(const InspectionResult& r, const SectionRecord& section, const std::string& title);
viz::Plot metric_plot(const InspectionResult& r, const std::string& metric,
                      const core::DefectDetectorOptions& rules);
viz::Plot deviation_map_plot(const InspectionResult& r);

// The deviation map's grid (mm; rows = angle bins, row 0 the largest clock angle; columns =
// reliable sections in order), at most max_columns wide: when there are more sections, each column
// pools its run of sections keeping, per bin, the deviation of largest magnitude, so that a
// one-section dent is not lost to the image's downscaling (an hour has ~5 400 sections for ~700
// pixels). Reads the profiles from the spool one section at a time.
struct DeviationGrid {
  std::vector<double> values_mm;  // rows x columns, row-major; NaN = no data
  int rows = 0, columns = 0;
  double station_first_m = 0.0, station_last_m = 0.0;
};
inline constexpr int kDeviationMapMaxColumns = 1024;
DeviationGrid deviation_grid(const InspectionResult& r, int max_columns = kDeviationMapMaxColumns);

// The sections shown as cross-sections: the worst one of each defect, then regular stations.
std::vector<std::size_t> sections_to_show(const InspectionResult& r, std::size_t regular);

// Every figure, rendered.
std::vector<Figure> all_figures(const InspectionResult& r, const core::DefectDetectorOptions& rules,
                                double zero_clock_hour = 12.0, bool clockwise = true);

}  // namespace pipescan::reports
