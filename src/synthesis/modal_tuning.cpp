#include "ambra/synthesis/modal_tuning.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <variant>

#include "ambra/models/amb_loop.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/golden_section.hpp"

namespace ambra::synthesis {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// Score of a controller whose nominal loop is unstable at some speed: far below any slack a
// stable one can have, so the search always prefers stability.
constexpr double kUnstableScore = -100.0;

// The log-parameter vector of the search: per channel kp, Ti, Td, lowpass ω, ζ, pair ω_z, ζ_z,
// ω_p, ζ_p (kChannelSize entries, translation then tilt), then the shared T_f.
constexpr std::size_t kChannelSize = 9;
constexpr std::size_t kParameterCount = 2 * kChannelSize + 1;

std::array<double*, kChannelSize> fields_of(ModalChannelParameters& c) {
  return {&c.kp,
          &c.ti_s,
          &c.td_s,
          &c.lowpass_rad_s,
          &c.lowpass_zeta,
          &c.pair_zero_rad_s,
          &c.pair_zero_zeta,
          &c.pair_pole_rad_s,
          &c.pair_pole_zeta};
}

// Damping ratios among a channel's fields: searched in [0.02, 1], not around their start.
bool is_damping(std::size_t field) { return field == 4 || field == 6 || field == 8; }

std::vector<double> to_vector(ModalControllerParameters p) {
  std::vector<double> v;
  for (ModalChannelParameters* c : {&p.translation, &p.tilt}) {
    for (double* f : fields_of(*c)) v.push_back(*f);
  }
  v.push_back(p.derivative_filter_s);
  return v;
}

ModalControllerParameters from_vector(const std::vector<double>& v) {
  ModalControllerParameters p;
  std::size_t i = 0;
  for (ModalChannelParameters* c : {&p.translation, &p.tilt}) {
    for (double* f : fields_of(*c)) *f = v[i++];
  }
  p.derivative_filter_s = v[i];
  return p;
}

// The first flexible mode's free frequency √(K_ii/M_ii) [rad/s] (the bending mode of paper
// 000's rotor), or 0 when the rotor has none.
double first_flexible_frequency(const models::ModalRotor& r) {
  double best = 0.0;
  for (Eigen::Index i = 0; i < r.stiffness.rows(); ++i) {
    if (r.stiffness(i, i) > 0.0 && r.mass(i, i) > 0.0) {
      const double w = std::sqrt(r.stiffness(i, i) / r.mass(i, i));
      if (best == 0.0 || w < best) best = w;
    }
  }
  return best;
}

double score_of(const std::vector<ModalMargins>& margins, const std::vector<ModalMargins>& original,
                const ModalTuningTargets& t) {
  double score = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < margins.size(); ++i) {
    const ModalMargins& m = margins[i];
    if (!m.nominal_stable) return kUnstableScore;
    const double controller_slack =
        std::isfinite(t.controller_gain_ratio)
            ? std::log(t.controller_gain_ratio * original[i].controller_peak_a_per_m /
                       m.controller_peak_a_per_m) /
                  0.1
            : std::numeric_limits<double>::infinity();
    score =
        std::min({score, std::log(t.uncertainty.gains.bearing_lower / m.gain_lower) / 0.1,
                  std::log(m.gain_upper / t.uncertainty.gains.bearing_upper) / 0.1,
                  (-m.penetration - t.performance_clearance) / 0.05,
                  (m.bending_phase_deg - original[i].bending_phase_deg) / 10.0, controller_slack});
  }
  return score;
}

// max σ̄(G_C(j2πf)) on a log grid of the band (200 points per decade, then a golden-section
// refinement around the largest sample); the controller does not depend on speed.
std::pair<double, double> controller_peak(const models::AmbMachine& machine, double f_min_hz,
                                          double f_max_hz) {
  const models::MachineLoop loop(machine, 0.0);
  auto gain = [&](double log_f) {
    const double w = 2.0 * std::numbers::pi * std::pow(10.0, log_f);
    lti::ResponseStatus status = lti::ResponseStatus::kOk;
    const Eigen::MatrixXcd g = loop.controller({0.0, w}, &status);
    if (status != lti::ResponseStatus::kOk) return std::numeric_limits<double>::infinity();
    return Eigen::JacobiSVD<Eigen::MatrixXcd>(g).singularValues()(0);
  };
  const double a = std::log10(f_min_hz), b = std::log10(f_max_hz);
  const int points = std::max(2, static_cast<int>(std::ceil(200.0 * (b - a))) + 1);
  const double step = (b - a) / (points - 1);
  double best = -1.0, best_x = a;
  for (int k = 0; k < points; ++k) {
    const double x = a + step * k, g = gain(x);
    if (g > best) {
      best = g;
      best_x = x;
    }
  }
  const numerics::GoldenMinimum refined = numerics::golden_section_minimum(
      [&](double x) { return -gain(x); }, std::max(a, best_x - step), std::min(b, best_x + step),
      1e-6, 60);
  if (-refined.value > best) {
    best = -refined.value;
    best_x = refined.argument;
  }
  return {best, std::pow(10.0, best_x)};
}

}  // namespace

models::AmbMachine with_modal_controller(const models::AmbMachine& machine,
                                         const ModalControllerParameters& p) {
  models::AmbMachine m = machine;
  const models::ModalStructure modal =
      models::modal_structure(m.rotor, models::rigid_body_modes(m.rotor));
  m.controller.coupling = modal.coupling;
  m.controller.sensor_transform = modal.sensor_transform;
  m.controller.channel_names = modal.channel_names;
  m.controller.blocks.clear();
  int channel = 0;
  for (const ModalChannelParameters* c : {&p.translation, &p.tilt}) {
    m.controller.blocks.push_back(
        {models::PidBlock{c->kp, c->ti_s, c->kp * c->td_s, p.derivative_filter_s}, {channel}});
    m.controller.blocks.push_back(
        {models::LowPass2Block{c->lowpass_rad_s, c->lowpass_zeta}, {channel}});
    m.controller.blocks.push_back({models::PoleZeroPairBlock{c->pair_zero_rad_s, c->pair_zero_zeta,
                                                             c->pair_pole_rad_s, c->pair_pole_zeta},
                                   {channel}});
    ++channel;
  }
  models::validate_machine(m);
  return m;
}

ModalControllerParameters modal_equivalent(const models::AmbMachine& machine) {
  const models::PidBlock* pid = nullptr;
  const models::LowPass2Block* lowpass = nullptr;
  for (const models::ControllerBlock& b : machine.controller.blocks) {
    if (!b.channels.empty()) {
      throw std::invalid_argument(
          "modal_equivalent: the controller's blocks must apply to every "
          "channel (a decentralized PID and low-pass, as paper 000 A4)");
    }
    if (const auto* p = std::get_if<models::PidBlock>(&b.kind)) pid = p;
    if (const auto* l = std::get_if<models::LowPass2Block>(&b.kind)) lowpass = l;
  }
  if (pid == nullptr || lowpass == nullptr || machine.controller.blocks.size() != 2 ||
      machine.controller.sensor_transform.size() != 0) {
    throw std::invalid_argument(
        "modal_equivalent: the redesign starts from a decentralized controller of one PID and "
        "one second-order low-pass per channel (paper 000 A4); this machine's controller is "
        "different");
  }
  const std::vector<int> rigid = models::rigid_body_modes(machine.rotor);
  (void)models::modal_structure(machine.rotor, rigid);  // throws for a non-modal rotor
  const std::size_t k = rigid.size();
  Eigen::MatrixXd cs(machine.rotor.num_sensors(), static_cast<Eigen::Index>(k));
  Eigen::MatrixXd bb(static_cast<Eigen::Index>(k), machine.rotor.num_bearings());
  for (std::size_t j = 0; j < k; ++j) {
    cs.col(static_cast<Eigen::Index>(j)) = machine.rotor.sensor_output.col(rigid[j]);
    bb.row(static_cast<Eigen::Index>(j)) = machine.rotor.bearing_input.row(rigid[j]);
  }
  // The original's modal gain matrix on the rigid modes; its diagonal is what a modal
  // controller with the same channel filter must reproduce.
  const Eigen::MatrixXd g = bb * machine.controller.coupling * cs;
  const double td =
      pid->proportional_gain != 0.0 ? pid->derivative_gain / pid->proportional_gain : 0.0;
  const double wb = first_flexible_frequency(machine.rotor);
  ModalControllerParameters p;
  for (ModalChannelParameters* c : {&p.translation, &p.tilt}) {
    c->ti_s = pid->integral_time_s;
    c->td_s = td;
    c->lowpass_rad_s = lowpass->natural_frequency_rad_s;
    c->lowpass_zeta = lowpass->damping_ratio;
    c->pair_zero_rad_s = c->pair_pole_rad_s =
        wb > 0.0 ? wb : 2.0 * lowpass->natural_frequency_rad_s;
    c->pair_zero_zeta = c->pair_pole_zeta = 0.3;
  }
  p.translation.kp = g(0, 0) * pid->proportional_gain;
  p.tilt.kp = g(1, 1) * pid->proportional_gain;
  p.derivative_filter_s = pid->derivative_filter_time_s;
  if (!(p.translation.kp > 0.0 && p.tilt.kp > 0.0 && pid->integral_time_s > 0.0 && td > 0.0 &&
        p.derivative_filter_s > 0.0)) {
    throw std::invalid_argument(
        "modal_equivalent: the PID needs kp, Ti, kd and Tf > 0 and the "
        "modal gains of the coupling must be positive");
  }
  return p;
}

std::vector<ModalMargins> modal_margins(const models::AmbMachine& machine,
                                        const ModalTuningTargets& targets) {
  models::AmbMachine m = machine;
  m.uncertainty = targets.uncertainty;
  const auto [peak, peak_hz] =
      controller_peak(m, targets.controller_band_min_hz, targets.controller_band_max_hz);
  std::vector<ModalMargins> out;
  for (double rpm : targets.speeds_rpm) {
    const double speed = models::rpm_to_rad_s(rpm);
    analysis::GeneralizedNyquistOptions full;
    full.performance_scales = {1.0};
    full.compare_with_eigenvalues = false;
    const analysis::GeneralizedNyquistResult r =
        analysis::analyze_generalized_nyquist(m, speed, full);
    ModalMargins mm;
    mm.speed_rpm = rpm;
    mm.controller_peak_a_per_m = peak;
    mm.controller_peak_hz = peak_hz;
    mm.nominal_stable = r.nominal_stable && r.nominal_certified;
    mm.gain_lower = r.robust_gain.lower;
    mm.gain_upper = r.robust_gain.upper;
    mm.penetration = r.performance.empty() ? 0.0 : r.performance[0].depth;
    if (mm.nominal_stable) {
      analysis::GeneralizedNyquistOptions band = full;
      band.frequency.min_frequency_hz = targets.bending_band_min_hz;
      band.frequency.max_frequency_hz = targets.bending_band_max_hz;
      band.structured = true;
      mm.bending_phase_deg = analysis::analyze_generalized_nyquist(m, speed, band).robust_phase_deg;
    }
    out.push_back(mm);
  }
  return out;
}

void ModalTuningOptions::validate() const {
  numerics::require_count(max_evaluations, 1, 10'000'000, "modal_tuning.max_evaluations");
  numerics::require_count(restarts, 0, 1000, "modal_tuning.restarts");
  if (targets.speeds_rpm.empty()) {
    throw std::invalid_argument("modal_tuning.targets.speeds_rpm: no target speed given");
  }
  for (const double rpm : targets.speeds_rpm) {
    numerics::require_non_negative(rpm, "modal_tuning.targets.speeds_rpm");
  }
  numerics::require_finite(targets.performance_clearance,
                           "modal_tuning.targets.performance_clearance");
  const auto band = [](double lo, double hi, const char* field) {
    numerics::require_positive(lo, field);
    numerics::require_positive(hi, field);
    if (!(hi > lo)) numerics::reject_argument(field, hi, "must be above the band's lower end");
  };
  band(targets.bending_band_min_hz, targets.bending_band_max_hz,
       "modal_tuning.targets.bending_band_hz");
  band(targets.controller_band_min_hz, targets.controller_band_max_hz,
       "modal_tuning.targets.controller_band_hz");
  if (!(targets.controller_gain_ratio > 1.0)) {
    numerics::reject_argument("modal_tuning.targets.controller_gain_ratio",
                              targets.controller_gain_ratio, "must be > 1 (inf: no limit)");
  }
}

ModalTuningResult tune_modal_controller(const models::AmbMachine& machine,
                                        const ModalTuningOptions& options) {
  options.validate();
  ModalTuningResult r;
  r.original = machine;
  r.start = modal_equivalent(machine);
  r.original_margins = modal_margins(machine, options.targets);
  r.start_margins = modal_margins(with_modal_controller(machine, r.start), options.targets);
  r.start_score = score_of(r.start_margins, r.original_margins, options.targets);

  const std::vector<double> start = to_vector(r.start);
  const std::size_t n = start.size();
  assert(n == kParameterCount);
  std::vector<double> x(n), lower(n), upper(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = std::log(start[i]);
    // A factor e² ≈ 7.4 either way: wide enough to move a crossover by an octave or reshape
    // the bending phase, narrow enough to stay in the family of the original design.
    lower[i] = x[i] - 2.0;
    upper[i] = x[i] + 2.0;
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    // Integral times up to 20 s: the integrator only has to remove a static load offset, and
    // every search so far drove T_i to the top of a narrower range (its phase lag at the lower
    // gain limit costs more than its gain buys).
    if (i % kChannelSize == 1) upper[i] = std::max(upper[i], std::log(20.0));
    if (is_damping(i % kChannelSize)) {
      lower[i] = std::log(0.02);
      upper[i] = std::log(1.0);
    }
  }
  // Stage 1 searches with the tilt channel's low-pass and pair tied to the translation
  // channel's (13 free parameters), stage 2 frees them (19): the untied search started from the
  // modal equivalent wanders along the kinks of the maximin and ends lower than the same budget
  // spent first on the smaller problem.
  std::vector<std::size_t> tied_free;
  for (std::size_t i = 0; i < n; ++i) {
    const bool tilt_filter = i >= kChannelSize + 3 && i < 2 * kChannelSize;
    if (!tilt_filter) tied_free.push_back(i);
  }
  std::vector<std::size_t> all_free(n);
  for (std::size_t i = 0; i < n; ++i) all_free[i] = i;

  int evaluations = 0;
  double best = r.start_score;
  std::vector<double> best_x = x;  // full log-parameter vector
  auto run_stage = [&](const std::vector<std::size_t>& free, bool tie, int budget) {
    const std::size_t m = free.size();
    auto expand = [&](const std::vector<double>& z) {
      std::vector<double> full = best_x;
      for (std::size_t k = 0; k < m; ++k) full[free[k]] = z[k];
      if (tie) {
        for (std::size_t f = 3; f < kChannelSize; ++f) full[kChannelSize + f] = full[f];
      }
      return full;
    };
    auto objective = [&](const std::vector<double>& z) {
      ++evaluations;
      const std::vector<double> full = expand(z);
      std::vector<double> v(n);
      for (std::size_t i = 0; i < n; ++i) v[i] = std::exp(full[i]);
      double s = kUnstableScore;
      try {
        s = score_of(modal_margins(with_modal_controller(machine, from_vector(v)), options.targets),
                     r.original_margins, options.targets);
      } catch (const std::invalid_argument&) {
        // A parameter set the model rejects scores as an unstable loop.
      }
      // A controller pole on the axis makes the peak infinite (log → -inf); subplex needs
      // finite values.
      if (!std::isfinite(s)) s = kUnstableScore;
      if (s > best) {
        best = s;
        best_x = full;
      }
      if (options.progress) options.progress(evaluations, best);
      return s;
    };
    std::vector<double> lo(m), hi(m), z(m);
    for (std::size_t k = 0; k < m; ++k) {
      lo[k] = lower[free[k]];
      hi[k] = upper[free[k]];
    }
    nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(m));
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_xtol_rel(1e-4);
    opt.set_initial_step(std::vector<double>(m, 0.2));
    using Objective = decltype(objective);
    opt.set_max_objective([](const std::vector<double>& zz, std::vector<double>&,
                             void* data) { return (*static_cast<Objective*>(data))(zz); },
                          &objective);
    // Subplex stops when its simplex collapses, often on a kink of the maximin objective where
    // two slacks are equal; a restart from the best point with fresh steps moves along the kink.
    const int end = std::min(options.max_evaluations, evaluations + budget);
    for (int round = 0; round < options.restarts + 1 && evaluations < end; ++round) {
      opt.set_maxeval(end - evaluations);
      for (std::size_t k = 0; k < m; ++k) z[k] = best_x[free[k]];
      double value = 0.0;
      try {
        opt.optimize(z, value);
      } catch (const nlopt::roundoff_limited&) {
        // The best point found so far stands.
      } catch (const std::runtime_error&) {
        // NLOPT_FAILURE (a degenerate simplex): likewise, the best point stands.
      }
    }
  };
  run_stage(tied_free, true, options.max_evaluations / 2);
  run_stage(all_free, false, options.max_evaluations - evaluations);
  std::vector<double> tuned(n);
  for (std::size_t i = 0; i < n; ++i) tuned[i] = std::exp(best_x[i]);
  r.tuned = from_vector(tuned);
  r.redesign = with_modal_controller(machine, r.tuned);
  r.redesign_margins = modal_margins(r.redesign, options.targets);
  r.score = score_of(r.redesign_margins, r.original_margins, options.targets);
  r.evaluations = evaluations;
  r.targets_met = r.score >= 0.0;
  return r;
}

}  // namespace ambra::synthesis
