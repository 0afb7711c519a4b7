#include "ambra/analysis/machine_stability.hpp"

#include <gtest/gtest.h>

#include "support/lantto_compressor.hpp"

namespace ambra::analysis {
namespace {

TEST(MachineStability, NominalCompressorIsStableByPolesAndByNyquist) {
  const models::AmbMachine m = testing::lantto_compressor();
  for (double rpm : {0.0, 50000.0}) {
    for (auto at : {models::LoopBreakPoint::kBearingInput, models::LoopBreakPoint::kSensorOutput}) {
      MachineStabilityOptions options;
      options.break_point = at;
      const MachineStability r = analyze_machine_stability(m, models::rpm_to_rad_s(rpm), options);
      // Four open-loop RHP poles: translation and tilt in x and y (k_p); the controller's four
      // integrators sit on the axis and are indented around.
      EXPECT_EQ(r.open_loop_rhp_poles, 4) << rpm;
      EXPECT_EQ(r.nyquist.open_loop_rhp_poles, 4) << rpm;
      EXPECT_EQ(r.nyquist.open_loop_axis_poles, 4) << rpm;
      EXPECT_TRUE(r.closed_loop_stable) << rpm;
      EXPECT_EQ(r.nyquist.status, NyquistStatus::kOk);
      EXPECT_EQ(r.nyquist.encirclements_ccw, 4);
      EXPECT_TRUE(r.nyquist_consistent);
      EXPECT_EQ(r.least_damped.mode_name, "bending");
    }
  }
}

// Scaling every bearing's current stiffness by k is the paper's experiment of "dropping the
// controller gain": for each k the Nyquist count of closed-loop RHP poles must equal the
// eigenvalue count, stable or not.
TEST(MachineStability, NyquistAgreesWithEigenvaluesWhenTheGainIsScaled) {
  int unstable_cases = 0;
  for (double k : {0.2, 0.4, 0.5, 0.6, 1.0, 1.8, 2.2, 3.0, 5.0}) {
    models::AmbMachine m = testing::lantto_compressor();
    for (models::RadialBearing& b : m.bearings) b.current_stiffness_n_per_a *= k;
    for (double rpm : {0.0, 50000.0}) {
      const MachineStability r = analyze_machine_stability(m, models::rpm_to_rad_s(rpm));
      ASSERT_EQ(r.nyquist.status, NyquistStatus::kOk) << "k = " << k << ", " << rpm;
      EXPECT_EQ(r.nyquist.closed_loop_rhp_poles, r.closed_loop_rhp_poles)
          << "k = " << k << ", " << rpm << " rpm";
      unstable_cases += r.closed_loop_stable ? 0 : 1;
    }
  }
  EXPECT_GT(unstable_cases, 0);  // the range reaches instability, so both outcomes are tested
}

}  // namespace
}  // namespace ambra::analysis
