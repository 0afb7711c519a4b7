#pragma once

// Test-only: reads back what io::render_line_plot() wrote — the data attributes of plots,
// series and bands, and a series' path in data coordinates — so that plot tests check content
// (where the performance circle is, how many regions are drawn), not only that a file exists.

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/text_format.hpp"

namespace ambra::testing {

/// How often `what` occurs in `text` (overlapping occurrences counted).
inline int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

/// The value of attribute `name` in the first tag of `element` (the text from '<' to '>').
inline std::string svg_attribute(const std::string& element, const std::string& name) {
  const std::string tag = element.substr(0, element.find('>'));
  std::string key = " ";  // appended: `" " + std::string` trips GCC 12's false -Wrestrict
  key += name;
  key += "=\"";
  const auto at = tag.find(key);
  if (at == std::string::npos) throw std::runtime_error("no attribute " + name + " in " + tag);
  const auto begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

inline double svg_number(const std::string& element, const std::string& name) {
  return std::stod(svg_attribute(element, name));
}

/// Every element that starts with `start` (e.g. "<g class=\"series\""), up to its end tag
/// `end` (e.g. "</g>"); nested elements of the same name are not expected.
inline std::vector<std::string> svg_elements(const std::string& svg, const std::string& start,
                                             const std::string& end) {
  std::vector<std::string> out;
  for (auto pos = svg.find(start); pos != std::string::npos; pos = svg.find(start, pos + 1)) {
    out.push_back(svg.substr(pos, svg.find(end, pos) + end.size() - pos));
  }
  return out;
}

/// text as the SVG writer escapes it (labels are looked up by their markup).
inline std::string svg_escaped(const std::string& text) {
  return io::internal::escape_markup(text);
}
/// The series of a plot by its data-label (the first one with that label, given unescaped).
inline std::string svg_series(const std::string& svg, const std::string& label) {
  for (const auto& g : svg_elements(svg, "<g class=\"series\"", "</g>")) {
    if (svg_attribute(g, "data-label") == svg_escaped(label)) return g;
  }
  throw std::runtime_error("no series labelled " + label);
}

/// The points of a series' path, mapped back from pixels to data units with the plot's axes
/// (log10 on a log axis).
inline std::vector<std::complex<double>> svg_path_points(const std::string& plot,
                                                         const std::string& series) {
  const double x0 = svg_number(plot, "data-x-min"), x1 = svg_number(plot, "data-x-max");
  const double y0 = svg_number(plot, "data-y-min"), y1 = svg_number(plot, "data-y-max");
  const double left = svg_number(plot, "data-plot-left"),
               right = svg_number(plot, "data-plot-right");
  const double top = svg_number(plot, "data-plot-top"),
               bottom = svg_number(plot, "data-plot-bottom");
  const bool x_log = svg_attribute(plot, "data-x-log") == "1";
  const bool y_log = svg_attribute(plot, "data-y-log") == "1";
  const auto d_at = series.find(" d=\"");
  if (d_at == std::string::npos) return {};
  const std::string d = series.substr(d_at + 4, series.find('"', d_at + 4) - d_at - 4);
  std::vector<std::complex<double>> points;
  // "M x,y L x,y …": every comma joins one pixel pair (no std::regex: GCC 12's <regex> trips
  // -Wmaybe-uninitialized in the sanitizer build).
  for (auto comma = d.find(','); comma != std::string::npos; comma = d.find(',', comma + 1)) {
    const auto begin = d.find_last_of(" ML", comma - 1) + 1;
    const double px = std::stod(d.substr(begin, comma - begin));
    const double py = std::stod(d.substr(comma + 1));
    const double tx = (px - left) / (right - left), ty = (bottom - py) / (bottom - top);
    points.emplace_back(
        x_log ? std::pow(10.0, std::log10(x0) + tx * (std::log10(x1) - std::log10(x0)))
              : x0 + tx * (x1 - x0),
        y_log ? std::pow(10.0, std::log10(y0) + ty * (std::log10(y1) - std::log10(y0)))
              : y0 + ty * (y1 - y0));
  }
  return points;
}

}  // namespace ambra::testing
