#include "ambra/analysis/robustness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::analysis {
namespace {

using cd = std::complex<double>;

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
