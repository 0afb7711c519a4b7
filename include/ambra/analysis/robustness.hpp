#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "ambra/analysis/machine_frequency.hpp"
#include "ambra/analysis/mu_sweep.hpp"
#include "ambra/analysis/structured_singular_value.hpp"
#include "ambra/analysis/uncertain_loop.hpp"
#include "ambra/analysis/worst_case_search.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::analysis {

/// Options of compare_robustness_methods().
struct RobustnessOptions {
  MachineFrequencyOptions frequency{1.0, 2000.0, 200};
  MuOptions mu{.relative_tolerance = 1e-4, .real_scaling_ratio = 3.0};
  /// Relative precision of the interval ends and margins (bisection).
  double relative_tolerance = 1e-4;

  /// Throws std::invalid_argument naming the field: frequency and mu valid, relative_tolerance
  /// in [1e-12, 1).
  void validate() const;
};

/// One method's answer for the same uncertainty: the certified current-stiffness interval of
/// independent bearing gains (sensors nominal) — lower: the smallest a with every K_B of
/// [a, 1]^{2n_b} certified; upper: the largest b with [1, b]^{2n_b} — and the margin of the
/// file's full set (the GainBox of its [uncertainty], bearing_gain and sensor_gain): the
/// largest factor on both half-widths, about the set's centre, that the method certifies.
struct MethodComparison {
  std::string name;
  std::string description;
  double lower = 1.0;
  double upper = 1.0;
  double margin = 0.0;
  double seconds = 0.0;
  bool certified = true;  ///< a guarantee (false: worst_case_search, and lower bounds)
};

struct RobustnessComparison {
  std::string machine;
  double speed_rpm = 0.0;
  GainBox full_set;                       ///< from the machine file
  std::vector<MethodComparison> methods;  ///< gershgorin, regions, structured_regions,
                                          ///< mu_complex, mu_mixed, worst_case_search
  MuSweep mu_mixed_full;                  ///< the full set's μ sweep (peak, destabilizing Δ)
  WorstCase exact_full;                   ///< the worst member of the full set
  double mu_lower_margin = 0.0;  ///< 1/peak of mixed μ's lower bound: the margin is below it
};

RobustnessComparison compare_robustness_methods(const models::AmbMachine& machine,
                                                double speed_rad_s,
                                                const RobustnessOptions& options = {});

}  // namespace ambra::analysis
