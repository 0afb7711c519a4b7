#include "ambra/lti/hinf_norm.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/lti/balancing.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"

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
bool hamiltonian_frequencies(MatrixXd h, std::vector<double>* axis, std::vector<double>* all) {
  balance_matrix(h);
  const double scale = one_norm(h);
  const Eigen::EigenSolver<MatrixXd> eig(h, /*computeEigenvectors=*/false);
  if (eig.info() != Eigen::Success) return false;
  axis->clear();
  all->clear();
  for (Eigen::Index i = 0; i < eig.eigenvalues().size(); ++i) {
    const Complex lambda = eig.eigenvalues()(i);
    const double w = std::abs(lambda.imag());
    all->push_back(w);
    if (std::abs(lambda.real()) <= kImagRelative * std::abs(lambda) + kImagAbsolute * scale) {
      axis->push_back(w);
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

  const Eigen::EigenSolver<MatrixXd> eig_a(a, /*computeEigenvectors=*/false);
  if (eig_a.info() != Eigen::Success) {
    result.status = HinfNorm::Status::kNotConverged;
    return result;
  }
  // A pole within the band of the axis makes the peak infinite to working precision: treated as
  // unstable rather than letting the level-set iteration chase it.
  const double axis_tolerance = imaginary_axis_band(sys.a());
  for (Eigen::Index i = 0; i < eig_a.eigenvalues().size(); ++i) {
    if (eig_a.eigenvalues()(i).real() >= -axis_tolerance) {
      result.status = HinfNorm::Status::kUnstable;
      result.value = std::numeric_limits<double>::infinity();
      return result;
    }
  }

  const StateSpace balanced(a, b, c, d);
  const SigmaEvaluator evaluator(balanced);

  // Initial lower bound (Bruinsma–Steinbuch): DC, every pole's damped and natural frequency,
  // and infinity. The first finite frequency wins ties so that a flat response reports DC.
  Peak lower;
  evaluator.consider(0.0, &lower);
  double largest_pole = 0.0;
  for (Eigen::Index i = 0; i < eig_a.eigenvalues().size(); ++i) {
    const Complex lambda = eig_a.eigenvalues()(i);
    largest_pole = std::max(largest_pole, std::abs(lambda));
    if (lambda.imag() > 0.0) evaluator.consider(lambda.imag(), &lower);
    if (lambda.imag() >= 0.0) evaluator.consider(std::abs(lambda), &lower);
  }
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

  std::vector<double> axis, all, candidates;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    result.iterations = iteration;
    const double gamma = lower.value * (1.0 + options.relative_tolerance);
    if (!hamiltonian_frequencies(hamiltonian(a, b, c, d, gamma), &axis, &all)) break;

    // σ_max < γ at ω = 0 and ω → ∞ (both are below the lower bound), so {ω : σ_max > γ} is a
    // union of intervals whose ends are crossings, i.e. among `all`. Every interval contains
    // the midpoint of some pair of consecutive entries of `all`, spurious ones included; so
    // if no midpoint exceeds γ, no interval exists and γ bounds the norm from above.
    candidates.clear();
    add_midpoints(axis, &candidates);
    add_midpoints(all, &candidates);

    Peak best;
    for (double w : candidates) evaluator.consider(w, &best);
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
