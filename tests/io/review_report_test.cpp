#include "ambra/io/review_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "ambra/analysis/sensitivity_bounds.hpp"
#include "ambra/io/levitation_bearing_file.hpp"
#include "support/lantto_compressor.hpp"
#include "support/svg_reading.hpp"

namespace ambra::io {
namespace {

using testing::svg_attribute;
using testing::svg_elements;
using testing::svg_number;
using testing::svg_path_points;
using testing::svg_series;

using testing::occurrences;

// The compressor at standstill, every analysis but the (slow) robustness comparison; computed
// once for the suite.
const MachineReviewInputs& compressor_inputs() {
  static const MachineReviewInputs inputs = [] {
    MachineReviewInputs in;
    in.machine = testing::lantto_compressor();
    in.speeds_rpm = {0.0};
    in.stability.push_back(analysis::analyze_machine_stability(in.machine, 0.0, {}));
    analysis::GeneralizedNyquistOptions nyquist;
    nyquist.structured = true;
    nyquist.region_frequencies_hz = analysis::figure4_frequencies_hz();
    in.nyquist.push_back(analysis::analyze_generalized_nyquist(in.machine, 0.0, nyquist));
    in.loci.push_back(analysis::analyze_machine_loci(in.machine, 0.0));
    in.sensitivity.push_back(analysis::analyze_machine_sensitivity(in.machine, 0.0));
    analysis::CampbellOptions campbell;
    campbell.speeds = 5;
    in.campbell = analysis::sweep_campbell(in.machine, campbell);
    return in;
  }();
  return inputs;
}

const std::map<std::string, std::string>& compressor_files() {
  static const std::map<std::string, std::string> files = [] {
    std::map<std::string, std::string> m;
    for (auto& f : render_machine_review(compressor_inputs(), {"ambra report x", "1.0", "src"})) {
      EXPECT_TRUE(m.emplace(f.name, f.content).second) << "file written twice: " << f.name;
    }
    return m;
  }();
  return files;
}

TEST(IoReviewReport, MachineVerdictAnswersFromTheResults) {
  const auto& in = compressor_inputs();
  const auto v = machine_verdict(in);
  // Nominal, Campbell, then gain, phase and performance circle per speed, then 4 axes.
  ASSERT_EQ(v.size(), 2u + 3u + 4u);
  EXPECT_EQ(v[0].level, VerdictItem::Level::kPass);  // the compressor is nominally stable
  EXPECT_EQ(v[1].level,
            in.campbell.stable_over_range ? VerdictItem::Level::kPass : VerdictItem::Level::kFail);
  const auto& n = in.nyquist[0];
  // The file's set (15 % coupling) is not covered at standstill: certified [0.588, 1.904]
  // against [0.5, 1.5] (docs/generalized-nyquist.md).
  EXPECT_FALSE(n.design_covered);
  EXPECT_EQ(v[2].level, VerdictItem::Level::kFail);
  EXPECT_NE(v[2].answer.find("0.58819"), std::string::npos) << v[2].answer;
  // The file requires no phase: the certified phase is information.
  EXPECT_EQ(v[3].level, VerdictItem::Level::kInformation);
  // Each axis' zone from the peak of its own |S_ii| curve, found here independently.
  const auto& s = in.sensitivity[0];
  for (std::size_t i = 0; i < s.input_channels.size(); ++i) {
    double peak = 0.0;
    for (const auto& p : s.input.points) {
      if (p.valid) {
        peak = std::max(
            peak, std::abs(p.sensitivities.channel_sensitivity(static_cast<Eigen::Index>(i))));
      }
    }
    const auto& item = v[5 + i];
    EXPECT_NE(item.question.find(s.input_channels[i].channel), std::string::npos);
    EXPECT_NE(item.answer.find(std::string("zone ") + analysis::iso14839_zone(peak)),
              std::string::npos)
        << item.answer << " peak " << peak;
  }
  MachineReviewInputs broken = in;
  broken.loci.clear();
  EXPECT_THROW(machine_verdict(broken), std::invalid_argument);
}

TEST(IoReviewReport, NyquistFigureHasTheRegionsAndThePerformanceCircle) {
  const auto& in = compressor_inputs();
  const std::string& svg = compressor_files().at("nyquist_0rpm.svg");
  const auto series = svg_elements(svg, "<g class=\"series\"", "</g>");
  const auto drawn = std::count_if(in.nyquist[0].regions.begin(), in.nyquist[0].regions.end(),
                                   [](const auto& r) { return r.frequency_hz <= 800.0; });
  // One polygon per region of Figure 4 up to 800 Hz, the circle and the critical point.
  EXPECT_EQ(static_cast<long>(series.size()), drawn + 2);
  EXPECT_GT(drawn, 20);
  // Axes show at least Figure 4's window, with equal aspect.
  EXPECT_LE(svg_number(svg, "data-x-min"), -3.0);
  EXPECT_GE(svg_number(svg, "data-x-max"), 1.0);
  EXPECT_LE(svg_number(svg, "data-y-min"), -2.5);
  EXPECT_GE(svg_number(svg, "data-y-max"), 1.0);
  // The performance circle is where it must be: radius r around −1 (to the SVG's 6 digits).
  const auto circle = svg_path_points(svg, svg_series(svg, "performance circle"));
  ASSERT_GT(circle.size(), 100u);
  for (const auto& z : circle) {
    EXPECT_NEAR(std::abs(z + 1.0), in.machine.uncertainty.performance_radius, 2e-4);
  }
  // Whole hundreds are filled, as in the paper.
  const auto hundreds =
      std::count_if(in.nyquist[0].regions.begin(), in.nyquist[0].regions.end(), [](const auto& r) {
        return r.frequency_hz <= 800.0 && std::fmod(r.frequency_hz, 100.0) == 0.0;
      });
  EXPECT_GE(hundreds, 4);
  EXPECT_EQ(occurrences(svg, "data-kind=\"fill\""), hundreds);
}

TEST(IoReviewReport, SensitivityPolesAndCampbellFiguresCarryTheirData) {
  const auto& in = compressor_inputs();
  const auto& files = compressor_files();
  const std::string& channels = files.at("0rpm_channel_sensitivity.svg");
  const auto bands = svg_elements(channels, "<g class=\"band\"", "</g>");
  ASSERT_EQ(bands.size(), 4u);  // ISO 14839-3 zones A, B, C, D
  EXPECT_EQ(svg_attribute(bands[1], "data-y-lo"), "3");
  EXPECT_EQ(svg_attribute(bands[3], "data-y-lo"), "5");
  EXPECT_EQ(svg_elements(channels, "<g class=\"series\"", "</g>").size(),
            in.sensitivity[0].input_channels.size());
  EXPECT_EQ(svg_attribute(channels, "data-x-log"), "1");
  // Every closed-loop pole is a marker with its hover text.
  const std::string& poles = files.at("0rpm_poles.svg");
  int markers = 0;  // inside the series (the legend has a dot per series too)
  for (const auto& g : svg_elements(poles, "<g class=\"series\"", "</g>")) {
    markers += occurrences(g, "<circle ");
  }
  EXPECT_EQ(markers, static_cast<int>(in.stability[0].closed_loop_poles.size()));
  EXPECT_EQ(occurrences(poles, "<title>"),
            static_cast<int>(in.stability[0].closed_loop_poles.size() +
                             svg_elements(poles, "<g class=\"series\"", "</g>").size()));
  std::size_t campbell_poles = 0;
  for (const auto& p : in.campbell.points) campbell_poles += p.poles.size();
  EXPECT_EQ(occurrences(files.at("campbell.svg"), "<circle "), static_cast<int>(campbell_poles));
  // The loci's unit circle has radius 1 about the origin.
  const std::string& loci = files.at("0rpm_loci.svg");
  for (const auto& z : svg_path_points(loci, svg_series(loci, "unit circle"))) {
    EXPECT_NEAR(std::abs(z), 1.0, 2e-4);
  }
}

TEST(IoReviewReport, MachineReportHasEveryPageTableAndJson) {
  const auto& files = compressor_files();
  const std::string& html = files.at("report.html");
  for (const char* page :
       {"verdict", "stability", "campbell", "nyquist", "loci", "sensitivity", "reproduce"}) {
    EXPECT_NE(html.find(std::string("<section class=\"page\" id=\"page-") + page + "\""),
              std::string::npos)
        << page;
  }
  EXPECT_EQ(html.find("id=\"page-robustness\""), std::string::npos);  // not run here
  // Every figure file is inline in the page and every table has its CSV.
  for (const auto& [name, content] : files) {
    if (name.ends_with(".svg")) {
      EXPECT_NE(html.find("<a href=\"" + name + "\">"), std::string::npos) << name;
    }
  }
  for (const char* csv : {"nyquist_margins.csv", "sensitivity_zones.csv", "0rpm_poles_table.csv",
                          "nyquist_regions.csv", "campbell.csv", "0rpm_loci.csv"}) {
    EXPECT_EQ(files.count(csv), 1u) << csv;
  }
  EXPECT_EQ(std::count(files.at("nyquist_margins.csv").begin(),
                       files.at("nyquist_margins.csv").end(), '\n'),
            2);  // header and one speed
  const auto json = nlohmann::json::parse(files.at("report.json"));
  EXPECT_EQ(json.at("verdict").size(), machine_verdict(compressor_inputs()).size());
  EXPECT_EQ(json.at("nyquist").size(), 1u);
  EXPECT_EQ(json.at("command"), "ambra report x");
}

// With an unstable nominal loop the diagram's margins and the sensitivities mean nothing: the
// verdict fails them instead of passing numbers computed for a loop that does not hold.
TEST(IoReviewReport, UnstableNominalLoopFailsTheMarginsAndZones) {
  MachineReviewInputs in = compressor_inputs();
  in.stability[0].closed_loop_stable = false;
  const auto v = machine_verdict(in);
  EXPECT_EQ(v[0].level, VerdictItem::Level::kFail);
  ASSERT_EQ(v.size(), 2u + 1u + 4u);  // one "none" item for the speed instead of three
  EXPECT_EQ(v[2].level, VerdictItem::Level::kFail);
  EXPECT_NE(v[2].answer.find("unstable"), std::string::npos) << v[2].answer;
  for (std::size_t i = 3; i < v.size(); ++i) {
    EXPECT_EQ(v[i].level, VerdictItem::Level::kFail) << v[i].question;
  }
}

// The robustness page from a comparison made up for the test (the real one takes half a
// minute; tests/analysis/robustness_test.cpp checks its numbers).
TEST(IoReviewReport, RobustnessPageShowsTheMethodsAndTheMuSweep) {
  MachineReviewInputs in = compressor_inputs();
  analysis::RobustnessComparison c;
  c.machine = in.machine.name;
  c.speed_rpm = 0.0;
  c.full_set = {0.5, 1.5, 0.9, 1.1};
  c.methods = {{"gershgorin", "bands", 1.0, 1.0, 0.0, 0.01, true},
               {"regions", "regions", 0.45, 2.55, 1.0, 0.1, true},
               {"worst_case_search", "search", 0.45, 2.56, 1.0001, 2.0, false}};
  c.mu_mixed_full.points = {{1.0, 0.1, 0.6}, {10.0, 0.2, 0.9}, {100.0, 0.1, 0.3}};
  c.mu_mixed_full.peak_upper = 0.99;
  c.mu_mixed_full.peak_lower = 0.98;
  c.mu_mixed_full.peak_lower_frequency_hz = 10.5;
  in.robustness = {c};
  const auto v = machine_verdict(in);
  EXPECT_EQ(v.back().level, VerdictItem::Level::kPass);  // exact margin 1.0001 ≥ 1
  std::map<std::string, std::string> files;
  for (auto& f : render_machine_review(in, {"ambra report x", "1.0", "src"})) {
    files.emplace(f.name, f.content);
  }
  EXPECT_NE(files.at("report.html").find("id=\"page-robustness\""), std::string::npos);
  const std::string& csv = files.at("robustness_methods.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);  // header and three methods
  EXPECT_NE(csv.find("0,gershgorin,none,none,0,"), std::string::npos) << csv;
  const std::string& mu = files.at("0rpm_mu.svg");
  // The crossing's lower bound is one marker at (10.5 Hz, 0.98); the axis shows μ = 1.
  const std::string crossing = svg_series(mu, "lower bound at the real crossing");
  EXPECT_EQ(svg_attribute(crossing, "data-points"), "1");
  EXPECT_GE(svg_number(mu, "data-y-max"), 1.0);
  EXPECT_EQ(svg_attribute(svg_series(mu, "mixed mu, upper bound"), "data-points"), "3");
}

// The hammer test's page and verdict: a failing run inside the file's [0.5, 1.5] fails the item,
// one outside it does not (the runs are made up; the simulation is tested on its own).
TEST(IoReviewReport, HammerPageAndVerdictJudgeTheFilesGainRange) {
  MachineReviewInputs in = compressor_inputs();
  simulation::GainStudy h = simulation::run_gain_study(
      in.machine, "hammer", simulation::hammer_test_options(0.0, 1.0, 5e-4, 0, 0, 0.02), {1.0, 2.0});
  h.runs[1].verdict = simulation::Verdict::kLimitCycle;
  h.large_signal_limit = 1.0;
  in.hammer = h;
  EXPECT_EQ(machine_verdict(in).back().level, VerdictItem::Level::kPass);
  in.hammer->runs[0].verdict = simulation::Verdict::kContact;
  const auto failing = machine_verdict(in);
  EXPECT_EQ(failing.back().level, VerdictItem::Level::kFail);
  EXPECT_NE(failing.back().answer.find("NO (1 contact)"), std::string::npos)
      << failing.back().answer;
  std::map<std::string, std::string> files;
  for (auto& f : render_machine_review(in, {"ambra report x", "1.0", "src"})) {
    files.emplace(f.name, f.content);
  }
  EXPECT_NE(files.at("report.html").find("id=\"page-large-signal\""), std::string::npos);
  EXPECT_TRUE(files.contains("hammer_simulate-displacement.svg"));
  const std::string& csv = files.at("hammer_runs.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header and two runs
  const nlohmann::json json = nlohmann::json::parse(files.at("report.json"));
  EXPECT_EQ(json.at("hammer").at("runs").size(), 2u);
}

TEST(IoReviewReport, LimitsReportOfTheMbc500) {
  const auto file =
      read_levitation_bearing_file(std::string(AMBRA_SOURCE_DIR) + "/examples/mbc500.toml");
  const auto r = analysis::analyze_limits(file.name, file.bearing, file.limits);
  const auto v = limits_verdict(r);
  ASSERT_GE(v.size(), 4u);
  // B_CM = 11.54 forces zone D: self-sensing fails the review (paper 003, Table 3).
  EXPECT_EQ(analysis::iso14839_zone(r.unconstrained.b_cm), 'D');
  EXPECT_EQ(v[0].level, VerdictItem::Level::kFail);
  EXPECT_NE(v[1].answer.find("11.536"), std::string::npos) << v[1].answer;
  std::map<std::string, std::string> files;
  for (auto& f : render_limits_review(r, {"ambra report mbc500.toml", "1.0", file.source})) {
    files.emplace(f.name, f.content);
  }
  const std::string& html = files.at("report.html");
  for (const char* figure : {"figure3_S_PM.svg", "figure4_T_PM.svg", "figure5_S_CM.svg",
                             "figure6_T_CM.svg", "figure7_parameters.svg", "figure8_gamma.svg"}) {
    ASSERT_EQ(files.count(figure), 1u) << figure;
    EXPECT_NE(html.find(std::string("<a href=\"") + figure + "\">"), std::string::npos);
  }
  EXPECT_EQ(occurrences(html, "<svg xmlns="), 6);
  EXPECT_EQ(files.count("limits_table3.csv"), 1u);
  EXPECT_EQ(nlohmann::json::parse(files.at("report.json")).at("limits").at("B_CM"),
            r.unconstrained.b_cm);
}

}  // namespace
}  // namespace ambra::io
