#include "ambra/simulation/gain_study.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace ambra::simulation {

namespace {

// The narrower of the exact k·I intervals at the two speeds: the run passes through both.
analysis::GainInterval interval_over(const models::AmbMachine& machine, double slow_rad_s,
                                     double fast_rad_s) {
  const analysis::GainInterval a = analysis::exact_common_gain_interval(machine, slow_rad_s);
  const analysis::GainInterval b = analysis::exact_common_gain_interval(machine, fast_rad_s);
  using Status = analysis::GainInterval::Status;
  if (a.status == Status::kNominalNotStable) return a;
  if (b.status == Status::kNominalNotStable) return b;
  analysis::GainInterval both = a.lower >= b.lower ? a : b;
  const analysis::GainInterval& top = a.upper <= b.upper ? a : b;
  both.upper = top.upper;
  both.upper_reached = top.upper_reached;
  both.upper_frequency_hz = top.upper_frequency_hz;
  both.status =
      both.lower_reached && both.upper_reached ? Status::kFound : Status::kNotReached;
  return both;
}

}  // namespace

GainStudy run_gain_study(const models::AmbMachine& machine, std::string scenario,
                         const SimulationOptions& options, std::vector<double> gain_factors,
                         unsigned threads) {
  if (gain_factors.empty()) {
    throw std::invalid_argument("gain_factors: the study needs at least one gain factor");
  }
  for (const double k : gain_factors) {
    if (!(std::isfinite(k) && k > 0.0)) {
      throw std::invalid_argument("gain_factors: " + std::to_string(k) +
                                  " must be finite and > 0");
    }
  }
  GainStudy study;
  study.scenario = std::move(scenario);
  study.options = options;
  study.options.progress = nullptr;
  study.gain_factors = std::move(gain_factors);
  study.runs = simulate_gain_sweep(machine, options, study.gain_factors, threads);
  for (std::size_t k = 0; k < study.runs.size(); ++k) {
    if (study.runs[k].verdict != Verdict::kStable) break;
    study.large_signal_limit = study.gain_factors[k];
  }
  const SpeedProfile& sp = options.speed;
  const double slow = std::min(sp.speed_rad_s(0.0), sp.speed_rad_s(options.duration_s));
  const double fast = std::max(sp.speed_rad_s(0.0), sp.speed_rad_s(options.duration_s));
  study.linear_limit_file = interval_over(machine, slow, fast);
  study.linear_limit_circuit = first_bearing_without_magnetics(machine)
                                   ? study.linear_limit_file
                                   : interval_over(linearized_at_centre(machine), slow, fast);
  return study;
}

}  // namespace ambra::simulation
