#pragma once

// Internal to the library: number and row formatting shared by the text summaries.

#include <cmath>
#include <cstdio>
#include <string>

namespace ambra::io::internal {

/// v with `digits + 1` significant digits (%g), "inf" for non-finite values.
inline std::string fixed(double v, int digits = 4) {
  if (!std::isfinite(v)) return "inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits + 1, v);
  return buffer;
}

/// text with &, <, >, " and ' replaced by entities, for SVG and HTML text and attributes.
inline std::string escape_markup(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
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
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// "  label<padding to 34 columns>value unit\n".
inline std::string row(const std::string& label, const std::string& value,
                       const std::string& unit = "") {
  std::string line = "  " + label;
  if (line.size() < 34) line.resize(34, ' ');
  line += value;
  if (!unit.empty()) line += " " + unit;
  return line + "\n";
}

}  // namespace ambra::io::internal
