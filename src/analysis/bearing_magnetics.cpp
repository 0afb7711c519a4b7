#include "ambra/analysis/bearing_magnetics.hpp"

#include <stdexcept>
#include <string>

#include "ambra/numerics/argument_checks.hpp"

namespace ambra::analysis {

namespace {

BearingMagnetics analyze_bearing(const models::RadialBearing& b, int index,
                                 const BearingMagneticsOptions& options,
                                 const models::GainUncertainty& u) {
  const models::RadialBearingAxisParameters& p = *b.magnetics;
  BearingMagnetics r;
  r.index = index;
  r.name = b.name.empty() ? std::to_string(index + 1) : b.name;
  r.bearing = b;
  r.centred = models::evaluate_axis(p, 0.0, 0.0);
  r.load_capacity_n = models::load_capacity(p);
  for (const double factor : options.gap_factors) r.gaps_m.push_back(factor * p.nominal_gap_m);
  const int steps = options.load_steps;
  for (int k = 0; k < steps; ++k) {
    r.loads_n.push_back(options.max_load_fraction * r.load_capacity_n * static_cast<double>(k) /
                        static_cast<double>(steps - 1));
  }
  r.sweep = models::sweep_gap_and_load(p, r.gaps_m, r.loads_n);
  // Never empty: the unloaded point of every gap needs no control current and is always found.
  r.spread = models::summarize_spread(r.sweep);
  r.current_stiffness_factor_lower =
      r.spread.current_stiffness_min / r.spread.current_stiffness_nominal;
  r.current_stiffness_factor_upper =
      r.spread.current_stiffness_max / r.spread.current_stiffness_nominal;
  r.covered_by_uncertainty = u.gains.bearing_lower <= r.current_stiffness_factor_lower &&
                             u.gains.bearing_upper >= r.current_stiffness_factor_upper;
  return r;
}

}  // namespace

void BearingMagneticsOptions::validate() const {
  if (gap_factors.empty() || gap_factors.size() > kMaxGapFactors) {
    throw std::invalid_argument("magnetics.gap_factors has " + std::to_string(gap_factors.size()) +
                                " entries: must have 1 to " + std::to_string(kMaxGapFactors));
  }
  for (std::size_t k = 0; k < gap_factors.size(); ++k) {
    const std::string field = "magnetics.gap_factors[" + std::to_string(k) + "]";
    numerics::require_positive(gap_factors[k], field);
    if (k > 0 && !(gap_factors[k] > gap_factors[k - 1])) {
      numerics::reject_argument(field, gap_factors[k],
                                "must be > the previous factor " +
                                    numerics::shortest_decimal(gap_factors[k - 1]) +
                                    " (strictly increasing)");
    }
  }
  if (!(max_load_fraction > 0.0 && max_load_fraction <= 1.0)) {
    numerics::reject_argument("magnetics.max_load_fraction", max_load_fraction,
                              "must be in (0, 1] (a fraction of the load capacity)");
  }
  numerics::require_count(load_steps, 2, kMaxLoadSteps, "magnetics.load_steps");
}

BearingMagneticsResult analyze_bearing_magnetics(const models::AmbMachine& machine,
                                                 const BearingMagneticsOptions& options) {
  options.validate();
  BearingMagneticsResult result;
  result.machine_name = machine.name;
  result.uncertainty_gain_lower = machine.uncertainty.gains.bearing_lower;
  result.uncertainty_gain_upper = machine.uncertainty.gains.bearing_upper;
  result.options = options;
  for (std::size_t j = 0; j < machine.bearings.size(); ++j) {
    if (machine.bearings[j].magnetics) {
      result.bearings.push_back(
          analyze_bearing(machine.bearings[j], static_cast<int>(j), options, machine.uncertainty));
    }
  }
  if (result.bearings.empty()) {
    throw std::invalid_argument(
        "no bearing has a magnetic circuit; add a [bearings.magnetics] table after a "
        "[[bearings]] table (docs/machine-files.md)");
  }
  return result;
}

}  // namespace ambra::analysis
