#include "ambra/models/amb_loop.hpp"

#include <cmath>
#include <limits>

#include "ambra/lti/interconnect.hpp"
#include "ambra/numerics/check.hpp"

namespace ambra::models {

namespace {

using cd = std::complex<double>;

Eigen::MatrixXd effective_stiffness(const AmbMachine& m) {
  Eigen::VectorXd kp(m.rotor.num_bearings());
  for (int j = 0; j < kp.size(); ++j) kp(j) = m.bearings[j].negative_stiffness_n_per_m;
  const Eigen::MatrixXd& bb = m.rotor.bearing_input;
  return m.rotor.stiffness - bb * kp.asDiagonal() * bb.transpose();
}

Eigen::MatrixXd block_diagonal(const Eigen::MatrixXd& a) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(2 * a.rows(), 2 * a.cols());
  out.topLeftCorner(a.rows(), a.cols()) = a;
  out.bottomRightCorner(a.rows(), a.cols()) = a;
  return out;
}

// [[0, X], [−X, 0]]: the skew x–y coupling pattern of A2.
Eigen::MatrixXd skew_coupling(const Eigen::MatrixXd& x) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  out.topRightCorner(n, n) = x;
  out.bottomLeftCorner(n, n) = -x;
  return out;
}

Eigen::MatrixXd circulatory(const ModalRotor& r) {
  return r.circulatory_damping ? r.damping
                               : Eigen::MatrixXd::Zero(r.damping.rows(), r.damping.cols());
}

// A rational factor is at a pole when its denominator vanishes relative to the size of its
// terms (rounding level, 1e3·ε of the evaluation scale).
bool at_pole(const lti::Polynomial& den, cd s) {
  return std::abs(den.evaluate(s)) <=
         1e3 * std::numeric_limits<double>::epsilon() * den.evaluation_scale(s);
}

void set(lti::ResponseStatus* status, lti::ResponseStatus value) {
  if (status != nullptr) *status = value;
}

}  // namespace

MachineLoop::MachineLoop(const AmbMachine& machine, double speed_rad_s)
    : machine_((validate_machine(machine), machine)),
      speed_rad_s_(speed_rad_s),
      effective_stiffness_(effective_stiffness(machine)) {
  AMBRA_DEMAND(std::isfinite(speed_rad_s));
  for (int j = 0; j < machine_.controller.num_channels(machine_.rotor.num_sensors()); ++j) {
    std::vector<lti::RationalFunction> factors;
    for (const ControllerBlock& block : machine_.controller.blocks) {
      if (block.applies_to(j)) factors.push_back(block_transfer_function(block.kind));
    }
    channel_factors_.push_back(std::move(factors));
  }
  const int ns = machine_.rotor.num_sensors();
  isotropic_ = true;
  for (int j = 0; j < ns; ++j) {
    isotropic_ = isotropic_ && machine_.sensor_gains[j] == machine_.sensor_gains[ns + j];
  }
}

Eigen::MatrixXcd MachineLoop::plant(cd s, lti::ResponseStatus* status) const {
  const ModalRotor& r = machine_.rotor;
  const Eigen::Index n = r.num_modes();
  const int nb = r.num_bearings();
  const int ns = r.num_sensors();
  const double w = speed_rad_s_;

  Eigen::MatrixXcd diagonal =
      (s * s) * r.mass.cast<cd>() + s * r.damping.cast<cd>() + effective_stiffness_.cast<cd>();
  const Eigen::MatrixXcd cross = w * (s * r.gyroscopic.cast<cd>() + circulatory(r).cast<cd>());
  Eigen::MatrixXcd z(2 * n, 2 * n);
  z << diagonal, cross, -cross, diagonal;

  Eigen::MatrixXcd forcing = Eigen::MatrixXcd::Zero(2 * n, 2 * nb);
  for (int j = 0; j < nb; ++j) {
    const RadialBearing& b = machine_.bearings[j];
    const cd den = b.dynamic_inductance_h * s + b.current_feedback_v_per_a;
    if (std::abs(den) <= 1e3 * std::numeric_limits<double>::epsilon() *
                             (std::abs(b.dynamic_inductance_h * s) + b.current_feedback_v_per_a)) {
      set(status, lti::ResponseStatus::kAtPole);
      return {};
    }
    const cd g_b = b.current_stiffness_n_per_a * b.current_feedback_v_per_a / den;
    forcing.block(0, j, n, 1) = g_b * r.bearing_input.col(j).cast<cd>();
    forcing.block(n, nb + j, n, 1) = g_b * r.bearing_input.col(j).cast<cd>();
  }
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(z);
  // Z(s) is singular exactly at the poles of the rotor; its reciprocal condition estimate at
  // rounding level says s is (numerically) one of them.
  if (!(lu.rcond() > 1e2 * std::numeric_limits<double>::epsilon())) {
    set(status, lti::ResponseStatus::kAtPole);
    return {};
  }
  const Eigen::MatrixXcd q = lu.solve(forcing);
  Eigen::MatrixXcd p(2 * ns, 2 * nb);
  p.topRows(ns) = r.sensor_output.cast<cd>() * q.topRows(n);
  p.bottomRows(ns) = r.sensor_output.cast<cd>() * q.bottomRows(n);
  for (int i = 0; i < 2 * ns; ++i) p.row(i) *= machine_.sensor_gains[i];
  set(status, lti::ResponseStatus::kOk);
  return p;
}

Eigen::MatrixXcd MachineLoop::controller(cd s, lti::ResponseStatus* status) const {
  const int ns = machine_.rotor.num_sensors();
  const int nb = machine_.rotor.num_bearings();
  const int nc = machine_.controller.num_channels(ns);
  Eigen::VectorXcd c(nc);
  for (int j = 0; j < nc; ++j) {
    cd value = 1.0;
    for (const lti::RationalFunction& f : channel_factors_[j]) {
      if (at_pole(f.denominator, s)) {
        set(status, lti::ResponseStatus::kAtPole);
        return {};
      }
      value *= f.evaluate(s);
    }
    c(j) = value;
  }
  Eigen::MatrixXcd one_direction = machine_.controller.coupling.cast<cd>() * c.asDiagonal();
  if (machine_.controller.sensor_transform.size() != 0) {
    one_direction = one_direction * machine_.controller.sensor_transform.cast<cd>();
  }
  Eigen::MatrixXcd g = Eigen::MatrixXcd::Zero(2 * nb, 2 * ns);
  g.topLeftCorner(nb, ns) = one_direction;
  g.bottomRightCorner(nb, ns) = one_direction;
  set(status, lti::ResponseStatus::kOk);
  return g;
}

Eigen::MatrixXcd MachineLoop::open_loop(cd s, LoopBreakPoint at,
                                        lti::ResponseStatus* status) const {
  lti::ResponseStatus plant_status = lti::ResponseStatus::kOk;
  lti::ResponseStatus controller_status = lti::ResponseStatus::kOk;
  const Eigen::MatrixXcd p = plant(s, &plant_status);
  const Eigen::MatrixXcd g = controller(s, &controller_status);
  if (plant_status != lti::ResponseStatus::kOk || controller_status != lti::ResponseStatus::kOk) {
    set(status, lti::ResponseStatus::kAtPole);
    return {};
  }
  set(status, lti::ResponseStatus::kOk);
  return at == LoopBreakPoint::kBearingInput ? Eigen::MatrixXcd(g * p) : Eigen::MatrixXcd(p * g);
}

namespace {

// F := Z⁻¹F by Gaussian elimination with partial pivoting (|re| + |im| as the pivot size, as
// LAPACK's zgetf2 does), in place. Returns the smallest pivot over the largest entry of Z: a
// cheap reciprocal-condition proxy that is 0 when Z is exactly singular.
template <typename SquareMatrix, typename RhsMatrix>
double solve_in_place(SquareMatrix& z, RhsMatrix& f) {
  const Eigen::Index n = z.rows();
  const Eigen::Index m = f.cols();
  auto size = [](cd x) { return std::abs(x.real()) + std::abs(x.imag()); };
  double largest = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) largest = std::max(largest, size(z(i, j)));
  }
  double smallest_pivot = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index p = k;
    for (Eigen::Index i = k + 1; i < n; ++i) {
      if (size(z(i, k)) > size(z(p, k))) p = i;
    }
    smallest_pivot = std::min(smallest_pivot, size(z(p, k)));
    if (size(z(p, k)) == 0.0) return 0.0;
    if (p != k) {
      z.row(k).swap(z.row(p));
      f.row(k).swap(f.row(p));
    }
    // Column by column (Eigen stores columns): the multipliers l_i go where z(i, k) was, then
    // each later column j takes z(i, j) −= l_i z(k, j). Every entry sees the same operations in
    // the same order as row by row, so the result is the same to the bit; walking rows with
    // stride n ran into cache-set conflicts (256 modes: a 4 KiB stride, 7× slower).
    const cd inverse = std::conj(z(k, k)) / std::norm(z(k, k));
    for (Eigen::Index i = k + 1; i < n; ++i) z(i, k) *= inverse;
    for (Eigen::Index j = k + 1; j < n; ++j) {
      const cd pivot_row = z(k, j);
      for (Eigen::Index i = k + 1; i < n; ++i) z(i, j) -= z(i, k) * pivot_row;
    }
    for (Eigen::Index j = 0; j < m; ++j) {
      const cd pivot_row = f(k, j);
      for (Eigen::Index i = k + 1; i < n; ++i) f(i, j) -= z(i, k) * pivot_row;
    }
  }
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    const cd inverse = std::conj(z(k, k)) / std::norm(z(k, k));
    for (Eigen::Index j = 0; j < m; ++j) {
      cd v = f(k, j);
      for (Eigen::Index i = k + 1; i < n; ++i) v -= z(k, i) * f(i, j);
      f(k, j) = v * inverse;
    }
  }
  return largest > 0.0 ? smallest_pivot / largest : 0.0;
}

// The halves of an isotropic loop in matrices of bounded size (stack storage, no allocation
// per frequency) where the machine is small enough, Eigen::Dynamic otherwise.
template <int MaxModes, int MaxChannels>
void evaluate_halves(const AmbMachine& m, const Eigen::MatrixXd& stiffness,
                     const std::vector<std::vector<lti::RationalFunction>>& channel_factors,
                     double speed, cd s, Eigen::MatrixXcd& plus, Eigen::MatrixXcd& minus,
                     Eigen::MatrixXcd& controller_block, lti::ResponseStatus* status) {
  using Square = Eigen::Matrix<cd, Eigen::Dynamic, Eigen::Dynamic, 0, MaxModes, MaxModes>;
  using Forcing = Eigen::Matrix<cd, Eigen::Dynamic, Eigen::Dynamic, 0, MaxModes, MaxChannels>;
  using Small = Eigen::Matrix<cd, Eigen::Dynamic, Eigen::Dynamic, 0, MaxChannels, MaxChannels>;
  const ModalRotor& r = m.rotor;
  const int nb = r.num_bearings();
  const int ns = r.num_sensors();
  auto fail = [&] {
    set(status, lti::ResponseStatus::kAtPole);
    plus.resize(0, 0);
    minus.resize(0, 0);
    controller_block.resize(0, 0);
  };
  Forcing forcing = r.bearing_input.cast<cd>();
  for (int j = 0; j < nb; ++j) {
    const RadialBearing& b = m.bearings[j];
    const cd den = b.dynamic_inductance_h * s + b.current_feedback_v_per_a;
    if (std::abs(den) <= 1e3 * std::numeric_limits<double>::epsilon() *
                             (std::abs(b.dynamic_inductance_h * s) + b.current_feedback_v_per_a)) {
      return fail();
    }
    forcing.col(j) *= b.current_stiffness_n_per_a * b.current_feedback_v_per_a / den;
  }
  Small controller = m.controller.coupling.cast<cd>();
  for (int j = 0; j < static_cast<int>(channel_factors.size()); ++j) {
    for (const lti::RationalFunction& f : channel_factors[j]) {
      if (at_pole(f.denominator, s)) return fail();
      controller.col(j) *= f.evaluate(s);
    }
  }
  if (m.controller.sensor_transform.size() != 0) {
    controller = Small(controller * m.controller.sensor_transform.cast<cd>());
  }
  const Square diagonal =
      (s * s) * r.mass.cast<cd>() + s * r.damping.cast<cd>() + stiffness.cast<cd>();
  Square cross = (s * speed) * r.gyroscopic.cast<cd>();
  if (r.circulatory_damping) cross += speed * r.damping.cast<cd>();
  const cd i(0.0, 1.0);
  for (Eigen::MatrixXcd* out : {&plus, &minus}) {
    Square z = out == &plus ? Square(diagonal + i * cross) : Square(diagonal - i * cross);
    Forcing q = forcing;
    // Z(s) is singular exactly at the rotor's poles: a pivot at rounding level of its largest
    // entry says s is (numerically) one of them.
    if (!(solve_in_place(z, q) > 1e2 * std::numeric_limits<double>::epsilon())) return fail();
    // Coefficient-wise products: these matrices are a few entries, where the blocked GEMM path
    // costs more than the arithmetic.
    Small p = r.sensor_output.cast<cd>().lazyProduct(q);
    for (int k = 0; k < ns; ++k) p.row(k) *= m.sensor_gains[k];
    *out = p;
  }
  controller_block = controller;
  set(status, lti::ResponseStatus::kOk);
}

}  // namespace

void MachineLoop::isotropic_plant_and_controller(cd s, Eigen::MatrixXcd& plant_plus,
                                                 Eigen::MatrixXcd& plant_minus,
                                                 Eigen::MatrixXcd& controller_block,
                                                 lti::ResponseStatus* status) const {
  if (!isotropic_) {
    throw std::logic_error(
        "MachineLoop::isotropic_open_loop: the sensor gains differ between x and y");
  }
  const bool small = machine_.rotor.num_modes() <= 8 && machine_.rotor.num_bearings() <= 4 &&
                     machine_.rotor.num_sensors() <= 4;
  if (small) {
    evaluate_halves<8, 4>(machine_, effective_stiffness_, channel_factors_, speed_rad_s_, s,
                          plant_plus, plant_minus, controller_block, status);
  } else {
    evaluate_halves<Eigen::Dynamic, Eigen::Dynamic>(machine_, effective_stiffness_,
                                                    channel_factors_, speed_rad_s_, s, plant_plus,
                                                    plant_minus, controller_block, status);
  }
}

void MachineLoop::isotropic_open_loop(cd s, LoopBreakPoint at, Eigen::MatrixXcd& plus,
                                      Eigen::MatrixXcd& minus, lti::ResponseStatus* status) const {
  Eigen::MatrixXcd p_plus, p_minus, controller_block;
  lti::ResponseStatus inner = lti::ResponseStatus::kOk;
  isotropic_plant_and_controller(s, p_plus, p_minus, controller_block, &inner);
  set(status, inner);
  if (inner != lti::ResponseStatus::kOk) {
    plus.resize(0, 0);
    minus.resize(0, 0);
    return;
  }
  if (at == LoopBreakPoint::kBearingInput) {
    plus.noalias() = controller_block.lazyProduct(p_plus);
    minus.noalias() = controller_block.lazyProduct(p_minus);
  } else {
    plus.noalias() = p_plus.lazyProduct(controller_block);
    minus.noalias() = p_minus.lazyProduct(controller_block);
  }
}

lti::StateSpace plant_state_space(const AmbMachine& machine, double speed_rad_s) {
  validate_machine(machine);
  const ModalRotor& r = machine.rotor;
  const Eigen::Index n = r.num_modes();
  const int nb = r.num_bearings();
  const int ns = r.num_sensors();
  const Eigen::Index nq = 2 * n;
  const Eigen::Index ni = 2 * nb;

  const Eigen::MatrixXd m_inv = block_diagonal(r.mass).inverse();
  const Eigen::MatrixXd k_total =
      block_diagonal(effective_stiffness(machine)) + speed_rad_s * skew_coupling(circulatory(r));
  const Eigen::MatrixXd d_total =
      block_diagonal(r.damping) + speed_rad_s * skew_coupling(r.gyroscopic);
  Eigen::VectorXd kc(ni), pole(ni);
  for (int j = 0; j < nb; ++j) {
    kc(j) = kc(nb + j) = machine.bearings[j].current_stiffness_n_per_a;
    pole(j) = pole(nb + j) = machine.bearings[j].current_loop_pole_rad_s();
  }

  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * nq + ni, 2 * nq + ni);
  a.block(0, nq, nq, nq).setIdentity();
  a.block(nq, 0, nq, nq) = -m_inv * k_total;
  a.block(nq, nq, nq, nq) = -m_inv * d_total;
  a.block(nq, 2 * nq, nq, ni) = m_inv * block_diagonal(r.bearing_input) * kc.asDiagonal();
  a.block(2 * nq, 2 * nq, ni, ni) = -Eigen::MatrixXd(pole.asDiagonal());
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(2 * nq + ni, ni);
  b.bottomRows(ni) = pole.asDiagonal();
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2 * ns, 2 * nq + ni);
  c.leftCols(nq) = block_diagonal(r.sensor_output);
  for (int i = 0; i < 2 * ns; ++i) c.row(i) *= machine.sensor_gains[i];

  std::vector<std::string> states;
  for (const char* kind : {"q", "dq"}) {
    for (const char* dir : {"x", "y"}) {
      for (Eigen::Index k = 0; k < n; ++k) {
        states.push_back(std::string(kind) + dir + std::to_string(k + 1));
      }
    }
  }
  for (const std::string& name : machine.bearing_channel_names()) states.push_back("i_" + name);
  return lti::StateSpace(a, b, c, Eigen::MatrixXd::Zero(2 * ns, ni),
                         machine.bearing_channel_names(), machine.sensor_channel_names(), states);
}

lti::StateSpace controller_state_space(const AmbMachine& machine) {
  validate_machine(machine);
  const int ns = machine.rotor.num_sensors();
  const int nc = machine.controller.num_channels(ns);
  std::vector<lti::StateSpace> channels;
  for (int j = 0; j < nc; ++j) {
    lti::StateSpace chain = lti::StateSpace::Gain(Eigen::MatrixXd::Identity(1, 1));
    for (const ControllerBlock& block : machine.controller.blocks) {
      if (block.applies_to(j)) chain = lti::series(chain, block_state_space(block.kind));
    }
    channels.push_back(chain);
  }
  const lti::StateSpace filters = lti::append(channels);
  lti::StateSpace one_direction =
      lti::series(filters, lti::StateSpace::Gain(machine.controller.coupling));
  if (machine.controller.sensor_transform.size() != 0) {
    one_direction =
        lti::series(lti::StateSpace::Gain(machine.controller.sensor_transform), one_direction);
  }
  const lti::StateSpace both = lti::append(one_direction, one_direction);
  return lti::rename(both, machine.sensor_channel_names(), machine.bearing_channel_names());
}

lti::StateSpace open_loop_state_space(const AmbMachine& machine, double speed_rad_s,
                                      LoopBreakPoint at) {
  const lti::StateSpace p = plant_state_space(machine, speed_rad_s);
  const lti::StateSpace g = controller_state_space(machine);
  return at == LoopBreakPoint::kBearingInput ? lti::series(p, g) : lti::series(g, p);
}

lti::StateSpace closed_loop_state_space(const AmbMachine& machine, double speed_rad_s) {
  return lti::feedback(plant_state_space(machine, speed_rad_s), controller_state_space(machine),
                       lti::FeedbackSign::kNegative);
}

lti::StateSpace closed_loop_state_space(const AmbMachine& machine, double speed_rad_s,
                                        const Eigen::MatrixXd& bearing_gain) {
  AMBRA_DEMAND(bearing_gain.rows() == machine.num_inputs() &&
               bearing_gain.cols() == machine.num_inputs());
  const lti::StateSpace plant = plant_state_space(machine, speed_rad_s);
  const lti::StateSpace gained = lti::series(
      lti::StateSpace::Gain(bearing_gain, plant.input_names(), plant.input_names()), plant);
  return lti::feedback(gained, controller_state_space(machine), lti::FeedbackSign::kNegative);
}

}  // namespace ambra::models
