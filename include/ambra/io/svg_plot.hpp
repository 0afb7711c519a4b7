#pragma once

#include <optional>
#include <string>
#include <vector>

namespace ambra::io {

/// One curve of a line plot. Points with a non-finite coordinate (or ≤ 0 on a log axis) break
/// the line instead of being drawn.
struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  bool markers = false;  ///< draw a dot at every point as well
  bool line = true;      ///< join the points (false: markers only)
  bool fill = false;     ///< close the path and fill it (polygons: regions of a Nyquist diagram)
  std::string color{};   ///< CSS colour; empty: the palette colour of the series' position
  // A series with an empty label is drawn but left out of the legend.
};

/// A horizontal reference line with a label (e.g. an ISO 14839-3 zone limit).
struct ReferenceLine {
  double y = 0.0;
  std::string label;
};

/// Axes, labels and size of a plot. Labels carry the unit, e.g. "ω_c [rad/s]".
struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  bool log_y = false;
  std::optional<double> y_min;  ///< fixed lower end of the y axis (default: the data)
  std::optional<double> y_max;
  std::optional<double> x_min;  ///< fixed x range (default: the data); points outside are clipped
  std::optional<double> x_max;
  std::vector<ReferenceLine> reference_lines;
  int width_px = 760;
  int height_px = 480;
};

/// A self-contained SVG document of the series: axes with "nice" ticks (decades on log axes),
/// grid, legend, title. Throws std::invalid_argument when no series has a drawable point.
std::string render_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace ambra::io
