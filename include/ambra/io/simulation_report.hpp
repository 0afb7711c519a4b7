#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/io/limits_report.hpp"
#include "ambra/simulation/time_simulation.hpp"

namespace ambra::io {

/// One large-signal experiment (`ambra simulate`): a scenario run for several controller gain
/// factors, with the linear stability limit of the same loop beside it.
struct SimulationStudy {
  std::string scenario;                   ///< "hammer", "runup" or "step"
  simulation::SimulationOptions options;  ///< as run (gain_factor per run below)
  std::vector<double> gain_factors;
  std::vector<simulation::SimulationResult> runs;
  /// Largest gain factor of the list up to which every run is stable (0 when the first is not).
  double large_signal_limit = 0.0;
  /// The linear limits: the interval of gain factors around 1 where the closed loop is stable
  /// (analysis::exact_common_gain_interval, the exact k·I interval of `ambra nyquist`), for the
  /// magnetic circuit's linearization at the centre and for the file's k_C, k_p, L_dyn; the
  /// narrower of the intervals at the slowest and fastest speed of the run.
  analysis::GainInterval linear_limit_circuit;
  analysis::GainInterval linear_limit_file;
};

/// Fills large_signal_limit and the two linear limits from the runs and the machine.
void complete_study(const models::AmbMachine& machine, SimulationStudy& study);

nlohmann::json to_json(const SimulationStudy& study);
std::string format_simulation_summary(const SimulationStudy& study);

/// Figures and data of a study: displacement at bearing 1 against time, its orbit, the coil
/// currents (runup: against speed) for up to five representative gains, and one CSV per run
/// (time, bearing displacements, control and coil currents, contact force; at most 5000 rows).
std::vector<ReportFile> render_simulation_files(const SimulationStudy& study);

}  // namespace ambra::io
