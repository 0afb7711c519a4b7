#include "ambra/io/svg_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ambra::io {

namespace {

// A colour-blind-safe qualitative palette (Okabe and Ito, 2008), cycled.
constexpr std::array<const char*, 8> kPalette{"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                              "#E69F00", "#56B4E9", "#000000", "#F0E442"};

struct Axis {
  bool log = false;
  double lo = 0.0, hi = 1.0;  // in data units (log axes: positive)
  double px_lo = 0.0, px_hi = 1.0;

  double t(double v) const { return log ? std::log10(v) : v; }
  double to_px(double v) const {
    const double a = t(lo), b = t(hi);
    return px_lo + (t(v) - a) / (b - a) * (px_hi - px_lo);
  }
  bool drawable(double v) const { return std::isfinite(v) && (!log || v > 0.0); }
};

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string format_tick(double v) {
  std::ostringstream s;
  s.precision(4);
  if (v != 0.0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3)) {
    s << std::scientific << std::setprecision(0) << v;
  } else {
    s << v;
  }
  return s.str();
}

// Ticks at 1, 2 or 5 times a power of ten, about five across the range.
std::vector<double> linear_ticks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    step = f * mag;
    if (span / step <= 7.0) break;
  }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) {
    ticks.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
  }
  return ticks;
}

std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> ticks;
  const int a = static_cast<int>(std::floor(std::log10(lo)));
  const int b = static_cast<int>(std::ceil(std::log10(hi)));
  const bool sparse = b - a > 8;
  for (int e = a; e <= b; ++e) {
    for (double m : sparse ? std::vector<double>{1.0} : std::vector<double>{1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, e);
      if (v >= lo * (1 - 1e-12) && v <= hi * (1 + 1e-12)) ticks.push_back(v);
    }
  }
  return ticks;
}

void fit_range(Axis& axis, double lo, double hi) {
  if (axis.log) {
    if (hi <= lo) {
      lo /= 2.0;
      hi *= 2.0;
    }
    axis.lo = lo;
    axis.hi = hi;
    return;
  }
  if (hi <= lo) {
    const double pad = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= pad;
    hi += pad;
  }
  axis.lo = lo;
  axis.hi = hi;
}

}  // namespace

std::string render_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  Axis x{options.log_x}, y{options.log_y};
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const auto& s : series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!x.drawable(s.x[i]) || !y.drawable(s.y[i])) continue;
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i]);
      yhi = std::max(yhi, s.y[i]);
    }
  }
  if (!std::isfinite(xlo))
    throw std::invalid_argument("plot '" + options.title + "': no drawable point");
  for (const auto& r : options.reference_lines) {
    if (y.drawable(r.y)) {
      ylo = std::min(ylo, r.y);
      yhi = std::max(yhi, r.y);
    }
  }
  if (options.y_min) ylo = *options.y_min;
  if (options.y_max) yhi = *options.y_max;
  if (options.x_min) xlo = *options.x_min;
  if (options.x_max) xhi = *options.x_max;
  fit_range(x, xlo, xhi);
  fit_range(y, ylo, yhi);

  const double left = 80, right = 190, top = 40, bottom = 60;
  const double w = options.width_px, h = options.height_px;
  x.px_lo = left;
  x.px_hi = w - right;
  y.px_lo = h - bottom;
  y.px_hi = top;

  std::ostringstream svg;
  svg.precision(6);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
      << "\" viewBox=\"0 0 " << w << ' ' << h
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << (left + x.px_hi) / 2 << "\" y=\"22\" text-anchor=\"middle\" "
      << "font-size=\"15\">" << escape(options.title) << "</text>\n";

  for (double v : x.log ? log_ticks(x.lo, x.hi) : linear_ticks(x.lo, x.hi)) {
    const double px = x.to_px(v);
    svg << "<line x1=\"" << px << "\" y1=\"" << top << "\" x2=\"" << px << "\" y2=\"" << y.px_lo
        << "\" stroke=\"#ddd\"/>\n<text x=\"" << px << "\" y=\"" << y.px_lo + 16
        << "\" text-anchor=\"middle\">" << format_tick(v) << "</text>\n";
  }
  for (double v : y.log ? log_ticks(y.lo, y.hi) : linear_ticks(y.lo, y.hi)) {
    const double py = y.to_px(v);
    svg << "<line x1=\"" << left << "\" y1=\"" << py << "\" x2=\"" << x.px_hi << "\" y2=\"" << py
        << "\" stroke=\"#ddd\"/>\n<text x=\"" << left - 6 << "\" y=\"" << py + 4
        << "\" text-anchor=\"end\">" << format_tick(v) << "</text>\n";
  }
  svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << x.px_hi - left
      << "\" height=\"" << y.px_lo - top << "\" fill=\"none\" stroke=\"black\"/>\n";
  svg << "<text x=\"" << (left + x.px_hi) / 2 << "\" y=\"" << h - 18 << "\" text-anchor=\"middle\">"
      << escape(options.x_label) << "</text>\n";
  svg << "<text transform=\"translate(18," << (top + y.px_lo) / 2
      << ") rotate(-90)\" text-anchor=\"middle\">" << escape(options.y_label) << "</text>\n";

  svg << "<clipPath id=\"plot-area\"><rect x=\"" << left << "\" y=\"" << top << "\" width=\""
      << x.px_hi - left << "\" height=\"" << y.px_lo - top << "\"/></clipPath>\n";
  svg << "<g clip-path=\"url(#plot-area)\">\n";
  for (const auto& r : options.reference_lines) {
    if (!y.drawable(r.y) || r.y < y.lo || r.y > y.hi) continue;
    const double py = y.to_px(r.y);
    svg << "<line x1=\"" << left << "\" y1=\"" << py << "\" x2=\"" << x.px_hi << "\" y2=\"" << py
        << "\" stroke=\"#888\" stroke-dasharray=\"6,4\"/>\n<text x=\"" << x.px_hi - 4 << "\" y=\""
        << py - 4 << "\" text-anchor=\"end\" fill=\"#555\">" << escape(r.label) << "</text>\n";
  }
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const std::string color = s.color.empty() ? kPalette[k % kPalette.size()] : s.color;
    std::ostringstream path;
    path.precision(6);
    bool pen_down = false;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!x.drawable(s.x[i]) || !y.drawable(s.y[i])) {
        pen_down = false;
        continue;
      }
      path << (pen_down ? " L" : " M") << x.to_px(s.x[i]) << ',' << y.to_px(s.y[i]);
      pen_down = true;
      if (s.markers) {
        svg << "<circle cx=\"" << x.to_px(s.x[i]) << "\" cy=\"" << y.to_px(s.y[i])
            << "\" r=\"2.5\" fill=\"" << color << "\"/>\n";
      }
    }
    if (s.fill) {
      svg << "<path d=\"" << path.str() << " Z\" fill=\"" << color
          << "\" fill-opacity=\"0.6\" stroke=\"" << color << "\" stroke-width=\"0.8\"/>\n";
    } else if (s.line) {
      svg << "<path d=\"" << path.str() << "\" fill=\"none\" stroke=\"" << color
          << "\" stroke-width=\"1.6\"/>\n";
    }
  }
  svg << "</g>\n";
  int legend_row = 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (series[k].label.empty()) continue;
    const double ly = top + 10 + 18.0 * static_cast<double>(legend_row++);
    const std::string color =
        series[k].color.empty() ? kPalette[k % kPalette.size()] : series[k].color;
    svg << "<line x1=\"" << x.px_hi + 12 << "\" y1=\"" << ly << "\" x2=\"" << x.px_hi + 36
        << "\" y2=\"" << ly << "\" stroke=\"" << color << "\" stroke-width=\"2\"/>\n<text x=\""
        << x.px_hi + 42 << "\" y=\"" << ly + 4 << "\">" << escape(series[k].label) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace ambra::io
