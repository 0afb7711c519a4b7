#include "ambra/analysis/lti_analysis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>

#include "ambra/numerics/constants.hpp"
#include "support/lti_models.hpp"

namespace ambra::analysis {
namespace {

using Complex = std::complex<double>;
using numerics::kPi;

using testing::model_of;
using testing::oscillator;

lti::TransferFunction third_order_loop() {
  // L(s) = 2/(s + 1)³
  return lti::TransferFunction(lti::Polynomial({2.0}), lti::Polynomial({1.0, 3.0, 3.0, 1.0}));
}

/// sup over a dense log grid (plus ω = 0) of f(ω): an estimate that shares no code with the
/// level-set H∞ algorithm. 200001 points over 1e-3..1e3 rad/s are 6.9e-5 apart in log ω, so at
/// a smooth maximum the grid misses the peak value by about (6.9e-5)²·|f''|/f ≈ 1e-8 relative.
std::pair<double, double> dense_sup(const std::function<double(double)>& f) {
  double best = f(0.0), at = 0.0;
  const int n = 200001;
  for (int k = 0; k < n; ++k) {
    const double omega = std::pow(10.0, -3.0 + 6.0 * k / (n - 1));
    const double value = f(omega);
    if (value > best) {
      best = value;
      at = omega;
    }
  }
  return {best, at};
}

void expect_root(const Root& root, Complex value, double tolerance) {
  EXPECT_NEAR(root.value_rad_s.real(), value.real(), tolerance);
  EXPECT_NEAR(root.value_rad_s.imag(), value.imag(), tolerance);
  EXPECT_NEAR(root.natural_frequency_rad_s, std::abs(value), tolerance);
  EXPECT_NEAR(root.natural_frequency_hz, std::abs(value) / (2 * kPi), tolerance);
}

TEST(LtiAnalysis, OscillatorMatchesClosedForms) {
  const LtiAnalysis a = analyze_lti(model_of(oscillator()));
  EXPECT_EQ(a.form, "state_space");
  EXPECT_EQ(a.order, 2);
  EXPECT_TRUE(a.stable);
  // λ = -ζω_n ± jω_n√(1-ζ²) = -0.2 ± j√3.96. A 2×2 real eigenproblem with ‖A‖ ≈ 4 is solved
  // to a few ulps of ‖A‖: 1e-12 leaves a wide margin.
  ASSERT_EQ(a.poles.size(), 2U);
  expect_root(a.poles[0], {-0.2, -std::sqrt(3.96)}, 1e-12);
  expect_root(a.poles[1], {-0.2, std::sqrt(3.96)}, 1e-12);
  ASSERT_TRUE(a.poles[0].damping.has_value());
  EXPECT_NEAR(*a.poles[0].damping, 0.1, 1e-12);
  EXPECT_TRUE(a.transmission_zeros.empty());
  // G(0) = 4/4 = 1; D - C A⁻¹ B of a well-conditioned 2×2: rounding only.
  ASSERT_EQ(a.dc_gain_status, LtiAnalysis::DcGainStatus::kOk);
  EXPECT_NEAR(a.dc_gain(0, 0), 1.0, 1e-13);
  // Resonance peak 1/(2ζ√(1-ζ²)) at ω_n√(1-2ζ²). The norm is converged to 1e-10 relative
  // (HinfNormOptions); the peak is flat to second order, so its frequency is only fixed to
  // about √1e-10 = 1e-5 relative.
  ASSERT_EQ(a.hinf_status, lti::HinfNorm::Status::kOk);
  const double zeta = 0.1;
  EXPECT_NEAR(a.hinf_norm, 1.0 / (2 * zeta * std::sqrt(1 - zeta * zeta)), 1e-8);
  EXPECT_NEAR(a.hinf_peak.rad_s, 2.0 * std::sqrt(1 - 2 * zeta * zeta), 1e-4);
  EXPECT_NEAR(a.hinf_peak.hz, a.hinf_peak.rad_s / (2 * kPi), 1e-12);
}

TEST(LtiAnalysis, OscillatorAsLoopHasItsClosedFormPhaseMargin) {
  const LtiAnalysis a = analyze_lti(model_of(oscillator()));
  ASSERT_EQ(a.loop_status, LtiAnalysis::LoopStatus::kOk);
  const auto& m = a.loop->margins;
  EXPECT_TRUE(m.closed_loop_stable);
  // |L(jω)| = 1 ⇔ ω²(ω² - 7.84) = 0: crossover at 2.8 rad/s, where
  // L = 4/(-3.84 + 1.12j), so PM = atan(1.12/3.84). Crossovers are polished polynomial roots:
  // 1e-9 is far above their rounding error.
  ASSERT_EQ(m.phase_margins.size(), 1U);
  EXPECT_NEAR(m.phase_margins[0].frequency_rad_s, 2.8, 1e-9);
  const double pm_deg = std::atan(1.12 / 3.84) * 180 / kPi;
  EXPECT_NEAR(m.phase_margins[0].phase_deg, pm_deg, 1e-7);
  EXPECT_NEAR(m.delay_margin_s, pm_deg * kPi / 180 / 2.8, 1e-9);
  // L(jω) is real only at 0 (positive) and ∞: no phase crossover, no gain margin.
  EXPECT_TRUE(m.gain_margins.empty());
  // Closed loop s² + 0.4 s + 8.
  ASSERT_EQ(a.loop->closed_loop_poles.size(), 2U);
  expect_root(a.loop->closed_loop_poles[0], {-0.2, -std::sqrt(7.96)}, 1e-12);
  // ‖S‖∞ with S = (s² + 0.4s + 4)/(s² + 0.4s + 8) by dense sweep (see dense_sup for the 1e-6).
  const auto [s_peak, s_at] = dense_sup([](double w) {
    const Complex s(0, w);
    return std::abs((s * s + 0.4 * s + 4.0) / (s * s + 0.4 * s + 8.0));
  });
  EXPECT_NEAR(a.loop->sensitivity_peak, s_peak, 1e-6 * s_peak);
  EXPECT_NEAR(m.modulus_margin, 1.0 / s_peak, 1e-6);
}

TEST(LtiAnalysis, ThirdOrderLoopGainAndPhaseMargins) {
  const LtiAnalysis a = analyze_lti(model_of(third_order_loop()));
  EXPECT_EQ(a.form, "transfer_function");
  EXPECT_EQ(a.order, 3);
  ASSERT_EQ(a.loop_status, LtiAnalysis::LoopStatus::kOk);
  const auto& m = a.loop->margins;
  // Each pole at -1 lags 60° at ω = √3, where |L| = 2/(1+3)^(3/2) = 1/4: gain margin 4.
  ASSERT_EQ(m.gain_margins.size(), 1U);
  EXPECT_NEAR(m.gain_margins[0].frequency_rad_s, std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(m.gain_margins[0].gain, 4.0, 1e-9);
  EXPECT_NEAR(m.gain_margins[0].gain_db, 20 * std::log10(4.0), 1e-8);
  // (1 + ω²)^(3/2) = 2 at ω² = 2^(2/3) - 1; phase there -3·atan(ω).
  const double w_gc = std::sqrt(std::cbrt(4.0) - 1.0);
  ASSERT_EQ(m.phase_margins.size(), 1U);
  EXPECT_NEAR(m.phase_margins[0].frequency_rad_s, w_gc, 1e-9);
  EXPECT_NEAR(m.phase_margins[0].phase_deg, 180.0 - 3 * std::atan(w_gc) * 180 / kPi, 1e-7);
  EXPECT_TRUE(m.closed_loop_stable);
  // (s + 1)³ = -2: s = -1 + 2^(1/3)·e^(jπ(2k+1)/3). The minimal realization's eigenvalues of a
  // well-scaled 3×3 companion-like matrix: 1e-10 covers its conditioning.
  const double r = std::cbrt(2.0);
  std::vector<Complex> expected = {
      {-1 - r, 0}, {-1 + r / 2, -r * std::sqrt(3.0) / 2}, {-1 + r / 2, r * std::sqrt(3.0) / 2}};
  ASSERT_EQ(a.loop->closed_loop_poles.size(), 3U);
  for (std::size_t k = 0; k < 3; ++k) expect_root(a.loop->closed_loop_poles[k], expected[k], 1e-10);
  // A triple pole at -1 is defective: the eigenvalues of a Jordan-like block scatter by
  // ε^(1/3) ≈ 6e-6, so the open-loop poles get that tolerance (times a safety factor).
  ASSERT_EQ(a.poles.size(), 3U);
  for (const auto& p : a.poles)
    EXPECT_NEAR(std::abs(p.value_rad_s - Complex(-1.0, 0.0)), 0.0, 1e-4);
  // |L| is largest at DC: ‖L‖∞ = L(0) = 2.
  EXPECT_NEAR(a.hinf_norm, 2.0, 1e-8);
  EXPECT_NEAR(a.dc_gain(0, 0), 2.0, 1e-12);
}

TEST(LtiAnalysis, RosenbrockHasItsRightHalfPlaneZero) {
  using lti::Polynomial;
  using lti::RationalFunction;
  const RationalFunction one_over_s1{Polynomial({1.0}), Polynomial({1.0, 1.0})};
  const RationalFunction two_over_s3{Polynomial({2.0}), Polynomial({1.0, 3.0})};
  const lti::TransferFunction g({{one_over_s1, two_over_s3}, {one_over_s1, one_over_s1}});
  const LtiAnalysis a = analyze_lti(model_of(g));
  // McMillan degree 3: poles -3, -1, -1 (the double pole is semisimple, so rounding-level
  // accuracy; 1e-8 allows for the staircase reduction's rank decisions).
  EXPECT_EQ(a.order, 3);
  ASSERT_EQ(a.poles.size(), 3U);
  expect_root(a.poles[0], {-3.0, 0.0}, 1e-8);
  expect_root(a.poles[1], {-1.0, 0.0}, 1e-8);
  expect_root(a.poles[2], {-1.0, 0.0}, 1e-8);
  // det G = (1 - s)/((s+1)²(s+3)): one zero at +1, damping -1.
  ASSERT_EQ(a.transmission_zeros.size(), 1U);
  expect_root(a.transmission_zeros[0], {1.0, 0.0}, 1e-8);
  EXPECT_NEAR(*a.transmission_zeros[0].damping, -1.0, 1e-8);
  ASSERT_EQ(a.dc_gain_status, LtiAnalysis::DcGainStatus::kOk);
  EXPECT_NEAR(a.dc_gain(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(a.dc_gain(0, 1), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(a.dc_gain(1, 0), 1.0, 1e-12);
  EXPECT_NEAR(a.dc_gain(1, 1), 1.0, 1e-12);
  // ‖G‖∞ against σ_max of the hand-written G(jω) on a dense grid.
  const auto [peak, at] = dense_sup([](double w) {
    const Complex s(0, w);
    Eigen::Matrix2cd m;
    m << 1.0 / (s + 1.0), 2.0 / (s + 3.0), 1.0 / (s + 1.0), 1.0 / (s + 1.0);
    return Eigen::JacobiSVD<Eigen::Matrix2cd>(m).singularValues()(0);
  });
  EXPECT_NEAR(a.hinf_norm, peak, 1e-6 * peak);
  EXPECT_EQ(a.loop_status, LtiAnalysis::LoopStatus::kNotSiso);
  EXPECT_FALSE(a.loop.has_value());
}

TEST(LtiAnalysis, TransferFunctionDcGainIsExactEntryByEntry) {
  // Channels 20 orders of magnitude apart: a realization is accurate relative to the 1e20 one
  // only, so G(0) comes from the channels. Closed forms: 1e20/(0+1), 2/(0-1), 2/(0+3) after
  // cancelling s in s/(s² + 3s), and 0 for s/(s + 1). 4 ulps of each entry.
  using lti::Polynomial;
  using lti::RationalFunction;
  const RationalFunction big{Polynomial({1e20}), Polynomial({1.0, 1.0})};
  const RationalFunction unstable{Polynomial({2.0}), Polynomial({1.0, -1.0})};
  const RationalFunction cancelled{Polynomial({2.0, 0.0}), Polynomial({1.0, 3.0, 0.0})};
  const RationalFunction derivative{Polynomial({1.0, 0.0}), Polynomial({1.0, 1.0})};
  const LtiAnalysis a =
      analyze_lti(model_of(lti::TransferFunction({{big, unstable}, {cancelled, derivative}})));
  ASSERT_EQ(a.dc_gain_status, LtiAnalysis::DcGainStatus::kOk);
  const double ulps = 4.0 * std::numeric_limits<double>::epsilon();
  EXPECT_NEAR(a.dc_gain(0, 0), 1e20, ulps * 1e20);
  EXPECT_NEAR(a.dc_gain(0, 1), -2.0, ulps * 2.0);
  EXPECT_NEAR(a.dc_gain(1, 0), 2.0 / 3.0, ulps);
  EXPECT_EQ(a.dc_gain(1, 1), 0.0);
  // A channel that keeps its pole at s = 0 (1/(s² + s)) has no DC gain, whatever the others.
  const RationalFunction integrating{Polynomial({1.0}), Polynomial({1.0, 1.0, 0.0})};
  const LtiAnalysis b = analyze_lti(model_of(lti::TransferFunction({{big, integrating}})));
  EXPECT_EQ(b.dc_gain_status, LtiAnalysis::DcGainStatus::kPoleAtOrigin);
  EXPECT_EQ(b.dc_gain.size(), 0);
}

TEST(LtiAnalysis, UnstableSystemHasNoHinfNorm) {
  // G(s) = 1/(s² - 1): poles ±1.
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2), d = Eigen::MatrixXd::Zero(1, 1);
  a << 0.0, 1.0, 1.0, 0.0;
  b << 0.0, 1.0;
  c << 1.0, 0.0;
  const LtiAnalysis result = analyze_lti(model_of(lti::StateSpace(a, b, c, d)));
  EXPECT_FALSE(result.stable);
  ASSERT_EQ(result.poles.size(), 2U);
  EXPECT_NEAR(*result.poles[1].damping, -1.0, 1e-12);
  EXPECT_EQ(result.hinf_status, lti::HinfNorm::Status::kUnstable);
  EXPECT_TRUE(std::isinf(result.hinf_norm));
  EXPECT_TRUE(std::isnan(result.hinf_peak.rad_s));
}

TEST(LtiAnalysis, IntegratorHasUndefinedDcGainAndDamping) {
  // L(s) = 1/s: crossover at 1 rad/s with 90° of phase margin, delay margin π/2 s.
  const auto one = Eigen::MatrixXd::Identity(1, 1);
  const LtiAnalysis a = analyze_lti(model_of(
      lti::StateSpace(Eigen::MatrixXd::Zero(1, 1), one, one, Eigen::MatrixXd::Zero(1, 1))));
  ASSERT_EQ(a.poles.size(), 1U);
  EXPECT_FALSE(a.poles[0].damping.has_value());
  EXPECT_EQ(a.dc_gain_status, LtiAnalysis::DcGainStatus::kPoleAtOrigin);
  ASSERT_EQ(a.loop_status, LtiAnalysis::LoopStatus::kOk);
  ASSERT_EQ(a.loop->margins.phase_margins.size(), 1U);
  EXPECT_NEAR(a.loop->margins.phase_margins[0].phase_deg, 90.0, 1e-9);
  EXPECT_NEAR(a.loop->margins.delay_margin_s, kPi / 2, 1e-9);
}

TEST(LtiAnalysis, MarginsCanBeSkippedAndIllPosedLoopsAreFlagged) {
  LtiAnalysisOptions options;
  options.compute_margins = false;
  EXPECT_EQ(analyze_lti(model_of(oscillator()), options).loop_status,
            LtiAnalysis::LoopStatus::kNotRequested);
  const auto one = Eigen::MatrixXd::Identity(1, 1);
  const lti::StateSpace minus_one(-one, one, one, -one);
  const LtiAnalysis a = analyze_lti(model_of(minus_one));
  EXPECT_EQ(a.loop_status, LtiAnalysis::LoopStatus::kNotWellPosed);
}

}  // namespace
}  // namespace ambra::analysis
