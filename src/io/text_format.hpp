#pragma once

// Internal to the library: number and row formatting shared by the text summaries.

#include <Eigen/Dense>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ambra::io::internal {

/// A number that is not finite as every text output writes it (docs/output-formats.md, "Numbers
/// that are not finite"): "inf", "-inf", and "undefined" for NaN (never "inf": an undefined value
/// is not a large one).
inline std::string non_finite_text(double v) {
  if (std::isnan(v)) return "undefined";
  return v > 0 ? "inf" : "-inf";
}

/// v with `digits + 1` significant digits (%g); non_finite_text() for non-finite values.
inline std::string fixed(double v, int digits = 4) {
  if (!std::isfinite(v)) return non_finite_text(v);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits + 1, v);
  return buffer;
}

/// v with exactly `digits` decimals (%.*f: "1.00" for a gain in a table or a file name);
/// non_finite_text() for non-finite values.
inline std::string decimals(double v, int digits) {
  if (!std::isfinite(v)) return non_finite_text(v);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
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

/// The shortest decimal form of v that reads back to the same double, as a TOML float (with a
/// '.' or an exponent: "2" would read back as an integer).
inline std::string toml_float(double v) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  std::string text(buffer, r.ptr);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

/// A matrix as a TOML array of rows of toml_float(); `row_prefix` starts every row (e.g. "\n  "
/// for one row per line, "" for one line), `close` ends the array.
inline std::string toml_matrix(const Eigen::MatrixXd& m, const char* row_prefix = "",
                               const char* close = "]") {
  std::string t = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    if (i > 0) t += row_prefix[0] == '\0' ? ", " : ",";
    t += row_prefix;
    t += "[";
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (j > 0) t += ", ";
      t += toml_float(m(i, j));
    }
    t += "]";
  }
  t += close;
  return t;
}

/// The items separated by ", " (names in messages and summaries).
inline std::string comma_separated(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

}  // namespace ambra::io::internal
