#include "ambra/io/lti_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "support/lti_models.hpp"
#include "support/svg_reading.hpp"

namespace ambra::io {
namespace {

using testing::svg_attribute;
using testing::svg_elements;
using testing::svg_path_points;
using testing::svg_series;

std::map<std::string, std::string> figures(const std::string& data_file) {
  const models::LtiModel model =
      read_lti_file(std::string(AMBRA_SOURCE_DIR) + "/tests/data/" + data_file);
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
  const models::LtiModel model = parse_lti_text(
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

// ---- JSON and summary (moved from tests/analysis/lti_analysis_test.cpp) ------------------------

using testing::model_of;
using testing::oscillator;

/// Every number in the document is finite: NaN and ±∞ must have become null or strings.
void expect_all_numbers_finite(const nlohmann::json& j, const std::string& where = "") {
  if (j.is_number()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << where;
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) expect_all_numbers_finite(value, where + "." + key);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      expect_all_numbers_finite(j[i], where + "[" + std::to_string(i) + "]");
    }
  }
}

TEST(IoLtiReport, JsonOfAMultivariableSystemHasNoLoop) {
  using lti::Polynomial;
  using lti::RationalFunction;
  const RationalFunction one_over_s1{Polynomial({1.0}), Polynomial({1.0, 1.0})};
  const RationalFunction two_over_s3{Polynomial({2.0}), Polynomial({1.0, 3.0})};
  const lti::TransferFunction g({{one_over_s1, two_over_s3}, {one_over_s1, one_over_s1}});
  const analysis::LtiAnalysis a = analysis::analyze_lti(model_of(g));
  EXPECT_EQ(to_json(a)["loop"], nlohmann::json({{"status", "not_siso"}}));
}

TEST(IoLtiReport, JsonOfAnUnstableSystemHasNoHinfNorm) {
  // G(s) = 1/(s² - 1): poles ±1.
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2), d = Eigen::MatrixXd::Zero(1, 1);
  a << 0.0, 1.0, 1.0, 0.0;
  b << 0.0, 1.0;
  c << 1.0, 0.0;
  const analysis::LtiAnalysis result = analysis::analyze_lti(model_of(lti::StateSpace(a, b, c, d)));
  const nlohmann::json j = to_json(result);
  EXPECT_EQ(j["hinf_norm"]["status"], "unstable");
  EXPECT_EQ(j["hinf_norm"]["value"], "inf");
  EXPECT_TRUE(j["hinf_norm"]["peak_frequency_rad_s"].is_null());
  // G(0) = -1 is still defined.
  EXPECT_NEAR(j["dc_gain"]["value"][0][0].get<double>(), -1.0, 1e-12);
  expect_all_numbers_finite(j);
}

TEST(IoLtiReport, JsonOfAnIntegratorHasUndefinedDcGainAndDamping) {
  const auto one = Eigen::MatrixXd::Identity(1, 1);
  const analysis::LtiAnalysis a = analysis::analyze_lti(model_of(
      lti::StateSpace(Eigen::MatrixXd::Zero(1, 1), one, one, Eigen::MatrixXd::Zero(1, 1))));
  const nlohmann::json j = to_json(a);
  EXPECT_EQ(j["dc_gain"]["status"], "pole_at_origin");
  EXPECT_TRUE(j["dc_gain"]["value"].is_null());
  EXPECT_TRUE(j["poles"][0]["damping"].is_null());
  expect_all_numbers_finite(j);
}

TEST(IoLtiReport, NoGainCrossoverGivesInfiniteDelayMarginAsString) {
  // |L(jω)| = 0.5/|jω + 1| < 1 everywhere: no gain crossover, delay margin +∞.
  const lti::TransferFunction loop(lti::Polynomial({0.5}), lti::Polynomial({1.0, 1.0}));
  const nlohmann::json j = to_json(analysis::analyze_lti(model_of(loop)));
  EXPECT_EQ(j["loop"]["delay_margin_s"], "inf");
  EXPECT_TRUE(j["loop"]["phase_margins"].empty());
  expect_all_numbers_finite(j);
}

TEST(IoLtiReport, JsonCarriesEveryNumber) {
  const analysis::LtiAnalysis a = analysis::analyze_lti(model_of(oscillator()));
  const nlohmann::json j = to_json(a);
  EXPECT_EQ(j["analysis"], "lti");
  EXPECT_EQ(j["order"], 2);
  EXPECT_EQ(j["inputs"], nlohmann::json::array({"u1"}));
  EXPECT_EQ(j["stable"], true);
  EXPECT_EQ(j["poles"][1]["imag_rad_s"].get<double>(), a.poles[1].value_rad_s.imag());
  EXPECT_EQ(j["poles"][1]["natural_frequency_hz"].get<double>(), a.poles[1].natural_frequency_hz);
  EXPECT_EQ(j["poles"][1]["damping"].get<double>(), *a.poles[1].damping);
  EXPECT_EQ(j["hinf_norm"]["value"].get<double>(), a.hinf_norm);
  EXPECT_EQ(j["hinf_norm"]["peak_frequency_hz"].get<double>(), a.hinf_peak.hz);
  const auto& pm = j["loop"]["phase_margins"][0];
  EXPECT_EQ(pm["phase_deg"].get<double>(), a.loop->margins.phase_margins[0].phase_deg);
  EXPECT_NEAR(pm["frequency_hz"].get<double>(), 2.8 / (2 * std::numbers::pi), 1e-9);
  for (const char* key :
       {"closed_loop_stable", "closed_loop_poles", "gain_margins", "delay_margin_s",
        "modulus_margin", "sensitivity_peak", "sensitivity_peak_frequency_rad_s",
        "sensitivity_peak_frequency_hz", "disk_margin"}) {
    EXPECT_TRUE(j["loop"].contains(key)) << key;
  }
  for (const char* key : {"alpha", "gain_lower", "gain_upper", "phase_deg"}) {
    EXPECT_TRUE(j["loop"]["disk_margin"].contains(key)) << key;
  }
  expect_all_numbers_finite(j);
}

TEST(IoLtiReport, SummaryShowsUnitsAndTheJsonNumbers) {
  const analysis::LtiAnalysis a = analysis::analyze_lti(model_of(oscillator()));
  const std::string text = format_lti_summary(a);
  for (const char* part : {"real [rad/s]", "fn [Hz]", "damping [-]", "phase [deg]",
                           "delay margin [s]", "5.02519", "0.1", "2.8", "-0.2"}) {
    EXPECT_NE(text.find(part), std::string::npos) << part << "\n" << text;
  }
}

TEST(IoLtiReport, JsonFlagsAnIllPosedLoop) {
  const auto one = Eigen::MatrixXd::Identity(1, 1);
  const lti::StateSpace minus_one(-one, one, one, -one);
  EXPECT_EQ(to_json(analysis::analyze_lti(model_of(minus_one)))["loop"]["status"],
            "not_well_posed");
}

}  // namespace
}  // namespace ambra::io
