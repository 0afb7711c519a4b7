#include "ambra/io/synthesis_report.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/polynomial.hpp"
#include "ambra/models/amb_loop.hpp"
#include "ambra/numerics/constants.hpp"

namespace ambra::io {
namespace {

using numerics::kPi;
const std::filesystem::path kCompressor =
    std::filesystem::path(AMBRA_SOURCE_DIR) / "examples" / "lantto-compressor.toml";

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A result made by hand, so that every field the document must carry has a known value: the
// three outcomes of a γ trial (admissible; infeasible by SB10FD's existence conditions; a
// controller ambra's checks rejected, "not reached") each keep their flags.
TEST(SynthesisReport, JsonCarriesEveryTrialWithItsOutcome) {
  synthesis::HinfSynthesisResult r;
  r.status = synthesis::HinfSynthesisResult::Status::kOk;
  r.gamma = 2.5;
  r.gamma_infeasible = 1.5;
  r.gamma_not_reached = 2.0;
  r.closed_loop_norm = 2.4;
  r.closed_loop_spectral_abscissa = -3.0;
  r.trials = {{1.5, false, true, "X Riccati equation has no stabilizing solution"},
              {2.0, false, false, "closed loop unstable"},
              {2.5, true, false, "admissible"}};
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["gamma"].get<double>(), 2.5);
  EXPECT_EQ(j["gamma_infeasible"].get<double>(), 1.5);
  EXPECT_EQ(j["gamma_not_reached"].get<double>(), 2.0);
  EXPECT_EQ(j["closed_loop_spectral_abscissa_1_s"].get<double>(), -3.0);
  ASSERT_EQ(j["trials"].size(), 3u);
  for (std::size_t i = 0; i < r.trials.size(); ++i) {
    EXPECT_EQ(j["trials"][i]["gamma"].get<double>(), r.trials[i].gamma) << i;
    EXPECT_EQ(j["trials"][i]["admissible"].get<bool>(), r.trials[i].admissible) << i;
    EXPECT_EQ(j["trials"][i]["infeasible"].get<bool>(), r.trials[i].infeasible) << i;
    EXPECT_EQ(j["trials"][i]["outcome"], r.trials[i].outcome) << i;
  }
}

// Without an admissible γ there is no controller, and the document says so by its status alone:
// no γ, norm or controller that would mean nothing.
TEST(SynthesisReport, JsonWithoutAnAdmissibleGammaHasNoController) {
  synthesis::HinfSynthesisResult r;
  r.status = synthesis::HinfSynthesisResult::Status::kNoAdmissibleGamma;
  r.trials = {{4.0, false, true, "Y Riccati equation has no stabilizing solution"}};
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["status"], "no_admissible_gamma");
  for (const char* key : {"gamma", "gamma_not_reached", "closed_loop_norm", "controller"}) {
    EXPECT_FALSE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["trials"][0]["infeasible"].get<bool>());
}

// A damped oscillator ẍ + 0.4 ẋ + 4 x = u: poles −0.2 ± j·√3.96 (the roots of s² + 0.4 s + 4).
TEST(SynthesisReport, StateSpaceJsonCarriesTheMatricesAndThePoles) {
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2), d(1, 1);
  a << 0.0, 1.0, -4.0, -0.4;
  b << 0.0, 1.0;
  c << 1.0, 0.0;
  d << 0.0;
  const nlohmann::json j = state_space_json(lti::StateSpace(a, b, c, d));
  EXPECT_EQ(j["order"].get<int>(), 2);
  EXPECT_EQ(j["a"][1][0].get<double>(), -4.0);
  ASSERT_EQ(j["poles_rad_s"].size(), 2u);
  // The eigenvalues of a 2×2 real matrix to a few ulps of their size 2.
  const double tol = 1e-14;
  for (const auto& p : j["poles_rad_s"]) {
    EXPECT_NEAR(p[0].get<double>(), -0.2, tol);
    EXPECT_NEAR(std::abs(p[1].get<double>()), std::sqrt(3.96), tol);
  }
}

// Two routes to the same controller must agree: the bundled compressor's controller written as
// a [controller] section, put back into the file and read again, has the same transfer matrix as
// the original at every frequency. Tolerance: the section writes shortest round-trip decimals, so
// the parameters are the same doubles and only the evaluation order may differ (1e-12 relative).
TEST(SynthesisReport, ControllerSectionReadsBackAsTheSameController) {
  const std::string text = read_text(kCompressor);
  const models::AmbMachine original = parse_amb_machine_text(text, "original").machine;
  const std::string section = format_controller_section(original.controller, false);
  const std::string rewritten = replace_controller_section(text, section);
  const models::AmbMachine reread = parse_amb_machine_text(rewritten, "rewritten").machine;
  const lti::StateSpace k0 = models::controller_state_space(original);
  const lti::StateSpace k1 = models::controller_state_space(reread);
  ASSERT_EQ(k0.num_inputs(), k1.num_inputs());
  ASSERT_EQ(k0.num_outputs(), k1.num_outputs());
  std::vector<double> omega;
  for (double hz : {0.1, 10.0, 150.0, 557.0, 1000.0, 5000.0}) omega.push_back(2.0 * kPi * hz);
  const lti::FrequencyResponse g0 = lti::frequency_response(k0, omega);
  const lti::FrequencyResponse g1 = lti::frequency_response(k1, omega);
  ASSERT_TRUE(g0.all_ok());
  ASSERT_TRUE(g1.all_ok());
  for (std::size_t k = 0; k < omega.size(); ++k) {
    EXPECT_LE((g0.values[k] - g1.values[k]).norm(), 1e-12 * g0.values[k].norm()) << omega[k];
  }
}

// The section writer refuses what a machine file's controller blocks cannot say.
TEST(SynthesisReport, ControllerSectionRefusesATransferFunctionBlock) {
  models::AmbMachine m = parse_amb_machine_text(read_text(kCompressor), "compressor").machine;
  models::TransferFunctionBlock tf;
  tf.function = {lti::Polynomial({1.0}), lti::Polynomial({1.0, 1.0})};
  m.controller.blocks.push_back({models::ControllerBlockKind{tf}, {}});
  EXPECT_THROW(format_controller_section(m.controller, false), std::invalid_argument);
}

// Paper 003's Table 3 as published (its lower bounds and μ-synthesis results).
TEST(SynthesisReport, PaperTable3IsThePublishedTable) {
  using synthesis::BearingConfiguration;
  using synthesis::SynthesisTarget;
  EXPECT_EQ(paper_table3(BearingConfiguration::kSelfSensing, SynthesisTarget::kSensitivity).bound,
            11.538);
  EXPECT_EQ(
      paper_table3(BearingConfiguration::kSelfSensing, SynthesisTarget::kComplementary).achieved,
      11.564);
  EXPECT_EQ(
      paper_table3(BearingConfiguration::kPositionSensed, SynthesisTarget::kSensitivity).achieved,
      1.0235);
}

}  // namespace
}  // namespace ambra::io
