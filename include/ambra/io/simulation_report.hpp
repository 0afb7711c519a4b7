#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambra/io/limits_report.hpp"
#include "ambra/simulation/gain_study.hpp"

namespace ambra::io {

/// simulate.json without ambra_version and source (docs/output-formats.md, "simulate"): the
/// scenario as run and per gain factor the verdict, the integration status and the peaks, then the
/// large-signal and linear limits. A run that diverged may have undefined values: null, with its
/// `integration` status beside them.
nlohmann::json to_json(const simulation::GainStudy& study);
/// The summary of `ambra simulate`: the scenario, one line per gain factor, the limits.
std::string format_simulation_summary(const simulation::GainStudy& study);

/// Figures and data of a study: displacement at bearing 1 against time, its orbit, the coil
/// currents (runup: against speed) for up to five representative gains, and one CSV per run
/// (time, bearing displacements, control and coil currents, contact force; at most 5000 rows).
std::vector<ReportFile> render_simulation_files(const simulation::GainStudy& study);

}  // namespace ambra::io
