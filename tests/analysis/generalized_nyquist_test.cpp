#include "ambra/analysis/generalized_nyquist.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "ambra/geometry/numerical_range.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/amb_loop.hpp"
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
      EXPECT_NEAR(geometry::numerical_range_support(l, theta), expected, 1e-12 * l.norm()) << hz;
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
  // gains of the four channels may differ. The certificate must lie inside the exact k·I
  // interval [0.450, 2.556] at standstill and, as the paper claims ("highly nonconservative"),
  // reach it: measured within 0.05 % at both ends (docs/generalized-nyquist.md); 0.5 % is
  // asserted, which a grid-only certificate or a lost refinement would miss at the upper end.
  models::AmbMachine m = testing::lantto_compressor();
  m.uncertainty.cross_coupling = 0.0;
  m.uncertainty.gains.sensor_lower = m.uncertainty.gains.sensor_upper = 1.0;
  const GeneralizedNyquistResult r = analyze_generalized_nyquist(m, 0.0, quick_options());
  EXPECT_EQ(r.sampled_unstable, 0);
  EXPECT_GE(r.robust_gain.lower, r.exact_gain.lower);
  EXPECT_LE(r.robust_gain.upper, r.exact_gain.upper);
  EXPECT_LT(r.robust_gain.lower, 1.005 * r.exact_gain.lower);
  EXPECT_GT(r.robust_gain.upper, 0.995 * r.exact_gain.upper);
}

TEST(GeneralizedNyquist, PaperUncertaintyReproducesTheFiftyPercentDecrease) {
  // The paper's set for Figure 4: real diagonal gains, sensors ±10 %. The certified decrease is
  // the exact k·I limit divided by the worst sensor factor, 0.44996/0.9 = 0.49996: "tolerates a
  // 50 % decrease (measured: exactly 50 %)". Checked to 0.1 %.
  models::AmbMachine m = testing::lantto_compressor();
  m.uncertainty.cross_coupling = 0.0;
  const GeneralizedNyquistResult r = analyze_generalized_nyquist(m, 0.0, quick_options());
  EXPECT_NEAR(r.robust_gain.lower, r.exact_gain.lower / 0.9, 1e-3 * r.robust_gain.lower);
  EXPECT_NEAR(r.robust_gain.lower, 0.5, 1e-3);
  EXPECT_EQ(r.sampled_unstable, 0);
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

// Support of a polygon: max over its vertices.
double polygon_support(const std::vector<cd>& vertices, double theta) {
  double h = -std::numeric_limits<double>::infinity();
  for (const cd& z : vertices) h = std::max(h, (std::polar(1.0, -theta) * z).real());
  return h;
}

TEST(GeneralizedNyquist, StructuredRegionsAgreeWithDenseSamplingOfTheScaling) {
  // The structured regions minimize over d ∈ [0.1, 10] exactly (golden section on a quasiconvex
  // function); the same regions with an explicit list of 20 001 log-spaced d must contain them
  // (a finite list can only do worse) and be no more than a sampling error larger. The minimum
  // over d can be a kink between two branches, where a list with steps Δt in ln d misses it by
  // up to |dh/dt|·Δt/2 ≤ size·1.2e-4 (Δt = 2.3e-4, |dh/dt| ≤ the region's size): 2e-4 of the
  // size is asserted.
  GeneralizedNyquistOptions exact = quick_options();
  exact.structured = true;
  exact.compare_with_eigenvalues = false;
  exact.region_frequencies_hz = {850.0, 960.0, 975.0, 990.0, 1040.0};
  GeneralizedNyquistOptions dense = exact;
  for (int i = 0; i <= 20000; ++i) dense.scalings.push_back(std::pow(10.0, -1.0 + i / 10000.0));
  const double speed = models::rpm_to_rad_s(50000.0);
  const GeneralizedNyquistResult a =
      analyze_generalized_nyquist(testing::lantto_compressor(), speed, exact);
  const GeneralizedNyquistResult b =
      analyze_generalized_nyquist(testing::lantto_compressor(), speed, dense);
  ASSERT_EQ(a.regions.size(), 5u);
  ASSERT_EQ(b.regions.size(), 5u);
  // And an unstructured region is never smaller than the structured one (d = 1 is allowed).
  GeneralizedNyquistOptions plain = exact;
  plain.structured = false;
  const GeneralizedNyquistResult c =
      analyze_generalized_nyquist(testing::lantto_compressor(), speed, plain);
  for (std::size_t k = 0; k < a.regions.size(); ++k) {
    ASSERT_TRUE(a.regions[k].structured);
    double size = 0.0;
    for (const cd& z : b.regions[k].vertices) size = std::max(size, std::abs(z));
    for (int j = 0; j < 720; ++j) {
      const double theta = 2 * std::numbers::pi * j / 720;
      const double ha = polygon_support(a.regions[k].vertices, theta);
      const double hb = polygon_support(b.regions[k].vertices, theta);
      const double hc = polygon_support(c.regions[k].vertices, theta);
      // The drawn polygons drop vertices within 1e-5 of the region's size from the chord of
      // their neighbours, which moves a support value by at most that: 2e-5 of the size.
      EXPECT_LE(ha, hb + 2e-5 * size) << a.regions[k].frequency_hz << " Hz, " << j;
      EXPECT_GE(ha, hb - 2e-4 * size) << a.regions[k].frequency_hz << " Hz, " << j;
      EXPECT_LE(ha, hc + 2e-5 * size) << a.regions[k].frequency_hz << " Hz, " << j;
    }
  }
}

TEST(GeneralizedNyquist, InteriorSensorGainsStayInsideTheCornerHull) {
  // The paper's argument, checked on the compressor: for K_S anywhere in the box (k11 = k33,
  // k22 = k44 ∈ [0.9, 1.1]) W(L0(K_S)) lies in the hull of the four corner regions, i.e. its
  // support never exceeds the corners' maximum. 100 random interior K_S at 6 frequencies and 90
  // angles; tolerance 1e-10 of ‖L0‖ (the rounding of two Z(s) solves).
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> gain(0.9, 1.1);
  const models::AmbMachine nominal = testing::lantto_compressor();
  const double speed = models::rpm_to_rad_s(50000.0);
  std::vector<models::MachineLoop> corners;
  for (double ga : {0.9, 1.1}) {
    for (double gb : {0.9, 1.1}) {
      models::AmbMachine m = nominal;
      m.sensor_gains = {ga, gb, ga, gb};
      corners.emplace_back(m, speed);
    }
  }
  int tight = 0;
  for (int n = 0; n < 100; ++n) {
    models::AmbMachine m = nominal;
    const double ga = gain(gen), gb = gain(gen);
    m.sensor_gains = {ga, gb, ga, gb};
    const models::MachineLoop loop(m, speed);
    for (double hz : {3.0, 20.0, 120.0, 215.0, 600.0, 1030.0}) {
      const cd s(0, 2 * std::numbers::pi * hz);
      const Eigen::MatrixXcd l = loop.open_loop(s, models::LoopBreakPoint::kBearingInput);
      for (int j = 0; j < 90; ++j) {
        const double theta = 2 * std::numbers::pi * j / 90;
        double hull = -std::numeric_limits<double>::infinity();
        for (const auto& c : corners) {
          hull = std::max(hull, geometry::numerical_range_support(
                                    c.open_loop(s, models::LoopBreakPoint::kBearingInput), theta));
        }
        const double h = geometry::numerical_range_support(l, theta);
        EXPECT_LE(h, hull + 1e-10 * l.norm()) << hz << " Hz, K_S (" << ga << ", " << gb << ")";
        if (h > hull - 0.02 * l.norm()) ++tight;
      }
    }
  }
  EXPECT_GT(tight, 0);  // and the hull is not loose everywhere: interiors come near it
}

double distance_to_polygon(cd p, const std::vector<cd>& poly) {
  bool inside = true;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const cd a = poly[k], b = poly[(k + 1) % poly.size()];
    const cd ab = b - a;
    if ((std::conj(ab) * (p - a)).imag() < 0.0) inside = false;
    const double t = std::norm(ab) > 0.0
                         ? std::clamp((std::conj(ab) * (p - a)).real() / std::norm(ab), 0.0, 1.0)
                         : 0.0;
    best = std::min(best, std::abs(p - (a + t * ab)));
  }
  return inside ? 0.0 : best;
}

TEST(GeneralizedNyquist, PerformancePenetrationMatchesThePolygonDistance) {
  // Independent route: the region polygons at every grid frequency, scaled by s, and the
  // Euclidean distance from −1 to each (edges and vertices). The drawn polygon is the outer one
  // (half-planes at the 2° grid angles), so its distance is at most the true one, which the
  // diagram reports (refined between the grid angles): the diagram's depth is at most the
  // polygon's, up to the 1e-5·size polygon simplification (sizes ≤ 2 here: 1e-4 allowed), and at
  // least the polygon's minus the overshoot of its vertices beyond the region, ≤ size·(1/cos 1° −
  // 1) ≈ 3e-4: 1e-3 is asserted.
  GeneralizedNyquistOptions o = quick_options();
  o.compare_with_eigenvalues = false;
  const GeneralizedNyquistResult grid =
      analyze_generalized_nyquist(testing::lantto_compressor(), 0.0, o);
  o.region_frequencies_hz = grid.frequency_hz;
  const GeneralizedNyquistResult r =
      analyze_generalized_nyquist(testing::lantto_compressor(), 0.0, o);
  ASSERT_EQ(r.regions.size(), grid.frequency_hz.size());
  for (const PerformancePenetration& p : r.performance) {
    double closest = std::numeric_limits<double>::infinity();
    double where = 0.0;
    for (const RegionPolygon& region : r.regions) {
      std::vector<cd> scaled;
      for (const cd& z : region.vertices) scaled.push_back(p.scale * z);
      const double d = distance_to_polygon(cd(-1.0, 0.0), scaled);
      if (d < closest) {
        closest = d;
        where = region.frequency_hz;
      }
    }
    const double depth = testing::lantto_compressor().uncertainty.performance_radius - closest;
    EXPECT_LE(p.depth, depth + 1e-4) << p.scale;
    EXPECT_GE(p.depth, depth - 1e-3) << p.scale;
    EXPECT_NEAR(p.frequency_hz, where, 0.05 * where) << p.scale;
  }
}

TEST(GeneralizedNyquist, AnisotropicSensorsTakeTheGeneralRouteAndStaySafe) {
  // x and y sensors of plane A differ by 4 %: no isotropic split, the 4×4 route throughout. The
  // certificate must still sit inside the exact k·I interval and the sampled K_B be stable.
  models::AmbMachine m = testing::lantto_compressor();
  m.sensor_gains[0] = 1.04;
  const GeneralizedNyquistResult r = analyze_generalized_nyquist(m, 0.0, quick_options());
  ASSERT_TRUE(r.nominal_certified);
  EXPECT_GE(r.robust_gain.lower, r.exact_gain.lower);
  EXPECT_LE(r.robust_gain.upper, r.exact_gain.upper);
  EXPECT_EQ(r.sampled_unstable, 0);
}

TEST(GeneralizedNyquist, MarginsAreConvergedInTheAngleGrid) {
  // Certificates and circle distances are refined between the grid angles, so the margins do
  // not depend on the grid: the default 180 and 5 760 angles agree to the margins' 1e-6
  // relative tolerance (the bisections stop at 1e-7; a grid-only certificate moved by 2e-4
  // between 360 and 5 760).
  GeneralizedNyquistOptions coarse = quick_options();
  coarse.angles = GeneralizedNyquistOptions{}.angles;
  coarse.structured = true;
  coarse.compare_with_eigenvalues = false;
  GeneralizedNyquistOptions fine = coarse;
  fine.angles = 5760;
  const double speed = models::rpm_to_rad_s(50000.0);
  const GeneralizedNyquistResult a =
      analyze_generalized_nyquist(testing::lantto_compressor(), speed, coarse);
  const GeneralizedNyquistResult b =
      analyze_generalized_nyquist(testing::lantto_compressor(), speed, fine);
  EXPECT_NEAR(a.robust_gain.lower, b.robust_gain.lower, 1e-6 * b.robust_gain.lower);
  EXPECT_NEAR(a.robust_gain.upper, b.robust_gain.upper, 1e-6 * b.robust_gain.upper);
  EXPECT_NEAR(a.robust_phase_deg, b.robust_phase_deg, 1e-6 * b.robust_phase_deg);
  ASSERT_EQ(a.performance.size(), b.performance.size());
  for (std::size_t k = 0; k < a.performance.size(); ++k) {
    EXPECT_NEAR(a.performance[k].depth, b.performance[k].depth, 1e-6);
  }
}

TEST(GeneralizedNyquist, BadScalingsAreRejected) {
  GeneralizedNyquistOptions o = quick_options();
  o.scalings = {1.0, -2.0};
  EXPECT_THROW(analyze_generalized_nyquist(testing::lantto_compressor(), 0.0, o),
               std::invalid_argument);
  o.scalings.clear();
  o.scaling_min = 0.0;
  EXPECT_THROW(analyze_generalized_nyquist(testing::lantto_compressor(), 0.0, o),
               std::invalid_argument);
}

}  // namespace
}  // namespace ambra::analysis

namespace ambra::analysis {
namespace {

// The exact k·I interval against the closed loop's eigenvalues just inside and outside each end
// (1e-5 relative: 100× the bisection's 1e-7).
TEST(GeneralizedNyquist, ExactCommonGainIntervalBracketsTheStabilityBoundary) {
  const models::AmbMachine& m = testing::lantto_compressor();
  for (double rpm : {0.0, 50000.0}) {
    const double speed = models::rpm_to_rad_s(rpm);
    const GainInterval g = exact_common_gain_interval(m, speed);
    const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(4, 4);
    const auto stable = [&](double k) {
      return lti::is_stable(models::closed_loop_state_space(m, speed, k * eye));
    };
    EXPECT_LT(g.lower, 1.0);
    EXPECT_GT(g.upper, 1.0);
    EXPECT_TRUE(stable(g.upper * (1.0 - 1e-5))) << rpm;
    EXPECT_FALSE(stable(g.upper * (1.0 + 1e-5))) << rpm;
    EXPECT_TRUE(stable(g.lower * (1.0 + 1e-5))) << rpm;
    EXPECT_FALSE(stable(g.lower * (1.0 - 1e-5))) << rpm;
  }
}

}  // namespace
}  // namespace ambra::analysis
