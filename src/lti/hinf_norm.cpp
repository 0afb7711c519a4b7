#include "ambra/lti/hinf_norm.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ambra/lti/balancing.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/dense_eigenvalues.hpp"
#include "ambra/numerics/golden_section.hpp"

namespace ambra::lti {

namespace {

using Complex = std::complex<double>;
using Eigen::MatrixXd;

using numerics::kEps;

// An eigenvalue of H(γ) counts as imaginary when |Re λ| ≤ kImagRelative·|λ| + kImagAbsolute·‖H‖;
// the midpoints between those are the Bruinsma–Steinbuch steps. Near a peak two crossings
// coalesce and the unstructured QR algorithm moves them off the axis by up to ~sqrt(ε)·‖H‖
// (seen: ~1e-5·|λ| for models spanning four decades, see the hinf_norm tests), so no fixed
// threshold is safe for every model. The imaginary parts of all eigenvalues are therefore
// candidates too: a missed crossing would end the iteration early with a wrong value, while a
// spurious candidate only costs one σ_max evaluation (O(n²) against the O(n³) eigenvalue problem).
// The absolute term, rounding level of H, catches crossings near ω = 0.
constexpr double kImagRelative = 1e-6;
constexpr double kImagAbsolute = 100.0 * kEps;
// Off the axis by less than this relative to |λ|: possibly a pair of crossings that rounding
// coalesced (≈ sqrt(ε)·κ off the axis, κ the pair's conditioning; 1e-2 leaves room for κ ≈ 1e6).
constexpr double kCoalescedRelative = 1e-2;
// How many of the least damped poles seed the lower bound, each with its damped and natural
// frequency (up to twice as many frequencies; the modal ranking keeps that many frequencies too).
constexpr std::size_t kLowerBoundPoles = 32;
// ModalBound ranks the lower bound's seeds and screens the candidates from this many states on
// (below, the O(n²) evaluations cost less than the decomposition), while κ(V) is below
// kMaxModalCondition (beyond, its bound would pass every candidate on anyway).
constexpr Eigen::Index kModalBoundStates = 64;
constexpr double kMaxModalCondition = 1e8;

// Parlett–Reinsch balancing stops once a sweep improves no row/column pair by 5% (the LAPACK
// xGEBAL criterion); a few sweeps suffice in practice, 50 bounds pathological cases.
constexpr double kBalanceImprovement = 0.95;
constexpr int kBalanceSweeps = 50;

double one_norm(const MatrixXd& m) {
  return m.size() == 0 ? 0.0 : m.cwiseAbs().colwise().sum().maxCoeff();
}

double sigma_max(const Eigen::MatrixXcd& g) {
  if (g.size() == 0) return 0.0;
  if (g.size() == 1) return std::abs(g(0, 0));
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(g).singularValues()(0);
}

double sigma_max(const MatrixXd& d) {
  if (d.size() == 0) return 0.0;
  return Eigen::JacobiSVD<MatrixXd>(d).singularValues()(0);
}

// Power-of-two factor f that balances a state (or index) whose off-diagonal column norm is c and
// row norm is r, i.e. minimises c·f + r/f; 1 when that improves the sum by less than 5%.
double balance_factor(double c, double r) {
  if (c == 0.0 || r == 0.0) return 1.0;
  const double f = std::exp2(std::round(0.5 * std::log2(r / c)));
  return (c * f + r / f < kBalanceImprovement * (c + r)) ? f : 1.0;
}

void balance_matrix(MatrixXd& h) {
  const Eigen::Index n = h.rows();
  for (int sweep = 0; sweep < kBalanceSweeps; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double col = h.col(i).cwiseAbs().sum() - std::abs(h(i, i));
      const double row = h.row(i).cwiseAbs().sum() - std::abs(h(i, i));
      const double f = balance_factor(col, row);
      if (f == 1.0) continue;
      h.col(i) *= f;
      h.row(i) /= f;
      changed = true;
    }
    if (!changed) break;
  }
}

// The Hamiltonian of the header for γ > σ_max(D). R and S are then negative definite, so their
// negatives are factored by Cholesky instead of being inverted.
MatrixXd hamiltonian(const MatrixXd& a, const MatrixXd& b, const MatrixXd& c, const MatrixXd& d,
                     double gamma) {
  const Eigen::Index n = a.rows();
  const Eigen::Index m = b.cols();
  const Eigen::Index p = c.rows();
  const double g2 = gamma * gamma;
  const MatrixXd minus_r = g2 * MatrixXd::Identity(m, m) - d.transpose() * d;
  const MatrixXd minus_s = g2 * MatrixXd::Identity(p, p) - d * d.transpose();
  const Eigen::LLT<MatrixXd> llt_r(minus_r);
  const Eigen::LLT<MatrixXd> llt_s(minus_s);
  // R⁻¹X = -(−R)⁻¹X.
  const MatrixXd r_inv_dt_c = -llt_r.solve(d.transpose() * c);
  const MatrixXd r_inv_bt = -llt_r.solve(b.transpose());
  const MatrixXd s_inv_c = -llt_s.solve(c);
  const MatrixXd a_h = a - b * r_inv_dt_c;
  MatrixXd h(2 * n, 2 * n);
  h.topLeftCorner(n, n) = a_h;
  h.topRightCorner(n, n) = -gamma * b * r_inv_bt;
  h.bottomLeftCorner(n, n) = gamma * c.transpose() * s_inv_c;
  h.bottomRightCorner(n, n) = -a_h.transpose();
  return h;
}

// |Im λ| of the eigenvalues of H, ascending: `axis` for those on the imaginary axis to the
// tolerance above, `all` for every eigenvalue. Conjugate and mirrored copies (λ, λ̄, -λ, -λ̄)
// give the same frequency.
bool hamiltonian_frequencies(MatrixXd h, std::vector<double>* axis, std::vector<double>* near,
                             std::vector<double>* all) {
  balance_matrix(h);
  const double scale = one_norm(h);
  const std::optional<Eigen::VectorXcd> eigenvalues = numerics::dense_eigenvalues(h);
  if (!eigenvalues) return false;
  axis->clear();
  near->clear();
  all->clear();
  for (const Complex& lambda : *eigenvalues) {
    const double w = std::abs(lambda.imag());
    all->push_back(w);
    const double off_axis = std::abs(lambda.real());
    if (off_axis <= kImagRelative * std::abs(lambda) + kImagAbsolute * scale) {
      axis->push_back(w);
    } else if (off_axis <= kCoalescedRelative * std::abs(lambda)) {
      near->push_back(w);
    }
  }
  std::sort(axis->begin(), axis->end());
  std::sort(all->begin(), all->end());
  return true;
}

// Midpoints of consecutive distinct frequencies; a lone frequency is its own candidate.
void add_midpoints(const std::vector<double>& w, std::vector<double>* out) {
  for (std::size_t k = 0; k + 1 < w.size(); ++k) {
    if (w[k + 1] > w[k]) out->push_back(0.5 * (w[k] + w[k + 1]));
  }
  if (w.size() == 1) out->push_back(w.front());
}

struct Peak {
  double value = 0.0;
  double omega = 0.0;
};

class SigmaEvaluator {
 public:
  explicit SigmaEvaluator(const StateSpace& sys) : realization_(sys) {}

  // σ_max(G(jω)); a frequency that is numerically a pole (possible only within rounding of the
  // stability test above) contributes nothing rather than an infinite bound.
  void consider(double omega, Peak* best) const {
    ResponseStatus status = ResponseStatus::kOk;
    const Eigen::MatrixXcd g = realization_.evaluate(Complex(0.0, omega), &status);
    if (status != ResponseStatus::kOk) return;
    const double s = sigma_max(g);
    if (s > best->value) *best = {s, omega};
  }

 private:
  HessenbergRealization realization_;
};

// An upper bound of σ_max(G(jω)) in O(n·p·m) operations, from the modal form
// G(s) = D + Σ_i (C v_i)(w_iᵀ B)/(s − λ_i) with W = V⁻¹: the modal value plus a bound of its
// rounding, ε·n·100·Σ_i ‖C v_i‖‖w_iᵀB‖/|s − λ_i|·(κ(V) + ‖A‖·‖w_i‖/|s − λ_i|) (the decomposition
// is exact for a perturbation of A of size ~nε‖A‖, which moves λ_i by ~nε‖A‖‖w_i‖ and V by
// ~nεκ(V); the factor 100 covers the constants). A frequency whose bound is below γ needs no
// O(n²) evaluation: the certificate's 2n midpoints of a large model are mostly such.
class ModalBound {
 public:
  /// The modal form of (A, B, C, D); none when A has no eigendecomposition or κ(V) is beyond
  /// kMaxModalCondition.
  static std::optional<ModalBound> of(const MatrixXd& a, const MatrixXd& b, const MatrixXd& c,
                                      const MatrixXd& d) {
    const std::optional<numerics::EigenDecomposition> e = numerics::dense_eigen_decomposition(a);
    if (!e) return std::nullopt;
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(e->vectors);
    const Eigen::MatrixXcd w = lu.inverse();
    if (!w.allFinite()) return std::nullopt;
    const double kappa =
        e->vectors.cwiseAbs().colwise().sum().maxCoeff() * w.cwiseAbs().colwise().sum().maxCoeff();
    if (!(kappa < kMaxModalCondition)) return std::nullopt;
    ModalBound m;
    m.d_ = d.cast<Complex>();
    m.d_norm_ = sigma_max(d);
    m.kappa_ = kappa;
    m.lambda_ = e->values;
    m.ct_ = c.cast<Complex>() * e->vectors;
    m.bt_ = w * b.cast<Complex>();
    const double n = static_cast<double>(a.rows());
    const double a_norm = one_norm(a);
    m.weight_.resize(m.lambda_.size());
    m.sensitivity_.resize(m.lambda_.size());
    for (Eigen::Index i = 0; i < m.lambda_.size(); ++i) {
      m.weight_(i) = 100.0 * n * kEps * m.ct_.col(i).norm() * m.bt_.row(i).norm();
      m.sensitivity_(i) = a_norm * w.row(i).norm();
    }
    return m;
  }

  /// σ_max of the modal form at jω: the ranking of the lower bound's seeds.
  double value(double omega) const { return sigma_of(modal_response(omega)); }

  /// The modal σ_max at jω plus the bound of its rounding: σ_max(G(jω)) is at most this.
  double upper(double omega) const {
    const Complex s(0.0, omega);
    double error = 100.0 * kEps * d_norm_;
    for (Eigen::Index i = 0; i < lambda_.size(); ++i) {
      const double resolvent = 1.0 / std::abs(s - lambda_(i));
      error += weight_(i) * resolvent * (kappa_ + sensitivity_(i) * resolvent);
    }
    const double bound = value(omega) + error;
    return std::isfinite(bound) ? bound : std::numeric_limits<double>::infinity();
  }

 private:
  ModalBound() = default;

  Eigen::MatrixXcd modal_response(double omega) const {
    const Complex s(0.0, omega);
    Eigen::MatrixXcd g = d_;
    for (Eigen::Index i = 0; i < lambda_.size(); ++i) {
      g.noalias() += (1.0 / (s - lambda_(i))) * (ct_.col(i) * bt_.row(i));
    }
    return g;
  }

  static double sigma_of(const Eigen::MatrixXcd& g) {
    return g.rows() == 1 && g.cols() == 1 ? std::abs(g(0, 0)) : sigma_max(g);
  }

  Eigen::MatrixXcd d_;
  double d_norm_ = 0.0;
  Eigen::VectorXcd lambda_;
  Eigen::MatrixXcd ct_;  // p×n: C V
  Eigen::MatrixXcd bt_;  // n×m: W B
  Eigen::VectorXd weight_;
  Eigen::VectorXd sensitivity_;
  double kappa_ = 0.0;
};

// The largest σ_max on the bracket of `seed` between its neighbours in `frequencies` (sorted),
// by golden section (80 steps shrink the bracket by 1e-17), stopping once σ_max > `enough`.
Peak polish_peak(const SigmaEvaluator& evaluator, double seed,
                 const std::vector<double>& frequencies, double enough) {
  if (!(seed > 0.0) || !(seed < 0.25 * std::numeric_limits<double>::max())) return {};
  const auto above = std::upper_bound(frequencies.begin(), frequencies.end(), seed);
  const auto below = std::lower_bound(frequencies.begin(), frequencies.end(), seed);
  const double hi = above != frequencies.end() ? *above : 2.0 * seed;
  const double lo = below != frequencies.begin() ? *(below - 1) : 0.5 * seed;
  const auto negative_sigma = [&evaluator](double w) {
    Peak p;
    evaluator.consider(w, &p);
    return -p.value;
  };
  const numerics::GoldenMinimum m = numerics::golden_section_minimum(
      negative_sigma, lo, hi, /*tol=*/0.0, /*max_steps=*/80, /*enough=*/-enough);
  return {-m.value, m.argument};
}

}  // namespace

void HinfNormOptions::validate() const {
  numerics::require_in_closed(relative_tolerance, 1e-15, 1.0, "hinf_norm.relative_tolerance");
  numerics::require_count(max_iterations, 1, 10'000, "hinf_norm.max_iterations");
}

HinfNorm hinf_norm(const StateSpace& sys, const HinfNormOptions& options) {
  options.validate();

  HinfNorm result;
  const double sigma_d = sigma_max(sys.d());
  if (sys.num_states() == 0 || sys.num_inputs() == 0 || sys.num_outputs() == 0) {
    result.value = sigma_d;
    return result;
  }

  MatrixXd a = sys.a();
  MatrixXd b = sys.b();
  MatrixXd c = sys.c();
  const MatrixXd& d = sys.d();
  balance_states_with_io(a, b, c);

  const std::optional<Eigen::VectorXcd> poles_of_a = numerics::dense_eigenvalues(a);
  if (!poles_of_a) {
    result.status = HinfNorm::Status::kNotConverged;
    return result;
  }
  const Eigen::VectorXcd& eig_a = *poles_of_a;
  // A pole within the band of the axis makes the peak infinite to working precision: treated as
  // unstable rather than letting the level-set iteration chase it.
  const double axis_tolerance = imaginary_axis_band(sys.a());
  for (Eigen::Index i = 0; i < eig_a.size(); ++i) {
    if (eig_a(i).real() >= -axis_tolerance) {
      result.status = HinfNorm::Status::kUnstable;
      result.value = std::numeric_limits<double>::infinity();
      return result;
    }
  }

  const StateSpace balanced(a, b, c, d);
  const SigmaEvaluator evaluator(balanced);

  // Initial lower bound (Bruinsma–Steinbuch start from the least damped pole): DC, the damped
  // and natural frequencies of the kLowerBoundPoles least damped poles, and infinity. The first
  // finite frequency wins ties so that a flat response reports DC. Every pole of a 1000-state
  // model would cost 2000 evaluations, as much as its eigenvalue problems; the lower bound only
  // sets how many iterations follow.
  // Large models: with a well-conditioned modal form, every pole's frequencies are ranked by
  // the modal σ_max (O(n) each) and the best kLowerBoundPoles evaluated; otherwise those of the
  // least damped poles.
  const std::optional<ModalBound> modal =
      a.rows() >= kModalBoundStates ? ModalBound::of(a, b, c, d) : std::nullopt;
  Peak lower;
  evaluator.consider(0.0, &lower);
  double largest_pole = 0.0;
  std::vector<Complex> upper;
  for (Eigen::Index i = 0; i < eig_a.size(); ++i) {
    const Complex lambda = eig_a(i);
    largest_pole = std::max(largest_pole, std::abs(lambda));
    if (lambda.imag() >= 0.0 && std::abs(lambda) > 0.0) upper.push_back(lambda);
  }
  std::vector<double> seeds;
  if (modal) {
    std::vector<std::pair<double, double>> ranked;  // (−modal σ_max, ω)
    for (const Complex& z : upper) {
      for (const double w : {z.imag(), std::abs(z)}) {
        if (w > 0.0) ranked.emplace_back(-modal->value(w), w);
      }
    }
    const std::size_t kept = std::min(ranked.size(), 2 * kLowerBoundPoles);
    std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(kept),
                      ranked.end());
    for (std::size_t i = 0; i < kept; ++i) seeds.push_back(ranked[i].second);
  } else {
    const auto damping = [](Complex z) { return -z.real() / std::abs(z); };
    const std::size_t kept = std::min(upper.size(), kLowerBoundPoles);
    std::partial_sort(upper.begin(), upper.begin() + static_cast<std::ptrdiff_t>(kept), upper.end(),
                      [&](Complex x, Complex y) { return damping(x) < damping(y); });
    for (std::size_t i = 0; i < kept; ++i) {
      if (upper[i].imag() > 0.0) seeds.push_back(upper[i].imag());
      seeds.push_back(std::abs(upper[i]));
    }
  }
  for (const double w : seeds) evaluator.consider(w, &lower);
  constexpr double kInfinityFrequency = std::numeric_limits<double>::max();
  if (sigma_d > lower.value) lower = {sigma_d, kInfinityFrequency};

  if (lower.value == 0.0) {
    // G vanished at every point tried. Unless it is identically zero, a sweep over the poles'
    // range finds a nonzero value to start from (γ = 0 would make R singular).
    const double lo = 1e-3 * std::max(largest_pole, 1e-300);
    for (int k = 0; k <= 60; ++k) {
      evaluator.consider(lo * std::pow(10.0, 0.1 * k), &lower);
    }
    if (lower.value == 0.0) {
      result.value = 0.0;
      return result;
    }
  }

  std::vector<double> axis, near, all, candidates;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    result.iterations = iteration;
    const double gamma = lower.value * (1.0 + options.relative_tolerance);
    if (!hamiltonian_frequencies(hamiltonian(a, b, c, d, gamma), &axis, &near, &all)) break;

    // σ_max < γ at ω = 0 and ω → ∞ (both are below the lower bound), so {ω : σ_max > γ} is a
    // union of intervals whose ends are crossings, i.e. among `all`. Every interval contains
    // the midpoint of some pair of consecutive entries of `all`, spurious ones included; so
    // if no midpoint exceeds γ, no interval exists and γ bounds the norm from above.
    // Two crossings that rounding coalesced into a quadruple ±a ± jb give four equal entries
    // b, between which there is no midpoint: b itself is the candidate (seen with LAPACK's
    // dgeev, which splits the pair on the other side of the axis than Eigen's iteration did).
    // The crossings proper (on or near the axis) are tried first; only when none of them
    // exceeds γ are the midpoints of every entry, the certificate, evaluated: once per call
    // instead of once per iteration.
    candidates.clear();
    add_midpoints(axis, &candidates);
    candidates.insert(candidates.end(), near.begin(), near.end());
    // A candidate whose modal bound is below γ cannot exceed it: no O(n²) evaluation.
    const auto try_candidates = [&](Peak* peak) {
      for (double w : candidates) {
        if (modal && modal->upper(w) < gamma) continue;
        evaluator.consider(w, peak);
      }
    };
    Peak best;
    try_candidates(&best);
    if (!(best.value > gamma)) {
      candidates.clear();
      add_midpoints(all, &candidates);
      try_candidates(&best);
    }
    if (!(best.value > gamma)) {
      // The crossings' frequencies carry the eigenvalue problem's error, up to ~sqrt(ε)·κ
      // relative (seen: 3e-3 for the companion-form modes of the hinf_norm tests), which can
      // exceed the width of the interval where σ_max > γ near a sharp peak: every candidate then
      // misses it. The peak lies between the computed crossings around the best frequencies so
      // far; a golden-section search there finds it before γ is accepted as an upper bound.
      for (const double seed : {lower.omega, best.omega}) {
        const Peak polished = polish_peak(evaluator, seed, all, gamma);
        if (polished.value > best.value) best = polished;
      }
    }
    if (best.value > lower.value) lower = best;
    if (!(best.value > gamma)) {
      result.status = HinfNorm::Status::kOk;
      result.value = lower.value;
      result.peak_frequency_rad_s = lower.omega;
      return result;
    }
  }

  result.status = HinfNorm::Status::kNotConverged;
  result.value = lower.value;
  result.peak_frequency_rad_s = lower.omega;
  return result;
}

}  // namespace ambra::lti
