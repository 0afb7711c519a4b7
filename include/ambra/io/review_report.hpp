#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/analysis/limits.hpp"
#include "ambra/analysis/machine_frequency.hpp"
#include "ambra/analysis/machine_poles.hpp"
#include "ambra/analysis/machine_stability.hpp"
#include "ambra/analysis/robustness.hpp"
#include "ambra/analysis/rotor_analysis.hpp"
#include "ambra/io/html_report.hpp"
#include "ambra/io/limits_report.hpp"
#include "ambra/io/simulation_report.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::io {

/// Where a report came from: shown on its "Reproduce" page and in its JSON.
struct ReportProvenance {
  std::string command;  ///< the exact command line that wrote it
  std::string version;  ///< ambra's version
  std::string source;   ///< the input file's text
};

/// The rotor of a machine file given by its geometry, for the report's rotor page.
struct RotorReviewInputs {
  analysis::RotorAnalysis analysis;
  models::RotorGeometry geometry;
};

/// The analyses of a paper-000 machine that `ambra report` runs, per speed in the same order
/// (stability, nyquist, loci and sensitivity each have one entry per speed; robustness one per
/// speed or none when it was not run).
struct MachineReviewInputs {
  models::AmbMachine machine;
  std::vector<double> speeds_rpm;
  std::vector<analysis::MachineStability> stability;
  analysis::CampbellResult campbell;
  std::vector<analysis::GeneralizedNyquistResult> nyquist;
  std::vector<analysis::MachineLoci> loci;
  std::vector<analysis::MachineSensitivity> sensitivity;
  std::vector<analysis::RobustnessComparison> robustness;
  /// Paper 000's hammer test at standstill over its gain factors (issue 9), when every bearing
  /// has a magnetic circuit; absent otherwise.
  std::optional<simulation::GainStudy> hammer;
  /// When the file gives the rotor by its geometry: `ambra rotor`'s analyses (with the
  /// Campbell diagram on the passive supports when the file has them).
  std::optional<RotorReviewInputs> rotor;
};

/// The verdict a design review asks for, in this order: nominally stable at the analysed
/// speeds and over the Campbell range; the certified gain interval of K_B (generalized Nyquist
/// diagram) against the file's [gain_lower, gain_upper] and the certified phase against its
/// phase, per speed; the performance circle at loop ×1; the ISO 14839-3 zone per bearing axis
/// (worst over the speeds); and, when the comparison was run, robust stability of the file's
/// whole set by the exact worst-case search; with the hammer test, every gain factor of the
/// file's [gain_lower, gain_upper] large-signal stable; with a rotor by geometry, the
/// truncation error of its modal rotor and the kept modes a sensor sees in antiphase with its
/// bearing. Throws std::invalid_argument when the
/// per-speed vectors disagree in length.
std::vector<VerdictItem> machine_verdict(const MachineReviewInputs& inputs);

/// The HTML report of a machine (report.html, see render_html_report) with every figure as SVG
/// and every table and curve as CSV beside it, and report.json (verdict and all results).
std::vector<ReportFile> render_machine_review(const MachineReviewInputs& inputs,
                                              const ReportProvenance& provenance);

/// The verdict of paper 003's limits for a bearing: self-sensing feasibility (B_CM and its ISO
/// zone), position-sensed bounds, the tolerance box's worst case, Theorems 3–6 when given.
std::vector<VerdictItem> limits_verdict(const analysis::LimitsResult& limits);

/// The limits report of a 1-DOF bearing (report.html with Figures 3–8, tables as CSV,
/// report.json).
std::vector<ReportFile> render_limits_review(const analysis::LimitsResult& limits,
                                             const ReportProvenance& provenance);

}  // namespace ambra::io
