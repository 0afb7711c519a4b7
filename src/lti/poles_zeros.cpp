// Poles, transmission zeros, stability and DC gain.
//
// Transmission zeros: every system, square or not, goes through the reduction of Emami-Naeini
// and Van Dooren (Automatica 18(4), 1982), as SLICOT AB08ND does, before the QZ step. Applying
// QZ directly to the square Rosenbrock pencil ([A B; C D], [I 0; 0 0]) is not robust: an
// infinite zero of order k is a k×k Jordan block at infinity of that pencil, which rounding
// splits into |β/α| up to ~eps^(1/k) (1/(s+1)³ in randomly rotated coordinates gives up to
// 3e-8), so a relative degree of 2 or 3 (the usual AMB position loop) leaves spurious "finite"
// zeros of size ‖A‖·eps^(-1/k) that no tolerance separates from true large zeros; and a square
// system of deficient normal rank has a singular pencil whose QZ eigenvalues mean nothing. The
// reduction removes the infinite and the singular structure with orthogonal transformations and
// rank decisions, leaving a regular pencil whose eigenvalues are exactly the finite zeros; the
// square pencil of the header is the special case it reduces to when D is invertible.

#include "ambra/lti/poles_zeros.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/lti/balancing.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/dense_eigenvalues.hpp"

namespace ambra::lti {
namespace {

using Complex = std::complex<double>;
using numerics::kEps;

// dc_gain reports a pole at the origin when σ_min(A) of the minimal realization is within this
// many eps of σ_max(A): the factor HessenbergRealization uses for "s is at a pole", so that
// dc_gain and the frequency response at ω = 0 agree on what is singular.
constexpr double kPoleAtOriginFactor = 1e3;

// transmission_zeros() takes the eigenvalues of A - B D⁻¹ C when the reduced D's reciprocal
// condition number is at least this (after signal scaling D is of order one, so forming D⁻¹
// loses at most four digits to the pencil's backward error), the pencil otherwise.
constexpr double kWellConditionedD = 1e-4;

void check_relative_tolerance(double tolerance, const char* function) {
  if (!(tolerance >= 0.0 && tolerance < 1.0)) {
    throw std::invalid_argument(std::string(function) + ": tolerance must lie in [0, 1), got " +
                                std::to_string(tolerance));
  }
}

void sort_roots(std::vector<Complex>& roots) {
  std::sort(roots.begin(), roots.end(), [](const Complex& x, const Complex& y) {
    return x.real() < y.real() || (x.real() == y.real() && x.imag() < y.imag());
  });
}

// The system with A balanced and the inputs and outputs scaled, by powers of two (exact): zeros
// are invariant under state similarity and under nonsingular input and output scaling, while
// the rank decisions of the reduction need entries of comparable size. As in realization.cpp, B
// and C stay out of the state balancing so that they cannot undo the balance of A.
struct System {
  Eigen::MatrixXd a, b, c, d;
};

void scale_signals(System& s) {
  const double a_norm = s.a.norm();
  const double target = a_norm > 0.0 ? a_norm : 1.0;
  for (Eigen::Index j = 0; j < s.b.cols(); ++j) {
    const double norm = std::hypot(s.b.col(j).norm(), s.d.col(j).norm());
    if (norm > 0.0) {
      const double f = power_of_two_ratio(norm, target);
      s.b.col(j) *= f;
      s.d.col(j) *= f;
    }
  }
  for (Eigen::Index i = 0; i < s.c.rows(); ++i) {
    const double norm = std::hypot(s.c.row(i).norm(), s.d.row(i).norm());
    if (norm > 0.0) {
      const double f = power_of_two_ratio(norm, target);
      s.c.row(i) *= f;
      s.d.row(i) *= f;
    }
  }
}

Eigen::Index numerical_rank(const Eigen::VectorXd& singular_values, double threshold) {
  Eigen::Index rank = 0;
  while (rank < singular_values.size() && singular_values(rank) > threshold) ++rank;
  return rank;
}

// One pass of the reduction: returns a system whose D has full row rank and whose system matrix
// has, at every s, the rank of the given one less a constant, hence the same finite zeros.
//
// With W orthogonal compressing the rows of D, W [C D] = [C1 0; C2 D̄] and D̄ of full row rank.
// If C1 = 0 its rows are identically zero rows of the system matrix and are dropped. Otherwise
// a state transformation V (the right singular vectors of C1) gives C1 V = [0 C̃] with C̃ of full
// column rank τ; the τ rows of C̃ then pin the last τ states, and eliminating them leaves
//   A' = A11, B' = B1, C' = [A21; C21], D' = [B2; D̄]
// (blocks of Vᵀ A V, Vᵀ B, C2 V split after n - τ states), with n - τ states.
System reduce(System s, double threshold) {
  while (s.c.rows() > 0) {
    const Eigen::Index n = s.a.rows();
    const Eigen::Index m = s.b.cols();
    const Eigen::Index p = s.c.rows();
    Eigen::MatrixXd u = Eigen::MatrixXd::Identity(p, p);
    Eigen::Index sigma = 0;
    if (m > 0) {
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(s.d, Eigen::ComputeFullU);
      sigma = numerical_rank(svd.singularValues(), threshold);
      u = svd.matrixU();
    }
    if (sigma == p) break;
    const Eigen::MatrixXd c1 = u.rightCols(p - sigma).transpose() * s.c;
    const Eigen::MatrixXd c2 = u.leftCols(sigma).transpose() * s.c;
    const Eigen::MatrixXd d_bar = u.leftCols(sigma).transpose() * s.d;
    Eigen::Index tau = 0;
    Eigen::MatrixXd range;  // n×τ: an orthonormal basis of C₁'s row space
    if (n > 0) {
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(c1, Eigen::ComputeThinV);
      tau = numerical_rank(svd.singularValues(), threshold);
      range = svd.matrixV().leftCols(tau);
    }
    if (tau == 0) {
      s.c = c2;
      s.d = d_bar;
      break;
    }
    // Q = [range basis, null-space basis] as τ Householder reflectors (the QR factorization of
    // the range basis), so that QᵀAQ costs O(n²τ) where a dense n×n V cost two O(n³) products
    // per step: the crossover systems of a 1000-state loop have n = 2000.
    const Eigen::Index k = n - tau;
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(range);
    const auto q = qr.householderQ();
    Eigen::MatrixXd w = s.a;
    w.applyOnTheLeft(q.transpose());
    w.applyOnTheRight(q);
    Eigen::MatrixXd qb = s.b;
    if (m > 0) qb.applyOnTheLeft(q.transpose());
    Eigen::MatrixXd c2q = c2;
    if (sigma > 0) c2q.applyOnTheRight(q);
    // A block of an empty matrix (no inputs, or no states left: k = 0) at a non-zero offset
    // offsets its null data pointer, undefined behaviour that clang's UBSan reports (found by
    // the libFuzzer target); Eigen 3.4.0 forms it, as Drake found with 3.3.7 (its PR 17094).
    // So every block below is taken only from and into a non-empty matrix.
    System next;
    next.a.resize(k, k);
    next.b.resize(k, m);
    next.c.resize(tau + sigma, k);
    next.d.resize(tau + sigma, m);
    if (k > 0) {
      next.a = w.bottomRightCorner(k, k);
      next.c.topRows(tau) = w.topRightCorner(tau, k);
      if (sigma > 0) next.c.bottomRows(sigma) = c2q.rightCols(k);
    }
    if (m > 0) {
      if (k > 0) next.b = qb.bottomRows(k);
      next.d.topRows(tau) = qb.topRows(tau);
      if (sigma > 0) next.d.bottomRows(sigma) = d_bar;
    }
    s = std::move(next);
  }
  return s;
}

// The eigenvalues α/β of the pencil (S, T) in generalized real Schur form (S quasi upper
// triangular, T upper triangular): a 1×1 block gives (S_ii, T_ii); a 2×2 block the two roots of
// det(S₂ - λT₂) = aλ² + bλ + c with a = t₀₀t₁₁, b = -(s₀₀t₁₁ + s₁₁t₀₀ - s₁₀t₀₁), c = det S₂,
// each as a pair (α, β) so that an infinite eigenvalue keeps β = 0.
void generalized_eigenvalues(const Eigen::MatrixXd& s, const Eigen::MatrixXd& t,
                             Eigen::VectorXcd& alphas, Eigen::VectorXd& betas) {
  const Eigen::Index n = s.rows();
  for (Eigen::Index i = 0; i < n;) {
    if (i == n - 1 || s(i + 1, i) == 0.0) {
      alphas(i) = s(i, i);
      betas(i) = t(i, i);
      ++i;
      continue;
    }
    const double a = t(i, i) * t(i + 1, i + 1);
    const double b =
        -(s(i, i) * t(i + 1, i + 1) + s(i + 1, i + 1) * t(i, i) - s(i + 1, i) * t(i, i + 1));
    const double c = s(i, i) * s(i + 1, i + 1) - s(i, i + 1) * s(i + 1, i);
    const double discriminant = b * b - 4.0 * a * c;
    if (discriminant < 0.0) {
      // The usual case: a complex pair, whose real part -b/2a suffers no cancellation.
      const double root = std::sqrt(-discriminant);
      alphas(i) = Complex(-b, root);
      alphas(i + 1) = Complex(-b, -root);
      betas(i) = betas(i + 1) = 2.0 * a;
    } else {
      // Two real roots (rounding kept them in one block): q/a and c/q without cancellation.
      const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
      alphas(i) = q;
      betas(i) = a;
      alphas(i + 1) = c;
      betas(i + 1) = q;
    }
    i += 2;
  }
}

System dual(const System& s) {
  return System{s.a.transpose(), s.c.transpose(), s.b.transpose(), s.d.transpose()};
}

}  // namespace

std::vector<Complex> poles(const StateSpace& sys) {
  if (sys.num_states() == 0) return {};
  // Balancing first keeps the eigenvalues of physically scaled models (entries over many
  // decades) accurate, as MATLAB's eig does by default (dgeev balances again; Eigen's fallback
  // does not).
  Eigen::MatrixXd a = sys.a(), b = sys.b(), c = sys.c();
  balance_states(a, b, c);
  // Where LAPACK's QR iteration does not converge, Eigen's with more sweeps and other shifts
  // (numerics::dense_eigenvalues()): only when all fail is there no answer.
  const std::optional<Eigen::VectorXcd> ev = numerics::dense_eigenvalues(a);
  if (!ev) throw std::runtime_error("poles: the eigenvalue iteration did not converge");
  std::vector<Complex> result(ev->data(), ev->data() + ev->size());
  sort_roots(result);
  return result;
}

std::vector<Complex> poles(const TransferFunction& g) { return poles(to_state_space(g)); }

std::vector<Complex> transmission_zeros(const StateSpace& sys, double tolerance) {
  check_relative_tolerance(tolerance, "transmission_zeros");
  if (sys.num_states() == 0) return {};
  System s{sys.a(), sys.b(), sys.c(), sys.d()};
  balance_states(s.a, s.b, s.c);
  scale_signals(s);
  Eigen::MatrixXd system_matrix(s.a.rows() + s.c.rows(), s.a.cols() + s.b.cols());
  system_matrix << s.a, s.b, s.c, s.d;
  const double threshold = tolerance * system_matrix.norm();

  // The first pass leaves D of full row rank; the second, on the dual, makes it also of full
  // column rank (stacking rows onto an invertible block keeps its rank), hence square and
  // invertible.
  const System f = dual(reduce(dual(reduce(s, threshold)), threshold));
  const Eigen::Index n = f.a.rows();
  if (n == 0) return {};

  // D is invertible: with it well conditioned, the zeros are the eigenvalues of A - B D⁻¹ C (a
  // standard eigenvalue problem, five times faster than the pencil below at n = 2000, where the
  // crossover systems of a 1000-state loop are).
  const Eigen::Index p = f.d.rows();
  if (p > 0) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(f.d);
    if (lu.rcond() >= kWellConditionedD) {
      const Eigen::MatrixXd closed = f.a - f.b * lu.solve(f.c);
      if (const std::optional<Eigen::VectorXcd> ev = numerics::dense_eigenvalues(closed)) {
        std::vector<Complex> zeros;
        for (const Complex& z : *ev) {
          if (std::isfinite(z.real()) && std::isfinite(z.imag())) zeros.push_back(z);
        }
        sort_roots(zeros);
        return zeros;
      }
    }
  }

  // Columns of N span the null space of [C D]; since D is invertible, [I 0] N is invertible and
  // [A - sI  B] N has the finite zeros as generalized eigenvalues.
  Eigen::MatrixXd null_space = Eigen::MatrixXd::Identity(n, n);
  if (p > 0) {
    Eigen::MatrixXd cd(p, n + p);
    cd << f.c, f.d;
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(cd.transpose());
    const Eigen::MatrixXd q = qr.householderQ();
    null_space = q.rightCols(n);
  }
  Eigen::MatrixXd ab(n, n + p);
  ab << f.a, f.b;
  const Eigen::MatrixXd a_z = ab * null_space;
  const Eigen::MatrixXd e_z = null_space.topRows(n);

  Eigen::VectorXcd alphas(n);
  Eigen::VectorXd betas(n);
  if (const auto pencil = numerics::dense_generalized_eigenvalues(a_z, e_z)) {
    alphas = pencil->alpha;
    betas = pencil->beta;
  } else {
    // As for the poles: more sweeps when LAPACK's QZ and the default number of Eigen's do not
    // suffice (seen on a loop with entries spanning twenty decades). RealQZ is used directly
    // because, unlike GeneralizedEigenSolver, it can be asked whether it converged after it did
    // not.
    Eigen::RealQZ<Eigen::MatrixXd> qz(n);
    for (const Eigen::Index sweeps : {Eigen::Index{40}, Eigen::Index{2000}}) {
      qz.setMaxIterations(std::max<Eigen::Index>(10 * sweeps, sweeps * n));
      qz.compute(a_z, e_z, /*computeQZ=*/false);
      if (qz.info() == Eigen::Success) break;
    }
    if (qz.info() != Eigen::Success) {
      throw std::runtime_error("transmission_zeros: the QZ iteration did not converge");
    }
    generalized_eigenvalues(qz.matrixS(), qz.matrixT(), alphas, betas);
  }
  const double a_norm = a_z.norm();
  const double e_norm = e_z.norm();
  std::vector<Complex> zeros;
  for (Eigen::Index k = 0; k < n; ++k) {
    // E_z is invertible after the reduction, so an infinite eigenvalue can only come from a
    // rank decision at the edge of the tolerance; such a pair, |α/β| beyond ‖A_z‖/‖E_z‖ by
    // the factor 1/tolerance, is no zero the data determine.
    if (std::abs(betas(k)) * a_norm < tolerance * std::abs(alphas(k)) * e_norm || betas(k) == 0.0) {
      continue;
    }
    // An overflowed quotient (entries near the ends of the double range) is no number either:
    // a zero is reported only when it is finite, never as NaN.
    const Complex z = alphas(k) / betas(k);
    if (std::isfinite(z.real()) && std::isfinite(z.imag())) zeros.push_back(z);
  }
  sort_roots(zeros);
  return zeros;
}

bool is_stable(const StateSpace& sys, double margin) {
  if (!std::isfinite(margin)) {
    throw std::invalid_argument("is_stable: margin must be finite, got " + std::to_string(margin));
  }
  for (const Complex& p : poles(sys)) {
    if (!(p.real() < -margin)) return false;
  }
  return true;
}

double imaginary_axis_band(const Eigen::MatrixXd& a) {
  if (a.size() == 0) return 0.0;
  Eigen::MatrixXd balanced = a;
  Eigen::MatrixXd no_inputs(a.rows(), 0);
  Eigen::MatrixXd no_outputs(0, a.cols());
  balance_states(balanced, no_inputs, no_outputs);
  // The 1-norm: the largest column sum of absolute values.
  return 1e3 * kEps * balanced.cwiseAbs().colwise().sum().maxCoeff();
}

StabilityVerdict classify_poles(const std::vector<Complex>& poles, double band) {
  StabilityVerdict verdict = StabilityVerdict::kStable;
  for (const Complex& p : poles) {
    if (p.real() > band) return StabilityVerdict::kUnstable;
    if (p.real() >= -band) verdict = StabilityVerdict::kMarginal;
  }
  return verdict;
}

DcGain dc_gain(const StateSpace& sys) {
  // Modes that are uncontrollable or unobservable do not appear in G(0), not even at s = 0.
  const StateSpace minimal = minimal_realization(sys);
  DcGain result;
  if (minimal.num_states() == 0) {
    result.value = minimal.d();
    return result;
  }
  // The singular value test needs A balanced: states in very different units make A look
  // ill-conditioned (σ_min/σ_max ~ 1e-18 for a 2×2 with off-diagonals 1e9 and 1e-9) without any
  // pole near the origin.
  Eigen::MatrixXd a = minimal.a(), b = minimal.b(), c = minimal.c();
  balance_states(a, b, c);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  if (sv(sv.size() - 1) <= kPoleAtOriginFactor * kEps * sv(0)) {
    result.status = DcGain::Status::kPoleAtOrigin;
    return result;
  }
  result.value = minimal.d() - c * svd.solve(b);
  return result;
}

}  // namespace ambra::lti
