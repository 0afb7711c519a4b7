#include "ambra/analysis/mu_sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/models/amb_loop.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::analysis {
namespace {

using cd = std::complex<double>;

// One μ sweep at top speed, where the compressor's file set is not robustly stable, on a coarse
// grid. Three independent answers must agree with it: the lower bound never exceeds the upper
// bound (two different computations, to the bisection's 1e-9 of each other); the lower bound's
// perturbation, put back into the machine, gives a closed-loop eigenvalue on the imaginary axis
// at the peak frequency (eigenvalues of the 40-state closed loop, 1e-6 relative as in
// robustness_test); and complex μ, over a superset of the real perturbations, is at least mixed
// μ (its upper bound to the two bounds' relative tolerances, 2e-2 at the grid points).
TEST(MuSweep, BoundsBracketAndTheLowerBoundIsADestabilizingMember) {
  const models::AmbMachine machine = testing::lantto_compressor();
  MuSweepOptions o;
  o.frequency.base_points = 60;
  o.lower_bound_points = 2;
  o.peak_refinements = 4;
  const MuSweep mixed = sweep_structured_singular_value(machine, machine.max_speed_rad_s,
                                                        machine.uncertainty.gains, o);
  ASSERT_TRUE(mixed.centre_stable);
  ASSERT_FALSE(mixed.points.empty());
  for (const MuFrequencyPoint& p : mixed.points) {
    EXPECT_LE(p.lower, p.upper * (1.0 + 1e-9)) << p.frequency_hz << " Hz";
  }
  EXPECT_GT(mixed.peak_lower, 0.0);
  EXPECT_EQ(mixed.margin, 1.0 / mixed.peak_upper);
  const double w = 2.0 * std::numbers::pi * mixed.peak_lower_frequency_hz;
  EXPECT_NEAR(mixed.destabilizing_pole.real(), 0.0, 1e-6 * w);
  EXPECT_NEAR(mixed.destabilizing_pole.imag(), w, 1e-6 * w);

  o.mixed = false;
  const MuSweep complex = sweep_structured_singular_value(machine, machine.max_speed_rad_s,
                                                          machine.uncertainty.gains, o);
  EXPECT_GE(complex.peak_upper, mixed.peak_upper * (1.0 - 2e-2));
  EXPECT_EQ(complex.destabilizing.size(), 0);
}

// A bad option is refused before any work, naming the field.
TEST(MuSweep, OptionsAreValidated) {
  MuSweepOptions o;
  o.grid_relative_tolerance = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.lower_bound_points = -1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::analysis
