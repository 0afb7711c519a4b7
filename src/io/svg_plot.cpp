#include "ambra/io/svg_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "ambra/numerics/argument_checks.hpp"
#include "text_format.hpp"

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

std::string escape(const std::string& s) { return internal::escape_markup(s); }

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
  // Ticks by integer index: an accumulated v += step stops advancing once step is below the
  // rounding of v, and fit_range() keeps the span wide enough for at most 8 of them.
  std::vector<double> ticks;
  const double first = std::ceil(lo / step);
  for (int k = 0; k <= 10; ++k) {
    const double v = (first + k) * step;
    if (v > hi + 1e-9 * span) break;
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
  // A range narrower than 1e-9 of its values (one value, or values that differ by rounding)
  // is widened: its ticks would not be distinct numbers.
  if (axis.log) {
    if (!(hi > lo * (1.0 + 1e-9))) {
      lo /= 2.0;
      hi *= 2.0;
    }
    axis.lo = lo;
    axis.hi = hi;
    return;
  }
  if (!(hi - lo > 1e-9 * std::max(std::abs(lo), std::abs(hi)))) {
    const double pad = lo == 0.0 && hi == 0.0 ? 1.0 : 0.1 * std::max(std::abs(lo), std::abs(hi));
    lo -= pad;
    hi += pad;
  }
  axis.lo = lo;
  axis.hi = hi;
}

// FNV-1a of the text, as a short id: stable across runs, so reports do not change needlessly.
std::string text_id(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  std::ostringstream s;
  s << "p" << std::hex << (h & 0xffffffffffull);
  return s.str();
}

// Widens the shorter range (in data units per pixel) about its centre.
void equalize(Axis& x, Axis& y) {
  const double wx = x.px_hi - x.px_lo, hy = y.px_lo - y.px_hi;
  const double ux = (x.hi - x.lo) / wx, uy = (y.hi - y.lo) / hy;
  if (ux > uy) {
    const double c = 0.5 * (y.lo + y.hi), half = 0.5 * ux * hy;
    y.lo = c - half;
    y.hi = c + half;
  } else {
    const double c = 0.5 * (x.lo + x.hi), half = 0.5 * uy * wx;
    x.lo = c - half;
    x.hi = c + half;
  }
}

// The stroke-dasharray attribute of a series' line ("" when solid).
std::string dash_attribute(const PlotSeries& s, const char* dashed_pattern) {
  if (!s.dash_array.empty()) return " stroke-dasharray=\"" + escape(s.dash_array) + "\"";
  return s.dashed ? std::string(" stroke-dasharray=\"") + dashed_pattern + "\"" : std::string();
}

const char* series_kind(const PlotSeries& s) {
  if (s.fill) return "fill";
  if (s.line) return "line";
  return "markers";
}

}  // namespace

void PlotOptions::validate() const {
  numerics::require_count(width_px, 100, 20'000, "plot.width_px");
  numerics::require_count(height_px, 100, 20'000, "plot.height_px");
  const auto axis = [](const std::optional<double>& lo, const std::optional<double>& hi, bool log,
                       const char* lo_name, const char* hi_name) {
    for (const auto& [end, name] : {std::pair{lo, lo_name}, std::pair{hi, hi_name}}) {
      if (!end) continue;
      if (log) {
        numerics::require_positive(*end, name);
      } else {
        numerics::require_finite(*end, name);
      }
    }
    if (lo && hi && !(*lo < *hi)) {
      numerics::reject_argument(
          hi_name, *hi,
          "must be above " + std::string(lo_name) + " = " + numerics::shortest_decimal(*lo));
    }
  };
  axis(x_min, x_max, log_x, "plot.x_min", "plot.x_max");
  axis(y_min, y_max, log_y, "plot.y_min", "plot.y_max");
}

std::string render_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& options,
                             PlotAxes* axes) {
  options.validate();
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
  // Without a drawable point (a response that is zero or infinite everywhere) the figure is
  // still drawn: an empty frame on the fixed ends or a unit range, which says so, since the
  // analysis behind it is valid.
  std::vector<PlotAnnotation> annotations = options.annotations;
  const bool fixed_axes = options.x_min && options.x_max && options.y_min && options.y_max;
  if (!std::isfinite(xlo)) {
    xlo = x.log ? 1.0 : 0.0;
    xhi = x.log ? 10.0 : 1.0;
    ylo = y.log ? 1.0 : 0.0;
    yhi = y.log ? 10.0 : 1.0;
    if (!fixed_axes) {
      const double ax = options.x_min.value_or(xlo);
      const double ay = (options.y_min.value_or(ylo) + options.y_max.value_or(yhi)) / 2.0;
      annotations.push_back(
          {ax, ay, "no finite point to draw: every value is zero, infinite or undefined"});
    }
  }
  for (const auto& r : options.reference_lines) {
    if (y.drawable(r.y)) {
      ylo = std::min(ylo, r.y);
      yhi = std::max(yhi, r.y);
    }
  }
  for (const auto& b : options.bands) {
    for (double v : {b.y_lo, b.y_hi}) {
      if (y.drawable(v)) {
        ylo = std::min(ylo, v);
        yhi = std::max(yhi, v);
      }
    }
    // An open band shows a strip of itself above its lower edge.
    if (!std::isfinite(b.y_hi) && y.drawable(b.y_lo)) {
      yhi = std::max(yhi, y.log ? 1.2 * b.y_lo : b.y_lo + 0.1 * std::abs(b.y_lo));
    }
  }
  if (options.y_min) ylo = *options.y_min;
  if (options.y_max) yhi = *options.y_max;
  if (options.x_min) xlo = *options.x_min;
  if (options.x_max) xhi = *options.x_max;
  fit_range(x, xlo, xhi);
  fit_range(y, ylo, yhi);

  const double w = options.width_px, h = options.height_px;
  // The legend's text starts 42 px right of the plot; at 12 px sans-serif a character is at most
  // ~7 px wide, so the margin grows with the longest label (up to half the figure) instead of
  // clipping it.
  std::size_t longest = 0;
  for (const PlotSeries& s : series) {
    const auto chars = static_cast<std::size_t>(
        std::count_if(s.label.begin(), s.label.end(), [](char c) { return (c & 0xC0) != 0x80; }));
    longest = std::max(longest, chars);
  }
  const double left = 80, top = 48, bottom = 60;
  const double right =
      std::max(190.0, std::min(42.0 + 7.0 * static_cast<double>(longest) + 8.0, w / 2));
  x.px_lo = left;
  x.px_hi = w - right;
  y.px_lo = h - bottom;
  y.px_hi = top;
  if (options.equal_aspect && !x.log && !y.log) equalize(x, y);
  if (axes != nullptr) *axes = {x.lo, x.hi, y.lo, y.hi};
  const std::string id = options.id.empty()
                             ? text_id(options.title + '\n' + options.x_label + '\n' +
                                       options.y_label + '\n' + std::to_string(series.size()))
                             : options.id;

  std::ostringstream svg;
  svg.precision(6);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"ambra-plot\" width=\"" << w
      << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << ' ' << h
      << "\" font-family=\"sans-serif\" font-size=\"12\" data-title=\"" << escape(options.title)
      << "\" data-x-min=\"" << x.lo << "\" data-x-max=\"" << x.hi << "\" data-y-min=\"" << y.lo
      << "\" data-y-max=\"" << y.hi << "\" data-x-label=\"" << escape(options.x_label)
      << "\" data-y-label=\"" << escape(options.y_label) << "\" data-x-log=\"" << x.log
      << "\" data-y-log=\"" << y.log << "\" data-plot-left=\"" << left << "\" data-plot-right=\""
      << x.px_hi << "\" data-plot-top=\"" << top << "\" data-plot-bottom=\"" << y.px_lo << "\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  // "what - machine": the machine goes to a second, smaller line so long titles fit.
  const auto dash = options.title.rfind(" - ");
  const std::string headline = options.title.substr(0, dash);
  svg << "<text x=\"" << w / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">"
      << escape(headline) << "</text>\n";
  if (dash != std::string::npos) {
    svg << "<text x=\"" << w / 2 << "\" y=\"36\" text-anchor=\"middle\" font-size=\"11\" "
        << "fill=\"#555\">" << escape(options.title.substr(dash + 3)) << "</text>\n";
  }

  svg << "<clipPath id=\"" << id << "-area\"><rect x=\"" << left << "\" y=\"" << top
      << "\" width=\"" << x.px_hi - left << "\" height=\"" << y.px_lo - top << "\"/></clipPath>\n";
  for (const auto& b : options.bands) {
    const double lo = y.drawable(b.y_lo) ? std::max(b.y_lo, y.lo) : y.lo;
    const double hi = std::isfinite(b.y_hi) ? std::min(b.y_hi, y.hi) : y.hi;
    if (!(hi > lo)) continue;
    const double py_hi = y.to_px(hi), py_lo = y.to_px(lo);
    svg << "<g class=\"band\" data-label=\"" << escape(b.label) << "\" data-y-lo=\"" << b.y_lo
        << "\" data-y-hi=\"" << b.y_hi << "\"><title>" << escape(b.label) << "</title><rect x=\""
        << left << "\" y=\"" << py_hi << "\" width=\"" << x.px_hi - left << "\" height=\""
        << py_lo - py_hi << "\" fill=\"" << b.color << "\" fill-opacity=\"0.13\"/><text x=\""
        << left + 6 << "\" y=\"" << std::min(py_hi + 14, py_lo - 3) << "\" fill=\"#444\">"
        << escape(b.label) << "</text></g>\n";
  }
  // Over more than four decades only the decades are labelled (the 2s and 5s would collide).
  const bool label_all_x = !x.log || std::log10(x.hi / x.lo) <= 4.0;
  for (double v : x.log ? log_ticks(x.lo, x.hi) : linear_ticks(x.lo, x.hi)) {
    const double px = x.to_px(v);
    svg << "<line x1=\"" << px << "\" y1=\"" << top << "\" x2=\"" << px << "\" y2=\"" << y.px_lo
        << "\" stroke=\"#ddd\"/>\n";
    const double mantissa = x.log ? v / std::pow(10.0, std::floor(std::log10(v) + 1e-9)) : 1.0;
    if (label_all_x || std::abs(mantissa - 1.0) < 1e-6) {
      svg << "<text x=\"" << px << "\" y=\"" << y.px_lo + 16 << "\" text-anchor=\"middle\">"
          << format_tick(v) << "</text>\n";
    }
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

  svg << "<g clip-path=\"url(#" << id << "-area)\">\n";
  for (const auto& r : options.reference_lines) {
    if (!y.drawable(r.y) || r.y < y.lo || r.y > y.hi) continue;
    const double py = y.to_px(r.y);
    svg << "<g class=\"reference-line\" data-label=\"" << escape(r.label) << "\" data-y=\"" << r.y
        << "\"><line x1=\"" << left << "\" y1=\"" << py << "\" x2=\"" << x.px_hi << "\" y2=\"" << py
        << "\" stroke=\"#888\" stroke-dasharray=\"6,4\"/><text x=\"" << x.px_hi - 4 << "\" y=\""
        << py - 4 << "\" text-anchor=\"end\" fill=\"#555\">" << escape(r.label) << "</text></g>\n";
  }
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const std::string color = s.color.empty() ? kPalette[k % kPalette.size()] : s.color;
    std::ostringstream path, dots;
    path.precision(6);
    dots.precision(6);
    bool pen_down = false;
    int points = 0;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!x.drawable(s.x[i]) || !y.drawable(s.y[i])) {
        pen_down = false;
        continue;
      }
      ++points;
      path << (pen_down ? " L" : " M") << x.to_px(s.x[i]) << ',' << y.to_px(s.y[i]);
      pen_down = true;
      if (s.markers) {
        dots << "<circle cx=\"" << x.to_px(s.x[i]) << "\" cy=\"" << y.to_px(s.y[i])
             << "\" r=\"2.5\" fill=\"" << color << "\">";
        if (i < s.point_labels.size()) dots << "<title>" << escape(s.point_labels[i]) << "</title>";
        dots << "</circle>\n";
      }
    }
    svg << "<g class=\"series\" data-label=\"" << escape(s.label) << "\" data-kind=\""
        << series_kind(s) << "\" data-points=\"" << points << "\" data-color=\"" << color
        << "\"><title>" << escape(s.label) << "</title>\n";
    if (points > 0 && s.fill) {
      svg << "<path d=\"" << path.str() << " Z\" fill=\"" << color
          << "\" fill-opacity=\"0.6\" stroke=\"" << color << "\" stroke-width=\"0.8\"/>\n";
    } else if (points > 0 && s.line) {
      svg << "<path d=\"" << path.str() << "\" fill=\"none\" stroke=\"" << color
          << "\" stroke-width=\"1.6\"" << dash_attribute(s, "7,4") << "/>\n";
    }
    svg << dots.str() << "</g>\n";
  }
  for (const auto& a : annotations) {
    if (!x.drawable(a.x) || !y.drawable(a.y)) continue;
    svg << "<text class=\"annotation\" data-x=\"" << a.x << "\" data-y=\"" << a.y << "\" x=\""
        << x.to_px(a.x) + 4 << "\" y=\"" << y.to_px(a.y) - 4 << "\" font-size=\"10\" fill=\"#333\">"
        << escape(a.text) << "</text>\n";
  }
  svg << "</g>\n";
  // The legend takes the rows that fit beside the plot; the rest are counted.
  const int fit_rows = std::max(2, static_cast<int>((y.px_lo - top - 10) / 18.0));
  const auto labelled = static_cast<int>(std::count_if(
      series.begin(), series.end(), [](const PlotSeries& s) { return !s.label.empty(); }));
  const int shown_rows = labelled > fit_rows ? fit_rows - 1 : labelled;
  int legend_row = 0, left_out = 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (series[k].label.empty()) continue;
    if (legend_row >= shown_rows) {
      ++left_out;
      continue;
    }
    const double ly = top + 10 + 18.0 * static_cast<double>(legend_row++);
    const auto& s = series[k];
    const std::string color = s.color.empty() ? kPalette[k % kPalette.size()] : s.color;
    if (s.fill) {
      svg << "<rect x=\"" << x.px_hi + 14 << "\" y=\"" << ly - 6 << "\" width=\"20\" height=\"12\""
          << " fill=\"" << color << "\" fill-opacity=\"0.6\" stroke=\"" << color << "\"/>\n";
    } else if (!s.line) {
      svg << "<circle cx=\"" << x.px_hi + 24 << "\" cy=\"" << ly << "\" r=\"3\" fill=\"" << color
          << "\"/>\n";
    } else {
      svg << "<line x1=\"" << x.px_hi + 12 << "\" y1=\"" << ly << "\" x2=\"" << x.px_hi + 36
          << "\" y2=\"" << ly << "\" stroke=\"" << color << "\" stroke-width=\"2\""
          << dash_attribute(s, "5,3") << "/>\n";
    }
    svg << "<text class=\"legend\" x=\"" << x.px_hi + 42 << "\" y=\"" << ly + 4 << "\">"
        << escape(s.label) << "</text>\n";
  }
  if (left_out > 0) {
    svg << "<text class=\"legend\" x=\"" << x.px_hi + 42 << "\" y=\""
        << top + 14 + 18.0 * static_cast<double>(legend_row) << "\" fill=\"#555\">… " << left_out
        << " more</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string render_stacked_plots(const std::vector<PlotPanel>& panels) {
  if (panels.empty()) throw std::invalid_argument("stacked plot: no panel");
  int width = 0, height = 0;
  std::ostringstream inner;
  for (const auto& panel : panels) {
    std::string svg = render_line_plot(panel.series, panel.options);
    // Nested at its offset: the inner root takes x/y attributes, its viewBox keeps it intact.
    svg.insert(4, " x=\"0\" y=\"" + std::to_string(height) + "\"");
    inner << svg;
    width = std::max(width, panel.options.width_px);
    height += panel.options.height_px;
  }
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"ambra-figure\" width=\"" << width
      << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << ' ' << height << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << inner.str() << "</svg>\n";
  return svg.str();
}

}  // namespace ambra::io
