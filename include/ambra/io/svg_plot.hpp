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
  bool dashed = false;   ///< dashed line (bounds, limits, reference curves)
  /// An SVG stroke-dasharray ("2,3": dotted) that overrides `dashed`; empty: solid or `dashed`.
  std::string dash_array{};
  /// Hover text per point of a marked series (e.g. a pole's frequency, damping and mode); empty,
  /// or one per point.
  std::vector<std::string> point_labels{};
  // A series with an empty label is drawn but left out of the legend.
};

/// A horizontal reference line with a label (e.g. an ISO 14839-3 zone limit).
struct ReferenceLine {
  double y = 0.0;
  std::string label;
};

/// A horizontal band y_lo ≤ y ≤ y_hi, tinted behind the data with its label at the left (e.g.
/// the ISO 14839-3 sensitivity zones A–D). Infinite or, on a log axis, non-positive ends extend
/// to the edge of the plot.
struct HorizontalBand {
  double y_lo = 0.0;
  double y_hi = 0.0;
  std::string label;
  std::string color;  ///< CSS colour of the tint
};

/// A text at a data point (e.g. the frequency of a region in a Nyquist diagram).
struct PlotAnnotation {
  double x = 0.0;
  double y = 0.0;
  std::string text;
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
  std::vector<HorizontalBand> bands;
  std::vector<PlotAnnotation> annotations;  ///< drawn inside the plot area, clipped
  /// One data unit is as long on x as on y (complex planes: circles stay round). The shorter
  /// range is widened about its centre; only for linear axes.
  bool equal_aspect = false;
  int width_px = 760;
  int height_px = 480;
  /// Prefix of the element ids (clip path), unique within an HTML page; empty: derived from the
  /// title and labels.
  std::string id{};

  /// Throws std::invalid_argument naming the field: width_px and height_px in [100, 20000], fixed
  /// axis ends finite (> 0 on a log axis) with min < max where both are given.
  void validate() const;
};

/// The axes a plot was drawn with (after fitting, padding and equal aspect), in data units.
struct PlotAxes {
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;
};

/// A self-contained SVG document of the series: axes with "nice" ticks (decades on log axes),
/// grid, legend, title. The document is machine-readable for tests and the HTML report's
/// scripts: the root has class "ambra-plot" and data-x-min/-max, data-y-min/-max, data-x-log,
/// data-y-log and data-plot-left/-right/-top/-bottom (the plot area in SVG pixels); every series
/// is a <g class="series" data-label data-kind="line|fill|markers" data-points> with a <title>
/// (hover), every band a <g class="band">, every reference line a <g class="reference-line">,
/// every annotation a <text class="annotation" data-x data-y>.
/// When no series has a drawable point the frame is drawn empty, on the fixed axis ends or a unit
/// range, with the annotation "no finite point to draw" unless all four ends are fixed (then
/// the caller's annotations say why it is empty).
std::string render_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& options,
                             PlotAxes* axes = nullptr);

/// One panel of a stacked figure.
struct PlotPanel {
  std::vector<PlotSeries> series;
  PlotOptions options;
};

/// Panels drawn one below the other in one SVG document (root class "ambra-figure"), each a
/// nested plot as render_line_plot draws it; e.g. a Bode diagram (magnitude over phase on the
/// same frequency axis). Throws std::invalid_argument when there is no panel or a panel has no
/// drawable point.
std::string render_stacked_plots(const std::vector<PlotPanel>& panels);

}  // namespace ambra::io
