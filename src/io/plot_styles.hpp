#pragma once

// Internal to the library: the plot conventions shared by every report (ISO zone bands,
// log-frequency and complex-plane axes, circles), so that all figures look alike.

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "ambra/io/svg_plot.hpp"

namespace ambra::io::internal {

/// The ISO 14839-3 zones of a peak sensitivity (limits 3, 4, 5 on |S|, also drawn for |T|).
inline std::vector<HorizontalBand> iso14839_zone_bands() {
  const double inf = std::numeric_limits<double>::infinity();
  return {{0.0, 3.0, "ISO 14839-3 zone A", "#009E73"},
          {3.0, 4.0, "zone B", "#E69F00"},
          {4.0, 5.0, "zone C", "#D55E00"},
          {5.0, inf, "zone D", "#CC0000"}};
}

/// Log-log axes over frequency in Hz.
inline PlotOptions log_frequency_plot(std::string title, std::string y_label,
                                      std::vector<ReferenceLine> reference_lines = {}) {
  PlotOptions o;
  o.title = std::move(title);
  o.x_label = "frequency [Hz]";
  o.y_label = std::move(y_label);
  o.log_x = true;
  o.log_y = true;
  o.reference_lines = std::move(reference_lines);
  return o;
}

/// A complex-plane view (Re, Im) with equal aspect, showing at least the given limits.
inline PlotOptions complex_plane_plot(std::string title, double re_min, double re_max,
                                      double im_min, double im_max) {
  PlotOptions o;
  o.title = std::move(title);
  o.x_label = "Re";
  o.y_label = "Im";
  o.x_min = re_min;
  o.x_max = re_max;
  o.y_min = im_min;
  o.y_max = im_max;
  o.equal_aspect = true;
  o.width_px = 760;
  o.height_px = 560;
  return o;
}

/// arg z in degrees, moved by whole turns to within 180° of `previous` (NaN: no previous value),
/// so that a phase curve followed along a grid does not jump by 360°.
inline double unwrapped_degrees(std::complex<double> z, double previous) {
  double deg = std::arg(z) * 180.0 / std::numbers::pi;
  if (std::isfinite(previous)) deg += 360.0 * std::round((previous - deg) / 360.0);
  return deg;
}

/// A Bode diagram: magnitude on log–log axes over phase [deg] on the same log frequency axis
/// [Hz], one SVG.
inline std::string render_bode(std::vector<PlotSeries> magnitude, std::vector<PlotSeries> phase,
                               const std::string& title, const std::string& magnitude_label,
                               const std::string& phase_title, const std::string& phase_label,
                               std::vector<ReferenceLine> magnitude_lines = {}) {
  PlotPanel top{std::move(magnitude),
                log_frequency_plot(title, magnitude_label, std::move(magnitude_lines))};
  top.options.height_px = 380;
  PlotPanel bottom{std::move(phase), {}};
  bottom.options.title = phase_title;
  bottom.options.x_label = "frequency [Hz]";
  bottom.options.y_label = phase_label;
  bottom.options.log_x = true;
  bottom.options.height_px = 320;
  return render_stacked_plots({top, bottom});
}

/// A closed circle of 200 segments.
inline PlotSeries circle_series(std::string label, std::complex<double> centre, double radius) {
  PlotSeries c{std::move(label), {}, {}, false};
  for (int i = 0; i <= 200; ++i) {
    const double t = 2.0 * std::numbers::pi * i / 200;
    c.x.push_back(centre.real() + radius * std::cos(t));
    c.y.push_back(centre.imag() + radius * std::sin(t));
  }
  return c;
}

}  // namespace ambra::io::internal
