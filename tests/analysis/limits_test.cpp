#include "ambra/analysis/limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/mbc500.hpp"

namespace ambra::analysis {
namespace {

using models::LevitationBearingParameters;

using testing::mbc500;

// B_CM from the dimensionless form of docs/limits.md, independent of the state-space model:
// with σ = p0/z0 and ε = z0/(R/L), s³ + (R/L)s² - (R/L)z0² = 0 becomes εσ³ + σ² - 1 = 0, and
// B_CM = (1 + σ)/(1 - σ); ε = √γ·I0·(μ0N²A_g)^{3/2} / (2R·√m·G0^{5/2}).
double b_cm_closed_form(const LevitationBearingParameters& p) {
  const double n2ag = p.turns * p.turns * p.gap_area_m2;
  const double eps =
      std::sqrt(p.derating) * p.bias_current_a * std::pow(p.mu0 * n2ag, 1.5) /
      (2.0 * p.resistance_ohm * std::sqrt(p.mass_kg) * std::pow(p.nominal_gap_m, 2.5));
  double lo = 0.0, hi = 1.0;  // f(0) = -1 < 0 < f(1) = ε
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (eps * mid * mid * mid + mid * mid - 1.0 > 0.0 ? hi : lo) = mid;
  }
  const double sigma = 0.5 * (lo + hi);
  return (1.0 + sigma) / (1.0 - sigma);
}

LimitsOptions quick_limits_options() {
  LimitsOptions o;
  o.box_interior_samples = 512;
  o.surface_points = 5;
  return o;
}

TEST(Limits, Table3AndTheDimensionlessForm) {
  const LimitsResult r = analyze_limits("MBC500", mbc500(), quick_limits_options());
  // Model (eigenvalues + QZ) against the scalar bisection: both accurate to ~1e-13, but B_CM
  // amplifies p0's error by 2σ/(1-σ²) ≈ 6: 1e-10 relative.
  EXPECT_NEAR(r.unconstrained.b_cm / b_cm_closed_form(mbc500()), 1.0, 1e-10);
  // Table 3: 11.538; ambra 11.5358. The paper's own p0, z0 give 11.536, so its last digit comes
  // from unrounded values of its own: 3e-4 relative covers it (docs/limits.md).
  EXPECT_NEAR(r.unconstrained.b_cm / 11.538, 1.0, 3e-4);
  EXPECT_EQ(r.unconstrained.sensitivity_cm.best_zone, 'D');
  EXPECT_EQ(r.unconstrained.sensitivity_pm.best_zone, 'A');
  EXPECT_NEAR(r.unconstrained.sensitivity_cm.margin, 1.0 / r.unconstrained.b_cm, 1e-15);
  EXPECT_DOUBLE_EQ(r.unconstrained.bode_integral, std::numbers::pi * r.plant.p0_rad_s);
}

TEST(Limits, DeratingOf0_6Raises_BCM_By21Percent) {
  const LimitsResult r = analyze_limits("MBC500", mbc500(), quick_limits_options());
  // Section 6.1.2: "a derating factor of 0.6 causes a 21 % increase". ambra: 21.17 %; the paper
  // rounds to whole percent, so ±0.5 %.
  EXPECT_NEAR(r.derating_0_6_increase, 0.21, 0.005);
  LevitationBearingParameters derated = mbc500();
  derated.derating = 0.6;
  EXPECT_NEAR(r.derating_0_6_increase + 1.0, b_cm_closed_form(derated) / b_cm_closed_form(mbc500()),
              1e-9);
}

TEST(Limits, BoxExtremesAreTheVerticesThatMonotonicityPredicts) {
  const LimitsResult r = analyze_limits("MBC500", mbc500(), quick_limits_options());
  EXPECT_EQ(r.box.vertices_checked, 64);
  EXPECT_EQ(r.box.interior_samples, 512);
  EXPECT_TRUE(r.box.vertices_are_extreme);
  // ε grows with I0, N²A_g, γ and falls with R, m, G0; B_CM falls with ε. So the best case is
  // R, m, G0 low and I0, N²A_g, γ high, the worst the opposite.
  const auto& best = r.box.best.bearing;
  EXPECT_DOUBLE_EQ(best.resistance_ohm, 1.1);
  EXPECT_DOUBLE_EQ(best.bias_current_a, 0.75);
  EXPECT_DOUBLE_EQ(best.nominal_gap_m, 2.0e-4);
  EXPECT_DOUBLE_EQ(best.derating, 1.0);
  const auto& worst = r.box.worst.bearing;
  EXPECT_DOUBLE_EQ(worst.resistance_ohm, 3.3);
  EXPECT_DOUBLE_EQ(worst.mass_kg, 0.1315 * 1.5);
  EXPECT_DOUBLE_EQ(worst.derating, 0.5);
  EXPECT_NEAR(r.box.best.b_cm / b_cm_closed_form(best), 1.0, 1e-10);
  // At the worst corner σ = 0.99399 and B_CM amplifies p0's rounding by 2σ/(1-σ²) ≈ 166: 1e-9.
  EXPECT_NEAR(r.box.worst.b_cm / b_cm_closed_form(worst), 1.0, 1e-9);
  // Eq. 18 prints 2.0445 and 337.22; ambra finds 2.0454 and 331.52. Both gaps correspond to a
  // relative difference of ~1e-4 in σ = p0/z0 (the size of the paper's error in its nominal p0),
  // magnified by 2/(1-σ)² at the near-cancelling worst corner (docs/limits.md). So: 1e-3 relative
  // for the best case, 2 % for the worst.
  EXPECT_NEAR(r.box.best.b_cm / 2.0445, 1.0, 1e-3);
  EXPECT_NEAR(r.box.worst.b_cm / 337.22, 1.0, 0.02);
}

TEST(Limits, SweepsMoveTheWayTheDimensionlessFormSays) {
  const LimitsResult r = analyze_limits("MBC500", mbc500(), quick_limits_options());
  ASSERT_EQ(r.sweeps.size(), 5u);
  for (const auto& s : r.sweeps) {
    ASSERT_EQ(s.values.size(), 41u);
    const bool rises = s.parameter == BearingParameter::kResistance ||
                       s.parameter == BearingParameter::kMass ||
                       s.parameter == BearingParameter::kGap;
    for (std::size_t i = 1; i < s.b_cm.size(); ++i) {
      if (rises) {
        EXPECT_GT(s.b_cm[i], s.b_cm[i - 1]) << parameter_name(s.parameter);
      } else {
        EXPECT_LT(s.b_cm[i], s.b_cm[i - 1]) << parameter_name(s.parameter);
      }
    }
    // The midpoint of each sweep is the nominal bearing.
    EXPECT_NEAR(s.b_cm[20] / r.unconstrained.b_cm, 1.0, 1e-12);
  }
  EXPECT_NEAR(r.derating_sweep.values.front(), 0.5, 1e-15);
  EXPECT_GT(r.derating_sweep.b_cm.front(), r.derating_sweep.b_cm.back());
}

TEST(Limits, TheoremsAtTheRequestedConstraint) {
  LimitsOptions o = quick_limits_options();
  o.constraint = HighFrequencyConstraint{800.0, 0.5, 2};
  const LimitsResult r = analyze_limits("MBC500", mbc500(), o);
  ASSERT_TRUE(r.theorems.has_value());
  const double p0 = r.plant.p0_rad_s, z0 = r.plant.z0_rad_s;
  EXPECT_DOUBLE_EQ(*r.theorems->theorem3_raw, theorem3_sensitivity_pm(p0, *o.constraint));
  EXPECT_DOUBLE_EQ(
      r.theorems->complementary_cm.bound,
      std::max(r.unconstrained.b_cm, theorem6_complementary_cm(p0, z0, *o.constraint)));
  // Surfaces: 4 bounds x 3 k x 3 ρ curves.
  EXPECT_EQ(r.surfaces.size(), 36u);
}

TEST(Limits, RejectsBadOptions) {
  LimitsOptions o = quick_limits_options();
  o.box = {{BearingParameter::kResistance, 3.0, 1.0}};
  EXPECT_THROW(analyze_limits("x", mbc500(), o), std::invalid_argument);
  o = quick_limits_options();
  o.box = {{BearingParameter::kDerating, 0.5, 1.5}};
  EXPECT_THROW(analyze_limits("x", mbc500(), o), std::invalid_argument);
  o = quick_limits_options();
  o.constraint = HighFrequencyConstraint{-1.0, 0.5, 2};
  EXPECT_THROW(analyze_limits("x", mbc500(), o), std::invalid_argument);
  o = quick_limits_options();
  o.constraint = HighFrequencyConstraint{100.0, 0.5, 1};  // Theorem 3 is skipped, not an error
  EXPECT_FALSE(analyze_limits("x", mbc500(), o).theorems->sensitivity_pm.has_value());
}

}  // namespace
}  // namespace ambra::analysis
