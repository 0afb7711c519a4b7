#include "ambra/synthesis/hinf_synthesis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/synthesis/mixed_sensitivity.hpp"

namespace ambra::synthesis {
namespace {

using Eigen::MatrixXd;

MatrixXd scalar(double v) { return MatrixXd::Constant(1, 1, v); }

// G(s) = (s - z)/((s - p)(s + a)) in controllable companion form: one RHP pole p, one zero z
// (RHP when z > 0), relative degree 1.
lti::StateSpace pole_zero_plant(double p, double z, double a) {
  // den = s² + (a - p) s - a p
  MatrixXd am(2, 2), bm(2, 1), cm(1, 2);
  am << 0.0, 1.0, a * p, p - a;
  bm << 0.0, 1.0;
  cm << -z, 1.0;
  return lti::StateSpace(am, bm, cm, scalar(0.0));
}

// 1/((s - p)(s + a)): one RHP pole, no finite zero (the position-sensed bearing's shape).
lti::StateSpace pole_plant(double p, double a) {
  MatrixXd am(2, 2), bm(2, 1), cm(1, 2);
  am << 0.0, 1.0, a * p, p - a;
  bm << 0.0, 1.0;
  cm << 1.0, 0.0;
  return lti::StateSpace(am, bm, cm, scalar(0.0));
}

MixedSensitivityWeights s_problem(double epsilon) {
  return {lti::StateSpace::Gain(scalar(1.0)), lti::StateSpace::Gain(scalar(epsilon)), std::nullopt};
}

MixedSensitivityWeights t_problem(double epsilon) {
  return {std::nullopt, lti::StateSpace::Gain(scalar(epsilon)), lti::StateSpace::Gain(scalar(1.0))};
}

// Freudenberg–Looze / Zames–Francis: with one RHP pole p and one RHP zero z every stabilizing
// controller has ‖S‖∞ ≥ |(p + z)/(p - z)| and ‖T‖∞ ≥ the same, and the infimum is approached as
// the control weight ε → 0. The H∞ γ bounds ‖[S; εKS]‖∞ ≥ ‖S‖∞ from above.
TEST(HinfSynthesis, SensitivityApproachesPoleZeroBound) {
  const double p = 1.0, z = 3.0, bound = std::abs((p + z) / (p - z));  // = 2
  const lti::StateSpace g = pole_zero_plant(p, z, 2.0);
  double previous = INFINITY;
  for (double eps : {1e-1, 1e-2, 1e-3}) {
    const HinfSynthesisResult r = synthesize_hinf(mixed_sensitivity_plant(g, s_problem(eps)));
    ASSERT_EQ(r.status, HinfSynthesisResult::Status::kOk) << eps;
    const LoopNorms loop = loop_norms(g, r.controller);
    ASSERT_TRUE(loop.stable);
    // The law: no controller beats the bound (1e-9: hinf_norm's 1e-10 accuracy and rounding).
    EXPECT_GE(loop.sensitivity, bound * (1.0 - 1e-9)) << eps;
    EXPECT_LE(loop.sensitivity, r.gamma * (1.0 + 1e-6)) << eps;
    EXPECT_LE(r.gamma, previous * (1.0 + 1e-3)) << "gamma grows as the weight shrinks";
    previous = r.gamma;
  }
  // ε = 1e-3: within 1 % of the bound (the weight's price is O(ε) times the controller's gain).
  EXPECT_LT(previous, bound * 1.01);
}

TEST(HinfSynthesis, ComplementarySensitivityApproachesPoleZeroBound) {
  const double p = 2.0, z = 5.0, bound = std::abs((p + z) / (p - z));
  const lti::StateSpace g = pole_zero_plant(p, z, 1.0);
  const HinfSynthesisResult r = synthesize_hinf(mixed_sensitivity_plant(g, t_problem(1e-3)));
  ASSERT_EQ(r.status, HinfSynthesisResult::Status::kOk);
  const LoopNorms loop = loop_norms(g, r.controller);
  ASSERT_TRUE(loop.stable);
  EXPECT_GE(loop.complementary, bound * (1.0 - 1e-9));
  EXPECT_LT(loop.complementary, bound * 1.01);
}

// Minimum-phase unstable plant: inf ‖S‖∞ = 1 (Bode: ∫log|S| = πp > 0 forces |S| > 1 somewhere
// but the excess can be spread over an arbitrarily wide band), approached as ε → 0.
TEST(HinfSynthesis, MinimumPhaseUnstablePlantApproachesOne) {
  const lti::StateSpace g = pole_plant(1.0, 3.0);
  const HinfSynthesisResult r = synthesize_hinf(mixed_sensitivity_plant(g, s_problem(1e-3)));
  ASSERT_EQ(r.status, HinfSynthesisResult::Status::kOk);
  const LoopNorms loop = loop_norms(g, r.controller);
  ASSERT_TRUE(loop.stable);
  EXPECT_GT(loop.sensitivity, 1.0);
  EXPECT_LT(loop.sensitivity, 1.05);
}

// The law on random plants: achieved ≥ bound, always, for S and for T.
TEST(HinfSynthesis, AchievedNeverBeatsTheBoundOnRandomPlants) {
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> log_freq(-1.0, 2.0);
  for (int trial = 0; trial < 12; ++trial) {
    const double p = std::pow(10.0, log_freq(rng));
    double z = std::pow(10.0, log_freq(rng));
    if (std::abs(z - p) < 0.2 * p) z = 3.0 * p;  // keep the bound finite and moderate
    const double a = std::pow(10.0, log_freq(rng));
    const double bound = std::abs((p + z) / (p - z));
    const lti::StateSpace g = pole_zero_plant(p, z, a);
    for (bool sensitivity : {true, false}) {
      const HinfSynthesisResult r = synthesize_hinf(
          mixed_sensitivity_plant(g, sensitivity ? s_problem(1e-2) : t_problem(1e-2)));
      ASSERT_EQ(r.status, HinfSynthesisResult::Status::kOk) << trial;
      const LoopNorms loop = loop_norms(g, r.controller);
      ASSERT_TRUE(loop.stable) << trial;
      const double achieved = sensitivity ? loop.sensitivity : loop.complementary;
      EXPECT_GE(achieved, bound * (1.0 - 1e-9)) << "p " << p << " z " << z << " a " << a;
      EXPECT_LE(achieved, r.gamma * (1.0 + 1e-6));
    }
  }
}

// The textbook scalar problem with a closed-form optimum (Doyle, Glover, Khargonekar, Francis
// 1989, conditions of Theorem 3): ẋ = a x + w1 + u, z = [x; u], y = x + w2. Both Riccati
// equations reduce to q X² - 2aX - 1 = 0 with q = 1 - 1/γ², so X = Y = (a + √(a² + q))/q, and
// a γ > 1 is admissible exactly when ρ(XY) = X² < γ², i.e. X(γ) < γ. The optimum solves
// X(γ) = γ, found here by scalar bisection: an answer that shares nothing with SLICOT.
TEST(HinfSynthesis, ScalarOutputFeedbackProblemMeetsItsClosedForm) {
  for (double a : {0.5, 1.0, 2.0}) {
    const auto x_of = [a](double g) {
      const double q = 1.0 - 1.0 / (g * g);
      return (a + std::sqrt(a * a + q)) / q;
    };
    double lo = 1.0 + 1e-12, hi = 1e3;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (x_of(mid) < mid ? hi : lo) = mid;
    }
    const double gamma_opt = hi;
    MatrixXd am = scalar(a), bm(1, 3), cm(3, 1), dm = MatrixXd::Zero(3, 3);
    bm << 1.0, 0.0, 1.0;  // [w1, w2, u]
    cm << 1.0, 0.0, 1.0;  // [z1 = x, z2 = u, y = x + w2]
    dm(1, 2) = 1.0;       // z2 = u
    dm(2, 1) = 1.0;       // y sees w2
    const GeneralizedPlant plant{lti::StateSpace(am, bm, cm, dm), 1, 1};
    HinfSynthesisOptions options;
    options.relative_tolerance = 1e-7;
    const HinfSynthesisResult r = synthesize_hinf(plant, options);
    ASSERT_EQ(r.status, HinfSynthesisResult::Status::kOk) << a;
    // The bracket [γ_infeasible, γ] contains γ_opt and is at most 1e-7·γ wide when the
    // iteration stops (seen: 3e-8 for a = 1, where γ_opt = 1 + √3).
    EXPECT_NEAR(r.gamma, gamma_opt, 1e-7 * gamma_opt) << a;
    EXPECT_LE(r.gamma_infeasible, gamma_opt * (1.0 + 1e-12)) << "an admissible gamma refused";
    EXPECT_LE(r.closed_loop_norm, r.gamma * (1.0 + 1e-6));
    EXPECT_GE(r.closed_loop_norm, gamma_opt * (1.0 - 1e-9)) << "no controller beats the optimum";
  }
}

// Sub-optimal synthesis: admissible above the iterated optimum, refused below it.
TEST(HinfSynthesis, SuboptimalAboveAndBelowTheOptimum) {
  const lti::StateSpace g = pole_zero_plant(1.0, 3.0, 2.0);
  const GeneralizedPlant plant = mixed_sensitivity_plant(g, s_problem(1e-2));
  const HinfSynthesisResult opt = synthesize_hinf(plant);
  ASSERT_EQ(opt.status, HinfSynthesisResult::Status::kOk);
  HinfSynthesisOptions above;
  above.gamma_iteration = false;
  above.gamma = 1.1 * opt.gamma;
  const HinfSynthesisResult r = synthesize_hinf(plant, above);
  ASSERT_EQ(r.status, HinfSynthesisResult::Status::kOk);
  EXPECT_LE(r.closed_loop_norm, above.gamma);
  EXPECT_LT(r.closed_loop_spectral_abscissa, 0.0);
  HinfSynthesisOptions below = above;
  below.gamma = 0.9 * opt.gamma;
  const HinfSynthesisResult refused = synthesize_hinf(plant, below);
  EXPECT_EQ(refused.status, HinfSynthesisResult::Status::kNoAdmissibleGamma);
  ASSERT_EQ(refused.trials.size(), 1u);
  EXPECT_FALSE(refused.trials[0].admissible);
  // And 0.9 γ_opt is below the true optimum: SB10FD's existence conditions say so (info 6–8),
  // which is what "infeasible" means; the iteration's bracket below γ is either such a γ or
  // one only not reached, within its tolerance of γ.
  EXPECT_EQ(std::max(refused.gamma_infeasible, refused.gamma_not_reached), below.gamma)
      << refused.trials[0].outcome;
  const double bracket = std::max(opt.gamma_infeasible, opt.gamma_not_reached);
  EXPECT_LE(bracket, opt.gamma);
  EXPECT_GE(bracket, opt.gamma * (1.0 - 2e-4));
  for (const GammaTrial& t : opt.trials) {
    if (t.infeasible) {
      EXPECT_LE(t.gamma, opt.gamma_infeasible);
    } else if (!t.admissible) {
      EXPECT_LE(t.gamma, opt.gamma_not_reached);
    }
  }
}

// Two ways to the closed loop: the LFT of the generalized plant and the S = (1 + GK)⁻¹ built
// from series/feedback must give the same first output at every frequency.
TEST(HinfSynthesis, LinearFractionalTransformationMatchesTheLoop) {
  const lti::StateSpace g = pole_zero_plant(1.0, 3.0, 2.0);
  const GeneralizedPlant plant = mixed_sensitivity_plant(g, s_problem(1e-2));
  const HinfSynthesisResult r = synthesize_hinf(plant);
  ASSERT_EQ(r.status, HinfSynthesisResult::Status::kOk);
  const lti::StateSpace lft = close_loop(plant, r.controller);
  const lti::StateSpace s = sensitivity_of(g, r.controller);
  const std::vector<double> omega{0.0, 0.1, 1.0, 3.0, 10.0, 100.0, 1e4};
  const lti::FrequencyResponse a = lti::frequency_response(lft, omega);
  const lti::FrequencyResponse b = lti::frequency_response(s, omega);
  for (std::size_t i = 0; i < omega.size(); ++i) {
    // 1e-9: two realizations of one rational function evaluated in double precision.
    EXPECT_NEAR(std::abs(a.values[i](0, 0) - b.values[i](0, 0)), 0.0,
                1e-9 * std::max(1.0, std::abs(b.values[i](0, 0))))
        << omega[i];
  }
}

TEST(HinfSynthesis, RankConditionFailuresAreReported) {
  const lti::StateSpace g = pole_zero_plant(1.0, 3.0, 2.0);
  // No weight on the control: D12 = 0.
  const GeneralizedPlant singular =
      mixed_sensitivity_plant(g, {lti::StateSpace::Gain(scalar(1.0)), std::nullopt, std::nullopt});
  const HinfSynthesisResult r = synthesize_hinf(singular);
  EXPECT_EQ(r.status, HinfSynthesisResult::Status::kRankConditionsFailed);
  EXPECT_FALSE(r.rank_conditions.d12_full_column_rank);
  ASSERT_FALSE(r.rank_conditions.failures().empty());
  EXPECT_NE(r.rank_conditions.failures()[0].find("D12"), std::string::npos);
  // An integrator in W1 puts a pole of the plant on the axis: (A4) fails.
  const lti::StateSpace integrator(scalar(0.0), scalar(1.0), scalar(1.0), scalar(0.0));
  const GeneralizedPlant axis =
      mixed_sensitivity_plant(g, {integrator, lti::StateSpace::Gain(scalar(0.1)), std::nullopt});
  const RankConditions rc = check_rank_conditions(axis);
  EXPECT_FALSE(rc.satisfied());
  EXPECT_TRUE(rc.d12_full_column_rank);
  EXPECT_TRUE(rc.d21_full_row_rank);
}

TEST(HinfSynthesis, MalformedInputThrows) {
  const lti::StateSpace g = pole_zero_plant(1.0, 3.0, 2.0);
  EXPECT_THROW(mixed_sensitivity_plant(g, {}), std::invalid_argument);
  EXPECT_THROW(mixed_sensitivity_plant(
                   g, {lti::StateSpace::Gain(MatrixXd::Ones(1, 2)), std::nullopt, std::nullopt}),
               std::invalid_argument);
  GeneralizedPlant p = mixed_sensitivity_plant(g, s_problem(0.1));
  HinfSynthesisOptions bad;
  bad.relative_tolerance = 0.0;
  EXPECT_THROW(synthesize_hinf(p, bad), std::invalid_argument);
  p.num_controls = 3;
  EXPECT_THROW(synthesize_hinf(p), std::invalid_argument);
}

// Order reduction: truncating a controller built with a needlessly high-order weight keeps the
// loop stable and costs at most the norm the re-check reports (never assumed from γ).
TEST(HinfSynthesis, ReducedControllerIsRechecked) {
  const lti::StateSpace g = pole_zero_plant(1.0, 3.0, 2.0);
  // A second-order W1 (poles -0.1 and -50) makes the controller order 2 + 2 = 4.
  MatrixXd aw(2, 2), bw(2, 1), cw(1, 2);
  aw << -0.1, 0.0, 1.0, -50.0;
  bw << 1.0, 0.0;
  cw << 0.05, 0.5;
  const lti::StateSpace w1(aw, bw, cw, scalar(0.5));
  const GeneralizedPlant plant =
      mixed_sensitivity_plant(g, {w1, lti::StateSpace::Gain(scalar(0.05)), std::nullopt});
  const HinfSynthesisResult r = synthesize_hinf(plant);
  ASSERT_EQ(r.status, HinfSynthesisResult::Status::kOk);
  ASSERT_EQ(r.controller.num_states(), 4);
  const ReducedController full = reduce_controller(plant, r.controller, 4);
  EXPECT_TRUE(full.closed_loop_stable);
  EXPECT_NEAR(full.closed_loop_norm, r.closed_loop_norm, 1e-8 * r.closed_loop_norm);
  const ReducedController reduced = reduce_controller(plant, r.controller, 3);
  EXPECT_EQ(reduced.controller.num_states(), 3);
  ASSERT_EQ(reduced.hankel_singular_values.size(), 4u);
  if (reduced.closed_loop_stable) {
    // Not better than the optimum (γ-iteration's bracket) to the iteration's tolerance.
    EXPECT_GE(reduced.closed_loop_norm,
              std::max(r.gamma_infeasible, r.gamma_not_reached) * (1.0 - 1e-9));
  }
}

}  // namespace
}  // namespace ambra::synthesis
