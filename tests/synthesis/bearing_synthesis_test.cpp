#include "ambra/synthesis/bearing_synthesis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "ambra/io/enum_names.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "support/mbc500.hpp"

namespace ambra::synthesis {
namespace {

using Eigen::MatrixXd;
using io::configuration_name;
using io::target_name;

std::complex<double> response(const lti::StateSpace& g, double w) {
  return lti::frequency_response_dense(g, std::vector<double>{w}).values[0](0, 0);
}

double magnitude(const lti::StateSpace& g, double w) { return std::abs(response(g, w)); }

struct Table3Row {
  BearingConfiguration configuration;
  SynthesisTarget target;
  double paper_bound, paper_achieved;
};

// Paper 003, Table 3 (μ-synthesis there, H∞ mixed sensitivity here).
const Table3Row kTable3[] = {
    {BearingConfiguration::kSelfSensing, SynthesisTarget::kSensitivity, 11.538, 11.578},
    {BearingConfiguration::kSelfSensing, SynthesisTarget::kComplementary, 11.538, 11.564},
    {BearingConfiguration::kPositionSensed, SynthesisTarget::kSensitivity, 1.0, 1.0235},
    {BearingConfiguration::kPositionSensed, SynthesisTarget::kComplementary, 1.0, 1.0349},
};

// Every Table 3 entry: a stabilizing controller, never below its bound, and at least as close
// to it (relative gap) as the paper's μ-synthesis got to the paper's bound. ambra's B_CM is
// 11.536, not 11.538 (docs/limits.md: p0 and z0 from the model rather than rounded), so the CM
// gap is measured against ambra's own bound.
TEST(BearingSynthesis, Table3AtLeastAsCloseAsThePaper) {
  for (const Table3Row& row : kTable3) {
    BearingSynthesisOptions options;
    options.configuration = row.configuration;
    options.target = row.target;
    const BearingSynthesisResult r = synthesize_bearing_controller(testing::mbc500(), options);
    const std::string what =
        std::string(configuration_name(row.configuration)) + " " + target_name(row.target);
    ASSERT_EQ(r.hinf.status, HinfSynthesisResult::Status::kOk) << what;
    ASSERT_TRUE(r.loop.stable) << what;
    EXPECT_TRUE(r.bound_respected) << what;
    const double gap = (r.achieved - r.unconstrained_bound) / r.unconstrained_bound;
    const double paper_gap = (row.paper_achieved - row.paper_bound) / row.paper_bound;
    EXPECT_GE(gap, -1e-9) << what;
    EXPECT_LE(gap, paper_gap) << what << ": achieved " << r.achieved;
    // The minimized norm is the one reported, and γ bounds it.
    EXPECT_DOUBLE_EQ(r.achieved, row.target == SynthesisTarget::kSensitivity
                                     ? r.loop.sensitivity
                                     : r.loop.complementary);
    // 2e-6: admissibility allows ‖[·; εKS]‖∞ up to γ(1 + 1e-6) on the normalized plant, and the
    // physical loop's realization agrees with it to ~1e-9.
    EXPECT_LE(r.achieved, r.hinf.gamma * (1.0 + 2e-6)) << what;
    if (row.configuration == BearingConfiguration::kSelfSensing) {
      EXPECT_NEAR(r.unconstrained_bound, 11.536, 5e-4);
    } else {
      EXPECT_EQ(r.unconstrained_bound, 1.0);
    }
  }
}

// The measured Constraint 1 is real: k is the slope of |L| far above every pole and zero, and
// |T(jω)| ≤ ρ (ω_c/ω)^k holds on an independent grid (31 points per decade, offset from the
// measurement's 200) from ω_c up; the Theorem bound at it is below the achieved norm.
TEST(BearingSynthesis, MeasuredConstraintHoldsAndBoundsTheNorm) {
  for (const Table3Row& row : kTable3) {
    BearingSynthesisOptions options;
    options.configuration = row.configuration;
    options.target = row.target;
    options.control_weight = 1e-3;  // a moderate bandwidth, where Constraint 1 can bind
    const BearingSynthesisResult r = synthesize_bearing_controller(testing::mbc500(), options);
    const std::string what =
        std::string(configuration_name(row.configuration)) + " " + target_name(row.target);
    ASSERT_TRUE(r.measured.has_value()) << what;
    ASSERT_TRUE(r.constrained_bound.has_value()) << what;
    const analysis::HighFrequencyConstraint& c = r.measured->constraint;
    const lti::StateSpace plant = row.configuration == BearingConfiguration::kPositionSensed
                                      ? models::position_sensed_plant(testing::mbc500())
                                      : models::self_sensing_plant(testing::mbc500());
    // |L| = |P||C| factor by factor (a realization of L or T is rounding noise up there).
    double fastest = 0.0;
    for (const auto& p : lti::poles(r.controller)) fastest = std::max(fastest, std::abs(p));
    for (const auto& z : lti::transmission_zeros(r.controller))
      fastest = std::max(fastest, std::abs(z));
    const double w_far = 1e4 * fastest;
    const auto loop_gain = [&](double w) {
      return magnitude(plant, w) * magnitude(r.controller, w);
    };
    const double slope = std::log10(loop_gain(w_far) / loop_gain(10.0 * w_far));
    // 1e-3: at 10⁴ times every corner the next term of the expansion is ~1e-4 of the first.
    EXPECT_NEAR(slope, c.relative_degree, 1e-3) << what;
    EXPECT_GE(c.relative_degree,
              row.configuration == BearingConfiguration::kPositionSensed ? 3 : 1);
    for (double decade = 0.013; decade < 6.0; decade += 1.0 / 31.0) {
      const double w = c.bandwidth_rad_s * std::pow(10.0, decade);
      // T = L/(1 + L) from the factors' responses (lti::frequency_response, the dense path
      // of neither realization ambra measured with). 1e-6: ρ is a sampled supremum refined by
      // golden section, so between samples it may sit a hair below the true curve; a coarse
      // miss would show as far more.
      const std::complex<double> l = response(plant, w) * response(r.controller, w);
      const double envelope = c.level * std::pow(c.bandwidth_rad_s / w, c.relative_degree);
      EXPECT_LE(std::abs(l / (1.0 + l)), envelope * (1.0 + 1e-6)) << what << " at " << w;
    }
    EXPECT_GT(c.level, 0.0);
    EXPECT_LE(c.level, 1.0);
    EXPECT_GE(r.achieved, *r.constrained_bound * (1.0 - 1e-9)) << what;
    EXPECT_GE(*r.constrained_bound, r.unconstrained_bound) << what;
  }
}

// Closed form for the level: T = ω_n²/(s + ω_n)² (ζ = 1) has |T| (ω/ω_c)² = (ω_n/ω_c)² ω²/(ω² +
// ω_n²), increasing towards (ω_n/ω_c)²: ρ(ω_c) = (ω_n/ω_c)², approached at the grid's end
// (10⁶ ω_c, where the ratio is 1 - 1e-14).
TEST(BearingSynthesis, ConstraintLevelClosedForm) {
  const double wn = 50.0;
  MatrixXd a(2, 2), b(2, 1), c(1, 2);
  a << 0.0, 1.0, -wn * wn, -2.0 * wn;
  b << 0.0, 1.0;
  c << wn * wn, 0.0;
  const lti::StateSpace t(a, b, c, MatrixXd::Zero(1, 1));
  // L = ω_n²/(s (s + 2ω_n)) closes to that T with a unit controller.
  MatrixXd al(2, 2);
  al << 0.0, 1.0, 0.0, -2.0 * wn;
  const lti::StateSpace plant(al, b, c, MatrixXd::Zero(1, 1));
  const lti::StateSpace unit = lti::StateSpace::Gain(MatrixXd::Identity(1, 1));
  for (double wc : {100.0, 500.0, 5000.0}) {
    EXPECT_NEAR(constraint_level(plant, unit, wc, 2, 200), wn * wn / (wc * wc),
                1e-9 * wn * wn / (wc * wc));
  }
  EXPECT_EQ(relative_degree(t), 2);
  EXPECT_EQ(relative_degree(unit), 0);
}

// The law on random bearings (parameters within ±40 % of the MBC500): whatever the plant, the
// synthesized controller never beats the bound its own roll-off implies.
TEST(BearingSynthesis, AchievedNeverBelowBoundOnRandomBearings) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> factor(0.6, 1.4);
  for (int trial = 0; trial < 5; ++trial) {
    models::LevitationBearingParameters b = testing::mbc500();
    b.resistance_ohm *= factor(rng);
    b.bias_current_a *= factor(rng);
    b.nominal_gap_m *= factor(rng);
    b.mass_kg *= factor(rng);
    b.turns *= factor(rng);
    for (const Table3Row& row : kTable3) {
      BearingSynthesisOptions options;
      options.configuration = row.configuration;
      options.target = row.target;
      options.control_weight = 1e-3;
      const BearingSynthesisResult r = synthesize_bearing_controller(b, options);
      ASSERT_EQ(r.hinf.status, HinfSynthesisResult::Status::kOk) << trial;
      EXPECT_TRUE(r.bound_respected)
          << trial << " " << configuration_name(row.configuration) << " " << target_name(row.target)
          << " achieved " << r.achieved << " bound "
          << r.constrained_bound.value_or(r.unconstrained_bound);
    }
  }
}

TEST(BearingSynthesis, BadOptionsThrow) {
  BearingSynthesisOptions options;
  options.control_weight = 0.0;
  EXPECT_THROW(synthesize_bearing_controller(testing::mbc500(), options), std::invalid_argument);
  options.control_weight = 1e-3;
  options.points_per_decade = 2;
  EXPECT_THROW(synthesize_bearing_controller(testing::mbc500(), options), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::synthesis
