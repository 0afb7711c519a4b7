#include "ambra/analysis/machine_poles.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "ambra/lti/balancing.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/amb_loop.hpp"
#include "ambra/numerics/argument_checks.hpp"

namespace ambra::analysis {

namespace {

using cd = std::complex<double>;

// Eigenvalues and right eigenvectors of A after an exact power-of-two balancing (the closed
// loop mixes modal states with 1e9 controller gains); the eigenvectors are mapped back to the
// original states, where the modal coordinates are read.
struct EigenPairs {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;           // in the original states
  Eigen::MatrixXcd balanced_vectors;  // in the balanced states, comparable in size
};

EigenPairs eigen_pairs(const Eigen::MatrixXd& a_original) {
  Eigen::MatrixXd a = a_original;
  Eigen::MatrixXd no_inputs(a.rows(), 0);
  Eigen::MatrixXd scaling = Eigen::MatrixXd::Identity(a.rows(), a.cols());
  lti::balance_states(a, no_inputs, scaling);  // scaling becomes T in A_b = T⁻¹ A T
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(a);
  return {eig.eigenvalues(), scaling * eig.eigenvectors(), eig.eigenvectors()};
}

// Two closed-loop poles closer than this (relative) are one x–y pair of an isotropic machine
// at standstill, whose eigenvectors may be any combination, so no whirl sense exists. 1e-6 is
// far above the rounding of the eigenvalues (~1e-12 relative) and far below the split that a
// speed of 1 rpm produces.
constexpr double kDegenerateRelTol = 1e-6;
// |r| below this is reported as a mixed (elliptic) orbit rather than forward or backward.
constexpr double kClearWhirl = 0.5;

}  // namespace

void label_whirl(ModalPole& pole, std::complex<double> qx, std::complex<double> qy,
                 const Eigen::VectorXcd& eigenvalues, Eigen::Index self) {
  const double forward = std::norm(qx + cd(0, 1) * qy);
  const double backward = std::norm(qx - cd(0, 1) * qy);
  pole.whirl_ratio = (forward - backward) / (forward + backward);
  pole.whirl = pole.whirl_ratio > kClearWhirl    ? Whirl::kForward
               : pole.whirl_ratio < -kClearWhirl ? Whirl::kBackward
                                                 : Whirl::kMixed;
  const cd lambda = eigenvalues(self);
  for (Eigen::Index j = 0; j < eigenvalues.size(); ++j) {
    if (j != self && std::abs(eigenvalues(j) - lambda) <= kDegenerateRelTol * std::abs(lambda)) {
      pole.whirl = Whirl::kDegenerate;
    }
  }
}

std::vector<ModalPole> closed_loop_modal_poles(const models::AmbMachine& machine,
                                               double speed_rad_s) {
  const lti::StateSpace closed = models::closed_loop_state_space(machine, speed_rad_s);
  const EigenPairs eig = eigen_pairs(closed.a());
  const int n = machine.rotor.num_modes();
  const Eigen::VectorXd mass = machine.rotor.mass.diagonal();
  std::vector<ModalPole> out;
  for (Eigen::Index i = 0; i < eig.values.size(); ++i) {
    const cd lambda = eig.values(i);
    // A real pole's imaginary part from the QR iteration is rounding (~1e-14 relative); 1e-8
    // relative keeps split real pairs of a spinning rotor real as well. Only an oscillatory
    // pole's lower half is left out (its row stands for the conjugate pair): a double real pole
    // that the QR iteration returns as a pair ±1e-15j is two rows, not one.
    const bool oscillatory = std::abs(lambda.imag()) > 1e-8 * std::abs(lambda);
    if (oscillatory && lambda.imag() < 0.0) continue;
    ModalPole pole;
    pole.root = make_root(oscillatory ? lambda : cd(lambda.real(), 0.0));
    const Eigen::VectorXcd v = eig.vectors.col(i);
    double best = 0.0;
    for (int k = 0; k < n; ++k) {
      const double weight = mass(k) * (std::norm(v(k)) + std::norm(v(n + k)));
      if (weight > best) {
        best = weight;
        pole.mode = k;
      }
    }
    // Whether the pole belongs to the rotor at all is judged in the balanced states, where
    // rotor, coil and controller states are of comparable size: below 5 % of the eigenvector in
    // the rotor's positions and velocities it is a current-loop or controller pole.
    const Eigen::VectorXcd vb = eig.balanced_vectors.col(i);
    const double rotor_share = vb.head(4 * n).squaredNorm() / vb.squaredNorm();
    if (pole.mode < 0 || rotor_share < 0.05) {
      pole.mode = -1;
      pole.mode_name = "controller";
    } else {
      pole.mode_name = machine.rotor.mode_name(pole.mode);
    }
    if (oscillatory && pole.mode >= 0) {
      label_whirl(pole, v(pole.mode), v(n + pole.mode), eig.values, i);
    } else if (oscillatory) {
      pole.whirl = Whirl::kMixed;
    }
    out.push_back(pole);
  }
  std::sort(out.begin(), out.end(), [](const ModalPole& a, const ModalPole& b) {
    return a.root.natural_frequency_rad_s < b.root.natural_frequency_rad_s;
  });
  return out;
}

void CampbellOptions::validate() const {
  numerics::require_count(speeds, 2, 100'000, "campbell.speeds");
  numerics::require_non_negative(max_speed_rad_s, "campbell.max_speed_rad_s");
  numerics::require_positive(max_frequency_hz, "campbell.max_frequency_hz");
}

void append_campbell_point(CampbellResult& result, double speed_rad_s,
                           const std::vector<ModalPole>& poles, double band,
                           double max_frequency_hz) {
  if (result.points.empty()) {
    result.stable_over_range = true;
    result.min_damping = 1.0;
  }
  CampbellPoint point;
  point.speed_rad_s = speed_rad_s;
  point.speed_rpm = models::rad_s_to_rpm(speed_rad_s);
  point.stable = true;
  std::vector<std::complex<double>> all_poles;
  for (const ModalPole& p : poles) {
    all_poles.push_back(p.root.value_rad_s);
    // A pole on or right of the axis is always listed: the verdict must show its cause.
    const bool not_stable = p.root.value_rad_s.real() >= -band;
    if (not_stable) point.stable = false;
    const bool shown =
        p.root.value_rad_s.imag() > 0.0 && p.root.natural_frequency_hz <= max_frequency_hz;
    if (!shown && !not_stable) continue;
    if (!shown) {
      point.poles.push_back(p);
      continue;
    }
    if (p.root.damping && *p.root.damping < result.min_damping) {
      result.min_damping = *p.root.damping;
      result.min_damping_speed_rpm = point.speed_rpm;
      result.min_damping_frequency_hz = p.root.natural_frequency_hz;
      result.min_damping_mode = p.mode_name;
    }
    point.poles.push_back(p);
  }
  point.stability = lti::classify_poles(all_poles, band);
  if (!point.stable && result.stable_over_range) {
    result.stable_over_range = false;
    result.first_unstable_speed_rpm = point.speed_rpm;
  }
  result.points.push_back(std::move(point));
}

CampbellResult sweep_campbell(const models::AmbMachine& machine, const CampbellOptions& options) {
  options.validate();
  const double top =
      options.max_speed_rad_s > 0.0 ? options.max_speed_rad_s : machine.max_speed_rad_s;
  CampbellResult result;
  result.machine = machine.name;
  for (int i = 0; i < options.speeds; ++i) {
    const double speed = top * i / (options.speeds - 1);
    const double band =
        lti::imaginary_axis_band(models::closed_loop_state_space(machine, speed).a());
    append_campbell_point(result, speed, closed_loop_modal_poles(machine, speed), band,
                          options.max_frequency_hz);
  }
  return result;
}

}  // namespace ambra::analysis
