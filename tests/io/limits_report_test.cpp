#include "ambra/io/limits_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "ambra/io/levitation_bearing_file.hpp"
#include "support/mbc500.hpp"
#include "support/svg_reading.hpp"

namespace ambra::io {
namespace {

using testing::svg_attribute;
using testing::svg_elements;
using testing::svg_number;
using testing::svg_path_points;
using testing::svg_series;

analysis::LimitsResult mbc500_limits() {
  const auto file =
      read_levitation_bearing_file(std::string(AMBRA_SOURCE_DIR) + "/examples/mbc500.toml");
  return analysis::analyze_limits(file.name, file.bearing, file.limits);
}

// Figure 5 of paper 003: Theorem 5 against ω_c, one curve per (ρ, k) of the file's surfaces;
// every drawn value is at least B_CM (the theorem is taken with the unconstrained bound, eq. 13)
// and the curves fall towards it as the bandwidth grows. Read back from the SVG's pixels
// (6 significant digits on a log axis of ~4 decades: relative 1e-4).
TEST(IoLimitsReport, Figure5DrawsEverySurfaceAboveTheUnconstrainedBound) {
  const analysis::LimitsResult r = mbc500_limits();
  std::map<std::string, std::string> files;
  for (auto& f : render_limits_figures(r)) files.emplace(f.name, f.content);
  const std::string& svg = files.at("figure5_S_CM.svg");
  const auto curves = std::count_if(r.surfaces.begin(), r.surfaces.end(),
                                    [](const auto& c) { return c.bound == "S_CM"; });
  ASSERT_GT(curves, 0);
  EXPECT_EQ(static_cast<long>(svg_elements(svg, "<g class=\"series\"", "</g>").size()), curves);
  // ISO zones B, C, D: the axis starts at the A/B limit 3 (the lowest band edge; every bound
  // here is above B_CM = 11.5), so zone A has no height to draw.
  const auto bands = svg_elements(svg, "<g class=\"band\"", "</g>");
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_EQ(svg_attribute(bands[0], "data-label"), "zone B");
  EXPECT_DOUBLE_EQ(svg_number(svg, "data-y-min"), 3.0);
  EXPECT_EQ(svg_attribute(svg, "data-x-log"), "1");
  const double b_cm = r.unconstrained.b_cm;
  EXPECT_EQ(svg_attribute(svg_series(svg, "rho=1 k=2"), "data-kind"), "line");
  for (const auto& g : svg_elements(svg, "<g class=\"series\"", "</g>")) {
    const auto points = svg_path_points(svg, g);
    ASSERT_GT(points.size(), 10u);
    for (const auto& p : points) EXPECT_GE(p.imag(), b_cm * (1.0 - 1e-4));
    EXPECT_GT(points.front().imag(), points.back().imag());  // falls with bandwidth
    EXPECT_NEAR(points.back().imag() / b_cm, 1.0, 0.1);      // and approaches B_CM
  }
  // The axis covers the data: the largest bound at the smallest bandwidth is inside.
  EXPECT_GE(svg_number(svg, "data-y-max"), b_cm);
  for (const char* f :
       {"figure3_S_PM.svg", "figure4_T_PM.svg", "figure6_T_CM.svg", "figure7_parameters.svg",
        "figure8_gamma.svg", "surfaces.csv", "sweeps.csv"}) {
    EXPECT_EQ(files.count(f), 1u) << f;
  }
}

TEST(IoLimitsReport, Figure7HasOneCurvePerParameterThroughTheNominalBound) {
  const analysis::LimitsResult r = mbc500_limits();
  std::map<std::string, std::string> files;
  for (auto& f : render_limits_figures(r)) files.emplace(f.name, f.content);
  const std::string& svg = files.at("figure7_parameters.svg");
  EXPECT_EQ(svg_elements(svg, "<g class=\"series\"", "</g>").size(), r.sweeps.size());
  // Each sweep passes through (1, B_CM): at the nominal value every parameter gives B_CM.
  for (const auto& g : svg_elements(svg, "<g class=\"series\"", "</g>")) {
    const auto points = svg_path_points(svg, g);
    ASSERT_GT(points.size(), 2u);
    const auto nearest = std::min_element(points.begin(), points.end(), [](auto a, auto b) {
      return std::abs(a.real() - 1.0) < std::abs(b.real() - 1.0);
    });
    // The default sweep (41 points over [0.5, 1.5] of nominal) has its 21st point at 1: the
    // figure must have drawn it (1e-3: the SVG's printed precision), or the check means nothing.
    ASSERT_LT(std::abs(nearest->real() - 1.0), 1e-3) << svg_attribute(g, "data-label");
    EXPECT_NEAR(nearest->imag() / r.unconstrained.b_cm, 1.0, 1e-3)
        << svg_attribute(g, "data-label");
  }
}

// The JSON other tools rely on (moved from tests/analysis/limits_test.cpp): the theorems at the
// requested constraint, the plant, B_CM and the box with its parameters.
TEST(IoLimitsReport, JsonCarriesTheTheoremsThePlantAndTheBox) {
  analysis::LimitsOptions o;
  o.box_interior_samples = 512;
  o.surface_points = 5;
  o.constraint = analysis::HighFrequencyConstraint{800.0, 0.5, 2};
  const analysis::LimitsResult r = analysis::analyze_limits("MBC500", testing::mbc500(), o);
  const nlohmann::json j = to_json(r);
  for (const char* key : {"S_PM", "T_PM", "S_CM", "T_CM"}) {
    EXPECT_TRUE(j["theorems"][key].is_number()) << key;
  }
  EXPECT_DOUBLE_EQ(j["plant"]["p0"].get<double>(), r.plant.p0_rad_s);
  EXPECT_DOUBLE_EQ(j["B_CM"].get<double>(), r.unconstrained.b_cm);
  EXPECT_DOUBLE_EQ(j["box"]["worst"]["B_CM"].get<double>(), r.box.worst.b_cm);
  EXPECT_DOUBLE_EQ(j["box"]["best"]["parameters"]["R"].get<double>(), 1.1);
}

// An infinite bound (p0 = z0 would give one; here set by hand) is the string "inf", as in every
// other document, not null (docs/output-formats.md, "Numbers that are not finite").
TEST(IoLimitsReport, JsonWritesAnInfiniteBoundAsInf) {
  analysis::LimitsOptions o;
  o.box_interior_samples = 16;
  o.surface_points = 2;
  analysis::LimitsResult r = analysis::analyze_limits("MBC500", testing::mbc500(), o);
  r.unconstrained.b_cm = std::numeric_limits<double>::infinity();
  r.unconstrained.sensitivity_cm.bound = std::numeric_limits<double>::infinity();
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["B_CM"], "inf");
  EXPECT_EQ(j["unconstrained"]["S_CM"]["bound"], "inf");
}

// A bandwidth range far below p0 (issue 19: wc_rad_s = [1, 2]) makes every T bound overflow to
// +inf: the figure is drawn with a note saying so, never an error.
TEST(IoLimitsReport, AnAllInfiniteBoundIsANoteNotAnError) {
  analysis::LimitsOptions o;
  o.box_interior_samples = 16;
  o.surface_points = 5;
  o.surface_bandwidth_min_rad_s = 1.0;
  o.surface_bandwidth_max_rad_s = 2.0;
  const analysis::LimitsResult r = analysis::analyze_limits("MBC500", testing::mbc500(), o);
  std::map<std::string, std::string> files;
  for (auto& f : render_limits_figures(r)) files.emplace(f.name, f.content);
  const std::string& svg = files.at("figure4_T_PM.svg");
  EXPECT_NE(svg.find("every bound is +inf for wc in [1, 2] rad/s"), std::string::npos)
      << svg.substr(0, 400);
}

}  // namespace
}  // namespace ambra::io
