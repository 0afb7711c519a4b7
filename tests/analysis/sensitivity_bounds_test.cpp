#include "ambra/analysis/sensitivity_bounds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ambra::analysis {
namespace {

// The MBC500 bearing of paper 003 (section 6): p0 and z0 as printed.
constexpr double kP0 = 248.55;
constexpr double kZ0 = 295.73;

TEST(SensitivityBounds, SelfSensingBoundMatchesTable3) {
  // Table 3: 11.538 from the rounded p0, z0 of section 6; (p0+z0)/(z0-p0) = 544.28/47.18 exactly
  // gives 11.5362, so the paper's figure carries a rounding of its own p0, z0 in the 4th digit:
  // compare at 3e-4 relative.
  EXPECT_NEAR(self_sensing_bound(kP0, kZ0), 11.538, 11.538 * 3e-4);
  EXPECT_EQ(self_sensing_bound(kZ0, kP0), self_sensing_bound(kP0, kZ0));
  EXPECT_TRUE(std::isinf(self_sensing_bound(100.0, 100.0)));
  EXPECT_DOUBLE_EQ(bode_sensitivity_integral(kP0), std::numbers::pi * kP0);
  EXPECT_THROW(self_sensing_bound(-1.0, kZ0), std::invalid_argument);
}

TEST(SensitivityBounds, Theorem3HasAClosedFormForK2) {
  // For k = 2: ∫₁^∞ log(1 + ρ/u²) du = -log(1 + ρ) + 2√ρ atan(√ρ) (integration by parts).
  for (double rho : {0.1, 0.5, 1.0}) {
    for (double wc : {300.0, 1000.0, 5000.0}) {
      const HighFrequencyConstraint c{wc, rho, 2};
      const double expected = std::exp(std::numbers::pi * kP0 / wc + std::log1p(rho) -
                                       2.0 * std::sqrt(rho) * std::atan(std::sqrt(rho)));
      // Gauss–Kronrod at 1e-14 on a smooth integrand: 1e-12 relative leaves a 100x margin.
      EXPECT_NEAR(theorem3_sensitivity_pm(kP0, c) / expected, 1.0, 1e-12) << rho << " " << wc;
    }
  }
}

TEST(SensitivityBounds, EveryTheoremAgreesWithDirectQuadratureOfItsIntegralRelation) {
  for (int k : {2, 3, 5}) {
    for (double rho : {0.05, 0.3, 1.0}) {
      for (double wc : {150.0, 600.0, 3000.0, 2e4}) {
        const HighFrequencyConstraint c{wc, rho, k};
        // Two independent evaluations (θ-substituted Gauss–Kronrod or Clausen closed form vs
        // exp-sinh over ω) each accurate to ~1e-13; bounds can reach 1e5, whose logarithm is
        // ~12, so 1e-9 relative on the bound is ~1e-10 on its exponent: a safe margin.
        EXPECT_NEAR(theorem3_sensitivity_pm(kP0, c) / theorem3_by_quadrature(kP0, c), 1.0, 1e-9);
        EXPECT_NEAR(theorem4_complementary_pm(kP0, c) / theorem4_by_quadrature(kP0, c), 1.0, 1e-9);
        EXPECT_NEAR(theorem5_sensitivity_cm(kP0, kZ0, c) / theorem5_by_quadrature(kP0, kZ0, c), 1.0,
                    1e-9);
        EXPECT_NEAR(theorem6_complementary_cm(kP0, kZ0, c) / theorem6_by_quadrature(kP0, kZ0, c),
                    1.0, 1e-9);
      }
    }
  }
}

TEST(SensitivityBounds, WideBandwidthLimitsAreTheUnconstrainedBounds) {
  // As ω_c → ∞: α, β → 1 and the roll-off integrals vanish, so the CM bounds tend to B_CM and
  // the PM complementary bound to 1 (eqs. 12-14). At ω_c = 1e8 rad/s, α - 1 ≈ 2p0/(πω_c) ≈ 1.6e-6
  // and the roll-off terms are of that order times log(ω_c/p0) ≈ 13: 1e-4 relative.
  const HighFrequencyConstraint c{1e8, 0.5, 3};
  const double b = self_sensing_bound(kP0, kZ0);
  EXPECT_NEAR(theorem5_sensitivity_cm(kP0, kZ0, c) / b, 1.0, 1e-4);
  EXPECT_NEAR(theorem6_complementary_cm(kP0, kZ0, c) / b, 1.0, 1e-4);
  EXPECT_NEAR(theorem4_complementary_pm(kP0, c), 1.0, 1e-4);
}

TEST(SensitivityBounds, Theorem3WeakensBelowOneAtWideBandwidth) {
  // Theorem 3's exponent is π p0/ω_c - ∫₁^∞ log(1 + ρu^{-k}) du: the roll-off term does not
  // depend on ω_c, so for ω_c → ∞ the bound tends to exp(-∫...) < 1 and eq. 11 (‖S‖∞ > 1) is
  // the stronger statement there. With k = 2 the integral is -log(1+ρ) + 2√ρ atan √ρ.
  const double rho = 0.5;
  const double rolloff = -std::log1p(rho) + 2.0 * std::sqrt(rho) * std::atan(std::sqrt(rho));
  const HighFrequencyConstraint c{1e8, rho, 2};
  // The remaining term π p0/ω_c = 7.8e-6 is the whole difference: 1e-5 relative.
  EXPECT_NEAR(theorem3_sensitivity_pm(kP0, c), std::exp(-rolloff), 1e-5);
  EXPECT_LT(theorem3_sensitivity_pm(kP0, c), 1.0);
}

TEST(SensitivityBounds, BoundsGrowAsBandwidthFallsAndRollOffSteepens) {
  // The water-bed effect of Figures 3-6: lower ω_c, larger k or smaller ρ raise every bound.
  const HighFrequencyConstraint base{1000.0, 0.5, 2};
  const HighFrequencyConstraint narrow{400.0, 0.5, 2};
  const HighFrequencyConstraint steep{1000.0, 0.5, 4};
  EXPECT_GT(theorem3_sensitivity_pm(kP0, narrow), theorem3_sensitivity_pm(kP0, base));
  EXPECT_GT(theorem4_complementary_pm(kP0, steep), theorem4_complementary_pm(kP0, base));
  EXPECT_GT(theorem6_complementary_cm(kP0, kZ0, narrow), theorem6_complementary_cm(kP0, kZ0, base));
  // Constrained CM bounds are never below the unconstrained B_CM (Theorem 6 multiplies B_CM^α,
  // α > 1, by factors ≥ 1).
  EXPECT_GT(theorem6_complementary_cm(kP0, kZ0, base), self_sensing_bound(kP0, kZ0));
}

TEST(SensitivityBounds, RejectsConstraintsOutsideTheirRange) {
  EXPECT_THROW(theorem3_sensitivity_pm(kP0, {1000.0, 0.5, 1}), std::invalid_argument);
  EXPECT_THROW(theorem4_complementary_pm(kP0, {0.0, 0.5, 2}), std::invalid_argument);
  EXPECT_THROW(theorem4_complementary_pm(kP0, {-5.0, 0.5, 2}), std::invalid_argument);
  EXPECT_THROW(theorem5_sensitivity_cm(kP0, kZ0, {1000.0, 1.5, 2}), std::invalid_argument);
  EXPECT_THROW(theorem6_complementary_cm(kP0, kZ0, {1000.0, 0.0, 2}), std::invalid_argument);
  EXPECT_THROW(theorem6_complementary_cm(kP0, kZ0, {1000.0, 0.5, -1}), std::invalid_argument);
}

TEST(SensitivityBounds, IsoZones) {
  EXPECT_EQ(iso14839_zone(1.0), 'A');
  EXPECT_EQ(iso14839_zone(2.9999), 'A');
  EXPECT_EQ(iso14839_zone(3.0), 'B');
  EXPECT_EQ(iso14839_zone(4.5), 'C');
  EXPECT_EQ(iso14839_zone(11.5), 'D');
}

}  // namespace
}  // namespace ambra::analysis
