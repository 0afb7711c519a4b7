#include "ambra/analysis/sensitivity_bounds.hpp"

#include <boost/math/quadrature/exp_sinh.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ambra/numerics/clausen.hpp"
#include "ambra/numerics/constants.hpp"

namespace ambra::analysis {

namespace {

using numerics::kHalfPi;
using numerics::kPi;

void require_positive(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw std::invalid_argument(std::string(name) + " = " + std::to_string(v) +
                                ": must be finite and > 0 [rad/s]");
  }
}

// Adaptive 61-point Gauss–Kronrod on a finite interval. The integrands here are smooth, so a
// 1e-12 relative error (far below what any bound needs) is reached in a few subdivisions.
template <class F>
double integrate(F f, double a, double b) {
  return boost::math::quadrature::gauss_kronrod<double, 61>::integrate(f, a, b, 15, 1e-12);
}

// ∫_{a}^{∞} f(ω) dω by the exp-sinh rule, for the direct-quadrature cross-checks.
template <class F>
double integrate_to_infinity(F f, double a) {
  // A local rule (not a shared static): its abscissa tables grow lazily, so sharing one across
  // threads of a parallel sweep would race.
  boost::math::quadrature::exp_sinh<double> rule;
  return rule.integrate([&](double t) { return f(a + t); }, 0.0,
                        std::numeric_limits<double>::infinity(), 1e-13);
}

// I(φ) = Cl₂(2φ) + Cl₂(π - 2φ) = 2 ∫_φ^{π/2} log tan θ dθ.
double clausen_pair(double phi) {
  return numerics::clausen_cl2(2.0 * phi) + numerics::clausen_cl2(kPi - 2.0 * phi);
}

// log of the Theorem 4/6 factor (1/ρ)^{α-1} [(p0/ω_c)^{α-1} e^{I(φ_c)/(2φ_c)}]^k, and α.
double log_pole_rolloff_factor(double p0, const HighFrequencyConstraint& c, double* alpha) {
  const double phi = std::atan(c.bandwidth_rad_s / p0);
  *alpha = kHalfPi / phi;
  return (*alpha - 1.0) * -std::log(c.level) +
         c.relative_degree *
             ((*alpha - 1.0) * std::log(p0 / c.bandwidth_rad_s) + clausen_pair(phi) / (2.0 * phi));
}

}  // namespace

void HighFrequencyConstraint::validate() const {
  if (!(std::isfinite(bandwidth_rad_s) && bandwidth_rad_s > 0.0)) {
    throw std::invalid_argument("wc = " + std::to_string(bandwidth_rad_s) +
                                ": the bandwidth must be finite and > 0 [rad/s]");
  }
  if (!(std::isfinite(level) && level > 0.0 && level <= 1.0)) {
    throw std::invalid_argument("rho = " + std::to_string(level) + ": must be in (0, 1]");
  }
  if (relative_degree < 0) {
    throw std::invalid_argument("k = " + std::to_string(relative_degree) +
                                ": the relative degree must be >= 0");
  }
}

double self_sensing_bound(double p0, double z0) {
  require_positive(p0, "p0");
  require_positive(z0, "z0");
  if (p0 == z0) return std::numeric_limits<double>::infinity();
  return std::abs((p0 + z0) / (p0 - z0));
}

double bode_sensitivity_integral(double p0) {
  require_positive(p0, "p0");
  return kPi * p0;
}

double theorem3_sensitivity_pm(double p0, const HighFrequencyConstraint& c) {
  require_positive(p0, "p0");
  c.validate();
  if (c.relative_degree < 2) {
    throw std::invalid_argument("k = " + std::to_string(c.relative_degree) +
                                ": Theorem 3 needs a relative degree k >= 2 (the Bode integral "
                                "and the roll-off integral diverge otherwise)");
  }
  const double rho = c.level;
  const int k = c.relative_degree;
  const double rolloff = integrate(
      [&](double v) {
        return v == 0.0 ? (k == 2 ? rho : 0.0) : std::log1p(rho * std::pow(v, k)) / (v * v);
      },
      0.0, 1.0);
  return std::exp(kPi * p0 / c.bandwidth_rad_s - rolloff);
}

double theorem4_complementary_pm(double p0, const HighFrequencyConstraint& c) {
  require_positive(p0, "p0");
  c.validate();
  double alpha = 0.0;
  return std::exp(log_pole_rolloff_factor(p0, c, &alpha));
}

double theorem5_sensitivity_cm(double p0, double z0, const HighFrequencyConstraint& c) {
  const double b = self_sensing_bound(p0, z0);
  c.validate();
  const double psi = std::atan(c.bandwidth_rad_s / z0);
  const double beta = kHalfPi / psi;
  // In θ = atan(ω/z0) the Poisson weight z0/(z0² + ω²) dω becomes dθ; with φ = π/2 - θ,
  // ω_c/ω = (ω_c/z0)·tan φ over φ ∈ [0, atan(z0/ω_c)], which avoids evaluating tan near π/2
  // (there its rounding noise kept the adaptive rule from ever meeting its tolerance).
  // The interval is mapped onto [0, 1] (φ = φ_max·u): for ω_c ≫ z0 it is only ~z0/ω_c wide,
  // and the adaptive rule then spent ~100 ms bisecting to its depth limit on a smooth integrand.
  const double scale = c.bandwidth_rad_s / z0;
  const double phi_max = std::atan(z0 / c.bandwidth_rad_s);
  const double rolloff =
      phi_max *
      integrate(
          [&](double u) {
            return std::log1p(c.level * std::pow(scale * std::tan(phi_max * u), c.relative_degree));
          },
          0.0, 1.0);
  return std::exp(beta * std::log(b) - rolloff / psi);
}

double theorem6_complementary_cm(double p0, double z0, const HighFrequencyConstraint& c) {
  const double b = self_sensing_bound(p0, z0);
  require_positive(p0, "p0");
  c.validate();
  double alpha = 0.0;
  const double log_rolloff = log_pole_rolloff_factor(p0, c, &alpha);
  return std::exp(alpha * std::log(b) + log_rolloff);
}

double theorem3_by_quadrature(double p0, const HighFrequencyConstraint& c) {
  require_positive(p0, "p0");
  c.validate();
  const double wc = c.bandwidth_rad_s;
  const double tail = integrate_to_infinity(
      [&](double w) { return std::log1p(c.level * std::pow(wc / w, c.relative_degree)); }, wc);
  return std::exp((kPi * p0 - tail) / wc);
}

namespace {

// The two Poisson-integral bounds on T share one relation: with weight W(ω) = p0/(p0² + ω²),
//   log B ≤ (2φ_c/π) log‖T‖∞ + (2/π) ∫_{ω_c}^∞ log(ρ (ω_c/ω)^k) W(ω) dω,
// where B = 1 (PM) or B_CM (CM). Solved here for ‖T‖∞ by quadrature over ω.
double poisson_complementary_bound(double p0, double log_b, const HighFrequencyConstraint& c) {
  const double wc = c.bandwidth_rad_s;
  const double phi = std::atan(wc / p0);
  const double tail = integrate_to_infinity(
      [&](double w) {
        return (std::log(c.level) + c.relative_degree * std::log(wc / w)) * p0 / (p0 * p0 + w * w);
      },
      wc);
  return std::exp((log_b - 2.0 / kPi * tail) * kPi / (2.0 * phi));
}

}  // namespace

double theorem4_by_quadrature(double p0, const HighFrequencyConstraint& c) {
  require_positive(p0, "p0");
  c.validate();
  return poisson_complementary_bound(p0, 0.0, c);
}

double theorem5_by_quadrature(double p0, double z0, const HighFrequencyConstraint& c) {
  const double b = self_sensing_bound(p0, z0);
  c.validate();
  const double wc = c.bandwidth_rad_s;
  const double psi = std::atan(wc / z0);
  const double tail = integrate_to_infinity(
      [&](double w) {
        return std::log1p(c.level * std::pow(wc / w, c.relative_degree)) * z0 / (z0 * z0 + w * w);
      },
      wc);
  return std::exp((std::log(b) - 2.0 / kPi * tail) * kPi / (2.0 * psi));
}

double theorem6_by_quadrature(double p0, double z0, const HighFrequencyConstraint& c) {
  const double b = self_sensing_bound(p0, z0);
  c.validate();
  return poisson_complementary_bound(p0, std::log(b), c);
}

char iso14839_zone(double peak_sensitivity) {
  if (peak_sensitivity < 3.0) return 'A';
  if (peak_sensitivity < 4.0) return 'B';
  if (peak_sensitivity < 5.0) return 'C';
  return 'D';
}

}  // namespace ambra::analysis
