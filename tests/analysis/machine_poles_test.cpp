#include "ambra/analysis/machine_poles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <vector>

#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/amb_loop.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::analysis {
namespace {

std::vector<ModalPole> bending_poles(const std::vector<ModalPole>& poles) {
  std::vector<ModalPole> out;
  for (const ModalPole& p : poles) {
    if (p.mode_name == "bending" && p.whirl != Whirl::kNotOscillatory) out.push_back(p);
  }
  return out;
}

TEST(MachinePoles, BendingModeSplitsIntoForwardAboveBackwardWithSpeed) {
  const models::AmbMachine m = testing::lantto_compressor();
  // Standstill: the x and y bending poles coincide (isotropic machine), no whirl sense.
  const auto still = bending_poles(closed_loop_modal_poles(m, 0.0));
  ASSERT_EQ(still.size(), 2u);
  EXPECT_EQ(still[0].whirl, Whirl::kDegenerate);
  EXPECT_NEAR(still[0].root.natural_frequency_hz, still[1].root.natural_frequency_hz, 1e-6);
  // Top speed (50 000 1/min): gyroscopic stiffening lifts the forward whirl (G33 > 0) and lowers
  // the backward one; both stay stable (paper 000 section 4). The whirl ratios are ±1 to
  // within the ellipticity the bearings' coupling allows (0.9).
  const auto top = bending_poles(closed_loop_modal_poles(m, models::rpm_to_rad_s(50000.0)));
  ASSERT_EQ(top.size(), 2u);
  const ModalPole& low = top[0];
  const ModalPole& high = top[1];
  EXPECT_EQ(low.whirl, Whirl::kBackward);
  EXPECT_EQ(high.whirl, Whirl::kForward);
  EXPECT_LT(low.whirl_ratio, -0.9);
  EXPECT_GT(high.whirl_ratio, 0.9);
  EXPECT_LT(low.root.natural_frequency_hz, still[0].root.natural_frequency_hz);
  EXPECT_GT(high.root.natural_frequency_hz, still[0].root.natural_frequency_hz);
  EXPECT_GT(*low.root.damping, 0.0);
  EXPECT_GT(*high.root.damping, 0.0);
}

TEST(MachinePoles, ReversingTheSpinSwapsWhirlButNotThePoles) {
  // Ω → −Ω is the mirror y → −y of the same machine: identical poles, opposite whirl senses.
  const models::AmbMachine m = testing::lantto_compressor();
  const double w = models::rpm_to_rad_s(30000.0);
  const auto plus = closed_loop_modal_poles(m, w);
  const auto minus = closed_loop_modal_poles(m, -w);
  ASSERT_EQ(plus.size(), minus.size());
  for (std::size_t i = 0; i < plus.size(); ++i) {
    // Sorted by |λ|; eigenvalues of the two mirrored matrices agree to rounding (1e-9 relative).
    EXPECT_NEAR(std::abs(plus[i].root.value_rad_s - minus[i].root.value_rad_s), 0.0,
                1e-9 * std::max(1.0, std::abs(plus[i].root.value_rad_s)));
    if (plus[i].whirl == Whirl::kForward) {
      EXPECT_EQ(minus[i].whirl, Whirl::kBackward);
    }
  }
}

TEST(MachinePoles, CampbellSweepIsStableWithTheBendingModeLeastDamped) {
  CampbellOptions options;
  options.speeds = 11;
  const CampbellResult r = sweep_campbell(testing::lantto_compressor(), options);
  ASSERT_EQ(r.points.size(), 11u);
  EXPECT_DOUBLE_EQ(r.points.front().speed_rpm, 0.0);
  EXPECT_NEAR(r.points.back().speed_rpm, 50000.0, 1e-9);
  EXPECT_TRUE(r.stable_over_range);
  EXPECT_EQ(r.min_damping_mode, "bending");
  EXPECT_GT(r.min_damping, 0.0);
  EXPECT_LT(r.min_damping, 0.006);  // ζ ≈ 0.003 modal damping, with AMB and speed effects
  for (const CampbellPoint& p : r.points) EXPECT_TRUE(p.stable) << p.speed_rpm;
}

TEST(MachinePoles, CampbellFindsTheSpeedWhereCirculatoryDampingDestabilizes) {
  // A bending mode the bearings neither push nor see (B_b row and C_S column zero, no gyroscopic
  // coupling to tilt), softened to K33 = 5e6 N/m: rotating damping destabilizes its forward
  // whirl once Ω exceeds the whirl frequency ω_f(Ω), the root of M ω² − GΩω − K = 0
  // (M s² + (D − jΩG)s + K − jΩD = 0 at s = jω, Ω = ω). Setting Ω = ω_f gives the closed form
  // Ω* = √(K/(M − G)) = √(5e6/(0.99 − 0.145)) = 2432.5 rad/s = 23 229 1/min. The sweep (steps
  // of 500 1/min) must report the first speed past it; without the circulatory term the
  // mode stays stable at every speed.
  models::AmbMachine m = testing::lantto_compressor();
  m.rotor.stiffness(2, 2) = 5e6;
  m.rotor.bearing_input.row(2).setZero();
  m.rotor.sensor_output.col(2).setZero();
  m.rotor.gyroscopic(1, 2) = m.rotor.gyroscopic(2, 1) = 0.0;
  const double critical_rpm = models::rad_s_to_rpm(std::sqrt(5e6 / (0.99 - 0.145)));
  EXPECT_NEAR(critical_rpm, 23229.0, 1.0);
  CampbellOptions options;
  options.speeds = 101;
  const CampbellResult with = sweep_campbell(m, options);
  EXPECT_FALSE(with.stable_over_range);
  EXPECT_GT(with.first_unstable_speed_rpm, critical_rpm);
  EXPECT_LE(with.first_unstable_speed_rpm, critical_rpm + 500.0);
  m.rotor.circulatory_damping = false;
  EXPECT_TRUE(sweep_campbell(m, options).stable_over_range);
}

// The verdict of each Campbell point in three states. The compressor: stable at every speed.
// Its bending mode cut off from the bearings with its stiffness removed (K33 = 0, no circulatory
// term): M s² + D s = 0 has the exact root s = 0 at every speed, which rounding puts a few ε·‖A‖
// off the axis, either side: marginal, never stable, never unstable. The softened mode of the
// test above: unstable past its critical speed.
TEST(MachinePoles, CampbellPointsCarryStableMarginalOrUnstable) {
  CampbellOptions options;
  options.speeds = 5;
  for (const CampbellPoint& p : sweep_campbell(testing::lantto_compressor(), options).points) {
    EXPECT_EQ(p.stability, lti::StabilityVerdict::kStable) << p.speed_rpm;
  }
  models::AmbMachine m = testing::lantto_compressor();
  m.rotor.bearing_input.row(2).setZero();
  m.rotor.sensor_output.col(2).setZero();
  m.rotor.gyroscopic(1, 2) = m.rotor.gyroscopic(2, 1) = 0.0;
  m.rotor.circulatory_damping = false;
  m.rotor.stiffness(2, 2) = 0.0;
  const CampbellResult free_mode = sweep_campbell(m, options);
  EXPECT_FALSE(free_mode.stable_over_range);
  for (const CampbellPoint& p : free_mode.points) {
    EXPECT_EQ(p.stability, lti::StabilityVerdict::kMarginal) << p.speed_rpm;
    EXPECT_FALSE(p.stable);
    // The pole at the origin is listed (every pole that is not stable is).
    EXPECT_TRUE(std::any_of(p.poles.begin(), p.poles.end(), [](const ModalPole& q) {
      return std::abs(q.root.value_rad_s) < 1e-6;
    })) << p.speed_rpm;
  }
  m.rotor.stiffness(2, 2) = 5e6;
  m.rotor.circulatory_damping = true;
  options.speeds = 3;  // 0, 25 000 and 50 000 1/min: the critical speed is 23 229 1/min
  const CampbellResult softened = sweep_campbell(m, options);
  EXPECT_EQ(softened.points[0].stability, lti::StabilityVerdict::kStable);
  EXPECT_EQ(softened.points[1].stability, lti::StabilityVerdict::kUnstable);
  EXPECT_EQ(softened.points[2].stability, lti::StabilityVerdict::kUnstable);
}

// The rows account for every closed-loop eigenvalue: a row with Im > 0 stands for a conjugate
// pair, a real row for one eigenvalue, and each eigenvalue of the state-space closed loop (an
// independent eigensolver, lti::poles) is matched by a row to 1e-6 relative (both are the same
// matrix's eigenvalues; rounding of the balanced vs unbalanced problems is ~1e-10). At
// standstill the compressor has a double real pole (−12.3813, the two axes alike) that must
// appear twice.
TEST(MachinePoles, RowsAccountForEveryEigenvalue) {
  const models::AmbMachine m = testing::lantto_compressor();
  for (double rpm : {0.0, 50000.0}) {
    const double speed = models::rpm_to_rad_s(rpm);
    const std::vector<ModalPole> rows = closed_loop_modal_poles(m, speed);
    const std::vector<std::complex<double>> eigenvalues =
        lti::poles(models::closed_loop_state_space(m, speed));
    std::vector<std::complex<double>> listed;
    for (const ModalPole& p : rows) {
      listed.push_back(p.root.value_rad_s);
      if (p.root.value_rad_s.imag() > 0.0) listed.push_back(std::conj(p.root.value_rad_s));
    }
    ASSERT_EQ(listed.size(), eigenvalues.size()) << rpm << " 1/min";
    std::vector<bool> used(listed.size(), false);
    for (const std::complex<double>& e : eigenvalues) {
      std::size_t best = listed.size();
      for (std::size_t k = 0; k < listed.size(); ++k) {
        if (used[k]) continue;
        if (best == listed.size() || std::abs(listed[k] - e) < std::abs(listed[best] - e)) best = k;
      }
      ASSERT_LT(best, listed.size());
      EXPECT_LE(std::abs(listed[best] - e), 1e-6 * std::max(1.0, std::abs(e))) << rpm << " " << e;
      used[best] = true;
    }
  }
}

TEST(MachinePoles, BadOptionsThrow) {
  for (const auto& change : std::vector<void (*)(CampbellOptions&)>{
           [](CampbellOptions& o) { o.speeds = 1; }, [](CampbellOptions& o) { o.speeds = 100'001; },
           [](CampbellOptions& o) { o.max_speed_rad_s = -1.0; },
           [](CampbellOptions& o) { o.max_frequency_hz = 0.0; }}) {
    CampbellOptions options;
    change(options);
    EXPECT_THROW(options.validate(), std::invalid_argument);
    EXPECT_THROW(sweep_campbell(testing::lantto_compressor(), options), std::invalid_argument);
  }
}

}  // namespace
}  // namespace ambra::analysis
