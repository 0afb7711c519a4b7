#include "ambra/io/html_report.hpp"

#include <gtest/gtest.h>

#include <string>

#include "ambra/io/svg_plot.hpp"
#include "support/svg_reading.hpp"

namespace ambra::io {
namespace {

using testing::occurrences;

HtmlReport small_report() {
  HtmlReport r;
  r.title = "Review <of> M&M";
  r.subtitle = "sub";
  r.verdict = {{"Stable?", "yes", VerdictItem::Level::kPass},
               {"Zone?", "D", VerdictItem::Level::kFail}};
  r.speeds_rpm = {"0", "50000"};
  r.assumptions = {"grid of 10 points"};
  r.reproduce_command = "ambra report m.toml --out 'a b'";
  r.version = "9.9";
  r.source = "[machine]\nname = \"<m>\"\n";
  HtmlBlock text;
  text.text = "an 'explanation'";
  HtmlBlock table;
  table.kind = HtmlBlock::Kind::kTable;
  table.table = {"caption", {"a", "b"}, {{"1.5", "x"}}, "t.csv"};
  table.speed_rpm = "50000";
  HtmlBlock figure;
  figure.kind = HtmlBlock::Kind::kFigure;
  PlotOptions o;
  o.title = "plot";
  figure.figure = {render_line_plot({{"s", {0.0, 1.0}, {0.0, 1.0}}}, o), "a plot", "p.svg"};
  figure.speed_rpm = "0";
  r.sections = {{"first", "First page", {text, table}}, {"second", "Second", {figure}}};
  return r;
}

TEST(IoHtmlReport, PagesVerdictTablesAndFiguresAreInline) {
  const std::string html = render_html_report(small_report());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  // Verdict, two sections and the reproduce page, each a tab.
  EXPECT_EQ(occurrences(html, "<section class=\"page\""), 4);
  for (const char* tab : {"#verdict", "#first", "#second", "#reproduce", "#all"}) {
    EXPECT_NE(html.find(std::string("<a href=\"") + tab + "\">"), std::string::npos) << tab;
  }
  EXPECT_EQ(occurrences(html, "<span class=\"badge pass\">"), 1);
  EXPECT_NE(html.find("1 pass, 0 warnings, 1 fail, 0 for information"), std::string::npos);
  // Pages are found by data-page; their ids differ from the hash so the browser keeps the
  // header in view instead of scrolling to the element.
  EXPECT_NE(html.find("id=\"page-first\" data-page=\"first\""), std::string::npos);
  EXPECT_EQ(occurrences(html, "<span class=\"badge fail\">"), 1);
  // Escaped text everywhere; the plot is inline SVG, not escaped.
  EXPECT_NE(html.find("Review &lt;of&gt; M&amp;M"), std::string::npos);
  EXPECT_NE(html.find("an &#39;explanation&#39;"), std::string::npos);
  EXPECT_NE(html.find("name = &quot;&lt;m&gt;&quot;"), std::string::npos);
  EXPECT_EQ(occurrences(html, "<svg xmlns="), 1);
  EXPECT_NE(html.find("<td class=\"num\">1.5</td><td>x</td>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"t.csv\">"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"p.svg\">"), std::string::npos);
  // The speed selector and the blocks it filters.
  EXPECT_NE(html.find("<option value=\"50000\">50000 1/min</option>"), std::string::npos);
  EXPECT_NE(html.find("<table data-speed=\"50000\">"), std::string::npos);
  EXPECT_NE(html.find("<figure data-speed=\"0\">"), std::string::npos);
  EXPECT_NE(html.find("ambra report m.toml --out &#39;a b&#39;"), std::string::npos);
}

TEST(IoHtmlReport, SelfContained) {
  const std::string html = render_html_report(small_report());
  // No external resource: the only URL is the SVG namespace (an identifier, never fetched).
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(occurrences(html, "http"), occurrences(html, "http://www.w3.org/2000/svg"));
  // The self-check attributes the browser test reads are set by the script.
  for (const char* a :
       {"data-ambra-ready", "data-ambra-plots", "data-ambra-drawn", "data-ambra-errors"}) {
    EXPECT_NE(html.find(a), std::string::npos) << a;
  }
}

TEST(IoHtmlReport, RejectsBadOrDuplicateSectionIds) {
  HtmlReport r = small_report();
  r.sections[1].id = "First";
  EXPECT_THROW(render_html_report(r), std::invalid_argument);
  r.sections[1].id = "first";
  EXPECT_THROW(render_html_report(r), std::invalid_argument);
  r.sections[1].id = "verdict";  // the report's own page
  EXPECT_THROW(render_html_report(r), std::invalid_argument);
}

TEST(IoHtmlReport, EscapesEveryMarkupCharacter) {
  EXPECT_EQ(escape_html("<a href=\"x\">'&'</a>"),
            "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;");
}

TEST(IoHtmlReport, TableCsvQuotesWhatNeedsIt) {
  const HtmlTable t{"", {"a", "b,c"}, {{"1", "say \"hi\""}, {"x\ny", ""}}, ""};
  EXPECT_EQ(table_to_csv(t), "a,\"b,c\"\n1,\"say \"\"hi\"\"\"\n\"x\ny\",\n");
}

}  // namespace
}  // namespace ambra::io
