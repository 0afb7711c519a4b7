#include "ambra/analysis/generalized_nyquist.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ambra/geometry/numerical_range.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::analysis {
namespace {

using cd = std::complex<double>;

GeneralizedNyquistOptions quick_options() {
  GeneralizedNyquistOptions o;
  o.angles = 180;  // 2° steps: coarser certificates, still certificates
  o.frequency.base_points = 120;
  return o;
}

TEST(GeneralizedNyquist, IsotropicSupportEqualsTheGeneralEigenvalueRoute) {
  // The compressor's L0 = [[P, Q], [−Q, P]]: the 2×2 closed forms of W(P ± iQ) must give the
  // λ_max of the 4×4 Hermitian part to rounding (1e-12 relative to ‖L0‖).
  const models::MachineLoop loop(testing::lantto_compressor(), models::rpm_to_rad_s(50000.0));
  for (double hz : {5.0, 100.0, 980.0, 1040.0}) {
    const Eigen::MatrixXcd l =
        loop.open_loop(cd(0, 2 * std::numbers::pi * hz), models::LoopBreakPoint::kBearingInput);
    ASSERT_TRUE(geometry::is_isotropic(l));
    for (int j = 0; j < 64; ++j) {
      const double theta = 2 * std::numbers::pi * j / 64;
      const cd e = std::polar(1.0, -theta);
      const Eigen::MatrixXcd h = 0.5 * (e * l + (e * l).adjoint());
      const double expected =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(h).eigenvalues().maxCoeff();
      EXPECT_NEAR(numerical_range_support(l, theta), expected, 1e-12 * l.norm()) << hz;
    }
  }
}

TEST(GeneralizedNyquist, CertifiedIntervalNeverClaimsMoreThanTheTruth) {
  // The region method's interval (independent channel gains, 15 % x–y coupling, ±10 % sensors)
  // must lie inside the exact interval of a common factor k·I (a special case of its own
  // uncertainty), and every sampled K_B of the certified box must give a stable closed loop.
  for (double rpm : {0.0, 50000.0}) {
    const GeneralizedNyquistResult r = analyze_generalized_nyquist(
        testing::lantto_compressor(), models::rpm_to_rad_s(rpm), quick_options());
    ASSERT_TRUE(r.nominal_stable);
    ASSERT_TRUE(r.nominal_certified);
    EXPECT_GE(r.robust_gain.lower, r.exact_gain.lower) << rpm;
    EXPECT_LE(r.robust_gain.upper, r.exact_gain.upper) << rpm;
    EXPECT_LT(r.robust_gain.lower, 1.0);
    EXPECT_GT(r.robust_gain.upper, 1.0);
    EXPECT_GT(r.sampled_gain_matrices, 0);
    EXPECT_EQ(r.sampled_unstable, 0) << rpm;
  }
}

TEST(GeneralizedNyquist, WithoutUncertaintyTheRegionsApproachTheExactScalarLimits) {
  // No coupling, exact sensors, real diagonal gains: the only conservatism left is that the
  // gains of the four channels may differ, so the certified interval is inside [0.450, 2.556]
  // (exact k·I at standstill) and, the loop being near normal at the crossovers (Henrici 0.3),
  // not far inside: within 25 % of each end. (The paper: "highly nonconservative".)
  models::AmbMachine m = testing::lantto_compressor();
  m.uncertainty.cross_coupling = 0.0;
  m.uncertainty.sensor_lower = m.uncertainty.sensor_upper = 1.0;
  const GeneralizedNyquistResult r = analyze_generalized_nyquist(m, 0.0, quick_options());
  EXPECT_EQ(r.sampled_unstable, 0);
  EXPECT_GE(r.robust_gain.lower, r.exact_gain.lower);
  EXPECT_LE(r.robust_gain.upper, r.exact_gain.upper);
  EXPECT_LT(r.robust_gain.lower, 1.25 * r.exact_gain.lower);
  EXPECT_GT(r.robust_gain.upper, 0.75 * r.exact_gain.upper);
}

TEST(GeneralizedNyquist, ScaledLoopsPenetrateThePerformanceCircle) {
  // Paper 000 section 4: scaled by 0.7 or by 1.8 the curve goes "clearly inside" the circle of
  // radius 0.5 around −1.
  const GeneralizedNyquistResult r =
      analyze_generalized_nyquist(testing::lantto_compressor(), 0.0, quick_options());
  ASSERT_EQ(r.performance.size(), 3u);
  for (const PerformancePenetration& p : r.performance) EXPECT_GT(p.depth, 0.0) << p.scale;
  EXPECT_GT(r.performance[2].depth, r.performance[0].depth);  // ×1.8 deeper than nominal
}

}  // namespace
}  // namespace ambra::analysis
