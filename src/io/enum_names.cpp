#include "ambra/io/enum_names.hpp"

#include <variant>

#include "ambra/numerics/overloaded.hpp"

namespace ambra::io {

using numerics::Overloaded;

const char* stability_verdict_name(lti::StabilityVerdict verdict) {
  switch (verdict) {
    case lti::StabilityVerdict::kStable:
      return "stable";
    case lti::StabilityVerdict::kMarginal:
      return "marginal";
    case lti::StabilityVerdict::kUnstable:
      return "unstable";
  }
  return "unstable";
}

const char* hinf_status_name(lti::HinfNorm::Status status) {
  switch (status) {
    case lti::HinfNorm::Status::kOk:
      return "ok";
    case lti::HinfNorm::Status::kUnstable:
      return "unstable";
    case lti::HinfNorm::Status::kNotConverged:
      return "not_converged";
  }
  return "unknown";
}

const char* dc_gain_status_name(analysis::LtiAnalysis::DcGainStatus status) {
  switch (status) {
    case analysis::LtiAnalysis::DcGainStatus::kOk:
      return "ok";
    case analysis::LtiAnalysis::DcGainStatus::kPoleAtOrigin:
      return "pole_at_origin";
  }
  return "unknown";
}

const char* loop_status_name(analysis::LtiAnalysis::LoopStatus status) {
  switch (status) {
    case analysis::LtiAnalysis::LoopStatus::kOk:
      return "ok";
    case analysis::LtiAnalysis::LoopStatus::kNotSiso:
      return "not_siso";
    case analysis::LtiAnalysis::LoopStatus::kNotRequested:
      return "not_requested";
    case analysis::LtiAnalysis::LoopStatus::kNotWellPosed:
      return "not_well_posed";
  }
  return "unknown";
}

const char* whirl_name(analysis::Whirl whirl) {
  switch (whirl) {
    case analysis::Whirl::kForward:
      return "forward";
    case analysis::Whirl::kBackward:
      return "backward";
    case analysis::Whirl::kMixed:
      return "mixed";
    case analysis::Whirl::kDegenerate:
      return "degenerate";
    case analysis::Whirl::kNotOscillatory:
      return "real";
  }
  return "?";
}

const char* nyquist_status_name(analysis::NyquistStatus status) {
  switch (status) {
    case analysis::NyquistStatus::kOk:
      return "ok";
    case analysis::NyquistStatus::kClosedLoopPoleOnAxis:
      return "closed_loop_pole_on_axis";
    case analysis::NyquistStatus::kNotWellPosed:
      return "not_well_posed";
    case analysis::NyquistStatus::kNotResolved:
      return "not_resolved";
  }
  return "?";
}

const char* scaling_status_name(analysis::DominanceScaling::Status status) {
  switch (status) {
    case analysis::DominanceScaling::Status::kPerronVector:
      return "perron_vector";
    case analysis::DominanceScaling::Status::kPerturbed:
      return "perturbed";
    case analysis::DominanceScaling::Status::kUnbounded:
      return "unbounded";
  }
  return "unknown";
}

const char* peak_status_name(analysis::GridPeak::Status status) {
  switch (status) {
    case analysis::GridPeak::Status::kOk:
      return "ok";
    case analysis::GridPeak::Status::kUnbounded:
      return "unbounded";
    case analysis::GridPeak::Status::kNoData:
      return "no_data";
  }
  return "unknown";
}

const char* sensitivity_status_name(analysis::LoopSensitivities::Status status) {
  switch (status) {
    case analysis::LoopSensitivities::Status::kOk:
      return "ok";
    case analysis::LoopSensitivities::Status::kSingular:
      return "singular";
  }
  return "unknown";
}

const char* synthesis_status_name(synthesis::HinfSynthesisResult::Status status) {
  switch (status) {
    case synthesis::HinfSynthesisResult::Status::kOk:
      return "ok";
    case synthesis::HinfSynthesisResult::Status::kRankConditionsFailed:
      return "rank_conditions_failed";
    case synthesis::HinfSynthesisResult::Status::kNoAdmissibleGamma:
      return "no_admissible_gamma";
  }
  return "unknown";
}

const char* configuration_name(synthesis::BearingConfiguration configuration) {
  return configuration == synthesis::BearingConfiguration::kPositionSensed ? "PM" : "CM";
}

const char* target_name(synthesis::SynthesisTarget target) {
  return target == synthesis::SynthesisTarget::kSensitivity ? "S" : "T";
}

const char* verdict_name(simulation::Verdict verdict) {
  switch (verdict) {
    case simulation::Verdict::kStable:
      return "stable";
    case simulation::Verdict::kLimitCycle:
      return "limit_cycle";
    case simulation::Verdict::kUnstable:
      return "unstable";
    case simulation::Verdict::kContact:
      return "contact";
  }
  return "unknown";
}

const char* integration_status_name(simulation::IntegrationStatus status) {
  switch (status) {
    case simulation::IntegrationStatus::kCompleted:
      return "completed";
    case simulation::IntegrationStatus::kStepLimit:
      return "step_limit";
    case simulation::IntegrationStatus::kStepTooSmall:
      return "step_too_small";
    case simulation::IntegrationStatus::kNonFinite:
      return "non_finite";
  }
  return "unknown";
}

const char* actuator_name(simulation::ActuatorModel actuator) {
  switch (actuator) {
    case simulation::ActuatorModel::kNonlinear:
      return "nonlinear";
    case simulation::ActuatorModel::kLinear:
      return "linear";
    case simulation::ActuatorModel::kNone:
      return "none";
  }
  return "none";
}

const char* timing_name(simulation::ControllerTiming timing) {
  return timing == simulation::ControllerTiming::kSampled ? "sampled" : "continuous";
}

const char* block_kind_name(const models::ControllerBlockKind& block) {
  return std::visit(Overloaded{
                        [](const models::PidBlock&) { return "pid"; },
                        [](const models::LowPass2Block&) { return "lowpass2"; },
                        [](const models::LeadLagBlock&) { return "leadlag"; },
                        [](const models::NotchBlock&) { return "notch"; },
                        [](const models::PoleZeroPairBlock&) { return "polezero"; },
                        [](const models::TransferFunctionBlock&) { return "tf"; },
                        [](const models::StateSpaceBlock&) { return "ss"; },
                    },
                    block);
}

const char* gain_interval_status_name(analysis::GainInterval::Status status) {
  switch (status) {
    case analysis::GainInterval::Status::kFound:
      return "found";
    case analysis::GainInterval::Status::kNotReached:
      return "not_reached";
    case analysis::GainInterval::Status::kNominalNotStable:
      return "nominal_not_stable";
  }
  return "nominal_not_stable";
}

const char* operating_point_status_name(models::OperatingPointStatus status) {
  switch (status) {
    case models::OperatingPointStatus::kFound:
      return "found";
    case models::OperatingPointStatus::kExceedsCurrentLimit:
      return "exceeds_current_limit";
    case models::OperatingPointStatus::kIterationLimit:
      return "iteration_limit";
  }
  return "iteration_limit";
}

const char* verdict_level_name(VerdictItem::Level level) {
  switch (level) {
    case VerdictItem::Level::kPass:
      return "pass";
    case VerdictItem::Level::kWarning:
      return "warning";
    case VerdictItem::Level::kFail:
      return "fail";
    case VerdictItem::Level::kInformation:
      break;
  }
  return "information";
}

}  // namespace ambra::io
