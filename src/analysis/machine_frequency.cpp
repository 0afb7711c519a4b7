#include "ambra/analysis/machine_frequency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "ambra/analysis/machine_stability.hpp"
#include "ambra/analysis/root.hpp"
#include "ambra/analysis/sensitivity_bounds.hpp"
#include "ambra/lti/frequency_grid.hpp"
#include "ambra/lti/poles_zeros.hpp"

namespace ambra::analysis {

namespace {

using cd = std::complex<double>;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

void check(const MachineFrequencyOptions& o) {
  if (!(o.min_frequency_hz > 0.0) || !(o.max_frequency_hz > o.min_frequency_hz) ||
      !std::isfinite(o.max_frequency_hz)) {
    throw std::invalid_argument("frequency range: expected 0 < min < max [Hz], got " +
                                std::to_string(o.min_frequency_hz) + " .. " +
                                std::to_string(o.max_frequency_hz));
  }
  if (o.base_points < 2) throw std::invalid_argument("frequency grid: at least 2 points");
}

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

nlohmann::json peaks_json(const std::vector<ChannelSensitivityPeak>& peaks) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : peaks) {
    out.push_back({{"channel", p.channel},
                   {"peak", json_number(p.peak)},
                   {"frequency_hz", json_number(p.frequency_hz)},
                   {"iso14839_zone", std::string(1, p.zone)}});
  }
  return out;
}

nlohmann::json crossings_json(const std::vector<LocusCrossing>& crossings, const char* margin) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : crossings) {
    out.push_back({{"branch", c.branch},
                   {"frequency_hz", json_number(c.frequency_hz)},
                   {"re", json_number(c.value.real())},
                   {"im", json_number(c.value.imag())},
                   {margin, json_number(c.margin)}});
  }
  return out;
}

}  // namespace

std::vector<double> machine_frequency_grid(const models::AmbMachine& machine, double speed_rad_s,
                                           const MachineFrequencyOptions& options,
                                           const std::vector<cd>* closed_loop_poles) {
  check(options);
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
  r.input_channels = channel_peaks(r.input, machine.bearing_channel_names());
  r.output_channels = channel_peaks(r.output, machine.sensor_channel_names());
  for (const auto& c : r.input_channels) r.worst_zone = std::max(r.worst_zone, c.zone);
  return r;
}

nlohmann::json to_json(const MachineLoci& r) {
  return {{"machine", r.machine},
          {"speed_rpm", json_number(r.speed_rpm)},
          {"break_point", r.break_point},
          {"gain_crossovers", crossings_json(r.gain_crossovers, "phase_margin_deg")},
          {"phase_crossovers", crossings_json(r.phase_crossovers, "gain_margin")},
          {"min_phase_margin_deg", json_number(r.min_phase_margin_deg)},
          {"gain_margin_upper", json_number(r.min_gain_margin_upper)},
          {"gain_margin_lower", json_number(r.max_gain_margin_lower)},
          {"max_henrici_near_crossover", json_number(r.max_henrici_near_crossover)},
          {"gershgorin_rows_exclude_fraction", json_number(r.gershgorin_excludes_fraction)},
          {"mees_rows_exclude_fraction", json_number(r.mees_excludes_fraction)},
          {"frequency_analysis", to_json(r.analysis)}};
}

nlohmann::json to_json(const MachineSensitivity& r) {
  auto peak = [](const GridPeak& p) {
    return nlohmann::json{{"value", json_number(p.status == GridPeak::Status::kUnbounded
                                                    ? std::numeric_limits<double>::infinity()
                                                    : p.value)},
                          {"frequency_hz", json_number(p.omega_rad_s / kTwoPi)}};
  };
  return {{"machine", r.machine},
          {"speed_rpm", json_number(r.speed_rpm)},
          {"iso14839_worst_zone", std::string(1, r.worst_zone)},
          {"plant_input",
           {{"max_sensitivity", peak(r.input.sensitivity_peak)},
            {"max_complementary", peak(r.input.complementary_peak)},
            {"channels", peaks_json(r.input_channels)},
            {"frequency_analysis", to_json(r.input)}}},
          {"plant_output",
           {{"max_sensitivity", peak(r.output.sensitivity_peak)},
            {"max_complementary", peak(r.output.complementary_peak)},
            {"channels", peaks_json(r.output_channels)},
            {"frequency_analysis", to_json(r.output)}}}};
}

}  // namespace ambra::analysis
