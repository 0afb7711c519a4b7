#include "ambra/io/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace ambra::io {
namespace {

int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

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
  EXPECT_THROW(render_line_plot({{"s", {1.0}, {NAN}, false}}, o), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::io
