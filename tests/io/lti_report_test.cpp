#include "ambra/io/lti_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <string>

#include "support/svg_reading.hpp"

namespace ambra::io {
namespace {

using testing::svg_attribute;
using testing::svg_elements;
using testing::svg_path_points;
using testing::svg_series;

std::map<std::string, std::string> figures(const std::string& data_file) {
  const LtiModel model = read_lti_file(std::string(AMBRA_SOURCE_DIR) + "/tests/data/" + data_file);
  std::map<std::string, std::string> files;
  for (auto& f : render_lti_figures(model, analysis::analyze_lti(model))) {
    files.emplace(f.name, f.content);
  }
  return files;
}

// G(s) = 2/(s + 3): |G(jω)| = 2/√(ω² + 9), arg G = −atan(ω/3), and the Nyquist curve is the
// circle |L − 1/3| = 1/3. Tolerances: the SVG keeps 6 significant digits of pixel coordinates,
// about 1e-5 of an axis span (relative 3e-5 on a log axis of 3 decades).
TEST(IoLtiReport, BodeAndNyquistOfAFirstOrderLagMatchTheClosedForm) {
  const auto files = figures("tf_first_order.toml");
  const std::string& bode = files.at("bode.svg");
  EXPECT_EQ(svg_attribute(bode, "class"), "ambra-figure");
  const auto panels = svg_elements(bode, "<svg x=\"0\"", "</svg>");
  ASSERT_EQ(panels.size(), 2u);
  const auto magnitude = svg_path_points(panels[0], svg_series(panels[0], "y1/u1"));
  const auto phase = svg_path_points(panels[1], svg_series(panels[1], "y1/u1"));
  ASSERT_GT(magnitude.size(), 100u);
  ASSERT_EQ(magnitude.size(), phase.size());
  for (std::size_t k = 0; k < magnitude.size(); ++k) {
    const double w = 2.0 * std::numbers::pi * magnitude[k].real();
    EXPECT_NEAR(magnitude[k].imag() / (2.0 / std::sqrt(w * w + 9.0)), 1.0, 1e-4) << w;
    EXPECT_NEAR(phase[k].imag(), -std::atan(w / 3.0) * 180.0 / std::numbers::pi, 1e-2) << w;
  }
  const std::string& nyquist = files.at("nyquist.svg");
  for (const char* branch : {"L(jw), w > 0", "w < 0 (mirror)"}) {
    const auto points = svg_path_points(nyquist, svg_series(nyquist, branch));
    ASSERT_GT(points.size(), 100u);
    for (const auto& z : points) EXPECT_NEAR(std::abs(z - 1.0 / 3.0), 1.0 / 3.0, 1e-4);
  }
  EXPECT_EQ(svg_attribute(svg_series(files.at("pole_zero.svg"), "poles"), "data-points"), "1");
  // bode.csv: one row per grid point, the header names the channel.
  EXPECT_EQ(files.at("bode.csv").rfind("frequency_hz,magnitude y1/u1,phase_deg y1/u1\n", 0), 0u);
}

TEST(IoLtiReport, MimoSystemsGetOneCurvePerChannelAndNoNyquist) {
  const auto files = figures("tf_mimo_partial.toml");
  const auto panels = svg_elements(files.at("bode.svg"), "<svg x=\"0\"", "</svg>");
  ASSERT_EQ(panels.size(), 2u);
  // 2 × 2 channels; the two absent ones are zero and have no drawable point on a log axis.
  EXPECT_EQ(svg_elements(panels[0], "<g class=\"series\"", "</g>").size(), 4u);
  EXPECT_EQ(svg_attribute(svg_series(panels[0], "y1/u1"), "data-points"), "0");
  EXPECT_NE(svg_attribute(svg_series(panels[0], "y1/u2"), "data-points"), "0");
  EXPECT_EQ(files.count("nyquist.svg"), 0u);
}

// An undamped oscillator has its pole on the grid (the pole-aware grid holds ω_d itself):
// that row has empty fields, never "nan".
TEST(IoLtiReport, PoleOnTheAxisLeavesAGapNotANan) {
  const LtiModel model = parse_lti_text(
      "[system]\nname = \"undamped\"\nform = \"transfer_function\"\n"
      "[transfer_function]\nnumerator = [1]\ndenominator = [1, 0, 4]\n",
      "undamped.toml");
  std::map<std::string, std::string> files;
  for (auto& f : render_lti_figures(model, analysis::analyze_lti(model))) {
    files.emplace(f.name, f.content);
  }
  const std::string& csv = files.at("bode.csv");
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
  EXPECT_NE(csv.find(",,\n"), std::string::npos) << "no row at the pole";
  for (const auto& [name, content] : files) {
    EXPECT_EQ(content.find("nan"), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace ambra::io
