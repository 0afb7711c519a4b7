#pragma once

// The names under which ambra's outputs (JSON, text, CSV, HTML) write the library's enumerations:
// one function per enumeration, so that every output spells a value the same way. The strings
// are part of the documented formats (docs/output-formats.md).

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/analysis/lti_analysis.hpp"
#include "ambra/analysis/machine_poles.hpp"
#include "ambra/analysis/mimo_frequency.hpp"
#include "ambra/analysis/nyquist.hpp"
#include "ambra/io/html_report.hpp"
#include "ambra/lti/hinf_norm.hpp"
#include "ambra/models/controller_block.hpp"
#include "ambra/models/magnetic_bearing.hpp"
#include "ambra/simulation/time_simulation.hpp"
#include "ambra/synthesis/bearing_synthesis.hpp"
#include "ambra/synthesis/hinf_synthesis.hpp"

namespace ambra::io {

/// "ok", "unstable", "not_converged".
/// "stable", "marginal" or "unstable".
const char* stability_verdict_name(lti::StabilityVerdict verdict);

const char* hinf_status_name(lti::HinfNorm::Status status);
/// "ok", "pole_at_origin".
const char* dc_gain_status_name(analysis::LtiAnalysis::DcGainStatus status);
/// "ok", "not_siso", "not_requested", "not_well_posed".
const char* loop_status_name(analysis::LtiAnalysis::LoopStatus status);
/// "forward", "backward", "mixed", "degenerate", "real".
const char* whirl_name(analysis::Whirl whirl);
/// "ok", "closed_loop_pole_on_axis", "not_well_posed", "not_resolved".
const char* nyquist_status_name(analysis::NyquistStatus status);
/// "perron_vector", "perturbed", "unbounded".
const char* scaling_status_name(analysis::DominanceScaling::Status status);
/// "ok", "unbounded", "no_data".
const char* peak_status_name(analysis::GridPeak::Status status);
/// "ok", "singular".
const char* sensitivity_status_name(analysis::LoopSensitivities::Status status);
/// "ok", "rank_conditions_failed", "no_admissible_gamma".
const char* synthesis_status_name(synthesis::HinfSynthesisResult::Status status);
/// "PM" or "CM".
const char* configuration_name(synthesis::BearingConfiguration configuration);
/// "S" or "T".
const char* target_name(synthesis::SynthesisTarget target);
/// "stable", "limit_cycle", "unstable", "contact".
const char* verdict_name(simulation::Verdict verdict);
/// "completed", "step_limit", "step_too_small", "non_finite".
const char* integration_status_name(simulation::IntegrationStatus status);
/// "nonlinear", "linear", "none".
const char* actuator_name(simulation::ActuatorModel actuator);
/// "continuous", "sampled".
const char* timing_name(simulation::ControllerTiming timing);
/// The block's type as machine files write it: "pid", "lowpass2", "leadlag", "notch",
/// "polezero", "tf", "ss".
const char* block_kind_name(const models::ControllerBlockKind& block);
/// "found", "not_reached" (an end is the search limit), "nominal_not_stable".
const char* gain_interval_status_name(analysis::GainInterval::Status status);
/// "found", "exceeds_current_limit", "iteration_limit".
const char* operating_point_status_name(models::OperatingPointStatus status);
/// "pass", "warning", "fail", "information".
const char* verdict_level_name(VerdictItem::Level level);

}  // namespace ambra::io
