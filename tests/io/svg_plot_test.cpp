#include "ambra/io/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>

#include "support/svg_reading.hpp"

namespace ambra::io {
namespace {

using testing::occurrences;

TEST(IoSvgPlot, DrawsEverySeriesWithLegendAndDecadeTicks) {
  PlotOptions o;
  o.title = "B <&> test";
  o.log_x = true;
  o.reference_lines = {{3.0, "A/B"}};
  const std::string svg = render_line_plot({{"one", {1.0, 10.0, 100.0}, {1.0, 2.0, 4.0}, false},
                                            {"two", {1.0, 100.0}, {2.0, 3.0}, true}},
                                           o);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("B &lt;&amp;&gt; test"), std::string::npos);  // escaped title
  // One path per series and one circle per point of the marked series.
  EXPECT_EQ(occurrences(svg, "<path d="), 2);
  EXPECT_EQ(occurrences(svg, "<circle "), 2);
  // Log axis from 1 to 100: the 1-2-5 ticks 1, 2, 5, 10, 20, 50, 100 are labelled.
  for (const char* tick : {">1<", ">2<", ">5<", ">10<", ">20<", ">50<", ">100<"}) {
    EXPECT_NE(svg.find(tick), std::string::npos) << tick;
  }
  EXPECT_NE(svg.find(">A/B<"), std::string::npos);
}

TEST(IoSvgPlot, NonFiniteAndNonPositivePointsBreakTheLine) {
  PlotOptions o;
  o.log_y = true;
  const std::string svg =
      render_line_plot({{"s", {1.0, 2.0, 3.0, 4.0}, {1.0, NAN, -1.0, 2.0}, false}}, o);
  // Two separate sub-paths: two "M" moves, no NaN text.
  EXPECT_EQ(std::count(svg.begin(), svg.end(), 'M'), 2);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  // Nothing drawable at all (a response that is zero on a log axis): an empty frame that says so.
  const std::string empty = render_line_plot({{"s", {1.0}, {NAN}, false}}, o);
  EXPECT_NE(empty.find("no finite point to draw"), std::string::npos);
  EXPECT_EQ(empty.find("nan"), std::string::npos);
}

TEST(IoSvgPlot, RangesNarrowerThanRoundingGetDistinctTicks) {
  // Values that differ in the last bits only (a flat response of 400 + 1e-13): stepping a tick
  // by a step below the rounding of 400 would never advance. The axis is widened instead, to a
  // handful of labelled ticks.
  const std::string svg = render_line_plot({{"flat", {1.0, 2.0}, {400.0, 400.0 + 1e-13}, false}},
                                           PlotOptions{});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  const int labels = occurrences(svg, "text-anchor=\"end\"");
  EXPECT_GE(labels, 2);
  EXPECT_LE(labels, 11);
  PlotOptions log;
  log.log_x = true;
  const std::string log_svg =
      render_line_plot({{"point", {3.0, 3.0 * (1.0 + 1e-15)}, {1.0, 2.0}, false}}, log);
  EXPECT_NE(log_svg.find("</svg>"), std::string::npos);
}

}  // namespace
}  // namespace ambra::io

namespace ambra::io {
namespace {

using testing::svg_attribute;
using testing::svg_elements;
using testing::svg_number;
using testing::svg_path_points;
using testing::svg_series;

TEST(IoSvgPlot, EqualAspectKeepsCirclesRound) {
  PlotOptions o;
  o.title = "circle";
  o.equal_aspect = true;
  o.x_min = -3.0;
  o.x_max = 1.0;
  o.y_min = -0.5;
  o.y_max = 0.5;
  PlotSeries c{"c", {}, {}, false};
  for (int i = 0; i <= 64; ++i) {
    c.x.push_back(-1.0 + 0.5 * std::cos(2 * M_PI * i / 64));
    c.y.push_back(0.5 * std::sin(2 * M_PI * i / 64));
  }
  const std::string svg = render_line_plot({c}, o);
  // Pixels per data unit equal on both axes (to the 6 digits the SVG is written with).
  const double px_x = (svg_number(svg, "data-plot-right") - svg_number(svg, "data-plot-left")) /
                      (svg_number(svg, "data-x-max") - svg_number(svg, "data-x-min"));
  const double px_y = (svg_number(svg, "data-plot-bottom") - svg_number(svg, "data-plot-top")) /
                      (svg_number(svg, "data-y-max") - svg_number(svg, "data-y-min"));
  EXPECT_NEAR(px_x / px_y, 1.0, 1e-5);
  // The asked-for x range is kept (x was the binding one) and y is widened about its centre.
  EXPECT_DOUBLE_EQ(svg_number(svg, "data-x-min"), -3.0);
  EXPECT_NEAR(svg_number(svg, "data-y-min") + svg_number(svg, "data-y-max"), 0.0, 1e-9);
  // Every drawn point is back at radius 0.5 from −1 (pixel rounding: 6 digits of ~500 px).
  for (const auto& z : svg_path_points(svg, svg_series(svg, "c"))) {
    EXPECT_NEAR(std::abs(z - std::complex<double>(-1.0, 0.0)), 0.5, 1e-4);
  }
}

TEST(IoSvgPlot, BandsSeriesAndPointLabelsAreMarkedUp) {
  PlotOptions o;
  o.title = "Zones - machine";
  o.log_y = true;
  o.bands = {{0.0, 3.0, "A", "green"}, {3.0, INFINITY, "D", "red"}};
  PlotSeries dots{"poles", {1.0, 2.0, 3.0}, {1.0, 2.0, 2.5}, true, false};
  dots.point_labels = {"first", "second", "third"};
  const std::string svg = render_line_plot({dots, {"line", {1.0, 3.0}, {0.5, 2.0}, false}}, o);
  EXPECT_EQ(svg_attribute(svg, "class"), "ambra-plot");
  const auto bands = svg_elements(svg, "<g class=\"band\"", "</g>");
  ASSERT_EQ(bands.size(), 2u);
  EXPECT_EQ(svg_attribute(bands[0], "data-label"), "A");
  // The open band D shows a strip above 3: the axis reaches 1.2 · 3.
  EXPECT_NEAR(svg_number(svg, "data-y-max"), 3.6, 1e-9);
  const std::string poles = svg_series(svg, "poles");
  EXPECT_EQ(svg_attribute(poles, "data-kind"), "markers");
  EXPECT_EQ(svg_attribute(poles, "data-points"), "3");
  EXPECT_EQ(occurrences(poles, "<circle "), 3);
  EXPECT_NE(poles.find("<title>second</title>"), std::string::npos);
  EXPECT_EQ(svg_attribute(svg_series(svg, "line"), "data-kind"), "line");
  // Title and machine on two lines.
  EXPECT_NE(svg.find(">Zones</text>"), std::string::npos);
  EXPECT_NE(svg.find(">machine</text>"), std::string::npos);
}

TEST(IoSvgPlot, LegendCountsWhatDoesNotFit) {
  std::vector<PlotSeries> many;
  for (int i = 0; i < 40; ++i) {
    std::string label = "s";  // appended: "s" + … trips GCC 12's false -Wrestrict at -O3
    label += std::to_string(i);
    many.push_back({label, {0.0, 1.0}, {0.0, static_cast<double>(i)}});
  }
  const std::string svg = render_line_plot(many, {});
  // 480 px high: (480 − 48 − 60 − 10)/18 = 20 rows fit, 19 labels and "… 21 more".
  EXPECT_EQ(occurrences(svg, "<text class=\"legend\""), 20);
  EXPECT_NE(svg.find("… 21 more"), std::string::npos);
  EXPECT_EQ(svg_elements(svg, "<g class=\"series\"", "</g>").size(), 40u);
}

// A long legend label widens the right margin instead of running off the figure: the label's
// text (from 42 px right of the plot, at most ~7 px per character of 12 px sans-serif) ends
// inside the width; a short one keeps the default 190 px margin.
TEST(IoSvgPlot, LongLegendLabelsFitTheFigure) {
  PlotOptions o;
  const std::string label = "regions (structured orange, D-scaled)";
  const std::string svg = render_line_plot({{label, {1.0, 2.0}, {1.0, 2.0}, false}}, o);
  const double right = svg_number(svg, "data-plot-right");
  EXPECT_LE(right + 42.0 + 7.0 * static_cast<double>(label.size()), o.width_px);
  const std::string short_svg = render_line_plot({{"one", {1.0, 2.0}, {1.0, 2.0}, false}}, o);
  EXPECT_EQ(svg_number(short_svg, "data-plot-right"), o.width_px - 190.0);
}

TEST(IoSvgPlot, StackedPanelsShareOneDocument) {
  PlotPanel magnitude{{{"|G|", {1.0, 10.0}, {1.0, 0.1}}}, {}};
  magnitude.options.title = "magnitude";
  magnitude.options.height_px = 300;
  PlotPanel phase{{{"arg G", {1.0, 10.0}, {0.0, -90.0}}}, {}};
  phase.options.title = "phase";
  phase.options.height_px = 250;
  const std::string svg = render_stacked_plots({magnitude, phase});
  EXPECT_EQ(svg_attribute(svg, "class"), "ambra-figure");
  EXPECT_EQ(svg_attribute(svg, "height"), "550");
  const auto plots = svg_elements(svg, "<svg x=\"0\"", ">");
  ASSERT_EQ(plots.size(), 2u);
  EXPECT_EQ(svg_attribute(plots[1], "y"), "300");
  // Distinct clip paths: two plots in one page must not share an id.
  EXPECT_NE(svg_attribute(svg_elements(svg, "<clipPath", ">")[0], "id"),
            svg_attribute(svg_elements(svg, "<clipPath", ">")[1], "id"));
  EXPECT_THROW(render_stacked_plots({}), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::io
