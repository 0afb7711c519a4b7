#include "ambra/analysis/machine_frequency.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "ambra/analysis/machine_stability.hpp"
#include "ambra/analysis/sensitivity_bounds.hpp"
#include "ambra/lti/frequency_grid.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/golden_section.hpp"

namespace ambra::analysis {

namespace {

using cd = std::complex<double>;
using numerics::kNaN;
using numerics::kTwoPi;

// The eigenvalue of L0(jω) nearest to `guess`; used to refine a crossing between two grid
// points by bisection on the same branch.
cd nearest_eigenvalue(const models::MachineLoop& loop, double w, models::LoopBreakPoint at,
                      cd guess, bool* ok) {
  lti::ResponseStatus status;
  const Eigen::MatrixXcd l = loop.open_loop(cd(0, w), at, &status);
  *ok = status == lti::ResponseStatus::kOk;
  if (!*ok) return guess;
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eig(l, false);
  cd best = eig.eigenvalues()(0);
  for (Eigen::Index i = 1; i < eig.eigenvalues().size(); ++i) {
    if (std::abs(eig.eigenvalues()(i) - guess) < std::abs(best - guess))
      best = eig.eigenvalues()(i);
  }
  return best;
}

// Bisection of f(λ(ω)) = 0 on one branch between grid points (w0, v0) and (w1, v1) where f
// changes sign; 40 halvings take the bracket to 1e-12 of its width.
template <typename F>
LocusCrossing refine_crossing(const models::MachineLoop& loop, models::LoopBreakPoint at, int b,
                              double w0, cd v0, double w1, cd v1, F f) {
  for (int it = 0; it < 40; ++it) {
    const double wm = std::sqrt(w0 * w1);
    const double t = 0.5;
    bool ok = false;
    const cd vm = nearest_eigenvalue(loop, wm, at, v0 + t * (v1 - v0), &ok);
    if (!ok) break;
    if ((f(v0) < 0) == (f(vm) < 0)) {
      w0 = wm;
      v0 = vm;
    } else {
      w1 = wm;
      v1 = vm;
    }
  }
  const double w = std::sqrt(w0 * w1);
  return {b, w / kTwoPi, 0.5 * (v0 + v1), 0.0};
}

// A grid maximum is only a lower bound of the peak between the grid's points: refine it by
// golden section on log ω between the peak's two grid neighbours (the pole-aware grid clusters
// points around every lightly damped pole, so the function is unimodal there). The refined
// value is an attained value, never below the grid's, so it stays a lower bound of the true
// peak and the grid's bracket holds it; 60 steps close the bracket to rounding.
void refine_peak(GridPeak& peak, const std::vector<double>& omega,
                 const std::function<double(double)>& value_at) {
  if (peak.status != GridPeak::Status::kOk || omega.size() < 2) return;
  // The neighbours strictly below and above the peak's point, so that a repeated point cannot
  // shrink the bracket to one side of the peak.
  const auto below = std::lower_bound(omega.begin(), omega.end(), peak.omega_rad_s);
  const auto above = std::upper_bound(omega.begin(), omega.end(), peak.omega_rad_s);
  const double lo = std::log(below == omega.begin() ? omega.front() : *std::prev(below));
  const double hi = std::log(above == omega.end() ? omega.back() : *above);
  const numerics::GoldenMinimum best = numerics::golden_section_minimum(
      [&](double log_w) {
        const double v = value_at(std::exp(log_w));
        return std::isfinite(v) ? -v : std::numeric_limits<double>::infinity();
      },
      lo, hi, 1e-12 * std::max(1.0, std::abs(hi)), 60);
  if (-best.value > peak.value) {
    peak.value = -best.value;
    peak.omega_rad_s = std::exp(best.argument);
  }
}

// σ̄(S), σ̄(T) and |S_ii| of the loop broken at `at`, refined as refine_peak() does.
void refine_peaks(MimoFrequencyAnalysis& a, const models::MachineLoop& loop,
                  const std::vector<double>& omega, models::LoopBreakPoint at) {
  const auto sensitivity = [&](double w) {
    lti::ResponseStatus status;
    const Eigen::MatrixXcd l = loop.open_loop(cd(0.0, w), at, &status);
    const Eigen::Index n = l.rows();
    if (status != lti::ResponseStatus::kOk) {
      return Eigen::MatrixXcd(Eigen::MatrixXcd::Constant(n, n, cd(kNaN, kNaN)));
    }
    return Eigen::MatrixXcd((Eigen::MatrixXcd::Identity(n, n) + l).partialPivLu().inverse());
  };
  const auto largest_singular_value = [](const Eigen::MatrixXcd& m) {
    return m.allFinite() ? Eigen::JacobiSVD<Eigen::MatrixXcd>(m).singularValues()(0) : kNaN;
  };
  refine_peak(a.sensitivity_peak, omega,
              [&](double w) { return largest_singular_value(sensitivity(w)); });
  refine_peak(a.complementary_peak, omega, [&](double w) {
    const Eigen::MatrixXcd s = sensitivity(w);
    return largest_singular_value(Eigen::MatrixXcd::Identity(s.rows(), s.cols()) - s);
  });
  for (std::size_t i = 0; i < a.channel_sensitivity_peaks.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    refine_peak(a.channel_sensitivity_peaks[i], omega,
                [&](double w) { return std::abs(sensitivity(w)(ii, ii)); });
  }
}

std::vector<ChannelSensitivityPeak> channel_peaks(const MimoFrequencyAnalysis& a,
                                                  const std::vector<std::string>& names) {
  std::vector<ChannelSensitivityPeak> out;
  for (std::size_t i = 0; i < a.channel_sensitivity_peaks.size(); ++i) {
    const GridPeak& p = a.channel_sensitivity_peaks[i];
    const double value = p.status == GridPeak::Status::kUnbounded
                             ? std::numeric_limits<double>::infinity()
                             : p.value;
    out.push_back({i < names.size() ? names[i] : std::to_string(i), value, p.omega_rad_s / kTwoPi,
                   iso14839_zone(value)});
  }
  return out;
}

}  // namespace

void MachineFrequencyOptions::validate() const {
  numerics::require_positive(min_frequency_hz, "frequency.min_frequency_hz");
  numerics::require_positive(max_frequency_hz, "frequency.max_frequency_hz");
  if (!(max_frequency_hz > min_frequency_hz)) {
    numerics::reject_argument(
        "frequency.max_frequency_hz", max_frequency_hz,
        "must be above min_frequency_hz = " + numerics::shortest_decimal(min_frequency_hz));
  }
  numerics::require_count(base_points, 2, 1'000'000, "frequency.base_points");
}

std::vector<double> machine_frequency_grid(const models::AmbMachine& machine, double speed_rad_s,
                                           const MachineFrequencyOptions& options,
                                           const std::vector<cd>* closed_loop_poles) {
  options.validate();
  std::vector<cd> poles =
      lti::poles(models::open_loop_state_space(machine, speed_rad_s, options.break_point));
  const std::vector<cd> closed =
      closed_loop_poles != nullptr
          ? *closed_loop_poles
          : lti::poles(models::closed_loop_state_space(machine, speed_rad_s));
  poles.insert(poles.end(), closed.begin(), closed.end());
  lti::PoleAwareGridOptions grid;
  grid.base_points = options.base_points;
  std::vector<double> omega = lti::pole_aware_grid(poles, kTwoPi * options.min_frequency_hz,
                                                   kTwoPi * options.max_frequency_hz, grid);
  return omega;
}

std::vector<Eigen::MatrixXcd> evaluate_open_loop(const models::MachineLoop& loop,
                                                 std::span<const double> omega_rad_s,
                                                 models::LoopBreakPoint at) {
  std::vector<Eigen::MatrixXcd> values;
  values.reserve(omega_rad_s.size());
  for (double w : omega_rad_s) values.push_back(loop.open_loop(cd(0, w), at));
  return values;
}

MachineLoci analyze_machine_loci(const models::AmbMachine& machine, double speed_rad_s,
                                 const MachineFrequencyOptions& options) {
  const std::vector<double> omega = machine_frequency_grid(machine, speed_rad_s, options);
  const models::MachineLoop loop(machine, speed_rad_s);
  const models::LoopBreakPoint at = options.break_point;
  const std::vector<Eigen::MatrixXcd> values = evaluate_open_loop(loop, omega, at);
  MachineLoci r;
  r.machine = machine.name;
  r.speed_rpm = models::rad_s_to_rpm(speed_rad_s);
  r.break_point = break_point_name(at);
  r.analysis = analyze_mimo_frequency(omega, values);

  const CharacteristicLoci& loci = r.analysis.loci;
  auto gain = [](cd v) { return std::abs(v) - 1.0; };
  auto imag = [](cd v) { return v.imag(); };
  for (int b = 0; b < static_cast<int>(loci.branches.size()); ++b) {
    const auto& branch = loci.branches[b];
    for (std::size_t k = 0; k + 1 < omega.size(); ++k) {
      if (!loci.valid[k] || !loci.valid[k + 1]) continue;
      const cd v0 = branch[k], v1 = branch[k + 1];
      if ((gain(v0) < 0) != (gain(v1) < 0)) {
        LocusCrossing c = refine_crossing(loop, at, b, omega[k], v0, omega[k + 1], v1, gain);
        // 180° + arg λ wrapped to (−180°, 180°]: positive is the usual phase margin (the lag that
        // takes the crossing to −1), negative the lead that does (resonance loops that cross
        // the unit circle in the upper half plane, such as the bending mode's).
        double pm = 180.0 + std::arg(c.value) * 180.0 / std::numbers::pi;
        if (pm > 180.0) pm -= 360.0;
        c.margin = pm;
        r.gain_crossovers.push_back(c);
      }
      if ((imag(v0) < 0) != (imag(v1) < 0) && std::min(v0.real(), v1.real()) < 0.0) {
        LocusCrossing c = refine_crossing(loop, at, b, omega[k], v0, omega[k + 1], v1, imag);
        if (c.value.real() < 0.0) {
          c.margin = 1.0 / std::abs(c.value);
          r.phase_crossovers.push_back(c);
        }
      }
    }
  }
  r.min_phase_margin_deg = std::numeric_limits<double>::infinity();
  for (const auto& c : r.gain_crossovers) {
    r.min_phase_margin_deg = std::min(r.min_phase_margin_deg, std::abs(c.margin));
    const auto nearest = std::min_element(omega.begin(), omega.end(), [&](double a, double b) {
      return std::abs(a - kTwoPi * c.frequency_hz) < std::abs(b - kTwoPi * c.frequency_hz);
    });
    const auto& point = r.analysis.points[nearest - omega.begin()];
    if (point.valid) {
      r.max_henrici_near_crossover =
          std::max(r.max_henrici_near_crossover, point.normality.henrici_departure);
    }
  }
  r.min_gain_margin_upper = std::numeric_limits<double>::infinity();
  r.max_gain_margin_lower = 0.0;
  for (const auto& c : r.phase_crossovers) {
    if (c.margin > 1.0) r.min_gain_margin_upper = std::min(r.min_gain_margin_upper, c.margin);
    if (c.margin < 1.0) r.max_gain_margin_lower = std::max(r.max_gain_margin_lower, c.margin);
  }
  int valid = 0, gershgorin = 0, mees = 0;
  for (const auto& p : r.analysis.points) {
    if (!p.valid) continue;
    ++valid;
    gershgorin += p.bands.row_ratio_critical < 1.0 ? 1 : 0;
    mees += p.rows_critical.achieved_ratio < 1.0 ? 1 : 0;
  }
  if (valid > 0) {
    r.gershgorin_excludes_fraction = static_cast<double>(gershgorin) / valid;
    r.mees_excludes_fraction = static_cast<double>(mees) / valid;
  }
  return r;
}

MachineSensitivity analyze_machine_sensitivity(const models::AmbMachine& machine,
                                               double speed_rad_s,
                                               const MachineFrequencyOptions& options) {
  const std::vector<double> omega = machine_frequency_grid(machine, speed_rad_s, options);
  const models::MachineLoop loop(machine, speed_rad_s);
  MachineSensitivity r;
  r.machine = machine.name;
  r.speed_rpm = models::rad_s_to_rpm(speed_rad_s);
  for (double w : omega) r.frequency_hz.push_back(w / kTwoPi);
  r.input = analyze_mimo_frequency(
      omega, evaluate_open_loop(loop, omega, models::LoopBreakPoint::kBearingInput));
  r.output = analyze_mimo_frequency(
      omega, evaluate_open_loop(loop, omega, models::LoopBreakPoint::kSensorOutput));
  refine_peaks(r.input, loop, omega, models::LoopBreakPoint::kBearingInput);
  refine_peaks(r.output, loop, omega, models::LoopBreakPoint::kSensorOutput);
  r.input_channels = channel_peaks(r.input, machine.bearing_channel_names());
  r.output_channels = channel_peaks(r.output, machine.sensor_channel_names());
  for (const auto& c : r.input_channels) r.worst_zone = std::max(r.worst_zone, c.zone);
  return r;
}

}  // namespace ambra::analysis
