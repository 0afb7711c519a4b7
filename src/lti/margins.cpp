#include "ambra/lti/margins.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/lti/balancing.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/hinf_norm.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/dense_eigenvalues.hpp"

namespace ambra::lti {

namespace {

using Complex = std::complex<double>;
using Ascending = std::vector<double>;  // c[k] multiplies ω^k (or x^k)

using numerics::kEps;
using numerics::kInf;

// Companion-matrix roots of a real polynomial are real to the last bit when simple (a 1×1 block
// of the real Schur form); a root whose imaginary part is up to 1e-4 of its modulus is a near
// double root (a crossover where |L| or ∠L only just reaches its level) or a real pair the
// rounding merged. Such candidates are kept and either polish onto a true crossover or fail
// the residual test below.
constexpr double kRealRootRelative = 1e-4;
// A simple crossover polishes to a residual at rounding level (~1e-15); a tangency (double root)
// to the square of the Newton error. 1e-8 [in log|L| or rad] rejects only spurious candidates
// where |L| or ∠L approach their level without reaching it by more than 1e-8 (about 1e-7 dB or
// 6e-7°), far outside rounding.
constexpr double kResidualTolerance = 1e-8;
// Horner's rounding error is below ~2·deg·ε·Σ|c_k||s|^k (Higham eq. 5.3): a value below 1e3·ε
// of that scale is zero to working precision (room for degrees up to ~500).
constexpr double kZeroFactor = 1e3 * kEps;
// Newton from a candidate accurate to ~1e-8 reaches rounding level in 2-4 steps; a double root
// converges linearly, halving the error per step, so 60 steps cover any starting error.
constexpr int kNewtonSteps = 60;
// Two polished roots closer than this (relative) are one crossover found twice (a near double
// root gives two conjugate candidates).
constexpr double kDuplicateRelative = 1e-9;

Ascending ascending(const Polynomial& p, double w0, double scale) {
  Ascending c(static_cast<std::size_t>(std::max(p.degree() + 1, 0)));
  double power = scale;
  for (std::size_t k = 0; k < c.size(); ++k) {
    c[k] = p.coefficient_of_power(static_cast<int>(k)) * power;
    power *= w0;
  }
  return c;
}

Ascending multiply(const Ascending& a, const Ascending& b) {
  if (a.empty() || b.empty()) return {};
  Ascending c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  }
  return c;
}

Ascending combine(const Ascending& a, double sa, const Ascending& b, double sb) {
  Ascending c(std::max(a.size(), b.size()), 0.0);
  for (std::size_t k = 0; k < a.size(); ++k) c[k] += sa * a[k];
  for (std::size_t k = 0; k < b.size(); ++k) c[k] += sb * b[k];
  return c;
}

// p(jω) = re(ω) + j·im(ω), with j^k = 1, j, -1, -j for k mod 4 = 0..3.
void split_on_axis(const Ascending& p, Ascending* re, Ascending* im) {
  re->assign(p.size(), 0.0);
  im->assign(p.size(), 0.0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    switch (k % 4) {
      case 0:
        (*re)[k] = p[k];
        break;
      case 1:
        (*im)[k] = p[k];
        break;
      case 2:
        (*re)[k] = -p[k];
        break;
      default:
        (*im)[k] = -p[k];
        break;
    }
  }
}

// The even polynomial q(ω) = Σ c_{2k} ω^{2k} as a polynomial in x = ω² (offset 0), or the odd
// polynomial q(ω)/ω = Σ c_{2k+1} x^k (offset 1). Working in x halves the degree and makes the
// ±ω symmetry exact.
Polynomial in_x(const Ascending& q, std::size_t offset) {
  std::vector<double> descending;
  for (std::size_t k = offset; k < q.size(); k += 2) descending.push_back(q[k]);
  std::reverse(descending.begin(), descending.end());
  return Polynomial(std::move(descending));
}

// Positive real roots of q(x), returned as ω = w0·sqrt(x).
std::vector<double> positive_frequencies(const Polynomial& q, double w0) {
  std::vector<double> w;
  if (q.degree() < 1) return w;
  for (const Complex& x : q.roots()) {
    if (!(x.real() > 0.0) || std::abs(x.imag()) > kRealRootRelative * std::abs(x)) continue;
    w.push_back(w0 * std::sqrt(x.real()));
  }
  return w;
}

// A power of two near the geometric mean of the nonzero roots of p: |c_low / c_high|^(1/span).
// Scaling ω by it keeps the coefficients of the crossover polynomials within a moderate range.
bool frequency_scale(const Polynomial& p, double* w0) {
  const int deg = p.degree();
  int low = 0;
  while (low < deg && p.coefficient_of_power(low) == 0.0) ++low;
  if (deg - low < 1) return false;
  const double ratio = std::abs(p.coefficient_of_power(low) / p.coefficient_of_power(deg));
  const double g = std::pow(ratio, 1.0 / static_cast<double>(deg - low));
  if (!std::isfinite(g) || g <= 0.0) return false;
  *w0 = std::exp2(std::round(std::log2(g)));
  return true;
}

class Loop {
 public:
  Loop(const Polynomial& n, const Polynomial& d)
      : n_(n), d_(d), dn_(n.derivative()), dd_(d.derivative()) {}

  // L(jω) and d/dω log L(jω) = j·(n'/n - d'/d); false where n or d is zero to working precision
  // (L is 0, infinite or 0/0 there: no crossover of either kind).
  bool evaluate(double w, Complex* l, Complex* dlog) const {
    const Complex s(0.0, w);
    const Complex nv = n_.evaluate(s);
    const Complex dv = d_.evaluate(s);
    if (std::abs(nv) <= kZeroFactor * n_.evaluation_scale(s) ||
        std::abs(dv) <= kZeroFactor * d_.evaluation_scale(s)) {
      return false;
    }
    *l = nv / dv;
    *dlog = Complex(0.0, 1.0) * (dn_.evaluate(s) / nv - dd_.evaluate(s) / dv);
    return std::isfinite(l->real()) && std::isfinite(l->imag());
  }

 private:
  Polynomial n_, d_, dn_, dd_;
};

// The loop in state space, for the route that needs no polynomial: one Hessenberg realization
// of L, whose factorization of sI - H at each ω gives L(jω) = C R B + D and dL/ds = -C R² B
// (R = (sI - A)⁻¹) in O(n²).
class StateSpaceLoop {
 public:
  explicit StateSpaceLoop(const StateSpace& l) : realization_(l) {}

  bool evaluate(double w, Complex* l, Complex* dlog) const {
    ResponseStatus status = ResponseStatus::kOk;
    Eigen::MatrixXcd derivative;
    const Eigen::MatrixXcd g = realization_.evaluate(Complex(0.0, w), &status, &derivative);
    if (status != ResponseStatus::kOk) return false;
    *l = g(0, 0);
    if (*l == 0.0) return false;
    // d/dω log L(jω) = j·L'(jω)/L(jω).
    *dlog = Complex(0.0, 1.0) * derivative(0, 0) / *l;
    return std::isfinite(l->real()) && std::isfinite(l->imag()) && std::isfinite(dlog->real()) &&
           std::isfinite(dlog->imag());
  }

 private:
  HessenbergRealization realization_;
};

enum class Crossover { kGain, kPhase };

// Residual whose zero is the crossover: log|L| for |L| = 1, arg(-L) for L real negative; its
// ω-derivative is Re or Im of d/dω log L.
template <typename LoopType>
bool residual(const LoopType& loop, Crossover kind, double w, double* r, double* dr) {
  Complex l, dlog;
  if (!loop.evaluate(w, &l, &dlog)) return false;
  if (kind == Crossover::kGain) {
    *r = std::log(std::abs(l));
    *dr = dlog.real();
  } else {
    *r = std::arg(-l);
    *dr = dlog.imag();
  }
  return std::isfinite(*r) && std::isfinite(*dr);
}

// Newton on the residual from the root-finder's estimate; keeps the best point seen so that a
// step that makes things worse (rounding level reached) ends the iteration.
template <typename LoopType>
bool polish(const LoopType& loop, Crossover kind, double* w) {
  double r = 0.0, dr = 0.0;
  if (!residual(loop, kind, *w, &r, &dr)) return false;
  for (int step = 0; step < kNewtonSteps && r != 0.0; ++step) {
    if (dr == 0.0) break;
    const double next = *w - r / dr;
    if (!(next > 0.0) || !std::isfinite(next)) break;
    double r_next = 0.0, dr_next = 0.0;
    if (!residual(loop, kind, next, &r_next, &dr_next) || !(std::abs(r_next) < std::abs(r))) break;
    const bool tiny_step = std::abs(next - *w) <= 4.0 * kEps * next;
    *w = next;
    r = r_next;
    dr = dr_next;
    if (tiny_step) break;
  }
  return std::abs(r) <= kResidualTolerance;
}

template <typename LoopType>
std::vector<double> polished_crossovers(const LoopType& loop, Crossover kind,
                                        const std::vector<double>& estimates) {
  std::vector<double> found;
  for (double w : estimates) {
    if (kind == Crossover::kPhase) {
      // Only L(jω) < 0 is a phase crossover; Newton on arg(-L) would run away from L > 0.
      Complex l, dlog;
      if (!loop.evaluate(w, &l, &dlog) || !(l.real() < 0.0)) continue;
    }
    // A candidate that Newton drags toward ω = 0 by more than half its value is the rounded
    // image of a double zero at s = 0 (|L(0)| = 1 or L(0) real, the DC case handled apart):
    // there log|L| or ∠L only touches its level, so the residual shrinks without a crossing.
    const double start = w;
    if (polish(loop, kind, &w) && std::abs(w - start) <= 0.5 * start) found.push_back(w);
  }
  std::sort(found.begin(), found.end());
  std::vector<double> unique;
  for (double w : found) {
    if (unique.empty() || w - unique.back() > kDuplicateRelative * w) unique.push_back(w);
  }
  return unique;
}

double wrap_degrees(double deg) {
  // Into (-180, 180].
  double r = std::fmod(deg, 360.0);
  if (r > 180.0) r -= 360.0;
  if (r <= -180.0) r += 360.0;
  return r;
}

void set_disk_margin(double alpha, StabilityMargins* m) {
  m->disk_margin = alpha;
  if (std::isinf(alpha)) {
    m->disk_gain_lower = 0.0;
    m->disk_gain_upper = kInf;
    m->disk_phase_deg = 180.0;
    return;
  }
  // For α ≥ 2 the disk reaches gain 0: every gain reduction is tolerated, reported as 0 (the
  // formula's negative value would read as a sign reversal, which the disk does not cover).
  m->disk_gain_lower = std::max(0.0, (2.0 - alpha) / (2.0 + alpha));
  m->disk_gain_upper = alpha >= 2.0 ? kInf : (2.0 + alpha) / (2.0 - alpha);
  m->disk_phase_deg = 2.0 * std::atan(alpha / 2.0) * 180.0 / std::numbers::pi;
}

// Sensitivity S = 1/(1 + L) in state space, for L = (A, B, C, D) and 1 + D ≠ 0:
//   e = r - y, y = Cx + De  ⇒  e = (r - Cx)/(1 + D),
//   S = (A - B C/(1+D), B/(1+D), -C/(1+D), 1/(1+D)).
StateSpace sensitivity(const StateSpace& l, double d_shift) {
  const double k = 1.0 / (1.0 + l.d()(0, 0));
  Eigen::MatrixXd d(1, 1);
  d(0, 0) = k - d_shift;
  return StateSpace(l.a() - k * l.b() * l.c(), k * l.b(), -k * l.c(), d);
}

// Frequencies ω > 0 of the zeros of `sys` on the imaginary axis: candidates within
// kRealRootRelative·|z| of the axis (a tangency splits a double zero off the axis by ~sqrt(ε)),
// to be polished on the loop itself. ω ≈ 0 is left to the DC test.
std::vector<double> axis_zero_frequencies(const StateSpace& sys) {
  std::vector<double> w;
  for (const Complex& z : transmission_zeros(sys)) {
    if (!(z.imag() > 0.0) || std::abs(z.real()) > kRealRootRelative * std::abs(z)) continue;
    w.push_back(z.imag());
  }
  return w;
}

// Φ(s) = L(s)·L(-s) - 1, whose zeros on the axis are the gain crossovers |L(jω)| = 1 (L(-jω) is
// the conjugate of L(jω) for a real system). L(-s) = (-A, B, -C, D), in series before L:
//   A_Φ = [A  -B C; 0  -A],  B_Φ = [B D; B],  C_Φ = [C  -D C],  D_Φ = D² - 1.
StateSpace gain_crossover_system(const StateSpace& l) {
  const Eigen::Index n = l.num_states();
  const double d = l.d()(0, 0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topLeftCorner(n, n) = l.a();
  a.topRightCorner(n, n) = -l.b() * l.c();
  a.bottomRightCorner(n, n) = -l.a();
  Eigen::MatrixXd b(2 * n, 1);
  b << d * l.b(), l.b();
  Eigen::MatrixXd c(1, 2 * n);
  c << l.c(), -d * l.c();
  Eigen::MatrixXd dd(1, 1);
  dd(0, 0) = d * d - 1.0;
  return StateSpace(a, b, c, dd);
}

// Ψ(s) = L(s) - L(-s), zero on the axis where Im L(jω) = 0 (the phase crossovers, where also
// Re L < 0): A_Ψ = diag(A, -A), B_Ψ = [B; B], C_Ψ = [C  C], D_Ψ = 0.
StateSpace phase_crossover_system(const StateSpace& l) {
  const Eigen::Index n = l.num_states();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topLeftCorner(n, n) = l.a();
  a.bottomRightCorner(n, n) = -l.a();
  Eigen::MatrixXd b(2 * n, 1);
  b << l.b(), l.b();
  Eigen::MatrixXd c(1, 2 * n);
  c << l.c(), l.c();
  return StateSpace(a, b, c, Eigen::MatrixXd::Zero(1, 1));
}

void add_phase_margins(const std::vector<double>& crossovers,
                       const std::function<Complex(double)>& value, StabilityMargins* result) {
  for (double w : crossovers) {
    const Complex lv = value(w);
    PhaseMargin pm;
    pm.frequency_rad_s = w;
    pm.phase_deg = wrap_degrees(180.0 + std::arg(lv) * 180.0 / std::numbers::pi);
    pm.delay_margin_s = pm.phase_deg > 0.0 ? pm.phase_deg * std::numbers::pi / 180.0 / w : 0.0;
    result->phase_margins.push_back(pm);
  }
  result->delay_margin_s = kInf;
  for (const PhaseMargin& pm : result->phase_margins) {
    result->delay_margin_s = std::min(result->delay_margin_s, pm.delay_margin_s);
  }
}

void add_gain_margins(const std::vector<double>& crossovers,
                      const std::function<Complex(double)>& value, StabilityMargins* result) {
  for (double w : crossovers) {
    const double gain = 1.0 / std::abs(value(w));
    result->gain_margins.push_back({gain, 20.0 * std::log10(gain), w});
  }
}

void add_dc_gain_margin(double l0, StabilityMargins* result) {
  if (l0 < 0.0 && std::isfinite(l0)) {
    const double gain = 1.0 / std::abs(l0);
    result->gain_margins.push_back({gain, 20.0 * std::log10(gain), 0.0});
  }
}

// Modulus and disk margins of a closed loop already known to be stable, from ‖S‖∞ and
// ‖S - 1/2‖∞ of `loop`; false when either norm finds a pole on the axis.
bool set_peak_margins(const StateSpace& loop, StabilityMargins* result) {
  const HinfNorm s_norm = hinf_norm(sensitivity(loop, 0.0));
  const HinfNorm disk_norm = hinf_norm(sensitivity(loop, 0.5));
  if (s_norm.status == HinfNorm::Status::kUnstable ||
      disk_norm.status == HinfNorm::Status::kUnstable) {
    return false;
  }
  result->modulus_margin = 1.0 / s_norm.value;
  result->sensitivity_peak_frequency_rad_s = s_norm.peak_frequency_rad_s;
  set_disk_margin(disk_norm.value > 0.0 ? 1.0 / disk_norm.value : kInf, result);
  return true;
}

// L(jω) alone, for the margins' reports (the crossovers are polished already).
template <typename LoopType>
std::function<Complex(double)> loop_value(const LoopType& l) {
  return [&l](double w) {
    Complex lv, dlog;
    l.evaluate(w, &lv, &dlog);
    return lv;
  };
}

template <typename System>
void require_siso(const System& loop) {
  if (!loop.is_siso()) {
    throw std::invalid_argument("stability_margins: the loop must be SISO, got " +
                                std::to_string(loop.num_outputs()) + " outputs x " +
                                std::to_string(loop.num_inputs()) + " inputs");
  }
}

}  // namespace

StabilityMargins stability_margins(const TransferFunction& loop) {
  require_siso(loop);
  if (!loop.is_proper()) {
    throw std::invalid_argument(
        "stability_margins: the loop transfer function is improper (numerator degree above "
        "denominator degree)");
  }
  const Polynomial& n = loop.channel(0, 0).numerator;
  const Polynomial& d = loop.channel(0, 0).denominator;
  const Loop l(n, d);
  StabilityMargins result;

  // Crossover polynomials in the scaled frequency ν = ω/w0, both n and d divided by the same
  // largest coefficient so that neither the ratio L nor the roots change.
  double w0 = 1.0;
  if (!frequency_scale(d + n, &w0) && !frequency_scale(d, &w0)) frequency_scale(n, &w0);
  Ascending dn = ascending(d, w0, 1.0);
  double largest = 0.0;
  for (double v : dn) largest = std::max(largest, std::abs(v));
  const double normalise = largest > 0.0 ? 1.0 / largest : 1.0;
  dn = ascending(d, w0, normalise);
  const Ascending nn = ascending(n, w0, normalise);
  Ascending n_re, n_im, d_re, d_im;
  split_on_axis(nn, &n_re, &n_im);
  split_on_axis(dn, &d_re, &d_im);

  // |n(jω)|² - |d(jω)|² and Im[n(jω)·conj d(jω)] = n_im·d_re - n_re·d_im.
  const Ascending gain_poly =
      combine(combine(multiply(n_re, n_re), 1.0, multiply(n_im, n_im), 1.0), 1.0,
              combine(multiply(d_re, d_re), 1.0, multiply(d_im, d_im), 1.0), -1.0);
  const Ascending phase_poly = combine(multiply(n_im, d_re), 1.0, multiply(n_re, d_im), -1.0);

  const std::function<Complex(double)> value = loop_value(l);
  add_phase_margins(
      polished_crossovers(l, Crossover::kGain, positive_frequencies(in_x(gain_poly, 0), w0)), value,
      &result);
  // DC: L(0) = n(0)/d(0) is real; a crossover when finite and negative.
  const double n0 = n.coefficient_of_power(0);
  const double d0 = d.coefficient_of_power(0);
  if (d0 != 0.0 && n0 != 0.0) add_dc_gain_margin(n0 / d0, &result);
  add_gain_margins(
      polished_crossovers(l, Crossover::kPhase, positive_frequencies(in_x(phase_poly, 1), w0)),
      value, &result);

  // Closed-loop poles are the roots of d + n, hidden (cancelled) modes included. 1 + L(∞) = 0
  // drops the degree: the closed loop is improper, not stable.
  const Polynomial characteristic = d + n;
  bool stable = characteristic.degree() == d.degree();
  if (stable) {
    for (const Complex& p : characteristic.roots()) stable = stable && p.real() < 0.0;
  }
  set_disk_margin(0.0, &result);
  if (!stable) return result;

  // The minimal realization drops cancelled modes, which the polynomial test above already
  // judged; hinf_norm() adds the check that no pole is on the axis to working precision.
  result.closed_loop_stable = set_peak_margins(to_state_space(loop), &result);
  return result;
}

StabilityMargins stability_margins(const StateSpace& loop) {
  require_siso(loop);
  StabilityMargins result;
  set_disk_margin(0.0, &result);
  result.delay_margin_s = kInf;
  // Scaling the states changes neither L nor its crossovers, and makes the zeros of Φ and Ψ and
  // the Hessenberg evaluations far less sensitive to rounding for badly scaled models.
  const StateSpace balanced = balance_states_with_io(loop);
  const StateSpaceLoop l(balanced);
  const std::function<Complex(double)> value = loop_value(l);
  add_phase_margins(polished_crossovers(l, Crossover::kGain,
                                        axis_zero_frequencies(gain_crossover_system(balanced))),
                    value, &result);
  const DcGain dc = dc_gain(balanced);
  if (dc.status == DcGain::Status::kOk) add_dc_gain_margin(dc.value(0, 0), &result);
  add_gain_margins(polished_crossovers(l, Crossover::kPhase,
                                       axis_zero_frequencies(phase_crossover_system(balanced))),
                   value, &result);
  std::sort(result.gain_margins.begin(), result.gain_margins.end(),
            [](const GainMargin& x, const GainMargin& y) {
              return x.frequency_rad_s < y.frequency_rad_s;
            });

  // The closed loop's eigenvalues, every mode of the realization included (a mode that L
  // hides is a closed-loop pole too), judged with the band of the axis.
  const double d = loop.d()(0, 0);
  if (d == -1.0) return result;  // 1 + L(∞) = 0: no closed loop
  const double k = 1.0 / (1.0 + d);
  const Eigen::MatrixXd closed = loop.a() - k * loop.b() * loop.c();
  const std::optional<Eigen::VectorXcd> eigenvalues = numerics::dense_eigenvalues(closed);
  if (!eigenvalues) return result;
  std::vector<Complex> poles(eigenvalues->begin(), eigenvalues->end());
  if (classify_poles(poles, imaginary_axis_band(closed)) != StabilityVerdict::kStable) {
    return result;
  }
  result.closed_loop_stable = set_peak_margins(loop, &result);
  return result;
}

}  // namespace ambra::lti
