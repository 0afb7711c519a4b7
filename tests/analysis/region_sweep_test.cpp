#include "ambra/analysis/region_sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "ambra/lti/frequency_grid.hpp"
#include "ambra/models/amb_loop.hpp"
#include "ambra/numerics/constants.hpp"
#include "support/lantto_compressor.hpp"
#include "support/random_matrix.hpp"

namespace ambra::analysis {
namespace {

using cd = std::complex<double>;
using numerics::kPi;

// Both routes solve systems with Z(s) (norm ~4e7, condition up to ~1e6 near the rigid-body
// poles) and a Hermitian eigenproblem: 1e-10 relative to the largest support value is far above
// their rounding and far below anything a plot or a margin could show.
constexpr double kAgreement = 1e-10;

std::vector<double> test_grid() { return lti::log_grid(2 * kPi * 1.0, 2 * kPi * 2000.0, 150); }

double scale_of(const RegionSweep& s, std::size_t f) {
  double m = 0.0;
  for (int k = 0; k < 2 * s.angles; ++k) m = std::max(m, std::abs(s.support[f * 2 * s.angles + k]));
  return m;
}

TEST(RegionSweep, TangentsAreTheExtremeEigenvaluesOfTheHermitianParts) {
  // Independent route: the 4×4 L0 of the block path and Eigen's Hermitian eigensolver, at the
  // paper's directions α_j = −90° + 9°·j.
  for (double rpm : {0.0, 50000.0}) {
    const double speed = models::rpm_to_rad_s(rpm);
    const models::MachineLoop loop(testing::lantto_compressor(), speed);
    const std::vector<double> grid = test_grid();
    const RegionSweep s = sweep_fixed_angle_regions(testing::lantto_compressor(), speed, grid);
    ASSERT_TRUE(s.isotropic);
    ASSERT_EQ(s.angles, 20);
    for (std::size_t f = 0; f < grid.size(); ++f) {
      const Eigen::MatrixXcd l =
          loop.open_loop(cd(0, grid[f]), models::LoopBreakPoint::kBearingInput);
      for (int j = 0; j < 20; ++j) {
        const cd e = std::polar(1.0, -kPi * (-0.5 + j / 20.0));
        const Eigen::VectorXd lambda =
            Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(0.5 * (e * l + (e * l).adjoint()))
                .eigenvalues();
        const double tol = kAgreement * scale_of(s, f);
        EXPECT_NEAR(s.support[f * 40 + j], lambda(3), tol) << rpm << " " << f << " " << j;
        EXPECT_NEAR(s.support[f * 40 + 20 + j], -lambda(0), tol) << rpm << " " << f << " " << j;
      }
    }
  }
}

TEST(RegionSweep, IsotropicSplitGivesTheSameBoundaryAsThe4x4Route) {
  RegionSweepOptions direct;
  direct.exploit_isotropy = false;
  for (double rpm : {0.0, 50000.0}) {
    const double speed = models::rpm_to_rad_s(rpm);
    const RegionSweep fast =
        sweep_fixed_angle_regions(testing::lantto_compressor(), speed, test_grid());
    const RegionSweep slow =
        sweep_fixed_angle_regions(testing::lantto_compressor(), speed, test_grid(), direct);
    ASSERT_FALSE(slow.isotropic);
    for (std::size_t f = 0; f < fast.frequency_hz.size(); ++f) {
      const double tol = kAgreement * scale_of(fast, f);
      for (int k = 0; k < 40; ++k) {
        EXPECT_NEAR(fast.support[f * 40 + k], slow.support[f * 40 + k], tol);
        // The extreme eigenvalues of these loops are simple (or, at standstill, doubled with
        // identical halves), so the boundary points are unique.
        EXPECT_LT(std::abs(fast.boundary[f * 40 + k] - slow.boundary[f * 40 + k]),
                  1e-8 * scale_of(fast, f))
            << rpm << " " << f << " " << k;
      }
      EXPECT_EQ(fast.real_axis[f].meets, slow.real_axis[f].meets);
      if (fast.real_axis[f].meets && slow.real_axis[f].meets) {
        EXPECT_NEAR(fast.real_axis[f].lower, slow.real_axis[f].lower, 1e-8 * scale_of(fast, f));
        EXPECT_NEAR(fast.real_axis[f].upper, slow.real_axis[f].upper, 1e-8 * scale_of(fast, f));
      }
    }
  }
}

TEST(RegionSweep, BoundaryPointsLieInTheRegionAndSamplesInsideTheTangents) {
  // Membership by the support function of W itself at 3 600 directions (a point z is in the
  // compact convex W iff Re(e^{−iθ}z) ≤ h_W(θ) for all θ), and 20 000 random Rayleigh quotients
  // xᴴL0x/xᴴx never beyond the 40 tangent lines. Tolerance: the same 1e-10 relative.
  std::mt19937 gen(5);
  const double speed = models::rpm_to_rad_s(50000.0);
  const models::MachineLoop loop(testing::lantto_compressor(), speed);
  const std::vector<double> omega{2 * kPi * 12.0, 2 * kPi * 215.0, 2 * kPi * 1030.0};
  const RegionSweep s = sweep_fixed_angle_regions(testing::lantto_compressor(), speed, omega);
  for (std::size_t f = 0; f < omega.size(); ++f) {
    const Eigen::MatrixXcd l =
        loop.open_loop(cd(0, omega[f]), models::LoopBreakPoint::kBearingInput);
    const double tol = kAgreement * scale_of(s, f);
    for (int k = 0; k < 3600; ++k) {
      const cd e = std::polar(1.0, -2 * kPi * k / 3600.0);
      const double h = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(
                           0.5 * (e * l + (e * l).adjoint()), Eigen::EigenvaluesOnly)
                           .eigenvalues()
                           .maxCoeff();
      for (int p = 0; p < 40; ++p) EXPECT_LE((e * s.boundary[f * 40 + p]).real(), h + tol);
    }
    for (int n = 0; n < 20000; ++n) {
      const Eigen::VectorXcd x = testing::random_complex_matrix(gen, 4).col(0);
      const cd z = x.dot(l * x) / x.squaredNorm();
      for (int j = 0; j < 20; ++j) {
        const cd e = std::polar(1.0, -kPi * (-0.5 + j / 20.0));
        EXPECT_LE((e * z).real(), s.support[f * 40 + j] + tol);
        EXPECT_LE(-(e * z).real(), s.support[f * 40 + 20 + j] + tol);
      }
    }
  }
}

// Whether z is inside (or on, to tol) the counter-clockwise convex polygon.
bool inside_polygon(const std::vector<cd>& poly, cd z, double tol) {
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const cd a = poly[k], b = poly[(k + 1) % poly.size()];
    if (std::abs(b - a) == 0.0) continue;
    if ((std::conj(b - a) * (z - a)).imag() / std::abs(b - a) < -tol) return false;
  }
  return true;
}

TEST(RegionSweep, RealAxisCutIsWhereThePolygonEntersAndLeavesTheAxis) {
  // Checked by a different construction: the interior test of a convex polygon. Inside the cut
  // the real axis is in the polygon; a little beyond either end it is not.
  for (double rpm : {0.0, 50000.0}) {
    const RegionSweep s = sweep_fixed_angle_regions(testing::lantto_compressor(),
                                                    models::rpm_to_rad_s(rpm), test_grid());
    int meets = 0, negative = 0;
    for (std::size_t f = 0; f < s.frequency_hz.size(); ++f) {
      const std::vector<cd> poly(s.boundary.begin() + static_cast<long>(f * 40),
                                 s.boundary.begin() + static_cast<long>(f * 40 + 40));
      const double size = scale_of(s, f);
      const RealAxisCut& c = s.real_axis[f];
      if (!c.meets) {
        for (int k = 0; k <= 200; ++k) {
          EXPECT_FALSE(inside_polygon(poly, cd(-size + 2 * size * k / 200.0, 0.0), -1e-9 * size));
        }
        continue;
      }
      ++meets;
      if (c.cuts_negative_axis()) ++negative;
      const double width = c.upper - c.lower;
      for (int k = 0; k <= 20; ++k) {
        EXPECT_TRUE(inside_polygon(poly, cd(c.lower + width * k / 20.0, 0.0), 1e-9 * size));
      }
      EXPECT_FALSE(inside_polygon(poly, cd(c.lower - 1e-6 * size, 0.0), 0.0));
      EXPECT_FALSE(inside_polygon(poly, cd(c.upper + 1e-6 * size, 0.0), 0.0));
    }
    EXPECT_GT(meets, 0);
    EXPECT_GT(negative, 0);  // the regions do cross the negative real axis (phase crossovers)
  }
}

TEST(RegionSweep, UnequalSensorGainsTakeTheGeneralRoute) {
  models::AmbMachine m = testing::lantto_compressor();
  m.sensor_gains[0] = 1.1;  // x of plane A only: L0 is no longer [[P, Q], [−Q, P]]
  const std::vector<double> omega{2 * kPi * 30.0, 2 * kPi * 500.0};
  const RegionSweep s = sweep_fixed_angle_regions(m, 0.0, omega);
  EXPECT_FALSE(s.isotropic);
  const models::MachineLoop loop(m, 0.0);
  for (std::size_t f = 0; f < omega.size(); ++f) {
    const Eigen::MatrixXcd l =
        loop.open_loop(cd(0, omega[f]), models::LoopBreakPoint::kBearingInput);
    for (int j = 0; j < 20; ++j) {
      const cd e = std::polar(1.0, -kPi * (-0.5 + j / 20.0));
      const double top = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(
                             0.5 * (e * l + (e * l).adjoint()), Eigen::EigenvaluesOnly)
                             .eigenvalues()
                             .maxCoeff();
      EXPECT_NEAR(s.support[f * 40 + j], top, kAgreement * scale_of(s, f));
    }
  }
}

TEST(RegionSweep, BadRequestsAreRejected) {
  const models::AmbMachine m = testing::lantto_compressor();
  RegionSweepOptions one;
  one.angles = 1;
  EXPECT_THROW(sweep_fixed_angle_regions(m, 0.0, {10.0}, one), std::invalid_argument);
  EXPECT_THROW(sweep_fixed_angle_regions(m, 0.0, {0.0}), std::invalid_argument);
  EXPECT_THROW(sweep_fixed_angle_regions(m, 0.0, {-1.0}), std::invalid_argument);
  EXPECT_THROW(sweep_fixed_angle_regions(m, 0.0, {std::nan("")}), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::analysis
