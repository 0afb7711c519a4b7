#include "ambra/io/html_report.hpp"

#include <set>
#include <sstream>
#include <stdexcept>

#include "ambra/io/enum_names.hpp"
#include "text_format.hpp"

namespace ambra::io {

namespace {

// Print-friendly, no web fonts (offline), the palette of the plots for the verdict badges.
constexpr const char* kStyle = R"css(
:root { --pass: #009E73; --warn: #E69F00; --fail: #CC0000; --info: #0072B2; }
body { font-family: system-ui, sans-serif; margin: 0; color: #222; background: #fafafa; }
header { background: #1f2d3d; color: white; padding: 14px 28px; }
header h1 { margin: 0; font-size: 22px; }
header .subtitle { margin: 4px 0 0; color: #cfd8e3; font-size: 14px; }
header .controls { margin-top: 8px; font-size: 14px; }
nav { background: #e9edf2; padding: 0 20px; position: sticky; top: 0; z-index: 2;
      border-bottom: 1px solid #c8d0da; }
nav a { display: inline-block; padding: 9px 12px; color: #1f2d3d; text-decoration: none;
        font-size: 14px; }
nav a.current { background: #fafafa; border: 1px solid #c8d0da; border-bottom-color: #fafafa;
                margin-bottom: -1px; font-weight: 600; }
main { max-width: 1180px; padding: 8px 28px 40px; }
h2 { border-bottom: 2px solid #1f2d3d; padding-bottom: 4px; }
table { border-collapse: collapse; margin: 10px 0 18px; font-size: 14px; background: white; }
th, td { border: 1px solid #ccd; padding: 4px 9px; text-align: left; vertical-align: top; }
th { background: #eef1f5; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
caption { text-align: left; font-weight: 600; padding: 4px 0; }
table.verdict td:first-child { font-weight: 600; }
.badge { display: inline-block; min-width: 54px; text-align: center; color: white;
         border-radius: 3px; padding: 1px 6px; font-size: 12px; font-weight: 700; }
.badge.pass { background: var(--pass); } .badge.warning { background: var(--warn); }
.badge.fail { background: var(--fail); } .badge.information { background: var(--info); }
figure { margin: 12px 0 22px; background: white; border: 1px solid #dde; padding: 8px;
         display: inline-block; max-width: 100%; box-sizing: border-box; }
figure svg { max-width: 100%; height: auto; display: block; cursor: crosshair; }
figcaption { font-size: 13px; color: #444; margin-top: 4px; max-width: 760px; }
figcaption a { color: #0072B2; }
pre { background: white; border: 1px solid #dde; padding: 10px; overflow-x: auto; font-size: 12px; }
#readout { position: absolute; pointer-events: none; background: rgba(31, 45, 61, 0.9);
           color: white; font-size: 12px; padding: 3px 6px; border-radius: 3px; display: none;
           z-index: 3; white-space: nowrap; }
.hint { color: #666; font-size: 12px; }
.tally { font-weight: 600; }
@media print {
  nav, header .controls, .hint { display: none; }
  section.page[hidden] { display: block; }
  figure { break-inside: avoid; }
}
)css";

// Tabs from the URL hash, the speed selector, zoom/pan/readout on every plot, and the
// self-check attributes the browser test reads. Plain ES5 so that any browser runs it.
constexpr const char* kScript = R"js(
(function () {
  var root = document.documentElement, errors = 0;
  root.setAttribute('data-ambra-errors', '0');
  window.addEventListener('error', function () {
    errors += 1;
    root.setAttribute('data-ambra-errors', String(errors));
  });
  var pages = Array.prototype.slice.call(document.querySelectorAll('section.page'));
  var plots = Array.prototype.slice.call(document.querySelectorAll('svg.ambra-plot'));
  var readout = document.getElementById('readout');

  function hiddenByPage(el) {
    var page = el.closest('section.page');
    return page !== null && page.hidden;
  }
  function drawnCount() {
    var drawn = 0;
    plots.forEach(function (plot) {
      if (hiddenByPage(plot)) return;
      var box = plot.getBoundingClientRect();
      var marks = plot.querySelectorAll('g.series path, g.series circle');
      var inked = false;
      for (var i = 0; i < marks.length && !inked; i += 1) {
        var b = marks[i].getBBox();
        inked = b.width > 0 || b.height > 0;
      }
      if (box.width > 0 && box.height > 0 && inked) drawn += 1;
    });
    return drawn;
  }
  function show(id) {
    var known = id === 'all' || pages.some(function (p) { return p.dataset.page === id; });
    if (!known) id = pages.length > 0 ? pages[0].dataset.page : 'all';
    pages.forEach(function (p) { p.hidden = !(id === 'all' || p.dataset.page === id); });
    Array.prototype.forEach.call(document.querySelectorAll('nav a'), function (a) {
      a.classList.toggle('current', a.getAttribute('href') === '#' + id);
    });
    root.setAttribute('data-ambra-page', id);
    root.setAttribute('data-ambra-drawn', String(drawnCount()));
  }
  function filterSpeed(value) {
    Array.prototype.forEach.call(document.querySelectorAll('[data-speed]'), function (el) {
      el.hidden = !(value === '' || el.getAttribute('data-speed') === value);
    });
  }
  function userPoint(svg, e) {
    var p = svg.createSVGPoint();
    p.x = e.clientX;
    p.y = e.clientY;
    return p.matrixTransform(svg.getScreenCTM().inverse());
  }
  function number(v) {
    return Math.abs(v) >= 1e5 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(3)
                                                                 : v.toPrecision(4);
  }
  function dataAt(plot, p) {
    var d = function (k) { return parseFloat(plot.getAttribute('data-' + k)); };
    var left = d('plot-left'), right = d('plot-right'), top = d('plot-top'), bottom = d('plot-bottom');
    if (p.x < left || p.x > right || p.y < top || p.y > bottom) return null;
    var along = function (t, lo, hi, log) {
      if (log) return Math.pow(10, Math.log10(lo) + t * (Math.log10(hi) - Math.log10(lo)));
      return lo + t * (hi - lo);
    };
    return {
      x: along((p.x - left) / (right - left), d('x-min'), d('x-max'), d('x-log') === 1),
      y: along((bottom - p.y) / (bottom - top), d('y-min'), d('y-max'), d('y-log') === 1)
    };
  }
  function zoomable(svg) {
    var vb = svg.viewBox.baseVal, home = [vb.x, vb.y, vb.width, vb.height], drag = null;
    svg.addEventListener('wheel', function (e) {
      e.preventDefault();
      var p = userPoint(svg, e), f = e.deltaY < 0 ? 0.8 : 1.25;
      vb.x = p.x - (p.x - vb.x) * f;
      vb.y = p.y - (p.y - vb.y) * f;
      vb.width *= f;
      vb.height *= f;
    }, { passive: false });
    svg.addEventListener('mousedown', function (e) { drag = userPoint(svg, e); e.preventDefault(); });
    window.addEventListener('mouseup', function () { drag = null; });
    svg.addEventListener('mousemove', function (e) {
      if (drag === null) return;
      var p = userPoint(svg, e);
      vb.x -= p.x - drag.x;
      vb.y -= p.y - drag.y;
    });
    svg.addEventListener('dblclick', function () {
      vb.x = home[0]; vb.y = home[1]; vb.width = home[2]; vb.height = home[3];
    });
  }
  plots.forEach(function (plot) {
    var outer = plot.parentNode && plot.parentNode.closest ? plot.parentNode.closest('svg') : null;
    if (outer === null) zoomable(plot);
    plot.addEventListener('mousemove', function (e) {
      var v = dataAt(plot, userPoint(plot, e));
      if (v === null) { readout.style.display = 'none'; return; }
      readout.textContent = (plot.getAttribute('data-x-label') || 'x') + ' ' + number(v.x) + ',  ' +
                            (plot.getAttribute('data-y-label') || 'y') + ' ' + number(v.y);
      readout.style.left = (e.pageX + 14) + 'px';
      readout.style.top = (e.pageY + 10) + 'px';
      readout.style.display = 'block';
    });
    plot.addEventListener('mouseleave', function () { readout.style.display = 'none'; });
  });
  Array.prototype.forEach.call(document.querySelectorAll('svg.ambra-figure'), zoomable);
  var select = document.getElementById('speed');
  if (select !== null) {
    select.addEventListener('change', function () {
      filterSpeed(select.value);
      root.setAttribute('data-ambra-drawn', String(drawnCount()));
    });
  }
  window.addEventListener('hashchange', function () { show(location.hash.slice(1)); });
  root.setAttribute('data-ambra-plots', String(plots.length));
  show(location.hash.slice(1));
  root.setAttribute('data-ambra-ready', '1');
})();
)js";

bool valid_id(const std::string& id) {
  if (id.empty()) return false;
  for (char c : id) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-')) return false;
  }
  return true;
}

// Cells that read as numbers align right.
bool numeric_cell(const std::string& cell) {
  if (cell.empty()) return false;
  for (char c : cell) {
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == ' ' ||
          c == '%')) {
      return false;
    }
  }
  return true;
}

void write_table(std::ostringstream& html, const HtmlTable& t, const std::string& attributes) {
  html << "<table" << attributes << ">";
  if (!t.caption.empty()) html << "<caption>" << escape_html(t.caption) << "</caption>";
  if (!t.header.empty()) {
    html << "<tr>";
    for (const auto& h : t.header) html << "<th>" << escape_html(h) << "</th>";
    html << "</tr>";
  }
  for (const auto& row : t.rows) {
    html << "<tr>";
    for (const auto& cell : row) {
      html << (numeric_cell(cell) ? "<td class=\"num\">" : "<td>") << escape_html(cell) << "</td>";
    }
    html << "</tr>";
  }
  html << "</table>\n";
  if (!t.file.empty()) {
    html << "<p class=\"hint\"" << attributes << ">data: <a href=\"" << escape_html(t.file) << "\">"
         << escape_html(t.file) << "</a></p>\n";
  }
}

}  // namespace

std::string table_to_csv(const HtmlTable& t) {
  auto quoted = [](const std::string& cell) {
    if (cell.find_first_of(",\"\n") == std::string::npos) return cell;
    std::string q = "\"";
    for (char c : cell) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string csv;
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) csv += ',';
      csv += quoted(cells[i]);
    }
    csv += '\n';
  };
  if (!t.header.empty()) line(t.header);
  for (const auto& row : t.rows) line(row);
  return csv;
}

std::string escape_html(const std::string& text) { return internal::escape_markup(text); }

std::string render_html_report(const HtmlReport& report) {
  std::set<std::string> ids{"verdict", "reproduce", "all"};
  for (const auto& s : report.sections) {
    if (!valid_id(s.id)) {
      throw std::invalid_argument("html report: section id '" + s.id + "': expected [a-z0-9-]+");
    }
    if (!ids.insert(s.id).second) {
      throw std::invalid_argument("html report: section id '" + s.id + "' used twice");
    }
  }
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<meta name=\"generator\" content=\"ambra " << escape_html(report.version) << "\">\n"
       << "<title>" << escape_html(report.title) << "</title>\n<style>" << kStyle
       << "</style>\n</head>\n<body>\n<header><h1>" << escape_html(report.title) << "</h1>";
  if (!report.subtitle.empty())
    html << "<p class=\"subtitle\">" << escape_html(report.subtitle) << "</p>";
  if (!report.speeds_rpm.empty()) {
    html << "<div class=\"controls\"><label for=\"speed\">speed </label><select id=\"speed\">"
         << "<option value=\"\">all speeds</option>";
    for (const auto& s : report.speeds_rpm) {
      html << "<option value=\"" << escape_html(s) << "\">" << escape_html(s) << " 1/min</option>";
    }
    html << "</select></div>";
  }
  html << "</header>\n<nav><a href=\"#verdict\">Verdict</a>";
  for (const auto& s : report.sections) {
    html << "<a href=\"#" << s.id << "\">" << escape_html(s.title) << "</a>";
  }
  html << "<a href=\"#reproduce\">Reproduce</a><a href=\"#all\">All pages</a></nav>\n<main>\n";

  html << "<section class=\"page\" id=\"page-verdict\" data-page=\"verdict\">\n<h2>Verdict</h2>\n";
  int counts[4] = {0, 0, 0, 0};
  for (const auto& v : report.verdict) ++counts[static_cast<int>(v.level)];
  html << "<p class=\"tally\">" << counts[0] << " pass, " << counts[1] << " warning"
       << (counts[1] == 1 ? "" : "s") << ", " << counts[2] << " fail, " << counts[3]
       << " for information</p>\n<table class=\"verdict\">";
  for (const auto& v : report.verdict) {
    html << "<tr><td>" << escape_html(v.question) << "</td><td><span class=\"badge "
         << verdict_level_name(v.level) << "\">" << verdict_level_name(v.level)
         << "</span></td><td>" << escape_html(v.answer) << "</td></tr>";
  }
  html << "</table>\n";
  if (!report.assumptions.empty()) {
    html << "<h3>What the verdict rests on</h3>\n<ul>";
    for (const auto& a : report.assumptions) html << "<li>" << escape_html(a) << "</li>";
    html << "</ul>\n";
  }
  html << "<p class=\"hint\">Plots: wheel to zoom, drag to pan, double-click to reset; the "
          "cursor shows data coordinates, points and curves name themselves on hover.</p>\n"
       << "</section>\n";

  for (const auto& s : report.sections) {
    html << "<section class=\"page\" id=\"page-" << s.id << "\" data-page=\"" << s.id << "\">\n<h2>"
         << escape_html(s.title) << "</h2>\n";
    for (const auto& b : s.blocks) {
      const std::string speed =
          b.speed_rpm.empty() ? "" : " data-speed=\"" + escape_html(b.speed_rpm) + "\"";
      switch (b.kind) {
        case HtmlBlock::Kind::kParagraph:
          html << "<p" << speed << ">" << escape_html(b.text) << "</p>\n";
          break;
        case HtmlBlock::Kind::kPreformatted:
          html << "<pre" << speed << ">" << escape_html(b.text) << "</pre>\n";
          break;
        case HtmlBlock::Kind::kTable:
          write_table(html, b.table, speed);
          break;
        case HtmlBlock::Kind::kFigure:
          html << "<figure" << speed << ">\n"
               << b.figure.svg << "<figcaption>" << escape_html(b.figure.caption);
          if (!b.figure.file.empty()) {
            html << " <a href=\"" << escape_html(b.figure.file) << "\">"
                 << escape_html(b.figure.file) << "</a>";
          }
          html << "</figcaption>\n</figure>\n";
          break;
      }
    }
    html << "</section>\n";
  }

  html << "<section class=\"page\" id=\"page-reproduce\" data-page=\"reproduce\">\n"
       << "<h2>How to reproduce</h2>\n"
       << "<p>Written by ambra " << escape_html(report.version) << " with</p>\n<pre>"
       << escape_html(report.reproduce_command) << "</pre>\n";
  if (!report.source.empty()) {
    html << "<p>from this input file:</p>\n<pre>" << escape_html(report.source) << "</pre>\n";
  }
  html << "</section>\n</main>\n<div id=\"readout\"></div>\n<script>" << kScript
       << "</script>\n</body>\n</html>\n";
  return html.str();
}

}  // namespace ambra::io
