#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambra/io/limits_report.hpp"
#include "ambra/lti/state_space.hpp"
#include "ambra/models/levitation_bearing.hpp"
#include "ambra/synthesis/bearing_synthesis.hpp"
#include "ambra/synthesis/hinf_synthesis.hpp"
#include "ambra/synthesis/modal_tuning.hpp"

namespace ambra::io {

/// A state-space system as JSON: order, a, b, c, d (row arrays), the signal names and its poles
/// [rad/s] as [re, im] pairs.
nlohmann::json state_space_json(const lti::StateSpace& system);

/// status, gamma, gamma_infeasible, gamma_not_reached, closed_loop_norm,
/// closed_loop_spectral_abscissa_1_s, rcond (control, measurement, x_riccati, y_riccati),
/// rank_conditions (each check, its value and the failures), the controller and every γ tried.
nlohmann::json to_json(const synthesis::HinfSynthesisResult& result);

/// One design of synthesis.json (docs/output-formats.md, "synthesize"): configuration, minimize,
/// achieved, bound (the larger of the two below), unconstrained_bound, constrained_bound and
/// theorem, constraint (wc_rad_s, rho, k, t_bandwidth_rad_s), the loop's norms, p0_rad_s,
/// z0_rad_s, control_weight, the controller (physical units) and the synthesis (to_json of the
/// normalized problem).
nlohmann::json to_json(const synthesis::BearingSynthesisResult& result);

/// The margins of one speed: speed_rpm, nominal_stable, gain_lower, gain_upper,
/// performance_penetration, bending_phase_deg, controller_peak_a_per_m, controller_peak_hz.
nlohmann::json to_json(const synthesis::ModalMargins& margins);
/// One modal channel: kp, Ti_s, Td_s, lowpass {omega_rad_s, zeta}, pole_zero_pair.
nlohmann::json to_json(const synthesis::ModalChannelParameters& channel);
/// translation, tilt and Tf_s.
nlohmann::json to_json(const synthesis::ModalControllerParameters& parameters);
/// synthesis.json of a machine file without name, ambra_version and source: the margins of the
/// original, its modal equivalent and the redesign per speed, the parameters and the scores.
nlohmann::json to_json(const synthesis::ModalTuningResult& result);

/// Paper 003's Table 3 entry for a configuration and target: its lower bound and the norm its
/// μ-synthesis achieved (CM: 11.538 / 11.578 for S, 11.538 / 11.564 for T; PM: 1 / 1.0235 for
/// S, 1 / 1.0349 for T).
struct PaperTable3Entry {
  double bound = 0.0;
  double achieved = 0.0;
};
PaperTable3Entry paper_table3(synthesis::BearingConfiguration configuration,
                              synthesis::SynthesisTarget target);

/// The human summary of `ambra synthesize` on a bearing file: one row per design (achieved,
/// bound, relative gap, the paper's numbers and gap, γ, order), then Constraint 1 as each
/// controller meets it with its Theorem bound, and whether every achieved norm respects it.
std::string format_bearing_synthesis_summary(
    const std::string& name, const std::vector<synthesis::BearingSynthesisResult>& designs);

/// Files of `ambra synthesize --out` for a bearing: table3.csv, and per design
/// <PM|CM>_<S|T>_controller.toml (the controller as a system file, `ambra lti` reads it),
/// <PM|CM>_<S|T>_loop.toml (L = P·C, input the error, output the measurement) and
/// <PM|CM>_<S|T>_loop.svg (|S| and |T| over frequency with the bound, γ and the measured
/// Constraint 1 envelope).
std::vector<ReportFile> render_bearing_synthesis_files(
    const std::string& name, const models::LevitationBearingParameters& bearing,
    const std::vector<synthesis::BearingSynthesisResult>& designs);

/// A machine file's [controller] section (and [uncertainty], when `uncertainty` is given) for a
/// controller of PID, low-pass, lead-lag, notch and pole–zero blocks: structure = "modal" when
/// `modal`, else the coupling and sensor transform written out. Throws std::invalid_argument
/// for a block kind it cannot write (tf, ss).
std::string format_controller_section(const models::CrossCoupledController& controller, bool modal,
                                      const models::GainUncertainty* uncertainty = nullptr);

/// `original_text` (a machine file) with its [controller] and [uncertainty] sections replaced by
/// format_controller_section(): the redesigned machine as a file `ambra nyquist` reads.
std::string replace_controller_section(const std::string& original_text,
                                       const std::string& new_sections);

/// The human summary of `ambra synthesize` on a machine file: original, its modal equivalent
/// and the redesign side by side per speed (certified gain interval, performance circle,
/// bending phase tolerance) against the targets, and the tuned parameters.
std::string format_modal_tuning_summary(const std::string& name,
                                        const synthesis::ModalTuningResult& result,
                                        const synthesis::ModalTuningTargets& targets);

}  // namespace ambra::io
