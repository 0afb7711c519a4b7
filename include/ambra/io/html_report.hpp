#pragma once

#include <string>
#include <vector>

namespace ambra::io {

/// One answer of a report's verdict: the question a reviewer asks, the short answer, and how it
/// stands against the requirement.
struct VerdictItem {
  enum class Level { kPass, kWarning, kFail, kInformation };
  std::string question;  ///< e.g. "Stable at every speed?"
  std::string answer;    ///< e.g. "yes: least damped pole ζ = 0.0031 (bending, 50 000 1/min)"
  Level level = Level::kInformation;
};

/// A table: header cells, rows of cells (plain text, escaped when rendered).
struct HtmlTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string file;  ///< the CSV file with the same content (linked under the table), or empty
};

/// A figure: an SVG document (io::render_line_plot) shown inline, with its caption and the name
/// of the file it is also written to.
struct HtmlFigure {
  std::string svg;
  std::string caption;
  std::string file;  ///< e.g. "nyquist_0rpm.svg"; a link to it is shown under the figure
};

/// A piece of a section: text, a table, a figure or preformatted text (a summary).
struct HtmlBlock {
  enum class Kind { kParagraph, kTable, kFigure, kPreformatted };
  Kind kind = Kind::kParagraph;
  std::string text;  ///< kParagraph (plain text) or kPreformatted
  HtmlTable table;
  HtmlFigure figure;
  /// The speed [1/min] this block belongs to, as its label ("0", "50000"), or empty for all:
  /// the report's speed selector shows only the blocks of the chosen speed.
  std::string speed_rpm;
};

/// A page of the report (a tab), reachable as report.html#id.
struct HtmlSection {
  std::string id;     ///< [a-z0-9-]+
  std::string title;  ///< tab and heading
  std::vector<HtmlBlock> blocks;
};

/// A whole report.
struct HtmlReport {
  std::string title;
  std::string subtitle;
  std::vector<VerdictItem> verdict;      ///< shown first, on the "verdict" page
  std::vector<HtmlSection> sections;     ///< pages after the verdict
  std::vector<std::string> speeds_rpm;   ///< selector entries (labels of HtmlBlock::speed_rpm)
  std::vector<std::string> assumptions;  ///< uncertainty sets, grids, tolerances (verdict page)
  std::string reproduce_command;         ///< the exact command that wrote the report
  std::string version;                   ///< ambra's version
  std::string source;                    ///< the input file as read (shown on the last page)
};

/// The report as one self-contained HTML document (no external resources: styles, scripts and
/// figures inline), readable offline and printable. Pages are tabs (report.html#verdict,
/// #<section id>, #all shows every page, as printing does; the page elements' ids are
/// "page-<id>", so that the browser does not scroll past the header to them); plots zoom with the
/// wheel, pan by dragging, reset on double-click and show the cursor's data coordinates; the speed
/// selector filters blocks by HtmlBlock::speed_rpm. When its script has run, the root element
/// carries data-ambra-ready="1", data-ambra-plots (number of plots), data-ambra-drawn (plots with a
/// non-empty drawing on the shown pages) and data-ambra-errors (script errors caught), which the
/// browser test reads. Throws std::invalid_argument for a section id that is not [a-z0-9-]+ or
/// is used twice.
std::string render_html_report(const HtmlReport& report);

/// An HTML table as CSV (RFC 4180 quoting): the header, then the rows.
std::string table_to_csv(const HtmlTable& table);

/// text with &, <, >, " and ' escaped for HTML.
std::string escape_html(const std::string& text);

}  // namespace ambra::io
