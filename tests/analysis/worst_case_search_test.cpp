#include "ambra/analysis/worst_case_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/models/amb_loop.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::analysis {
namespace {

using cd = std::complex<double>;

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

}  // namespace
}  // namespace ambra::analysis
