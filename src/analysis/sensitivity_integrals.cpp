#include "ambra/analysis/sensitivity_integrals.hpp"

#include <algorithm>
#include <boost/math/quadrature/exp_sinh.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "ambra/lti/frequency_grid.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/lti/transfer_function.hpp"

namespace ambra::analysis {

namespace {

using Complex = std::complex<double>;

void require_siso(const lti::StateSpace& loop) {
  if (!loop.is_siso()) {
    throw std::invalid_argument("the loop transfer function must be SISO, got " +
                                std::to_string(loop.num_outputs()) + "x" +
                                std::to_string(loop.num_inputs()));
  }
}

// Relative degree of a SISO L as n minus the number of finite invariant zeros: each decoupling
// zero of a non-minimal realization adds one state and one zero, so the difference is the pole
// excess of the transfer function. Markov parameters C·A^{r-1}·B or the high-frequency slope
// would need a threshold that rounding at the scales of AMB models (1 to 1e8) defeats.
int relative_degree(const lti::StateSpace& loop) {
  if (loop.d()(0, 0) != 0.0) return 0;
  return loop.num_states() - static_cast<int>(lti::transmission_zeros(loop).size());
}

// The frequency response of L, with the grid that resolves it.
class LoopResponse {
 public:
  explicit LoopResponse(const lti::StateSpace& loop)
      : rational_(lti::to_transfer_function(loop).channel(0, 0)) {
    auto reversed = [](const lti::Polynomial& p) {
      std::vector<double> c = p.coefficients();
      std::reverse(c.begin(), c.end());
      return lti::Polynomial(std::move(c));
    };
    reversed_numerator_ = reversed(rational_.numerator);
    reversed_denominator_ = reversed(rational_.denominator);
    pole_excess_ = rational_.denominator.degree() - rational_.numerator.degree();
    std::vector<Complex> all = lti::poles(loop);
    const lti::StateSpace closed =
        lti::feedback(loop, lti::StateSpace::Gain(Eigen::MatrixXd::Identity(1, 1)));
    for (const Complex& p : lti::poles(closed)) all.push_back(p);
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (const Complex& p : all) {
      if (std::abs(p) > 0.0) {
        lo = std::min(lo, std::abs(p));
        hi = std::max(hi, std::abs(p));
      }
    }
    if (!std::isfinite(lo)) {
      lo = 1.0;
      hi = 1.0;
    }
    // Three decades below the slowest and four above the fastest dynamics: beyond, log|S| and
    // the Poisson integrands are smooth power laws that exp-sinh integrates exactly.
    lti::PoleAwareGridOptions options;
    options.base_points = 600;
    grid_ = lti::pole_aware_grid(all, 1e-3 * lo, 1e4 * hi, options);
  }

  // L(jω) as n(jω)/d(jω) by Horner. Far above the loop's dynamics a state-space solve has a
  // rounding floor ε‖C‖‖B‖/ω that hides the true |L| ~ ω^{-r} (r ≥ 2), which biases the Poisson
  // integral of log|T| by ~1e-5; the polynomials' leading terms keep full relative accuracy
  // there.
  Complex l(double w) const {
    const double log_abs = log_abs_l(w);
    if (log_abs < -700.0) return 0.0;  // underflows: L is negligible against 1
    return std::polar(std::exp(log_abs), arg_l(w));
  }
  // log|L(jω)|. Above ω = 1 Horner runs on the reversed polynomials in 1/s, so that neither
  // overflows at the huge ω an exp-sinh tail visits: n(s)/d(s) = s^{-r} ñ(1/s)/d̃(1/s).
  double log_abs_l(double w) const {
    if (w <= 1.0) {
      return std::log(std::abs(rational_.numerator.evaluate(Complex(0.0, w)))) -
             std::log(std::abs(rational_.denominator.evaluate(Complex(0.0, w))));
    }
    const Complex z(0.0, -1.0 / w);  // 1/(jω)
    return std::log(std::abs(reversed_numerator_.evaluate(z))) -
           std::log(std::abs(reversed_denominator_.evaluate(z))) - pole_excess_ * std::log(w);
  }
  double arg_l(double w) const {
    if (w <= 1.0) {
      return std::arg(rational_.numerator.evaluate(Complex(0.0, w)) /
                      rational_.denominator.evaluate(Complex(0.0, w)));
    }
    const Complex z(0.0, -1.0 / w);
    return std::arg(reversed_numerator_.evaluate(z) / reversed_denominator_.evaluate(z)) -
           pole_excess_ * std::numbers::pi / 2.0;
  }
  // log|S| = -½ log(|1 + L|²) = -½ log1p(2 Re L + |L|²), accurate when |L| ≪ 1.
  double log_abs_s(double w) const {
    const Complex v = l(w);
    if (!std::isfinite(v.real())) return -std::numeric_limits<double>::infinity();
    return -0.5 * std::log1p(2.0 * v.real() + std::norm(v));
  }
  double log_abs_t(double w) const { return log_abs_l(w) + log_abs_s(w); }
  const std::vector<double>& grid() const { return grid_; }
  // S(x) = d/(n + d) and T(x) = n/(n + d) at a real point, finite even where d(x) = 0.
  double sensitivity_at(double x) const {
    const double n = rational_.numerator.evaluate(x), d = rational_.denominator.evaluate(x);
    return d / (n + d);
  }
  double complementary_at(double x) const {
    const double n = rational_.numerator.evaluate(x), d = rational_.denominator.evaluate(x);
    return n / (n + d);
  }

  // ∫₀^∞ f(ω) dω: tanh-sinh on [0, first point] (log singularities at ω = 0 from integrators),
  // adaptive Gauss–Kronrod between grid points, exp-sinh from the last point on.
  template <class F>
  double integrate(F f) const {
    boost::math::quadrature::tanh_sinh<double> near_zero;
    double sum = near_zero.integrate(f, 0.0, grid_.front());
    for (std::size_t i = 0; i + 1 < grid_.size(); ++i) {
      sum += boost::math::quadrature::gauss_kronrod<double, 31>::integrate(f, grid_[i],
                                                                           grid_[i + 1], 8, 1e-12);
    }
    boost::math::quadrature::exp_sinh<double> tail;
    const double last = grid_.back();
    sum += tail.integrate([&](double t) { return f(last + t); }, 0.0,
                          std::numeric_limits<double>::infinity(), 1e-12);
    return sum;
  }

 private:
  lti::RationalFunction rational_;
  lti::Polynomial reversed_numerator_, reversed_denominator_;
  int pole_excess_ = 0;
  std::vector<double> grid_;
};

}  // namespace

IntegralRelation bode_integral_of_loop(const lti::StateSpace& loop) {
  require_siso(loop);
  if (relative_degree(loop) < 2) {
    throw std::invalid_argument(
        "Bode's integral pi*sum(Re p) needs a loop of relative degree >= 2");
  }
  const LoopResponse response(loop);
  IntegralRelation r;
  r.numerical = response.integrate([&](double w) { return response.log_abs_s(w); });
  for (const Complex& p : lti::poles(loop)) {
    if (p.real() > 0.0) r.predicted += std::numbers::pi * p.real();
  }
  return r;
}

IntegralRelation poisson_integral_of_sensitivity(const lti::StateSpace& loop, double z) {
  require_siso(loop);
  if (!(z > 0.0)) throw std::invalid_argument("the Poisson point z must be > 0 [rad/s]");
  const LoopResponse response(loop);
  if (response.sensitivity_at(z) == 0.0) {
    throw std::invalid_argument("the Poisson point z is a pole of L, where log|S| = -inf");
  }
  IntegralRelation r;
  // The integrand is even in ω: (1/π)∫_{-∞}^{∞} = (2/π)∫₀^∞.
  r.numerical = 2.0 / std::numbers::pi * response.integrate([&](double w) {
    return response.log_abs_s(w) * z / (z * z + w * w);
  });
  r.predicted = std::log(std::abs(response.sensitivity_at(z)));
  for (const Complex& p : lti::poles(loop)) {
    if (p.real() > 0.0) r.predicted += std::log(std::abs((z + p) / (z - p)));
  }
  return r;
}

IntegralRelation poisson_integral_of_complementary(const lti::StateSpace& loop, double p) {
  require_siso(loop);
  if (!(p > 0.0)) throw std::invalid_argument("the Poisson point p must be > 0 [rad/s]");
  const LoopResponse response(loop);
  if (response.complementary_at(p) == 0.0) {
    throw std::invalid_argument("the Poisson point p is a zero of L, where log|T| = -inf");
  }
  IntegralRelation r;
  r.numerical = 2.0 / std::numbers::pi * response.integrate([&](double w) {
    return response.log_abs_t(w) * p / (p * p + w * w);
  });
  r.predicted = std::log(std::abs(response.complementary_at(p)));
  for (const Complex& z : lti::transmission_zeros(loop)) {
    if (z.real() > 0.0) r.predicted += std::log(std::abs((p + z) / (p - z)));
  }
  return r;
}

HighFrequencyConstraint measure_constraint(const lti::StateSpace& loop) {
  require_siso(loop);
  const int k = relative_degree(loop);
  const LoopResponse response(loop);
  const std::vector<double>& w = response.grid();
  std::vector<double> t(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) t[i] = std::exp(response.log_abs_t(w[i]));
  // Closed-loop bandwidth: the last grid point with |T| ≥ 1/√2.
  std::size_t start = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (t[i] >= std::numbers::sqrt2 / 2.0) start = i;
  }
  // Suffix maxima of |T(jω)|·ω^k, in logarithms to avoid overflow of ω^k.
  std::vector<double> suffix(w.size());
  double running = -std::numeric_limits<double>::infinity();
  for (std::size_t i = w.size(); i-- > 0;) {
    running = std::max(running, std::log(t[i]) + k * std::log(w[i]));
    suffix[i] = running;
  }
  std::size_t i = start;
  while (i + 1 < w.size() && suffix[i] - k * std::log(w[i]) > 0.0) ++i;
  HighFrequencyConstraint c;
  c.bandwidth_rad_s = w[i];
  c.relative_degree = k;
  c.level = std::min(1.0, std::exp(suffix[i] - k * std::log(w[i])));
  return c;
}

}  // namespace ambra::analysis
