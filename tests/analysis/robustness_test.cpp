#include "ambra/analysis/robustness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::analysis {
namespace {

using cd = std::complex<double>;

// det(I − M(s)Δ) = det(I + L(s; K_B, K_S)) / det(I + L(s; centre)) for real structured Δ: the
// LFT is the loop itself, checked against the loop evaluated with the perturbed gains. Both sides
// are products of O(1) factors here; 1e-9 relative covers the two LU solves' rounding.
TEST(UncertaintyLft, DeterminantIsTheRatioOfReturnDifferences) {
  const models::AmbMachine machine = testing::lantto_compressor();
  const double speed = machine.max_speed_rad_s;
  const GainBox box{0.5, 1.5, 0.9, 1.1};
  const UncertaintyLft lft(machine, speed, box);
  const Eigen::Index n = 8;
  ASSERT_EQ(lft.structure().size(), 6u);
  Eigen::MatrixXcd delta = Eigen::MatrixXcd::Zero(n, n);
  const double d[] = {0.3, -0.7, 0.9, -0.2};
  for (int i = 0; i < 4; ++i) delta(i, i) = d[i];
  delta(4, 4) = delta(5, 5) = 0.6;   // sensor plane 1 (x and y)
  delta(6, 6) = delta(7, 7) = -0.8;  // sensor plane 2
  const GainParameters p = lft.parameters_of(delta);
  EXPECT_NEAR(p(0), 1.0 * (1.0 + 0.5 * 0.3), 1e-15);
  EXPECT_NEAR(p(4), 1.0 * (1.0 + 0.1 * 0.6), 1e-15);
  const models::AmbMachine perturbed = machine_with_sensor_factors(machine, p.tail(2));
  const models::MachineLoop pert_loop(perturbed, speed);
  const models::MachineLoop centre_loop(lft.centre_machine(), speed);
  for (double f_hz : {3.0, 57.0, 181.0, 572.9, 1000.0}) {
    const cd s(0.0, 2.0 * std::numbers::pi * f_hz);
    const Eigen::MatrixXcd m = lft.evaluate(s);
    const cd lhs = (Eigen::MatrixXcd::Identity(n, n) - m * delta).determinant();
    const Eigen::MatrixXcd kb = p.head(4).cast<cd>().asDiagonal();
    const Eigen::MatrixXcd l_pert =
        pert_loop.controller(s) * pert_loop.plant(s) * kb;  // G_C K_S P K_B
    const Eigen::MatrixXcd l_centre =
        centre_loop.open_loop(s, models::LoopBreakPoint::kBearingInput);
    const cd rhs = (Eigen::MatrixXcd::Identity(4, 4) + l_pert).determinant() /
                   (Eigen::MatrixXcd::Identity(4, 4) + l_centre).determinant();
    EXPECT_NEAR(std::abs(lhs - rhs), 0.0, 1e-9 * std::abs(rhs)) << f_hz;
  }
}

}  // namespace
}  // namespace ambra::analysis

namespace ambra::analysis {
namespace {

TEST(UncertaintyLft, PointSensorRangeLeavesOnlyTheBearingBlocks) {
  const models::AmbMachine machine = testing::lantto_compressor();
  const UncertaintyLft lft(machine, 0.0, GainBox{0.5, 1.0, 1.0, 1.0});
  ASSERT_EQ(lft.structure().size(), 4u);
  EXPECT_EQ(lft.evaluate(cd(0.0, 100.0)).rows(), 4);
  EXPECT_THROW(UncertaintyLft(machine, 0.0, GainBox{1.5, 0.5, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(UncertaintyLft(machine, 0.0, GainBox{0.0, 1.0, 1.0, 1.0}), std::invalid_argument);
}

// The boundary along k·(1, 1, 1, 1) is the exact k·I interval that the generalized Nyquist
// analysis finds by its own bisection; both stop at a relative bracket far below 1e-6.
TEST(StabilityBoundary, ScalarGainDirectionMatchesTheExactScalarInterval) {
  const models::AmbMachine machine = testing::lantto_compressor();
  const double speed = machine.max_speed_rad_s;
  GeneralizedNyquistOptions gn;
  gn.performance_scales.clear();
  const GeneralizedNyquistResult exact = analyze_generalized_nyquist(machine, speed, gn);
  GainParameters origin = GainParameters::Ones(6);
  GainParameters up = GainParameters::Zero(6);
  up.head(4).setOnes();
  const StabilityBoundary above = stability_boundary_along(machine, speed, origin, up, 4.0);
  const StabilityBoundary below = stability_boundary_along(machine, speed, origin, -up, 0.99);
  EXPECT_LT(above.stable, above.unstable);
  EXPECT_NEAR(1.0 + above.unstable, exact.exact_gain.upper, 1e-6 * exact.exact_gain.upper);
  EXPECT_NEAR(1.0 - below.unstable, exact.exact_gain.lower, 1e-6);
  // Certified bracket: the stable end is stable, the unstable end is not.
  EXPECT_LT(closed_loop_abscissa(machine, speed, origin + above.stable * up), 0.0);
  EXPECT_GE(closed_loop_abscissa(machine, speed, origin + above.unstable * up), 0.0);
}

TEST(WorstCase, FindsTheScalarInstabilityInsideABoxAndNoneInASmallerOne) {
  const models::AmbMachine machine = testing::lantto_compressor();
  // k·I is unstable below ≈ 0.450 at standstill (docs/generalized-nyquist.md), so the box
  // [0.44, 1]^4 holds an unstable member and [0.47, 1]^4 none (the exact method's interval).
  const WorstCase bad = find_worst_case(machine, 0.0, GainBox{0.44, 1.0, 1.0, 1.0});
  EXPECT_GE(bad.abscissa, 0.0);
  EXPECT_GE(closed_loop_abscissa(machine, 0.0, bad.parameters), 0.0);
  const WorstCase good = find_worst_case(machine, 0.0, GainBox{0.47, 1.0, 1.0, 1.0});
  EXPECT_LT(good.abscissa, 0.0);
  EXPECT_GT(good.evaluations, 16);  // vertices, edges, interior and the ascent all ran
}

// The comparison at top speed, where the file's set is not robustly stable (margin < 1). No
// certified method may claim more than the exact search; the tolerance 5e-4 relative is the
// interval bisection's 1e-4 on each of the two answers compared, plus the frequency sampling
// of mixed μ's cusp (256 samples around each of the three highest grid maxima, which bounds the
// missed top to ≈ 2e-4 for real_scaling_ratio 3: docs/robustness-methods.md).
TEST(RobustnessComparison, NoMethodClaimsMoreThanTheExactSearch) {
  const models::AmbMachine machine = testing::lantto_compressor();
  const RobustnessComparison r = compare_robustness_methods(machine, machine.max_speed_rad_s);
  ASSERT_EQ(r.methods.size(), 6u);
  const MethodComparison& exact = r.methods.back();
  ASSERT_EQ(exact.name, "worst_case_search");
  constexpr double kTol = 5e-4;
  for (const MethodComparison& m : r.methods) {
    EXPECT_GE(m.lower, exact.lower * (1.0 - kTol)) << m.name;
    EXPECT_LE(m.upper, exact.upper * (1.0 + kTol)) << m.name;
    EXPECT_LE(m.margin, exact.margin * (1.0 + kTol)) << m.name;
    EXPECT_LE(m.lower, 1.0) << m.name;
    EXPECT_GE(m.upper, 1.0) << m.name;
  }
  auto method = [&](const std::string& name) {
    for (const MethodComparison& m : r.methods) {
      if (m.name == name) return m;
    }
    ADD_FAILURE() << name;
    return MethodComparison{};
  };
  // Real uncertainty is a subset of complex: mixed μ certifies at least what complex μ does.
  EXPECT_LE(method("mu_mixed").lower, method("mu_complex").lower * (1.0 + kTol));
  EXPECT_GE(method("mu_mixed").upper, method("mu_complex").upper * (1.0 - kTol));
  // The file's set is unstable at top speed: the exact search found a member with a closed-loop
  // eigenvalue in the right half-plane, and the exact margin is below 1.
  EXPECT_GT(r.exact_full.abscissa, 0.0);
  EXPECT_LT(exact.margin, 1.0);
  // Mixed μ's bounds bracket the exact margin: 1/upper ≤ margin ≤ 1/lower.
  const MuSweep& s = r.mu_mixed_full;
  EXPECT_LE(s.peak_lower, s.peak_upper * (1.0 + 1e-9));
  EXPECT_LE(s.margin, exact.margin * (1.0 + kTol));
  EXPECT_GE(r.mu_lower_margin, exact.margin * (1.0 - kTol));
  // The lower bound's perturbation, put back into the machine, puts a closed-loop eigenvalue on
  // the imaginary axis at the peak frequency (to the bisection's 1e-14 in frequency and the
  // eigensolver's rounding on a 40-state closed loop, 1e-6 relative).
  const double w = 2.0 * std::numbers::pi * s.peak_lower_frequency_hz;
  EXPECT_NEAR(s.destabilizing_pole.real(), 0.0, 1e-6 * w);
  EXPECT_NEAR(s.destabilizing_pole.imag(), w, 1e-6 * w);
  // Every interval and time is a number (tests/io/robustness_report_test.cpp: a JSON number).
  for (const MethodComparison& m : r.methods) {
    EXPECT_TRUE(std::isfinite(m.lower) && std::isfinite(m.upper) && std::isfinite(m.seconds))
        << m.name;
  }
}

}  // namespace
}  // namespace ambra::analysis
