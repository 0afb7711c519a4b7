#include "ambra/models/levitation_bearing.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ambra/numerics/check.hpp"
#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/argument_checks.hpp"

namespace ambra::models {

void LevitationBearingParameters::validate() const {
  using numerics::require_positive;
  require_positive(mu0, "mu0");
  require_positive(turns, "N");
  require_positive(gap_area_m2, "A_g");
  require_positive(mass_kg, "m");
  require_positive(nominal_gap_m, "G0");
  require_positive(resistance_ohm, "R");
  require_positive(bias_current_a, "I0");
  if (!(std::isfinite(derating) && derating > 0.0 && derating <= 1.0)) {
    throw std::invalid_argument("gamma = " + std::to_string(derating) + ": must be in (0, 1]");
  }
}

LevitationBearingConstants derive_constants(const LevitationBearingParameters& p) {
  p.validate();
  LevitationBearingConstants c;
  // Two gaps in series per C-core: Φ = μ0 N I A_g / (2G), so L = NΦ/I.
  c.inductance_h = p.mu0 * p.turns * p.turns * p.gap_area_m2 / (2.0 * p.nominal_gap_m);
  // Net force of the opposed pair, F = (μ0N²A_g/4)[(I0+i)²/(G0-x)² - (I0-i)²/(G0+x)²],
  // differentiated at (0, 0): ∂F/∂i = μ0N²A_g I0/G0² = 2 L I0/G0, ∂F/∂x = 2 L I0²/G0³.
  c.current_gain = 2.0 * c.inductance_h * p.bias_current_a / (p.mass_kg * p.nominal_gap_m);
  c.position_gain = c.current_gain * p.bias_current_a / p.nominal_gap_m;
  c.back_emf_gain = p.bias_current_a / p.nominal_gap_m;
  return c;
}

lti::StateSpace linearized_bearing(const LevitationBearingParameters& p) {
  const LevitationBearingConstants c = derive_constants(p);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, 3);
  a(0, 1) = 1.0;
  a(1, 0) = p.derating * c.position_gain;
  a(1, 2) = p.derating * c.current_gain;
  a(2, 1) = -c.back_emf_gain;
  a(2, 2) = -p.resistance_ohm / c.inductance_h;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(3, 1);
  b(2, 0) = 1.0 / c.inductance_h;
  Eigen::MatrixXd cm = Eigen::MatrixXd::Zero(2, 3);
  cm(0, 0) = 1.0;
  cm(1, 2) = 1.0;
  return lti::StateSpace(a, b, cm, Eigen::MatrixXd::Zero(2, 1), {"Vc"}, {"x", "Ic"},
                         {"x", "xdot", "Ic"});
}

lti::StateSpace position_sensed_plant(const LevitationBearingParameters& p) {
  return lti::select(linearized_bearing(p), std::vector<int>{0}, std::vector<int>{0});
}

lti::StateSpace self_sensing_plant(const LevitationBearingParameters& p) {
  return lti::select(linearized_bearing(p), std::vector<int>{0}, std::vector<int>{1});
}

UnstablePoleAndZero unstable_pole_and_zero(const LevitationBearingParameters& p) {
  UnstablePoleAndZero r;
  const lti::StateSpace cm = self_sensing_plant(p);
  int unstable = 0;
  for (const auto& lambda : lti::poles(cm)) {
    if (lambda.real() > 0.0) {
      r.p0_rad_s = lambda.real();
      ++unstable;
    }
  }
  int nmp = 0;
  for (const auto& z : lti::transmission_zeros(cm)) {
    if (z.real() > 0.0) {
      r.z0_rad_s = z.real();
      ++nmp;
    }
  }
  // The cubic s³ + a s² - a·k (a, k > 0) has exactly one positive root (Descartes' rule of
  // signs), and s² - γk_x exactly one positive zero: anything else is a broken invariant.
  AMBRA_DEMAND(unstable == 1 && nmp == 1);
  return r;
}

}  // namespace ambra::models
