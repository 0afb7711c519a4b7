#include "ambra/analysis/uncertain_loop.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/golden_section.hpp"
#include "ambra/numerics/real_eigenvalue_crossings.hpp"
#include "gain_box_arithmetic.hpp"

namespace ambra::analysis {

using cd = std::complex<double>;

namespace {

using internal::bearing_channels;
using internal::centre_of;
using internal::check_box;
using internal::relative_weight;
using internal::sensor_planes;
using numerics::kInf;

}  // namespace

std::vector<Eigen::VectorXd> sensor_factor_corners(const GainBox& box, int planes) {
  std::vector<Eigen::VectorXd> corners;
  if (box.sensor_lower == box.sensor_upper) {
    corners.push_back(Eigen::VectorXd::Constant(planes, box.sensor_lower));
    return corners;
  }
  for (unsigned mask = 0; mask < (1u << planes); ++mask) {
    Eigen::VectorXd c(planes);
    for (int j = 0; j < planes; ++j) {
      c(j) = ((mask >> j) & 1u) ? box.sensor_upper : box.sensor_lower;
    }
    corners.push_back(c);
  }
  return corners;
}

models::AmbMachine machine_with_sensor_factors(const models::AmbMachine& machine,
                                               const Eigen::VectorXd& sensor_factors) {
  const int planes = sensor_planes(machine);
  if (sensor_factors.size() != planes) {
    throw std::invalid_argument("machine_with_sensor_factors: " + std::to_string(planes) +
                                " sensor factors expected, got " +
                                std::to_string(sensor_factors.size()));
  }
  models::AmbMachine m = machine;
  for (int j = 0; j < planes; ++j) {
    m.sensor_gains[static_cast<std::size_t>(j)] *= sensor_factors(j);
    m.sensor_gains[static_cast<std::size_t>(j + planes)] *= sensor_factors(j);
  }
  return m;
}

double closed_loop_abscissa(const models::AmbMachine& machine, double speed_rad_s,
                            const GainParameters& parameters) {
  const int nb = bearing_channels(machine);
  const int ns = sensor_planes(machine);
  if (parameters.size() != nb + ns) {
    throw std::invalid_argument("closed_loop_abscissa: " + std::to_string(nb + ns) +
                                " parameters expected (bearing channels, then sensor planes)");
  }
  const Eigen::MatrixXd kb = parameters.head(nb).asDiagonal();
  const lti::StateSpace sys = models::closed_loop_state_space(
      machine_with_sensor_factors(machine, parameters.tail(ns)), speed_rad_s, kb);
  double top = -kInf;
  for (const cd& p : lti::poles(sys)) top = std::max(top, p.real());
  return top;
}

UncertaintyLft::UncertaintyLft(const models::AmbMachine& machine, double speed_rad_s,
                               const GainBox& box)
    : loop_(machine_with_sensor_factors(
                machine, Eigen::VectorXd::Constant(sensor_planes(machine),
                                                   centre_of(box.sensor_lower, box.sensor_upper))),
            speed_rad_s) {
  check_box(box);
  bearing_channels_ = bearing_channels(machine);
  sensor_planes_ = sensor_planes(machine);
  bearing_centre_ = centre_of(box.bearing_lower, box.bearing_upper);
  bearing_weight_ = relative_weight(box.bearing_lower, box.bearing_upper);
  sensor_centre_ = centre_of(box.sensor_lower, box.sensor_upper);
  sensor_weight_ = relative_weight(box.sensor_lower, box.sensor_upper);
  sensor_blocks_ = box.sensor_upper > box.sensor_lower;
  structure_.assign(static_cast<std::size_t>(bearing_channels_),
                    UncertaintyBlock{UncertaintyBlock::Kind::kRepeatedReal, 1});
  if (sensor_blocks_) {
    for (int j = 0; j < sensor_planes_; ++j) {
      structure_.push_back({UncertaintyBlock::Kind::kRepeatedReal, 2});
    }
  }
}

Eigen::MatrixXcd UncertaintyLft::evaluate(cd s, lti::ResponseStatus* status) const {
  lti::ResponseStatus st = lti::ResponseStatus::kOk;
  const Eigen::MatrixXcd p = loop_.plant(s, &st);
  if (status != nullptr) *status = st;
  if (p.size() == 0) return {};
  const Eigen::MatrixXcd g = loop_.controller(s, &st);
  if (status != nullptr) *status = st;
  if (g.size() == 0) return {};
  const Eigen::Index nu = bearing_channels_, ny = 2 * sensor_planes_;
  const Eigen::MatrixXcd l = bearing_centre_ * g * p;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(Eigen::MatrixXcd::Identity(nu, nu) + l);
  const Eigen::MatrixXcd si_l = lu.solve(l);
  const Eigen::MatrixXcd si = Eigen::MatrixXcd::Identity(nu, nu) - si_l;  // (I + L)⁻¹
  if (!si.allFinite()) {
    if (status != nullptr) *status = lti::ResponseStatus::kAtPole;
    return {};
  }
  if (!sensor_blocks_) return -bearing_weight_ * si_l;
  // Sensor channels plane by plane (x_j, y_j), so that each repeated block is contiguous.
  Eigen::MatrixXcd p_perm(ny, nu), g_perm(nu, ny);
  for (int j = 0; j < sensor_planes_; ++j) {
    for (int d = 0; d < 2; ++d) {
      const Eigen::Index from = j + d * sensor_planes_, to = 2 * j + d;
      p_perm.row(to) = p.row(from);
      g_perm.col(to) = g.col(from);
    }
  }
  Eigen::MatrixXcd m(nu + ny, nu + ny);
  m.topLeftCorner(nu, nu) = -bearing_weight_ * si_l;
  m.topRightCorner(nu, ny) = -sensor_weight_ * si * g_perm;
  m.bottomLeftCorner(ny, nu) = bearing_centre_ * bearing_weight_ * p_perm * si;
  m.bottomRightCorner(ny, ny) = -bearing_centre_ * sensor_weight_ * p_perm * si * g_perm;
  return m;
}

GainParameters UncertaintyLft::parameters_of(const Eigen::MatrixXcd& delta) const {
  GainParameters p = centre();
  for (int i = 0; i < bearing_channels_; ++i) {
    p(i) = bearing_centre_ * (1.0 + bearing_weight_ * delta(i, i).real());
  }
  if (sensor_blocks_) {
    for (int j = 0; j < sensor_planes_; ++j) {
      const Eigen::Index k = bearing_channels_ + 2 * j;
      p(bearing_channels_ + j) = sensor_centre_ * (1.0 + sensor_weight_ * delta(k, k).real());
    }
  }
  return p;
}

GainParameters UncertaintyLft::centre() const {
  GainParameters p(bearing_channels_ + sensor_planes_);
  p.head(bearing_channels_).setConstant(bearing_centre_);
  p.tail(sensor_planes_).setConstant(sensor_centre_);
  return p;
}

}  // namespace ambra::analysis
