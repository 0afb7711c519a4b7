#include "ambra/analysis/machine_poles.hpp"

#include <gtest/gtest.h>

#include <algorithm>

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
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["points"].size(), 11u);
  EXPECT_TRUE(j["stable_over_range"].get<bool>());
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

TEST(MachinePoles, BadOptionsThrow) {
  CampbellOptions options;
  options.speeds = 1;
  EXPECT_THROW(sweep_campbell(testing::lantto_compressor(), options), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::analysis
