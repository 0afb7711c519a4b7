#include "ambra/io/enum_names.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ambra::io {
namespace {

// The names are part of the documented formats (docs/output-formats.md): a few of each kind.
TEST(EnumNames, AreTheDocumentedStrings) {
  EXPECT_STREQ(hinf_status_name(lti::HinfNorm::Status::kNotConverged), "not_converged");
  EXPECT_STREQ(dc_gain_status_name(analysis::LtiAnalysis::DcGainStatus::kPoleAtOrigin),
               "pole_at_origin");
  EXPECT_STREQ(loop_status_name(analysis::LtiAnalysis::LoopStatus::kNotWellPosed),
               "not_well_posed");
  EXPECT_STREQ(whirl_name(analysis::Whirl::kNotOscillatory), "real");
  EXPECT_STREQ(whirl_name(analysis::Whirl::kDegenerate), "degenerate");
  EXPECT_STREQ(nyquist_status_name(analysis::NyquistStatus::kClosedLoopPoleOnAxis),
               "closed_loop_pole_on_axis");
  EXPECT_STREQ(scaling_status_name(analysis::DominanceScaling::Status::kPerronVector),
               "perron_vector");
  EXPECT_STREQ(peak_status_name(analysis::GridPeak::Status::kNoData), "no_data");
  EXPECT_STREQ(sensitivity_status_name(analysis::LoopSensitivities::Status::kSingular), "singular");
  EXPECT_STREQ(synthesis_status_name(synthesis::HinfSynthesisResult::Status::kNoAdmissibleGamma),
               "no_admissible_gamma");
  EXPECT_STREQ(configuration_name(synthesis::BearingConfiguration::kSelfSensing), "CM");
  EXPECT_STREQ(target_name(synthesis::SynthesisTarget::kComplementary), "T");
  EXPECT_STREQ(verdict_name(simulation::Verdict::kLimitCycle), "limit_cycle");
  EXPECT_STREQ(integration_status_name(simulation::IntegrationStatus::kNonFinite), "non_finite");
  EXPECT_STREQ(actuator_name(simulation::ActuatorModel::kLinear), "linear");
  EXPECT_STREQ(timing_name(simulation::ControllerTiming::kSampled), "sampled");
  EXPECT_STREQ(block_kind_name(models::ControllerBlockKind{models::NotchBlock{}}), "notch");
  EXPECT_STREQ(verdict_level_name(VerdictItem::Level::kInformation), "information");
  EXPECT_STREQ(gain_interval_status_name(analysis::GainInterval::Status::kNotReached),
               "not_reached");
  EXPECT_STREQ(gain_interval_status_name(analysis::GainInterval::Status::kNominalNotStable),
               "nominal_not_stable");
}

TEST(EnumNames, OperatingPointStatus) {
  EXPECT_STREQ(operating_point_status_name(models::OperatingPointStatus::kFound), "found");
  EXPECT_STREQ(operating_point_status_name(models::OperatingPointStatus::kExceedsCurrentLimit),
               "exceeds_current_limit");
  EXPECT_STREQ(operating_point_status_name(models::OperatingPointStatus::kIterationLimit),
               "iteration_limit");
}

}  // namespace
}  // namespace ambra::io
