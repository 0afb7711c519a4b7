#pragma once

#include <string>
#include <vector>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/models/amb_machine.hpp"
#include "ambra/simulation/time_simulation.hpp"

namespace ambra::simulation {

/// One large-signal experiment (`ambra simulate`, the report's hammer test): a scenario run for
/// several controller gain factors (paper 000, Section 5: the hammer test with the controller
/// gain changed), with the linear stability limit of the same loop beside it.
struct GainStudy {
  std::string scenario;        ///< "hammer", "runup" or "step": a name only, for reports
  SimulationOptions options;   ///< as run (gain_factor per run below; no progress callback)
  std::vector<double> gain_factors;
  std::vector<SimulationResult> runs;  ///< one per gain factor, in their order
  /// Largest gain factor of the list up to which every run is stable (0 when the first is not).
  double large_signal_limit = 0.0;
  /// The linear limits: the interval of gain factors around 1 where the closed loop is stable
  /// (analysis::exact_common_gain_interval, the exact k·I interval of `ambra nyquist`), for the
  /// magnetic circuit's linearization at the centre and for the file's k_C, k_p, L_dyn; the
  /// narrower of the intervals at the slowest and fastest speed of the run. Without a magnetic
  /// circuit on every bearing both are the file's.
  analysis::GainInterval linear_limit_circuit;
  analysis::GainInterval linear_limit_file;
};

/// Runs `options` once per gain factor (simulate_gain_sweep(), on up to `threads` threads, 0: the
/// machine's cores; options.progress is called as there) and fills the large-signal and the
/// linear limits. Throws std::invalid_argument as simulate() does, and for an empty list of gain
/// factors or one that is not finite and > 0.
GainStudy run_gain_study(const models::AmbMachine& machine, std::string scenario,
                         const SimulationOptions& options, std::vector<double> gain_factors,
                         unsigned threads = 0);

}  // namespace ambra::simulation
