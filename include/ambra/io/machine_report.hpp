#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/analysis/machine_frequency.hpp"
#include "ambra/analysis/machine_poles.hpp"
#include "ambra/analysis/machine_stability.hpp"
#include "ambra/analysis/mimo_frequency.hpp"
#include "ambra/analysis/region_sweep.hpp"
#include "ambra/io/limits_report.hpp"

namespace ambra::io {

/// A modal pole (docs/output-formats.md, "Roots"): the root, mode, whirl and whirl_ratio.
nlohmann::json to_json(const analysis::ModalPole& pole);

/// campbell.json without ambra_version and source: per speed the listed poles, the least damped
/// one, the first unstable speed (null when stable over the range).
nlohmann::json to_json(const analysis::CampbellResult& result);

/// poles.json without ambra_version and source: open_loop_rhp_poles, closed_loop_stable,
/// closed_loop_poles, open_loop_poles and the Nyquist counts (the contour samples are left out).
nlohmann::json to_json(const analysis::MachineStability& result);

/// The frequency_analysis object of loci.json and sensitivity.json. A complex number is a
/// two-element array [re, im]; a value that is not finite (an unbounded ratio or peak) is "inf"
/// (json_number()), with a status string next to it where the reason is not evident; an invalid
/// frequency holds only "omega_rad_s" and "valid": false, and its characteristic loci entries are
/// null. The S and T matrices are not written (their singular values and diagonal are).
nlohmann::json to_json(const analysis::MimoFrequencyAnalysis& analysis);

/// loci.json without ambra_version and source: crossovers, margins, dominance fractions and the
/// frequency analysis.
nlohmann::json to_json(const analysis::MachineLoci& result);

/// sensitivity.json without ambra_version and source: peaks at plant input and output, the
/// channels with their ISO 14839-3 zones, and both frequency analyses.
nlohmann::json to_json(const analysis::MachineSensitivity& result);

/// nyquist.json of one speed without ambra_version and source: certified and exact gain
/// intervals, the certified phase, the performance circle and the drawn regions.
nlohmann::json to_json(const analysis::GeneralizedNyquistResult& result);

/// {"speed_rpm", "angles", "isotropic", "frequency_hz": [...], "real_axis": [{"lower", "upper"}
/// or null, ...]}; the boundary points are left out (2·angles per frequency).
nlohmann::json to_json(const analysis::RegionSweep& sweep);

/// Summary of `ambra poles`: open-loop RHP poles, closed-loop stability by eigenvalues and by
/// the generalized Nyquist criterion, and the closed-loop poles with mode and whirl.
std::string format_stability_summary(const analysis::MachineStability& result);

/// Summary of `ambra campbell`: stability over the speed range, the least damped pole, and the
/// poles at standstill and top speed.
/// `poles_of` names whose poles they are (the machine's closed loop, a rotor on its supports).
std::string format_campbell_summary(const analysis::CampbellResult& result,
                                    const std::string& poles_of = "Closed-loop poles");

/// campbell.svg (natural frequency vs speed, per mode and whirl), campbell_damping.svg and
/// campbell.csv.
/// `loop` names the system in the titles, `stem` the files (STEM.svg, STEM_damping.svg,
/// STEM.csv).
std::vector<ReportFile> render_campbell_figures(const analysis::CampbellResult& result,
                                                const std::string& loop = "closed loop",
                                                const std::string& stem = "campbell");

/// A table of poles, one per line: real and imaginary part, natural frequency, damping ratio,
/// mode and whirl.
std::string format_pole_table(const std::vector<analysis::ModalPole>& poles);

/// poles.svg (closed-loop poles in the s-plane, Hz) and poles.csv.
std::vector<ReportFile> render_stability_figures(const analysis::MachineStability& result);

/// Summary of `ambra loci`: crossovers and margins of the characteristic loci, normality,
/// Gershgorin dominance with and without Mees' scaling.
std::string format_loci_summary(const analysis::MachineLoci& result);

/// loci.svg (characteristic loci near −1 with the unit circle), loop_bode.svg (|l_ii| over
/// arg l_ii [deg] of the diagonal channels, stacked) with loop_bode.csv, principal_gains.svg,
/// dominance.svg (Gershgorin ratio and Henrici departure vs frequency) and loci.csv.
std::vector<ReportFile> render_loci_figures(const analysis::MachineLoci& result);

/// Summary of `ambra sensitivity`: peaks of σ̄(S), σ̄(T) at plant input and output, per-channel
/// |S_ii| peaks and their ISO 14839-3 zones.
std::string format_sensitivity_summary(const analysis::MachineSensitivity& result);

/// sensitivity.svg (σ̄(S), σ̄(T) at input and output), channel_sensitivity.svg (|S_ii| with the
/// ISO 14839-3 zone limits) and sensitivity.csv.
std::vector<ReportFile> render_sensitivity_figures(const analysis::MachineSensitivity& result);

/// Summary of `ambra nyquist`: certified gain and phase intervals against the exact k·I limits
/// and the sampled truth, and the performance-circle penetrations, per speed.
std::string format_generalized_nyquist_summary(
    const std::vector<analysis::GeneralizedNyquistResult>& results,
    const models::GainUncertainty& uncertainty);

/// Figure 4 of paper 000 per speed: nyquist_<rpm>rpm.svg (regions at 5 … 800 Hz, exact hundreds
/// filled, with the performance circle) and nyquist_bending_<rpm>rpm.svg (800–1100 Hz).
std::vector<ReportFile> render_generalized_nyquist_figures(
    const std::vector<analysis::GeneralizedNyquistResult>& results,
    const models::GainUncertainty& uncertainty);

}  // namespace ambra::io
