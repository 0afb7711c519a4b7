#include "ambra/simulation/gain_study.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "ambra/io/amb_machine_file.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::simulation {
namespace {

using testing::lantto_compressor;

SimulationOptions short_hammer() {
  SimulationOptions o;
  o.duration_s = 0.05;
  o.pulses.push_back({0, 0, 0.05, 5e-4, 0.0});
  return o;
}

// Three short hammer runs at standstill: 0.5 and 1 inside the linear interval, 3 far above its
// upper end (2.56 with the file's values, docs/large-signal.md), so the large-signal limit is
// the last factor before the first run that is not stable; the linear limits are the exact k·I
// intervals of the same loop, the circuit's from the linearization at the centre.
TEST(GainStudy, LimitsComeFromTheRunsAndTheExactIntervals) {
  const models::AmbMachine m = lantto_compressor();
  const GainStudy study = run_gain_study(m, "hammer", short_hammer(), {0.5, 1.0, 3.0});
  ASSERT_EQ(study.runs.size(), 3u);
  EXPECT_EQ(study.runs[0].verdict, Verdict::kStable);
  EXPECT_EQ(study.runs[1].verdict, Verdict::kStable);
  EXPECT_NE(study.runs[2].verdict, Verdict::kStable);
  EXPECT_EQ(study.large_signal_limit, 1.0);
  // At standstill both ends of the run are the same speed: the exact interval there.
  const analysis::GainInterval file = analysis::exact_common_gain_interval(m, 0.0);
  EXPECT_EQ(study.linear_limit_file.upper, file.upper);
  EXPECT_EQ(study.linear_limit_file.lower, file.lower);
  const analysis::GainInterval circuit =
      analysis::exact_common_gain_interval(linearized_at_centre(m), 0.0);
  EXPECT_EQ(study.linear_limit_circuit.upper, circuit.upper);
  EXPECT_EQ(study.linear_limit_circuit.lower, circuit.lower);
  EXPECT_EQ(study.scenario, "hammer");
  EXPECT_FALSE(study.options.progress);
}

// A first run that is not stable leaves the large-signal limit at 0.
TEST(GainStudy, AnUnstableFirstRunGivesLimitZero) {
  const GainStudy study = run_gain_study(lantto_compressor(), "hammer", short_hammer(), {3.0});
  EXPECT_NE(study.runs[0].verdict, Verdict::kStable);
  EXPECT_EQ(study.large_signal_limit, 0.0);
}

TEST(GainStudy, RefusesAnEmptyOrNonPositiveGainList) {
  const models::AmbMachine m = lantto_compressor();
  EXPECT_THROW((void)run_gain_study(m, "hammer", short_hammer(), {}), std::invalid_argument);
  EXPECT_THROW((void)run_gain_study(m, "hammer", short_hammer(), {1.0, 0.0}),
               std::invalid_argument);
  EXPECT_THROW((void)run_gain_study(m, "hammer", short_hammer(), {1.0, -1.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace ambra::simulation
