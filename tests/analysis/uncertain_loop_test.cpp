#include "ambra/analysis/uncertain_loop.hpp"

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

}  // namespace
}  // namespace ambra::analysis
