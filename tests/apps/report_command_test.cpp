// `ambra report`: the files it writes, its errors, PNG export, and the HTML report in a real
// headless Chromium (Debian's chromium, installed by scripts/setup.sh).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/example_files.hpp"
#include "support/run_cli.hpp"

namespace ambra::testing {
namespace {

using ambra::testing::kCompressorFile;
using ambra::testing::kMbc500File;

// The compressor's report without the robustness comparison (minutes under the sanitizers;
// its page is tested in tests/io/review_report_test.cpp and by `ambra robustness`).
fs::path compressor_report() {
  static const fs::path dir = [] {
    const fs::path d = scratch_dir() / "compressor-report";
    const CliRun run = run_cli({"report", kCompressorFile, "--no-robustness", "--campbell-speeds",
                                "6", "--out", d.string()});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return d;
  }();
  return dir;
}

fs::path mbc500_report() {
  static const fs::path dir = [] {
    const fs::path d = scratch_dir() / "mbc500-report";
    const CliRun run = run_cli({"report", kMbc500File, "--format", "both", "--out", d.string()});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return d;
  }();
  return dir;
}

TEST(CliReport, MachineReportWritesPageFiguresDataAndVerdict) {
  const fs::path d = scratch_dir() / "compressor-report-stdout";
  const CliRun run = run_cli({"report", kCompressorFile, "--no-robustness", "--speed", "0",
                              "--campbell-speeds", "3", "--out", d.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("[pass]    Nominally stable at the analysed speeds?"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("Report: " + (d / "report.html").string()), std::string::npos);
  EXPECT_NE(run.err.find("ambra report: generalized Nyquist diagram at 0 1/min"),
            std::string::npos);  // progress on stderr
  for (const char* f : {"report.html", "report.json", "summary.txt", "nyquist_0rpm.svg",
                        "0rpm_channel_sensitivity.svg", "campbell.svg", "nyquist_margins.csv"}) {
    EXPECT_TRUE(fs::exists(d / f)) << f;
  }
  EXPECT_FALSE(fs::exists(d / "nyquist_0rpm.png"));  // svg unless asked
  const auto json = nlohmann::json::parse(read_text(d / "report.json"));
  EXPECT_EQ(json.at("command"), "ambra report " + kCompressorFile +
                                    " --speed 0 --campbell-speeds 3 --no-robustness --out " +
                                    d.string());
  EXPECT_EQ(json.at("stability").size(), 1u);
}

// A rotor by geometry gets the rotor page: mode shapes with the planes, the Campbell diagram on
// its passive supports, the rotor's JSON, and two verdict lines (the truncation error, the
// non-collocated mode the beam compressor has by design: bending 1 between sensor 2 and
// bearing 2).
fs::path beam_report() {
  static const fs::path dir = [] {
    const fs::path d = scratch_dir() / "beam-report";
    const CliRun run =
        run_cli({"report", ambra::testing::kExamplesDir + "beam-compressor.toml", "--no-robustness",
                 "--speed", "0", "--campbell-speeds", "3", "--out", d.string()});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("[WARNING] Does a kept mode have a node between a sensor and its "
                           "bearing?"),
              std::string::npos)
        << run.out;
    EXPECT_NE(run.out.find("Does the reduced rotor (4 of 74 modes) represent"), std::string::npos)
        << run.out;
    return d;
  }();
  return dir;
}

TEST(CliReport, RotorByGeometryGetsTheRotorPage) {
  const fs::path d = beam_report();
  for (const char* f : {"rotor_modes.svg", "rotor_modes.csv", "rotor_campbell.svg",
                        "rotor_campbell_damping.svg", "rotor_campbell.csv"}) {
    EXPECT_TRUE(fs::exists(d / f)) << f;
  }
  const auto json = nlohmann::json::parse(read_text(d / "report.json"));
  EXPECT_EQ(json.at("rotor").at("mode_shapes").size(), 5u);
  EXPECT_EQ(json.at("rotor").at("supported_campbell").at("points").size(), 3u);
  EXPECT_NE(read_text(d / "report.html").find("id=\"page-rotor\""), std::string::npos);
}

TEST(CliReport, BearingReportWithPngFigures) {
  const fs::path d = mbc500_report();
  for (const char* f : {"figure5_S_CM.svg", "figure5_S_CM.png", "figure7_parameters.png"}) {
    ASSERT_TRUE(fs::exists(d / f)) << f;
  }
  // A real PNG (signature and IHDR) at twice the SVG's 760 × 480 pixels.
  const std::string png = read_text(d / "figure5_S_CM.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) |
           (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 1520u);
  EXPECT_EQ(be32(20), 960u);
  EXPECT_GT(png.size(), 20000u);  // drawn, not blank (a blank 1520 × 960 PNG is ~6 kB)
}

TEST(CliReport, PngFormatForAnalysisCommands) {
  const fs::path d = scratch_dir() / "poles-png";
  const CliRun run = run_cli({"poles", kCompressorFile, "--format", "png", "--out", d.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(fs::exists(d / "poles.png"));
  EXPECT_FALSE(fs::exists(d / "poles.svg"));  // png instead of svg
  EXPECT_TRUE(fs::exists(d / "poles.csv"));
}

TEST(CliReport, WrongOptionsForTheFileKindAreUsageErrors) {
  const fs::path d = scratch_dir() / "never";
  CliRun run = run_cli({"report", kMbc500File, "--speed", "100", "--out", d.string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("ambra: error: --speed: "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("bearing file"), std::string::npos);
  run = run_cli({"report", kCompressorFile, "--wc", "1000", "--out", d.string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("rotor machine file"), std::string::npos) << run.err;
  run = run_cli({"report", kCompressorFile, "--format", "gif", "--out", d.string()});
  EXPECT_EQ(run.exit_code, 2);
  run = run_cli({"report", "/nonexistent/m.toml", "--out", d.string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("/nonexistent/m.toml"), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(d));  // nothing half-written
}

// ---- The report in a real browser ----------------------------------------------------------

std::string chromium() {
  for (const char* candidate : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (fs::exists(candidate)) return candidate;
  }
  return {};
}

struct BrowserRun {
  int exit_code = -1;
  std::string dom;
  std::string log;
};

// Headless Chromium on file://page#fragment: the DOM after the scripts ran (or a screenshot).
BrowserRun run_chromium(const fs::path& page, const std::string& fragment,
                        const std::string& screenshot = {}) {
  static int counter = 0;
  const fs::path dir = scratch_dir() / ("chromium" + std::to_string(counter++));
  fs::create_directories(dir);
  // Built by appending only: `" " + std::string` trips GCC 12's false -Wrestrict at -O3.
  std::string command = shell_quote(chromium());
  command += " --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run";
  command += " --enable-logging=stderr --v=0 --virtual-time-budget=10000";
  command += " --window-size=1280,1500 --user-data-dir=";
  command += shell_quote((dir / "profile").string());
  if (screenshot.empty()) {
    command += " --dump-dom";
  } else {
    command += " --screenshot=";
    command += shell_quote(screenshot);
  }
  command += ' ';
  command += shell_quote("file://" + fs::absolute(page).string() + "#" + fragment);
  command += " > ";
  command += shell_quote((dir / "dom.html").string());
  command += " 2> ";
  command += shell_quote((dir / "log.txt").string());
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(dir / "dom.html"),
          read_text(dir / "log.txt")};
}

// An attribute of the <html> element of a dumped DOM (no std::regex: see svg_reading.hpp).
std::string root_attribute(const std::string& dom, const std::string& name) {
  const auto open = dom.find("<html");
  if (open == std::string::npos) return {};
  const std::string tag = dom.substr(open, dom.find('>', open) - open);
  std::string key = " ";
  key += name;
  key += "=\"";
  const auto at = tag.find(key);
  if (at == std::string::npos) return {};
  const auto begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

void expect_page_clean(const fs::path& report, const std::string& what) {
  ASSERT_FALSE(chromium().empty()) << "Debian's chromium is needed for the browser test: run "
                                      "scripts/setup.sh (it installs the package)";
  const BrowserRun run = run_chromium(report, "all");
  ASSERT_EQ(run.exit_code, 0) << run.log;
  EXPECT_EQ(root_attribute(run.dom, "data-ambra-ready"), "1") << what << ": script did not run";
  EXPECT_EQ(root_attribute(run.dom, "data-ambra-errors"), "0") << what;
  const std::string plots = root_attribute(run.dom, "data-ambra-plots");
  ASSERT_FALSE(plots.empty());
  EXPECT_GT(std::stoi(plots), 5) << what;
  EXPECT_EQ(root_attribute(run.dom, "data-ambra-drawn"), plots) << what << ": a plot is empty";
  // Our page logs nothing: any console message (an error, a failed resource) is a defect.
  EXPECT_EQ(run.log.find(":CONSOLE("), std::string::npos) << what << "\n" << run.log;
}

fs::path test_output() {
  const fs::path dir = fs::path(AMBRA_TEST_OUTPUT_DIR) / "report";
  fs::create_directories(dir);
  return dir;
}

TEST(CliReportBrowser, CompressorReportLoadsWithEveryPlotDrawn) {
  expect_page_clean(compressor_report() / "report.html", "compressor report");
  // The tab the hash names is the one shown.
  const BrowserRun run = run_chromium(compressor_report() / "report.html", "nyquist");
  EXPECT_EQ(root_attribute(run.dom, "data-ambra-page"), "nyquist");
  const fs::path shot = test_output() / "compressor-nyquist.png";
  fs::remove(shot);
  ASSERT_EQ(run_chromium(compressor_report() / "report.html", "nyquist", shot.string()).exit_code,
            0);
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::file_size(shot), 50000u);  // a page with plots, not a blank window
}

TEST(CliReportBrowser, BeamCompressorReportLoadsWithEveryPlotDrawn) {
  expect_page_clean(beam_report() / "report.html", "beam compressor report");
}

TEST(CliReportBrowser, Mbc500LimitsReportLoadsWithEveryPlotDrawn) {
  expect_page_clean(mbc500_report() / "report.html", "MBC500 report");
  const fs::path shot = test_output() / "mbc500-limits.png";
  fs::remove(shot);
  ASSERT_EQ(run_chromium(mbc500_report() / "report.html", "verdict", shot.string()).exit_code, 0);
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::file_size(shot), 30000u);
}

}  // namespace
}  // namespace ambra::testing
