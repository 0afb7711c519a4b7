#include "ambra/simulation/time_simulation.hpp"

#include <algorithm>
#include <atomic>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <complex>
#include <deque>
#include <limits>
#include <mutex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <thread>
#include <utility>

#include "ambra/numerics/check.hpp"
#include "ambra/models/amb_loop.hpp"
#include "ambra/models/magnetic_bearing.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/lti/discretization.hpp"

namespace ambra::simulation {

namespace odeint = boost::numeric::odeint;
using models::AmbMachine;
using models::RadialBearingAxisParameters;
using State = std::vector<double>;

double SpeedProfile::speed_rad_s(double t) const {
  if (ramp_end_s <= ramp_start_s || t <= ramp_start_s) return start_rad_s;
  if (t >= ramp_end_s) return end_rad_s;
  return start_rad_s + (end_rad_s - start_rad_s) * (t - ramp_start_s) / (ramp_end_s - ramp_start_s);
}

double SpeedProfile::acceleration_rad_s2(double t) const {
  if (ramp_end_s <= ramp_start_s || t < ramp_start_s || t >= ramp_end_s) return 0.0;
  return (end_rad_s - start_rad_s) / (ramp_end_s - ramp_start_s);
}

double SpeedProfile::angle_rad(double t) const {
  if (ramp_end_s <= ramp_start_s || t <= ramp_start_s) return start_rad_s * t;
  const double ramp_t = std::min(t, ramp_end_s) - ramp_start_s;
  const double a = (end_rad_s - start_rad_s) / (ramp_end_s - ramp_start_s);
  double angle = start_rad_s * ramp_start_s + start_rad_s * ramp_t + 0.5 * a * ramp_t * ramp_t;
  if (t > ramp_end_s) angle += end_rad_s * (t - ramp_end_s);
  return angle;
}

models::AmbMachine linearized_at_centre(const models::AmbMachine& machine) {
  models::AmbMachine linear = machine;
  for (std::size_t b = 0; b < linear.bearings.size(); ++b) {
    models::RadialBearing& bearing = linear.bearings[b];
    if (!bearing.magnetics) {
      throw std::invalid_argument("bearings[" + std::to_string(b) +
                                  "]: no magnetics to linearize (add [bearings.magnetics])");
    }
    const models::AxisState s = models::evaluate_axis(*bearing.magnetics, 0.0, 0.0);
    bearing.current_stiffness_n_per_a = s.current_stiffness_n_per_a;
    bearing.negative_stiffness_n_per_m = s.position_stiffness_n_per_m;
    bearing.dynamic_inductance_h = s.control_inductance_h;
  }
  return linear;
}

namespace {

// The modal vector of a rigid translation that moves every bearing plane by one metre: in the
// span of the rigid-body modes, B_bᵀ e = 1.
Eigen::VectorXd rigid_translation(const AmbMachine& machine) {
  const models::ModalRotor& r = machine.rotor;
  const std::vector<int> rigid = models::rigid_body_modes(r);
  Eigen::MatrixXd bt(r.num_bearings(), static_cast<Eigen::Index>(rigid.size()));
  for (std::size_t k = 0; k < rigid.size(); ++k) {
    bt.col(static_cast<Eigen::Index>(k)) = r.bearing_input.row(rigid[k]).transpose();
  }
  const Eigen::VectorXd er =
      bt.completeOrthogonalDecomposition().solve(Eigen::VectorXd::Ones(r.num_bearings()));
  if (rigid.empty() || (bt * er - Eigen::VectorXd::Ones(r.num_bearings())).norm() > 1e-9) {
    throw std::invalid_argument(
        "gravity and unbalance need rigid-body modes (zero rows of rotor.K) that translate every "
        "bearing plane alike");
  }
  Eigen::VectorXd e = Eigen::VectorXd::Zero(r.num_modes());
  for (std::size_t k = 0; k < rigid.size(); ++k) e(rigid[k]) = er(static_cast<Eigen::Index>(k));
  return e;
}

// The static equilibrium of one direction under the modal load `modal_force`, with the
// controller's integral action holding every controller channel at zero:
//   K q − B_b f = modal_force,  T_S K_S C_S q = 0.
struct StaticSolution {
  Eigen::VectorXd modal_displacement;  // q
  Eigen::VectorXd bearing_force_n;     // f, what each bearing must produce
};

StaticSolution solve_static(const AmbMachine& machine, const Eigen::VectorXd& modal_force,
                            int direction) {
  const models::ModalRotor& r = machine.rotor;
  const Eigen::Index n = r.num_modes();
  const int nb = r.num_bearings();
  const int ns = r.num_sensors();
  Eigen::MatrixXd ks = Eigen::MatrixXd::Zero(ns, ns);
  for (int j = 0; j < ns; ++j) ks(j, j) = machine.sensor_gains[direction * ns + j];
  Eigen::MatrixXd channels = ks * r.sensor_output;
  if (machine.controller.sensor_transform.size() != 0) {
    channels = machine.controller.sensor_transform * channels;
  }
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n + channels.rows(), n + nb);
  system.topLeftCorner(n, n) = r.stiffness;
  system.topRightCorner(n, nb) = -r.bearing_input;
  system.bottomLeftCorner(channels.rows(), n) = channels;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(system.rows());
  rhs.head(n) = modal_force;
  const Eigen::VectorXd x = system.completeOrthogonalDecomposition().solve(rhs);
  if ((system * x - rhs).norm() > 1e-9 * std::max(1.0, rhs.norm())) {
    throw std::invalid_argument(
        "gravity: no static equilibrium with the sensors held at zero (the controller channels "
        "and bearings do not determine the rigid-body position)");
  }
  return {x.head(n), x.tail(nb)};
}

// A rough magnitude of each controller state for 1 µm at the sensors, at 100 Hz (where AMB
// controllers act): the scale that makes one absolute tolerance fit every state.
Eigen::VectorXd controller_state_scales(const lti::StateSpace& c) {
  const Eigen::Index n = c.num_states();
  Eigen::VectorXd scale(n);
  if (n == 0) return scale;
  const std::complex<double> s(0.0, 2.0 * std::numbers::pi * 100.0);
  const Eigen::MatrixXcd resolvent =
      (s * Eigen::MatrixXcd::Identity(n, n) - c.a().cast<std::complex<double>>())
          .partialPivLu()
          .solve(c.b().cast<std::complex<double>>());
  for (Eigen::Index k = 0; k < n; ++k) {
    scale(k) = std::max(1e-6 * resolvent.row(k).cwiseAbs().sum(), 1e-300);
  }
  return scale;
}

// Quantities at one instant besides the state derivative, for the trace and the peaks.
struct Auxiliary {
  Eigen::VectorXd modal_displacement;    // 2 n
  Eigen::VectorXd modal_velocity;        // 2 n
  Eigen::VectorXd bearing_displacement;  // 2 n_b
  Eigen::VectorXd sensor_signal;         // 2 n_s
  Eigen::VectorXd control_current;       // 2 n_b
  Eigen::VectorXd coil_current;          // 4 n_b or 2 n_b
  Eigen::VectorXd coil_voltage;
  Eigen::VectorXd contact_force;  // n_b
  bool current_limited = false;
  bool voltage_saturated = false;
  bool outside_gap = false;
};

class Model {
 public:
  Model(const AmbMachine& machine, const SimulationOptions& options)
      : machine_(machine), options_(options) {
    const models::ModalRotor& r = machine.rotor;
    n_ = r.num_modes();
    nb_ = r.num_bearings();
    ns_ = r.num_sensors();
    mass_llt_.compute(r.mass);
    circulatory_ = r.circulatory_damping ? r.damping : Eigen::MatrixXd::Zero(n_, n_);
    controller_ = models::controller_state_space(machine);
    if (options.actuator == ActuatorModel::kNonlinear) {
      if (const std::optional<int> b = first_bearing_without_magnetics(machine)) {
        throw std::invalid_argument(
            "bearings[" + std::to_string(*b) +
            "]: the nonlinear simulation needs the bearing's magnetic circuit "
            "([bearings.magnetics] in the machine file), or use the linear actuator");
      }
      for (const models::RadialBearing& b : machine.bearings) b.magnetics->validate();
    }
    const int per_axis = options.actuator == ActuatorModel::kNonlinear ? 2 : 1;
    actuator_states_ = options.actuator == ActuatorModel::kNone ? 0 : 2 * nb_ * per_axis;
    controller_states_ =
        options.timing == ControllerTiming::kContinuous ? controller_.num_states() : 0;
    size_ = 4 * n_ + actuator_states_ + controller_states_;
    scale_ = Eigen::VectorXd::Ones(size_);
    scale_.segment(0, 2 * n_).setConstant(1e-6);
    scale_.segment(2 * n_, 2 * n_).setConstant(1e-3);
    for (int a = 0; a < 2 * nb_ && actuator_states_ > 0; ++a) {
      if (options.actuator == ActuatorModel::kNonlinear) {
        const RadialBearingAxisParameters& p = *machine.bearings[a % nb_].magnetics;
        const double bias_flux =
            models::solve_magnet_flux(p, p.bias_current_a, p.nominal_gap_m).flux_wb;
        scale_(4 * n_ + 2 * a) = scale_(4 * n_ + 2 * a + 1) = bias_flux;
      } else {
        scale_(4 * n_ + a) = 1e-3;
      }
    }
    if (controller_states_ > 0) {
      scale_.tail(controller_states_) = controller_state_scales(controller_);
    }
    held_command_ = Eigen::VectorXd::Zero(2 * nb_);
    noise_ = Eigen::VectorXd::Zero(2 * ns_);
    if (!options.unbalance.unbalance_kg_m.empty()) {
      unbalance_ = Eigen::Map<const Eigen::VectorXd>(options.unbalance.unbalance_kg_m.data(), nb_);
      unbalance_angle_ = options.unbalance.angle_rad.empty()
                             ? Eigen::VectorXd::Zero(nb_)
                             : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                                   options.unbalance.angle_rad.data(), nb_));
    }
    gravity_force_ = Eigen::VectorXd::Zero(n_);
    if (options.gravity_m_s2 != 0.0) {
      gravity_force_ = -options.gravity_m_s2 * (r.mass * rigid_translation(machine));
    }
    has_touchdown_ = options.use_touchdown && machine.touchdown.has_value();
    // Work vectors, so that evaluations do not allocate.
    qx_.resize(n_);
    qy_.resize(n_);
    vx_.resize(n_);
    vy_.resize(n_);
    fx_.resize(nb_);
    fy_.resize(nb_);
    rhs_.resize(n_);
    y_.resize(2 * ns_);
    u_.resize(2 * nb_);
    s_.resize(2 * nb_);
    sdot_.resize(2 * nb_);
  }

  int size() const { return size_; }
  int controller_states() const { return controller_states_; }
  const Eigen::VectorXd& scale() const { return scale_; }
  const lti::StateSpace& controller() const { return controller_; }
  Eigen::VectorXd& held_command() { return held_command_; }
  Eigen::VectorXd& noise() { return noise_; }

  // The sensor signals K_S C_S q + noise of scaled state z.
  Eigen::VectorXd sensors(const State& z) const {
    Eigen::VectorXd y(2 * ns_);
    const models::ModalRotor& r = machine_.rotor;
    for (int d = 0; d < 2; ++d) {
      Eigen::VectorXd q(n_);
      for (Eigen::Index k = 0; k < n_; ++k) q(k) = z[d * n_ + k] * scale_(d * n_ + k);
      y.segment(d * ns_, ns_) = r.sensor_output * q;
    }
    for (int j = 0; j < 2 * ns_; ++j) y(j) = machine_.sensor_gains[j] * y(j) + noise_(j);
    return y;
  }

  // dz/dt of the scaled state, and the auxiliary quantities when `aux` is given.
  void evaluate(const State& z, State& dz, double t, Auxiliary* aux) {
    const models::ModalRotor& r = machine_.rotor;
    for (Eigen::Index k = 0; k < n_; ++k) {
      qx_(k) = z[k] * scale_(k);
      qy_(k) = z[n_ + k] * scale_(n_ + k);
      vx_(k) = z[2 * n_ + k] * scale_(2 * n_ + k);
      vy_(k) = z[3 * n_ + k] * scale_(3 * n_ + k);
    }
    s_.head(nb_).noalias() = r.bearing_input.transpose() * qx_;
    s_.tail(nb_).noalias() = r.bearing_input.transpose() * qy_;
    sdot_.head(nb_).noalias() = r.bearing_input.transpose() * vx_;
    sdot_.tail(nb_).noalias() = r.bearing_input.transpose() * vy_;
    y_.head(ns_).noalias() = r.sensor_output * qx_;
    y_.tail(ns_).noalias() = r.sensor_output * qy_;
    for (int j = 0; j < 2 * ns_; ++j) y_(j) = machine_.sensor_gains[j] * y_(j) + noise_(j);

    const int ctrl = 4 * n_ + actuator_states_;
    if (controller_states_ > 0) {
      Eigen::VectorXd& xc = controller_work_;
      xc.resize(controller_states_);
      for (int k = 0; k < controller_states_; ++k) xc(k) = z[ctrl + k] * scale_(ctrl + k);
      u_.noalias() = -options_.gain_factor * (controller_.c() * xc + controller_.d() * y_);
      controller_rate_.noalias() = controller_.a() * xc + controller_.b() * y_;
      for (int k = 0; k < controller_states_; ++k) {
        dz[ctrl + k] = controller_rate_(k) / scale_(ctrl + k);
      }
    } else {
      u_ = held_command_;
    }

    if (aux) {
      aux->modal_displacement.resize(2 * n_);
      aux->modal_displacement << qx_, qy_;
      aux->modal_velocity.resize(2 * n_);
      aux->modal_velocity << vx_, vy_;
      aux->bearing_displacement = s_;
      aux->sensor_signal = y_;
      aux->control_current = u_;
      const int coils = options_.actuator == ActuatorModel::kNonlinear ? 4 * nb_ : 2 * nb_;
      aux->coil_current = Eigen::VectorXd::Zero(coils);
      aux->coil_voltage = Eigen::VectorXd::Zero(coils);
      aux->contact_force = Eigen::VectorXd::Zero(nb_);
      aux->current_limited = aux->voltage_saturated = aux->outside_gap = false;
    }

    const int act = 4 * n_;
    for (int a = 0; a < 2 * nb_; ++a) {
      const int b = a % nb_;
      double force = 0.0;
      if (options_.actuator == ActuatorModel::kNonlinear) {
        const RadialBearingAxisParameters& p = *machine_.bearings[b].magnetics;
        const double cos_alpha = std::cos(p.pole_angle_rad);
        const double k_i = machine_.bearings[b].current_feedback_v_per_a;
        const double reference[2] = {std::clamp(p.bias_current_a + u_(a), 0.0, p.max_current_a),
                                     std::clamp(p.bias_current_a - u_(a), 0.0, p.max_current_a)};
        const double gap_change = s_(a) * cos_alpha;
        // A rotor at a pole face is outside the model (the touchdown bearings are meant to
        // prevent it); the gap is kept at 1 % of nominal so that the run reaches a verdict.
        const double min_gap = 0.01 * p.nominal_gap_m;
        const double gaps[2] = {std::max(p.nominal_gap_m - gap_change, min_gap),
                                std::max(p.nominal_gap_m + gap_change, min_gap)};
        const double linkage_per_flux = static_cast<double>(p.poles_per_magnet) * p.turns_per_pole;
        double pull[2];
        for (int m = 0; m < 2; ++m) {
          const int idx = act + 2 * a + m;
          const double flux = std::max(z[idx] * scale_(idx), 0.0);
          const double current = models::current_from_flux(p, flux, gaps[m]);
          const double voltage =
              std::clamp(k_i * (reference[m] - current), -p.max_voltage_v, p.max_voltage_v);
          double linkage_rate = voltage - p.coil_resistance_ohm * current;
          // Unipolar amplifier: once the coil current is zero, a negative voltage cannot drive it
          // further (the bridge's diodes block).
          if (flux <= 0.0 && linkage_rate < 0.0) linkage_rate = 0.0;
          dz[idx] = linkage_rate / linkage_per_flux / scale_(idx);
          pull[m] = models::force_from_flux(p, flux);
          if (aux) {
            aux->coil_current(2 * a + m) = current;
            aux->coil_voltage(2 * a + m) = voltage;
            if (reference[m] >= p.max_current_a) aux->current_limited = true;
            if (std::abs(voltage) >= p.max_voltage_v) aux->voltage_saturated = true;
          }
        }
        force = pull[0] - pull[1];
        if (aux && std::abs(gap_change) >= p.nominal_gap_m) aux->outside_gap = true;
      } else if (options_.actuator == ActuatorModel::kLinear) {
        const models::RadialBearing& bearing = machine_.bearings[b];
        const int idx = act + a;
        const double current = z[idx] * scale_(idx);
        const double voltage = bearing.current_feedback_v_per_a * (u_(a) - current);
        dz[idx] = voltage / bearing.dynamic_inductance_h / scale_(idx);
        force = bearing.current_stiffness_n_per_a * current +
                bearing.negative_stiffness_n_per_m * s_(a);
        if (aux) {
          aux->coil_current(a) = current;
          aux->coil_voltage(a) = voltage;
        }
      }
      (a < nb_ ? fx_(b) : fy_(b)) = force;
    }

    if (has_touchdown_) {
      const models::TouchdownBearing& td = *machine_.touchdown;
      for (int b = 0; b < nb_; ++b) {
        const double radius = std::hypot(s_(b), s_(nb_ + b));
        if (radius <= td.clearance_m) continue;
        const double radial_speed = (s_(b) * sdot_(b) + s_(nb_ + b) * sdot_(nb_ + b)) / radius;
        const double normal =
            std::max(0.0, td.contact_stiffness_n_per_m * (radius - td.clearance_m) +
                              td.contact_damping_n_s_per_m * radial_speed);
        fx_(b) -= normal * s_(b) / radius;
        fy_(b) -= normal * s_(nb_ + b) / radius;
        if (aux) aux->contact_force(b) = normal;
      }
    }

    const double speed = options_.speed.speed_rad_s(t);
    const double acceleration = options_.speed.acceleration_rad_s2(t);
    if (unbalance_.size() > 0) {
      const double angle = options_.speed.angle_rad(t);
      for (int b = 0; b < nb_; ++b) {
        const double phase = angle + unbalance_angle_(b);
        const double c = std::cos(phase), s = std::sin(phase);
        fx_(b) += unbalance_(b) * (speed * speed * c + acceleration * s);
        fy_(b) += unbalance_(b) * (speed * speed * s - acceleration * c);
      }
    }
    for (const ForcePulse& pulse : options_.pulses) {
      if (t >= pulse.start_s && t <= pulse.start_s + pulse.duration_s) {
        const double f = std::numbers::pi * pulse.impulse_n_s / (2.0 * pulse.duration_s) *
                         std::sin(std::numbers::pi * (t - pulse.start_s) / pulse.duration_s);
        (pulse.direction == 0 ? fx_ : fy_)(pulse.bearing) += f;
      }
    }
    for (const ForceStep& step : options_.steps) {
      if (t >= step.start_s) (step.direction == 0 ? fx_ : fy_)(step.bearing) += step.force_n;
    }

    // Paper 000 eq. A2 with Ω(t): M q̈_x + D q̇_x + K q_x + Ω G q̇_y + Ω̇ G q_y + Ω D q_y = B_b f_x
    // (Ω̇ G q from d/dt(Ω G q)), and the mirror image in y.
    rhs_.noalias() = r.bearing_input * fx_;
    rhs_.noalias() -= r.damping * vx_ + r.stiffness * qx_;
    rhs_.noalias() -= speed * (r.gyroscopic * vy_) + acceleration * (r.gyroscopic * qy_);
    rhs_.noalias() -= speed * (circulatory_ * qy_);
    accel_ = mass_llt_.solve(rhs_);
    for (Eigen::Index k = 0; k < n_; ++k) {
      dz[k] = vx_(k) / scale_(k);
      dz[2 * n_ + k] = accel_(k) / scale_(2 * n_ + k);
    }
    rhs_.noalias() = r.bearing_input * fy_ + gravity_force_;
    rhs_.noalias() -= r.damping * vy_ + r.stiffness * qy_;
    rhs_.noalias() += speed * (r.gyroscopic * vx_) + acceleration * (r.gyroscopic * qx_);
    rhs_.noalias() += speed * (circulatory_ * qx_);
    accel_ = mass_llt_.solve(rhs_);
    for (Eigen::Index k = 0; k < n_; ++k) {
      dz[n_ + k] = vy_(k) / scale_(n_ + k);
      dz[3 * n_ + k] = accel_(k) / scale_(3 * n_ + k);
    }
  }

  // The initial state: the static equilibrium under gravity (rotor levitated, integrators
  // charged), plus the options' initial displacement and velocity. Also returns the held command
  // and the discrete controller state for kSampled.
  State initial_state(const lti::StateSpace* discrete, Eigen::VectorXd& discrete_state) {
    State z(static_cast<std::size_t>(size_), 0.0);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(2 * n_);
    Eigen::VectorXd command = Eigen::VectorXd::Zero(2 * nb_);
    Eigen::VectorXd bearing_force = Eigen::VectorXd::Zero(2 * nb_);
    if (options_.gravity_m_s2 != 0.0) {
      const StaticSolution st = solve_static(machine_, gravity_force_, 1);
      q.tail(n_) = st.modal_displacement;
      bearing_force.tail(nb_) = st.bearing_force_n;
    }
    const Eigen::VectorXd s = [&] {
      Eigen::VectorXd out(2 * nb_);
      out.head(nb_) = machine_.rotor.bearing_input.transpose() * q.head(n_);
      out.tail(nb_) = machine_.rotor.bearing_input.transpose() * q.tail(n_);
      return out;
    }();
    const int act = 4 * n_;
    for (int a = 0; a < 2 * nb_; ++a) {
      const int b = a % nb_;
      if (options_.actuator == ActuatorModel::kNonlinear) {
        const RadialBearingAxisParameters& p = *machine_.bearings[b].magnetics;
        const models::StaticOperatingPoint op =
            models::find_static_operating_point(p, bearing_force(a), s(a));
        if (op.status != models::OperatingPointStatus::kFound) {
          throw std::invalid_argument(
              "bearings[" + std::to_string(b) + "]: cannot carry the static load of " +
              std::to_string(bearing_force(a)) + " N within its current limit");
        }
        command(a) = op.control_current_a;
        z[static_cast<std::size_t>(act + 2 * a)] =
            op.state.magnet1.flux.flux_wb / scale_(act + 2 * a);
        z[static_cast<std::size_t>(act + 2 * a + 1)] =
            op.state.magnet2.flux.flux_wb / scale_(act + 2 * a + 1);
      } else if (options_.actuator == ActuatorModel::kLinear) {
        const models::RadialBearing& bearing = machine_.bearings[b];
        command(a) = (bearing_force(a) - bearing.negative_stiffness_n_per_m * s(a)) /
                     bearing.current_stiffness_n_per_a;
        z[static_cast<std::size_t>(act + a)] = command(a) / scale_(act + a);
      }
    }
    for (Eigen::Index k = 0; k < 2 * n_; ++k) z[static_cast<std::size_t>(k)] = q(k) / scale_(k);
    // Controller steady state: A x + B y = 0 (Φ x + Γ y = x when discrete), −g (C x + D y) = i_c.
    const lti::StateSpace& c = discrete ? *discrete : controller_;
    const Eigen::Index nx = c.num_states();
    Eigen::VectorXd y_static(2 * ns_);
    y_static.head(ns_) = machine_.rotor.sensor_output * q.head(n_);
    y_static.tail(ns_) = machine_.rotor.sensor_output * q.tail(n_);
    for (int j = 0; j < 2 * ns_; ++j) y_static(j) *= machine_.sensor_gains[j];
    Eigen::VectorXd xc = Eigen::VectorXd::Zero(nx);
    if (nx > 0 && command.norm() > 0.0) {
      Eigen::MatrixXd system(nx + c.num_outputs(), nx);
      system.topRows(nx) =
          discrete ? Eigen::MatrixXd(c.a() - Eigen::MatrixXd::Identity(nx, nx)) : c.a();
      system.bottomRows(c.num_outputs()) = c.c();
      Eigen::VectorXd rhs(nx + c.num_outputs());
      rhs.head(nx) = -c.b() * y_static;
      rhs.tail(c.num_outputs()) = -command / options_.gain_factor - c.d() * y_static;
      xc = system.completeOrthogonalDecomposition().solve(rhs);
      if ((system * xc - rhs).norm() > 1e-6 * rhs.norm()) {
        throw std::invalid_argument(
            "gravity: the controller has no integral action in every channel, so the static "
            "equilibrium is not the levitated centre; set gravity to 0");
      }
    }
    if (discrete) {
      discrete_state = xc;
      held_command_ = command;
    } else {
      const int ctrl = 4 * n_ + actuator_states_;
      for (Eigen::Index k = 0; k < nx; ++k) {
        z[static_cast<std::size_t>(ctrl + k)] = xc(k) / scale_(ctrl + k);
      }
    }
    for (const auto& [extra, offset] :
         {std::pair{&options_.initial_displacement, 0}, std::pair{&options_.initial_velocity, 2}}) {
      if (extra->size() == 0) continue;
      for (Eigen::Index k = 0; k < 2 * n_; ++k) {
        const Eigen::Index idx = offset * n_ + k;
        z[static_cast<std::size_t>(idx)] += (*extra)(k) / scale_(idx);
      }
    }
    return z;
  }

 private:
  const AmbMachine& machine_;
  const SimulationOptions& options_;
  int n_ = 0;
  int nb_ = 0, ns_ = 0;
  int actuator_states_ = 0, controller_states_ = 0, size_ = 0;
  Eigen::LLT<Eigen::MatrixXd> mass_llt_;
  Eigen::MatrixXd circulatory_;
  lti::StateSpace controller_ = lti::StateSpace::Gain(Eigen::MatrixXd::Zero(1, 1));
  Eigen::VectorXd scale_;
  Eigen::VectorXd held_command_, noise_;
  Eigen::VectorXd unbalance_, unbalance_angle_;
  Eigen::VectorXd gravity_force_;
  bool has_touchdown_ = false;
  Eigen::VectorXd qx_, qy_, vx_, vy_, fx_, fy_, rhs_, accel_, y_, u_, s_, sdot_;
  Eigen::VectorXd controller_work_, controller_rate_;
};

void check_options(const AmbMachine& machine, const SimulationOptions& o) {
  o.validate();
  const int nb = machine.rotor.num_bearings();
  const auto check_target = [&](int bearing, int direction, const char* what) {
    if (bearing < 0 || bearing >= nb || (direction != 0 && direction != 1)) {
      throw std::invalid_argument(std::string("simulation: ") + what + " needs a bearing in 0.." +
                                  std::to_string(nb - 1) + " and direction 0 (x) or 1 (y)");
    }
  };
  for (const ForcePulse& p : o.pulses) {
    check_target(p.bearing, p.direction, "a force pulse");
    numerics::require_positive(p.duration_s, "simulation: pulse duration_s");
  }
  for (const ForceStep& s : o.steps) check_target(s.bearing, s.direction, "a force step");
  const auto n_b = static_cast<std::size_t>(nb);
  if (!o.unbalance.unbalance_kg_m.empty() && o.unbalance.unbalance_kg_m.size() != n_b) {
    throw std::invalid_argument("simulation: unbalance needs one value per bearing plane");
  }
  if (!o.unbalance.angle_rad.empty() && o.unbalance.angle_rad.size() != n_b) {
    throw std::invalid_argument("simulation: unbalance angles need one value per bearing plane");
  }
  const Eigen::Index two_n = 2 * machine.rotor.num_modes();
  if ((o.initial_displacement.size() != 0 && o.initial_displacement.size() != two_n) ||
      (o.initial_velocity.size() != 0 && o.initial_velocity.size() != two_n)) {
    throw std::invalid_argument("simulation: initial displacement/velocity need 2n = " +
                                std::to_string(two_n) + " entries");
  }
}

// Largest radial excursion over the rows [begin, end) from the window's mean or, when `angle`
// is given (unbalance-forced runs), from the least-squares fit c + Σ_h a_h cos hθ + b_h sin hθ
// (h = 1..3: saturation distorts the forced response into harmonics of the speed) of each column:
// what remains is the motion the unbalance does not force (a self-excited oscillation).
double window_amplitude(const Eigen::MatrixXd& displacement, int nb, Eigen::Index begin,
                        Eigen::Index end, const std::vector<double>* angle = nullptr) {
  if (end <= begin) return 0.0;
  const Eigen::Index rows = end - begin;
  constexpr int harmonics = 3;
  Eigen::MatrixXd basis = Eigen::MatrixXd::Ones(rows, angle ? 1 + 2 * harmonics : 1);
  if (angle) {
    for (Eigen::Index k = 0; k < rows; ++k) {
      const double theta = (*angle)[static_cast<std::size_t>(begin + k)];
      for (int h = 1; h <= harmonics; ++h) {
        basis(k, 2 * h - 1) = std::cos(h * theta);
        basis(k, 2 * h) = std::sin(h * theta);
      }
    }
  }
  const auto fit = basis.completeOrthogonalDecomposition();
  const Eigen::MatrixXd window = displacement.middleRows(begin, rows);
  const Eigen::MatrixXd residual = window - basis * fit.solve(window);
  double amplitude = 0.0;
  for (int b = 0; b < nb; ++b) {
    for (Eigen::Index k = 0; k < rows; ++k) {
      amplitude = std::max(amplitude, std::hypot(residual(k, b), residual(k, nb + b)));
    }
  }
  return amplitude;
}

}  // namespace

void SimulationOptions::validate() const {
  const SimulationOptions& o = *this;
  const auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw std::invalid_argument(std::string("simulation: ") + name + " must be finite and > 0");
    }
  };
  positive(o.duration_s, "duration_s");
  positive(o.gain_factor, "gain_factor");
  positive(o.output_rate_hz, "output_rate_hz");
  // The trace is kept in memory, about 600 bytes a row for the compressor (eight small vectors):
  // two million rows (200 s at the default 10 kHz) are about 1.2 GB.
  if (o.duration_s * o.output_rate_hz > 2e6) {
    throw std::invalid_argument(
        "simulation: duration_s x output_rate_hz must not exceed 2e6 recorded rows; shorten the "
        "run or lower the output rate");
  }
  const auto finite = [](double v, const char* name) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument(std::string("simulation: ") + name + " must be finite");
    }
  };
  for (const auto& [v, name] : {std::pair{o.speed.start_rad_s, "speed.start_rad_s"},
                                std::pair{o.speed.end_rad_s, "speed.end_rad_s"},
                                std::pair{o.speed.ramp_start_s, "speed.ramp_start_s"},
                                std::pair{o.speed.ramp_end_s, "speed.ramp_end_s"},
                                std::pair{o.gravity_m_s2, "gravity_m_s2"}}) {
    finite(v, name);
  }
  for (double u : o.unbalance.unbalance_kg_m) finite(u, "unbalance");
  for (double a : o.unbalance.angle_rad) finite(a, "unbalance angle");
  for (const ForcePulse& p : o.pulses) {
    finite(p.impulse_n_s, "pulse impulse_n_s");
    finite(p.start_s, "pulse start_s");
  }
  for (const ForceStep& st : o.steps) {
    finite(st.force_n, "step force_n");
    finite(st.start_s, "step start_s");
  }
  if (!o.initial_displacement.allFinite() || !o.initial_velocity.allFinite()) {
    throw std::invalid_argument("simulation: initial displacement/velocity must be finite");
  }
  positive(o.relative_tolerance, "relative_tolerance");
  positive(o.absolute_tolerance, "absolute_tolerance");
  if (o.timing == ControllerTiming::kSampled) positive(o.sample_rate_hz, "sample_rate_hz");
  if (!(std::isfinite(o.delay_s) && o.delay_s >= 0.0)) {
    throw std::invalid_argument("simulation: delay_s must be finite and >= 0");
  }
  if (o.delay_s > 0.0 && o.timing != ControllerTiming::kSampled) {
    throw std::invalid_argument("simulation: a delay needs the sampled controller");
  }
  if (!(std::isfinite(o.sensor_noise_m) && o.sensor_noise_m >= 0.0)) {
    throw std::invalid_argument("simulation: sensor_noise_m must be finite and >= 0");
  }
  if (o.sensor_noise_m > 0.0) positive(o.noise_rate_hz, "noise_rate_hz");
}

SimulationResult simulate(const AmbMachine& machine, const SimulationOptions& options) {
  models::validate_machine(machine);
  check_options(machine, options);
  Model model(machine, options);
  const int nb = machine.rotor.num_bearings();
  const bool sampled = options.timing == ControllerTiming::kSampled;
  const double period = sampled ? 1.0 / options.sample_rate_hz : 0.0;
  std::optional<lti::StateSpace> discrete;
  if (sampled) discrete = lti::discretize_bilinear(model.controller(), period);
  Eigen::VectorXd discrete_state;
  State z = model.initial_state(discrete ? &*discrete : nullptr, discrete_state);

  std::mt19937_64 random(options.noise_seed);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  const auto draw_noise = [&] {
    if (options.sensor_noise_m <= 0.0) return;
    for (Eigen::Index j = 0; j < model.noise().size(); ++j) {
      model.noise()(j) = options.sensor_noise_m * gaussian(random);
    }
  };

  SimulationResult result;
  result.peaks.bearing_radius_m.assign(static_cast<std::size_t>(nb), 0.0);
  std::vector<Auxiliary> rows;
  const auto rows_expected =
      static_cast<std::size_t>(options.duration_s * options.output_rate_hz) + 2;
  rows.reserve(rows_expected);
  result.trace.time_s.reserve(rows_expected);

  // Breakpoint grids, counted in integers so that instants land exactly.
  long next_output = 0, next_sample = 0, next_noise = 0;
  const double noise_period =
      options.sensor_noise_m > 0.0 && !sampled ? 1.0 / options.noise_rate_hz : 0.0;
  std::deque<std::pair<double, Eigen::VectorXd>> pending;  // (apply at, command)
  std::vector<double> edges;
  for (const ForcePulse& p : options.pulses) {
    edges.push_back(p.start_s);
    edges.push_back(p.start_s + p.duration_s);
  }
  for (const ForceStep& s : options.steps) edges.push_back(s.start_s);
  edges.push_back(options.speed.ramp_start_s);
  edges.push_back(options.speed.ramp_end_s);

  State dz(z.size());
  Auxiliary aux;
  bool in_contact = false;
  std::vector<double> previous_radius(static_cast<std::size_t>(nb), 0.0);
  double previous_time = 0.0;
  const double clearance =
      options.use_touchdown && machine.touchdown ? machine.touchdown->clearance_m : 0.0;
  double limited_time = 0.0, saturated_time = 0.0;

  const auto observe = [&](double t, double dt) {
    model.evaluate(z, dz, t, &aux);
    SimulationPeaks& pk = result.peaks;
    bool touching = false;
    for (int b = 0; b < nb; ++b) {
      const double radius =
          std::hypot(aux.bearing_displacement(b), aux.bearing_displacement(nb + b));
      pk.bearing_radius_m[static_cast<std::size_t>(b)] =
          std::max(pk.bearing_radius_m[static_cast<std::size_t>(b)], radius);
      if (clearance > 0.0 && radius > clearance) {
        touching = true;
        if (!in_contact && !pk.first_contact_s) {
          const double r0 = previous_radius[static_cast<std::size_t>(b)];
          const double fraction =
              radius > r0 ? std::clamp((clearance - r0) / (radius - r0), 0.0, 1.0) : 1.0;
          pk.first_contact_s = previous_time + fraction * (t - previous_time);
        }
      }
      previous_radius[static_cast<std::size_t>(b)] = radius;
    }
    if (touching && !in_contact) ++pk.contact_events;
    in_contact = touching;
    previous_time = t;
    pk.coil_current_a = std::max(pk.coil_current_a, aux.coil_current.cwiseAbs().maxCoeff());
    pk.coil_voltage_v = std::max(pk.coil_voltage_v, aux.coil_voltage.cwiseAbs().maxCoeff());
    pk.control_current_a =
        std::max(pk.control_current_a, aux.control_current.cwiseAbs().maxCoeff());
    pk.contact_force_n = std::max(pk.contact_force_n, aux.contact_force.maxCoeff());
    if (aux.current_limited) limited_time += dt;
    if (aux.voltage_saturated) saturated_time += dt;
    return aux.outside_gap;
  };

  const auto process_events = [&](double t) {
    if (noise_period > 0.0 && t >= static_cast<double>(next_noise) * noise_period) {
      draw_noise();
      ++next_noise;
    }
    if (sampled && t >= static_cast<double>(next_sample) * period) {
      if (options.sensor_noise_m > 0.0) draw_noise();
      const Eigen::VectorXd y = model.sensors(z);
      Eigen::VectorXd command =
          -options.gain_factor * (discrete->c() * discrete_state + discrete->d() * y);
      discrete_state = discrete->a() * discrete_state + discrete->b() * y;
      pending.emplace_back(t + options.delay_s, std::move(command));
      ++next_sample;
    }
    while (!pending.empty() && pending.front().first <= t * (1.0 + 1e-12) + 1e-15) {
      model.held_command() = pending.front().second;
      pending.pop_front();
    }
    if (t >= static_cast<double>(next_output) / options.output_rate_hz) {
      model.evaluate(z, dz, t, &aux);
      rows.push_back(aux);
      result.trace.time_s.push_back(t);
      result.trace.speed_rad_s.push_back(options.speed.speed_rad_s(t));
      ++next_output;
    }
  };

  const auto next_breakpoint = [&](double t) {
    double next = options.duration_s;
    next = std::min(next, static_cast<double>(next_output) / options.output_rate_hz);
    if (sampled) next = std::min(next, static_cast<double>(next_sample) * period);
    if (noise_period > 0.0) next = std::min(next, static_cast<double>(next_noise) * noise_period);
    if (!pending.empty()) next = std::min(next, pending.front().first);
    for (double e : edges) {
      if (e > t) next = std::min(next, e);
    }
    return next;
  };

  auto stepper = odeint::make_controlled(options.absolute_tolerance, options.relative_tolerance,
                                         odeint::runge_kutta_dopri5<State>());
  const auto system = [&](const State& x, State& dxdt, double t) {
    model.evaluate(x, dxdt, t, nullptr);
  };

  draw_noise();
  double t = 0.0;
  double dt = 1e-6;
  observe(0.0, 0.0);
  process_events(0.0);
  long steps = 0;
  double last_progress = 0.0;
  bool left_gap = false;
  while (t < options.duration_s && result.status == IntegrationStatus::kCompleted) {
    const double target = next_breakpoint(t);
    while (t < target) {
      if (++steps > options.max_steps) {
        result.status = IntegrationStatus::kStepLimit;
        break;
      }
      const double remaining = target - t;
      const bool clamped = dt >= remaining;
      const double proposed = dt;
      double step = clamped ? remaining : dt;
      const double t_before = t;
      if (stepper.try_step(system, z, t, step) == odeint::success) {
        ++result.accepted_steps;
        if (clamped) t = target;  // land exactly on the breakpoint
        dt = clamped ? std::max(proposed, step) : step;
        bool finite = true;
        for (double v : z) finite = finite && std::isfinite(v);
        if (!finite) {
          result.status = IntegrationStatus::kNonFinite;
          break;
        }
        left_gap = observe(t, t - t_before) || left_gap;
      } else {
        ++result.rejected_steps;
        dt = step;
        if (dt < 1e-14 * std::max(1.0, t)) {
          result.status = IntegrationStatus::kStepTooSmall;
          break;
        }
      }
    }
    if (result.status != IntegrationStatus::kCompleted) break;
    t = target;
    process_events(t);
    if (options.progress && t - last_progress >= 0.02 * options.duration_s) {
      options.progress(t / options.duration_s);
      last_progress = t;
    }
  }
  result.final_time_s = t;
  result.peaks.current_limited_fraction = limited_time / options.duration_s;
  result.peaks.voltage_saturated_fraction = saturated_time / options.duration_s;

  // The trace.
  const auto count = static_cast<Eigen::Index>(rows.size());
  SimulationTrace& tr = result.trace;
  const auto fill = [&](Eigen::MatrixXd& m, auto member) {
    const Eigen::Index cols = count > 0 ? (rows.front().*member).size() : 0;
    m.resize(count, cols);
    for (Eigen::Index k = 0; k < count; ++k) {
      m.row(k) = (rows[static_cast<std::size_t>(k)].*member).transpose();
    }
  };
  fill(tr.modal_displacement, &Auxiliary::modal_displacement);
  fill(tr.modal_velocity, &Auxiliary::modal_velocity);
  fill(tr.bearing_displacement_m, &Auxiliary::bearing_displacement);
  fill(tr.sensor_signal_m, &Auxiliary::sensor_signal);
  fill(tr.control_current_a, &Auxiliary::control_current);
  fill(tr.coil_current_a, &Auxiliary::coil_current);
  fill(tr.coil_voltage_v, &Auxiliary::coil_voltage);
  fill(tr.contact_force_n, &Auxiliary::contact_force);

  // The verdict: contact first; then growth (or a run that could not finish); then whether the
  // motion of the last fifth is above 1 µm and does not decay against the fifth before it. With
  // unbalance the synchronous response is forced and persists, so it is fitted out (least squares
  // at the rotor angle) and the verdict judges what remains, in fifths of the constant-speed dwell
  // after the ramp when there is one.
  const bool forced = !options.unbalance.unbalance_kg_m.empty();
  const double ramp_end = std::max(options.speed.ramp_end_s, options.speed.ramp_start_s);
  const double judged_from = forced && ramp_end < options.duration_s ? ramp_end : 0.0;
  const double fifth = (options.duration_s - judged_from) / 5.0;
  const auto row_at = [&](double time) {
    return static_cast<Eigen::Index>(std::lower_bound(tr.time_s.begin(), tr.time_s.end(), time) -
                                     tr.time_s.begin());
  };
  const Eigen::Index late_begin = std::min(row_at(options.duration_s - fifth), count - 1);
  const Eigen::Index previous_begin =
      std::min(row_at(options.duration_s - 2.0 * fifth), late_begin);
  std::vector<double> angle;
  if (forced) {
    for (double time : tr.time_s) angle.push_back(options.speed.angle_rad(time));
  }
  const std::vector<double>* synchronous = forced ? &angle : nullptr;
  result.late_amplitude_m =
      window_amplitude(tr.bearing_displacement_m, nb, late_begin, count, synchronous);
  result.previous_amplitude_m =
      window_amplitude(tr.bearing_displacement_m, nb, previous_begin, late_begin, synchronous);
  // Floors: sustained motion below 1 µm is negligible against any AMB's airgap; growth (1.5× per
  // fifth) counts from 0.1 µm, above the integrator's and the static solve's pm-level noise.
  // With unbalance, both floors are at least 5 % of the forced response: what the fit leaves of a
  // heavily saturated forced response (harmonics above the third) stays below 5 % of it (2 %
  // measured at ISO grade G100); a self-excited oscillation beside it is several times that.
  const double forced_amplitude =
      forced ? window_amplitude(tr.bearing_displacement_m, nb, late_begin, count) : 0.0;
  const double negligible_m = std::max(1e-6, 0.05 * forced_amplitude);
  const double growth_floor_m = std::max(1e-7, 0.05 * forced_amplitude);
  if (result.peaks.contact_events > 0) {
    result.verdict = Verdict::kContact;
  } else if (result.status != IntegrationStatus::kCompleted || left_gap) {
    result.verdict = Verdict::kUnstable;
  } else if (result.late_amplitude_m > growth_floor_m &&
             result.late_amplitude_m > 1.5 * result.previous_amplitude_m) {
    result.verdict = Verdict::kUnstable;
  } else if (result.late_amplitude_m <= negligible_m) {
    result.verdict = Verdict::kStable;
  } else if (result.late_amplitude_m >= 0.5 * result.previous_amplitude_m) {
    result.verdict = Verdict::kLimitCycle;
  } else {
    result.verdict = Verdict::kStable;
  }
  return result;
}

std::vector<SimulationResult> simulate_gain_sweep(const AmbMachine& machine,
                                                  const SimulationOptions& options,
                                                  std::span<const double> gain_factors,
                                                  unsigned threads) {
  std::vector<SimulationResult> results(gain_factors.size());
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(gain_factors.size()));
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&] {
    for (std::size_t k = next++; k < gain_factors.size(); k = next++) {
      try {
        SimulationOptions run = options;
        run.gain_factor = gain_factors[k];
        run.progress = nullptr;
        results[k] = simulate(machine, run);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
      const std::size_t finished = ++done;
      if (options.progress) {
        const std::lock_guard lock(progress_mutex);
        options.progress(static_cast<double>(finished) / static_cast<double>(gain_factors.size()));
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (std::thread& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

std::optional<int> first_bearing_without_magnetics(const AmbMachine& machine) {
  for (std::size_t b = 0; b < machine.bearings.size(); ++b) {
    if (!machine.bearings[b].magnetics) return static_cast<int>(b);
  }
  return std::nullopt;
}

SimulationOptions hammer_test_options(double speed_rad_s, double impulse_n_s, double pulse_s,
                                      int bearing, int direction, double duration_s) {
  SimulationOptions o;
  o.duration_s = duration_s;
  o.speed.start_rad_s = o.speed.end_rad_s = speed_rad_s;
  o.gravity_m_s2 = 9.81;
  o.pulses.push_back({bearing, direction, impulse_n_s, pulse_s, 0.01});
  return o;
}

std::vector<double> paper_gain_factors() {
  std::vector<double> gains;
  for (int k = 5; k <= 24; ++k) gains.push_back(k / 10.0);
  return gains;
}

std::vector<double> bearing_plane_masses(const AmbMachine& machine) {
  models::validate_machine(machine);
  const Eigen::VectorXd weight = -(machine.rotor.mass * rigid_translation(machine));
  const StaticSolution st = solve_static(machine, weight, 1);
  return {st.bearing_force_n.data(), st.bearing_force_n.data() + st.bearing_force_n.size()};
}

Unbalance iso1940_unbalance(const AmbMachine& machine, double grade_mm_s, double max_speed_rad_s,
                            double plane_angle_rad) {
  if (!(std::isfinite(grade_mm_s) && grade_mm_s >= 0.0 && std::isfinite(max_speed_rad_s) &&
        max_speed_rad_s > 0.0 && std::isfinite(plane_angle_rad))) {
    throw std::invalid_argument(
        "unbalance: the balance grade must be finite and >= 0 mm/s and the maximum speed > 0");
  }
  const double eccentricity_m = grade_mm_s * 1e-3 / max_speed_rad_s;
  Unbalance u;
  const std::vector<double> masses = bearing_plane_masses(machine);
  for (std::size_t b = 0; b < masses.size(); ++b) {
    u.unbalance_kg_m.push_back(masses[b] * eccentricity_m);
    u.angle_rad.push_back(b % 2 == 0 ? 0.0 : plane_angle_rad);
  }
  return u;
}

}  // namespace ambra::simulation
