#include "ambra/models/levitation_bearing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ambra/lti/poles_zeros.hpp"
#include "support/direct_response.hpp"
#include "support/mbc500.hpp"

namespace ambra::models {
namespace {

using Complex = std::complex<double>;

using testing::mbc500;

// The real root of s³ + a s² - a k by bisection on [0, √k] (f(0) < 0 < f(√k)): an
// independent route to p0 that uses no eigenvalue solver.
double positive_root(double a, double k) {
  double lo = 0.0, hi = std::sqrt(k);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mid * mid * mid + a * mid * mid - a * k > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(LevitationBearing, DerivedConstantsMatchTable2) {
  const LevitationBearingConstants c = derive_constants(mbc500());
  // Table 2 prints three significant figures: L = 3.68 mH, k_f = 7.00e4 mm/(A s²),
  // k_x = 8.74e4 1/s². Half a unit in the last printed digit is the tolerance.
  EXPECT_NEAR(c.inductance_h, 3.68e-3, 0.005e-3);
  EXPECT_NEAR(c.current_gain * 1e3, 7.00e4, 0.005e4);
  EXPECT_NEAR(c.position_gain, 8.74e4, 0.005e4);
  // Table 1's relation k_x = k_I·I0/G0 holds exactly by construction of the magnetics.
  EXPECT_DOUBLE_EQ(c.position_gain, c.current_gain * 0.5 / 4.0e-4);
}

TEST(LevitationBearing, PoleAndZeroMatchSection6AndTheCubic) {
  const LevitationBearingParameters p = mbc500();
  const LevitationBearingConstants c = derive_constants(p);
  const UnstablePoleAndZero pz = unstable_pole_and_zero(p);
  const double r = p.resistance_ohm / c.inductance_h;
  // Eigenvalues of a 3x3 and the bisection agree to rounding: 1e-10 relative.
  EXPECT_NEAR(pz.p0_rad_s / positive_root(r, c.position_gain), 1.0, 1e-10);
  EXPECT_NEAR(pz.z0_rad_s / std::sqrt(c.position_gain), 1.0, 1e-10);
  // Section 6 prints p0 = 248.55 and z0 = 295.73 rad/s; the model gives 248.53 and 295.71, both
  // ~7e-5 lower, a difference of the printed inputs' rounding (Table 2 has 3-4 digits; k_x
  // 0.013 % higher reproduces the paper). 3e-4 relative bounds that.
  EXPECT_NEAR(pz.p0_rad_s / 248.55, 1.0, 3e-4);
  EXPECT_NEAR(pz.z0_rad_s / 295.73, 1.0, 3e-4);
}

TEST(LevitationBearing, DeratingScalesOnlyTheForceEquation) {
  // With γ: z0 = √(γk_x) and p0 is the root of s³ + (R/L)s² - (R/L)γk_x (docs/limits.md).
  LevitationBearingParameters p = mbc500();
  p.derating = 0.6;
  const LevitationBearingConstants c = derive_constants(p);
  const UnstablePoleAndZero pz = unstable_pole_and_zero(p);
  const double r = p.resistance_ohm / c.inductance_h;
  EXPECT_NEAR(pz.z0_rad_s / std::sqrt(0.6 * c.position_gain), 1.0, 1e-10);
  EXPECT_NEAR(pz.p0_rad_s / positive_root(r, 0.6 * c.position_gain), 1.0, 1e-10);
}

TEST(LevitationBearing, PlantsMatchEquations4And5) {
  const LevitationBearingParameters p = mbc500();
  const LevitationBearingConstants c = derive_constants(p);
  const double l = c.inductance_h, r = p.resistance_ohm / l, kx = c.position_gain;
  const lti::StateSpace pm = position_sensed_plant(p);
  const lti::StateSpace cm = self_sensing_plant(p);
  EXPECT_EQ(pm.output_names().front(), "x");
  EXPECT_EQ(cm.output_names().front(), "Ic");
  for (Complex s : {Complex(0.0, 10.0), Complex(0.0, 300.0), Complex(50.0, 2000.0)}) {
    const Complex den = s * s * s + r * s * s - r * kx;
    const Complex pm_expected = c.current_gain / l / den;  // eq. 4 with k_I (see header)
    const Complex cm_expected = (s * s - kx) / l / den;    // eq. 5
    // A 3-state solve against a closed form with O(1e8) coefficients: 1e-11 relative.
    EXPECT_NEAR(std::abs(testing::direct_response(pm, s)(0, 0) / pm_expected - 1.0), 0.0, 1e-11);
    EXPECT_NEAR(std::abs(testing::direct_response(cm, s)(0, 0) / cm_expected - 1.0), 0.0, 1e-11);
  }
  // The PM plant has no finite zeros, the CM plant exactly ±z0 (section 2).
  EXPECT_TRUE(lti::transmission_zeros(pm).empty());
  EXPECT_EQ(lti::transmission_zeros(cm).size(), 2u);
}

TEST(LevitationBearing, RejectsNonPhysicalParameters) {
  LevitationBearingParameters p = mbc500();
  p.mass_kg = -0.1;
  EXPECT_THROW(derive_constants(p), std::invalid_argument);
  p = mbc500();
  p.nominal_gap_m = 0.0;
  EXPECT_THROW(linearized_bearing(p), std::invalid_argument);
  p = mbc500();
  p.derating = 1.2;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

// Each parameter finite and positive, their products not: an exception about the inputs, never
// an abort (issue 19: such inputs reached a broken-invariant check).
TEST(LevitationBearing, DegenerateParametersThrowInsteadOfAborting) {
  LevitationBearingParameters p = mbc500();
  p.mu0 = 1e300;
  p.turns = 1e300;
  EXPECT_THROW(derive_constants(p), std::invalid_argument);
  // Each inside the file ranges, together too stiff for double precision: R/L = 2e-20 1/s next to
  // k_x = 1e40 1/s^2.
  p = mbc500();
  p.mu0 = 1e-5;
  p.turns = 1e6;
  p.gap_area_m2 = 10.0;
  p.nominal_gap_m = 1e-6;
  p.bias_current_a = 1e4;
  p.mass_kg = 1e-6;
  p.resistance_ohm = 1e-6;
  EXPECT_THROW(unstable_pole_and_zero(p), std::invalid_argument);
  p = mbc500();
  p.bias_current_a = 1e-300;
  EXPECT_THROW(unstable_pole_and_zero(p), std::invalid_argument);
  // A rotor of 1e308 kg is far outside the machine-file range, but its pole is well conditioned:
  // k_x = 1.15e-304 1/s², and with p ≪ R/L = 598 1/s the cubic's root is √(γ k_x) to a relative
  // p/(R/L) ≈ 1e-155; the zero is √(γ k_x) exactly. 1e-12 allows for LAPACK's QR on a matrix
  // whose entries span 300 decades after balancing.
  p = mbc500();
  p.mass_kg = 1e308;
  const UnstablePoleAndZero tiny = unstable_pole_and_zero(p);
  const double root = std::sqrt(p.derating * derive_constants(p).position_gain);
  EXPECT_NEAR(tiny.p0_rad_s, root, 1e-12 * root);
  EXPECT_NEAR(tiny.z0_rad_s, root, 1e-12 * root);
}

}  // namespace
}  // namespace ambra::models
