#include "ambra/synthesis/modal_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>
#include <variant>

#include "ambra/analysis/root.hpp"

namespace ambra::synthesis {

namespace {

using analysis::json_number;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// Score of a controller whose nominal loop is unstable at some speed: far below any slack a
// stable one can have, so the search always prefers stability.
constexpr double kUnstableScore = -100.0;

std::vector<double> to_vector(const ModalControllerParameters& p) {
  return {p.translation_kp, p.translation_ti_s, p.translation_td_s,    p.tilt_kp,
          p.tilt_ti_s,      p.tilt_td_s,        p.derivative_filter_s, p.lowpass_rad_s,
          p.lowpass_zeta,   p.pair_zero_rad_s,  p.pair_zero_zeta,      p.pair_pole_rad_s,
          p.pair_pole_zeta};
}

ModalControllerParameters from_vector(const std::vector<double>& v) {
  ModalControllerParameters p;
  p.translation_kp = v[0];
  p.translation_ti_s = v[1];
  p.translation_td_s = v[2];
  p.tilt_kp = v[3];
  p.tilt_ti_s = v[4];
  p.tilt_td_s = v[5];
  p.derivative_filter_s = v[6];
  p.lowpass_rad_s = v[7];
  p.lowpass_zeta = v[8];
  p.pair_zero_rad_s = v[9];
  p.pair_zero_zeta = v[10];
  p.pair_pole_rad_s = v[11];
  p.pair_pole_zeta = v[12];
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
    score = std::min({score, std::log(t.uncertainty.gain_lower / m.gain_lower) / 0.1,
                      std::log(m.gain_upper / t.uncertainty.gain_upper) / 0.1,
                      (-m.penetration - t.performance_clearance) / 0.05,
                      (m.bending_phase_deg - original[i].bending_phase_deg) / 10.0});
  }
  return score;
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
  m.controller.blocks = {
      {models::PidBlock{p.translation_kp, p.translation_ti_s, p.translation_kp * p.translation_td_s,
                        p.derivative_filter_s},
       {0}},
      {models::PidBlock{p.tilt_kp, p.tilt_ti_s, p.tilt_kp * p.tilt_td_s, p.derivative_filter_s},
       {1}},
      {models::LowPass2Block{p.lowpass_rad_s, p.lowpass_zeta}, {}},
      {models::PoleZeroPairBlock{p.pair_zero_rad_s, p.pair_zero_zeta, p.pair_pole_rad_s,
                                 p.pair_pole_zeta},
       {}}};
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
  p.translation_kp = g(0, 0) * pid->proportional_gain;
  p.tilt_kp = g(1, 1) * pid->proportional_gain;
  p.translation_ti_s = p.tilt_ti_s = pid->integral_time_s;
  p.translation_td_s = p.tilt_td_s = td;
  p.derivative_filter_s = pid->derivative_filter_time_s;
  p.lowpass_rad_s = lowpass->natural_frequency_rad_s;
  p.lowpass_zeta = lowpass->damping_ratio;
  p.pair_zero_rad_s = p.pair_pole_rad_s = wb > 0.0 ? wb : 2.0 * lowpass->natural_frequency_rad_s;
  p.pair_zero_zeta = p.pair_pole_zeta = 0.3;
  if (!(p.translation_kp > 0.0 && p.tilt_kp > 0.0 && p.translation_ti_s > 0.0 && td > 0.0 &&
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

ModalTuningResult tune_modal_controller(const models::AmbMachine& machine,
                                        const ModalTuningOptions& options) {
  if (options.max_evaluations < 1) throw std::invalid_argument("max_evaluations must be >= 1");
  if (options.targets.speeds_rpm.empty()) throw std::invalid_argument("no target speed given");
  ModalTuningResult r;
  r.original = machine;
  r.start = modal_equivalent(machine);
  r.original_margins = modal_margins(machine, options.targets);
  r.start_margins = modal_margins(with_modal_controller(machine, r.start), options.targets);
  r.start_score = score_of(r.start_margins, r.original_margins, options.targets);

  const std::vector<double> start = to_vector(r.start);
  const std::size_t n = start.size();
  std::vector<double> x(n), lower(n), upper(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = std::log(start[i]);
    // A factor e² ≈ 7.4 either way: wide enough to move a crossover by an octave or reshape
    // the bending phase, narrow enough to stay in the family of the original design.
    lower[i] = x[i] - 2.0;
    upper[i] = x[i] + 2.0;
  }
  for (std::size_t i : {std::size_t{8}, std::size_t{10}, std::size_t{12}}) {  // damping ratios
    lower[i] = std::log(0.02);
    upper[i] = std::log(1.0);
  }
  int evaluations = 0;
  double best = r.start_score;
  std::vector<double> best_x = x;
  auto objective = [&](const std::vector<double>& z) {
    ++evaluations;
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = std::exp(z[i]);
    double s = kUnstableScore;
    try {
      s = score_of(modal_margins(with_modal_controller(machine, from_vector(v)), options.targets),
                   r.original_margins, options.targets);
    } catch (const std::invalid_argument&) {
      // A parameter set the model rejects scores as an unstable loop.
    }
    if (s > best) {
      best = s;
      best_x = z;
    }
    if (options.progress) options.progress(evaluations, best);
    return s;
  };
  nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_maxeval(options.max_evaluations);
  opt.set_xtol_rel(1e-4);
  std::vector<double> step(n, 0.2);
  opt.set_initial_step(step);
  using Objective = decltype(objective);
  opt.set_max_objective([](const std::vector<double>& z, std::vector<double>&,
                           void* data) { return (*static_cast<Objective*>(data))(z); },
                        &objective);
  // Subplex stops when its simplex collapses, often on a kink of the maximin objective where
  // two slacks are equal; a restart from the best point with fresh steps moves along the kink.
  for (int round = 0; round < options.restarts + 1 && evaluations < options.max_evaluations;
       ++round) {
    opt.set_maxeval(options.max_evaluations - evaluations);
    x = best_x;
    double value = 0.0;
    try {
      opt.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
      // The best point found so far stands.
    }
  }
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

nlohmann::json to_json(const ModalMargins& m) {
  return {{"speed_rpm", json_number(m.speed_rpm)},
          {"nominal_stable", m.nominal_stable},
          {"gain_lower", json_number(m.gain_lower)},
          {"gain_upper", json_number(m.gain_upper)},
          {"performance_penetration", json_number(m.penetration)},
          {"bending_phase_deg", json_number(m.bending_phase_deg)}};
}

nlohmann::json to_json(const ModalControllerParameters& p) {
  return {{"translation",
           {{"kp", p.translation_kp}, {"Ti_s", p.translation_ti_s}, {"Td_s", p.translation_td_s}}},
          {"tilt", {{"kp", p.tilt_kp}, {"Ti_s", p.tilt_ti_s}, {"Td_s", p.tilt_td_s}}},
          {"Tf_s", p.derivative_filter_s},
          {"lowpass", {{"omega_rad_s", p.lowpass_rad_s}, {"zeta", p.lowpass_zeta}}},
          {"pole_zero_pair",
           {{"zero_rad_s", p.pair_zero_rad_s},
            {"zeta_zero", p.pair_zero_zeta},
            {"pole_rad_s", p.pair_pole_rad_s},
            {"zeta_pole", p.pair_pole_zeta}}}};
}

nlohmann::json to_json(const ModalTuningResult& r) {
  nlohmann::json original = nlohmann::json::array(), start = nlohmann::json::array(),
                 redesign = nlohmann::json::array();
  for (const auto& m : r.original_margins) original.push_back(to_json(m));
  for (const auto& m : r.start_margins) start.push_back(to_json(m));
  for (const auto& m : r.redesign_margins) redesign.push_back(to_json(m));
  return {{"original", original},           {"modal_equivalent", start},
          {"redesign", redesign},           {"start_parameters", to_json(r.start)},
          {"parameters", to_json(r.tuned)}, {"start_score", json_number(r.start_score)},
          {"score", json_number(r.score)},  {"evaluations", r.evaluations},
          {"targets_met", r.targets_met}};
}

}  // namespace ambra::synthesis
