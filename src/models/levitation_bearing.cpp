#include "ambra/models/levitation_bearing.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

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
  // Each parameter may be finite and positive while their products over- or underflow (mu0 =
  // 1e300 with N = 1e300): the model would then hold inf or 0 where the physics has neither.
  const double resistance_rate = p.resistance_ohm / c.inductance_h;
  for (const double v : {c.inductance_h, c.current_gain, c.position_gain, c.back_emf_gain,
                         resistance_rate, 1.0 / c.inductance_h}) {
    if (!(std::isfinite(v) && v >= std::numeric_limits<double>::min())) {
      throw std::invalid_argument("the bearing's derived constants (L = mu0 N^2 A_g / (2 G0) = " +
                                  numerics::shortest_decimal(c.inductance_h) +
                                  " H, k_I, k_x, R/L) are not finite and positive: "
                                  "the parameters are outside any physical range");
    }
  }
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
  // signs), and s² - γk_x exactly one positive zero. Parameters that are each in range can still
  // make the cubic too stiff to resolve in double precision (R/L of 1e20 next to k_x of 1): that
  // is a property of the inputs, not a broken invariant.
  // The count can come out right with the wrong root: with k_I·k_e = k_x, the s coefficient of
  // det(sI - A) = s³ + a s² + (β κ - α) s - a α (α = γ k_x, β = γ k_I, κ = k_e, a = R/L) is a
  // cancellation, and a root is resolved only when that coefficient's rounding, ε(|βκ| + |α|),
  // moves it by little: the root's relative condition Σ|c_i||p|^i / (|p|·|P'(p)|) times ε must
  // leave 8 significant digits.
  if (unstable == 1) {
    const Eigen::MatrixXd& a = cm.a();
    const double alpha = a(1, 0), beta = a(1, 2), kappa = -a(2, 1), rate = -a(2, 2);
    const double p0 = r.p0_rad_s;
    const double terms = p0 * p0 * p0 + rate * p0 * p0 +
                         (std::abs(beta * kappa) + std::abs(alpha)) * p0 + rate * std::abs(alpha);
    const double slope = p0 * std::abs(3.0 * p0 * p0 + 2.0 * rate * p0 + (beta * kappa - alpha));
    if (!(std::numeric_limits<double>::epsilon() * terms <= 1e-8 * slope)) unstable = -1;
  }
  if (unstable != 1 || nmp != 1) {
    throw std::invalid_argument(
        "the linearized bearing's unstable pole and zero cannot be resolved numerically (" +
        (unstable < 0 ? std::string("the unstable pole is not determined to 8 digits")
                      : "found " + std::to_string(unstable) + " unstable poles and " +
                            std::to_string(nmp) + " non-minimum-phase zeros, expected one each") +
        "): the parameters are too far apart in "
        "scale (R/L = " +
        numerics::shortest_decimal(p.resistance_ohm / derive_constants(p).inductance_h) +
        " 1/s, gamma k_x = " +
        numerics::shortest_decimal(p.derating * derive_constants(p).position_gain) + " 1/s^2)");
  }
  return r;
}

}  // namespace ambra::models
