#include "ambra/geometry/numerical_range.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"
#include "plane_coordinates.hpp"

namespace ambra::geometry {

namespace {

using numerics::kPi;
using numerics::kTiny;
using numerics::kTwoPi;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// λ_max(H(θ)) counts as repeated (the face at θ is a segment) when the next eigenvalue is within
// this of it, relative to ‖A‖_F. The eigenvalues of H(θ) are accurate to a few ε·‖A‖ ≈ 1e-15, and
// so is the normal of a straight piece that the chord rule computes from its two ends; 1e-12
// recognizes the repetition with a wide margin. A face taken as a segment when the eigenvalues are
// merely that close is still made of points of W(A) (any xᴴAx/xᴴx is), off the tangent line by at
// most that much.
constexpr double kFlatTolerance = 1e-12;

using internal::along;
using internal::reduce_angle;
using internal::tangential;

std::string shape(const Eigen::MatrixXcd& m) {
  return std::to_string(m.rows()) + "×" + std::to_string(m.cols());
}

void require_matrix(const Eigen::MatrixXcd& a, const char* function) {
  if (a.size() == 0) throw std::invalid_argument(std::string(function) + ": A is empty (0×0)");
  if (a.rows() != a.cols()) {
    throw std::invalid_argument(std::string(function) + ": A must be square (n×n), but is " +
                                shape(a));
  }
  if (!a.allFinite()) {
    throw std::invalid_argument(std::string(function) + ": A has a non-finite entry");
  }
}

}  // namespace

void NumericalRangeOptions::validate() const {
  refinement.validate();
  if (!(structure_tolerance >= 0.0 && structure_tolerance < 1.0)) {
    numerics::reject_argument("numerical_range.structure_tolerance", structure_tolerance,
                              "must be finite and in [0, 1)");
  }
}

namespace {

// Faces of W(A) from the eigenpairs of H(θ) = cos θ·Hr + sin θ·Hi, Hr = (A + Aᴴ)/2 and
// Hi = (A − Aᴴ)/(2i) formed once. MaxN bounds the size at compile time (Eigen::Dynamic: none), so
// that for the small matrices of the main use every evaluation runs without a heap allocation.
template <int MaxN>
class PencilSampler {
 public:
  using Matrix =
      Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxN, MaxN>;
  using Vector = Eigen::Matrix<Complex, Eigen::Dynamic, 1, Eigen::ColMajor, MaxN, 1>;

  explicit PencilSampler(const Eigen::MatrixXcd& a)
      : n_(a.rows()),
        hr_(n_, n_),
        hi_(n_, n_),
        h_(n_, n_),
        work_(n_),
        solver_(n_),
        flat_(kFlatTolerance * a.norm()) {
    hr_ = (a + a.adjoint()) * 0.5;
    // Multiplying by −i/2 (exact) keeps the diagonal exactly real.
    hi_ = (a - a.adjoint()) * Complex(0.0, -0.5);
  }

  // The face at θ and, when `opposite` is given, the face at θ + π: H(θ + π) = −H(θ), whose top
  // eigenpairs are the bottom ones of H(θ).
  void faces(double theta, SupportFace* top, SupportFace* opposite) {
    h_ = std::cos(theta) * hr_ + std::sin(theta) * hi_;
    solver_.compute(h_, Eigen::ComputeEigenvectors);
    if (solver_.info() != Eigen::Success) {
      throw std::runtime_error(
          "numerical_range: the Hermitian eigenvalue iteration did not "
          "converge");
    }
    const auto& values = solver_.eigenvalues();  // ascending
    const Eigen::Index last = n_ - 1;
    if (top != nullptr) {
      Eigen::Index count = 1;
      while (count < n_ && values(last - count) >= values(last) - flat_) ++count;
      *top = face(theta, n_ - count, count, values(last));
    }
    if (opposite != nullptr) {
      Eigen::Index count = 1;
      while (count < n_ && values(count) <= values(0) + flat_) ++count;
      *opposite = face(theta + kPi, 0, count, -values(0));
    }
  }

 private:
  // xᴴAx/xᴴx with real and imaginary parts from the Hermitian parts (each real in exact
  // arithmetic).
  template <class V>
  Complex point(const V& x) {
    const double norm2 = x.squaredNorm();
    work_.noalias() = hr_ * x;
    const double re = x.dot(work_).real();
    work_.noalias() = hi_ * x;
    const double im = x.dot(work_).real();
    return Complex(re, im) / norm2;
  }

  // The face at θ from the `count` eigenvectors from column `first` on, of eigenvalue `support`.
  SupportFace face(double theta, Eigen::Index first, Eigen::Index count, double support) {
    const double c = std::cos(theta);
    const double s = std::sin(theta);
    if (count == 1) {
      const Complex z = point(solver_.eigenvectors().col(first));
      // The point's own projection may exceed the eigenvalue by rounding: keeping the larger
      // keeps the point inside its half-plane, hence the inner polygon inside the outer one.
      return {std::max(support, along(z, c, s)), z, z};
    }
    // On the eigenspace V every unit x has Re(e^{-iθ} xᴴAx) = λ_max; the face is swept by the
    // tangential coordinate Im(e^{-iθ} xᴴAx) = xᴴK x, K = cos θ·Hi − sin θ·Hr, whose extremes
    // over V are the extreme eigenvalues of the compression VᴴKV.
    const Eigen::MatrixXcd v = solver_.eigenvectors().middleCols(first, count);
    const Eigen::MatrixXcd k = c * hi_ - s * hr_;
    const Eigen::MatrixXcd compressed = v.adjoint() * k * v;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> ends(compressed);
    if (ends.info() != Eigen::Success) {
      throw std::runtime_error(
          "numerical_range: the Hermitian eigenvalue iteration did not "
          "converge");
    }
    const Eigen::VectorXcd x0 = v * ends.eigenvectors().col(0);
    const Eigen::VectorXcd x1 = v * ends.eigenvectors().col(count - 1);
    Complex z0 = point(x0);
    Complex z1 = point(x1);
    if (tangential(z0, c, s) > tangential(z1, c, s)) std::swap(z0, z1);
    return {std::max({support, along(z0, c, s), along(z1, c, s)}), z0, z1};
  }

  Eigen::Index n_;
  Matrix hr_;
  Matrix hi_;
  Matrix h_;
  Vector work_;
  Eigen::SelfAdjointEigenSolver<Matrix> solver_;
  double flat_;
};

NumericalRange from_refined(RefinedSet r, NumericalRange::Method method) {
  NumericalRange out;
  out.status = r.status == RefinedSet::Status::kConverged ? NumericalRange::Status::kConverged
                                                          : NumericalRange::Status::kNotConverged;
  out.method = method;
  out.gap = r.gap;
  out.tolerance = r.tolerance;
  out.evaluations = r.evaluations;
  out.set = std::move(r.set);
  return out;
}

NumericalRange exact_polygon(std::vector<Complex> points, NumericalRange::Method method,
                             const NumericalRangeOptions& options) {
  NumericalRange out;
  out.method = method;
  out.set = ConvexSet::from_points(points);
  out.gap = 0.0;
  out.tolerance =
      options.refinement.relative_tolerance * std::max(out.set.numerical_radius().upper, kTiny);
  return out;
}

template <int MaxN>
RefinedSet adaptive(const Eigen::MatrixXcd& a, const RefinementOptions& options) {
  PencilSampler<MaxN> sampler(a);
  return refine_support(
      [&sampler](double theta) {
        SupportFace f;
        sampler.faces(theta, &f, nullptr);
        return f;
      },
      options);
}

// Rotor loops are 4×4 (two bearings × two planes): the fixed-capacity sampler covers them.
constexpr int kSmallSize = 4;

RefinedSet adaptive_any(const Eigen::MatrixXcd& a, const RefinementOptions& options) {
  return a.rows() <= kSmallSize ? adaptive<kSmallSize>(a, options)
                                : adaptive<Eigen::Dynamic>(a, options);
}

Ellipse ellipse_from_schur(const Eigen::Matrix2cd& t) {
  const Complex l1 = t(0, 0);
  const Complex l2 = t(1, 1);
  const double beta = std::abs(t(0, 1));
  Ellipse e;
  e.centre = 0.5 * (l1 + l2);
  e.semi_axis_a = 0.5 * std::hypot(beta, std::abs(l1 - l2));
  e.semi_axis_b = 0.5 * beta;
  e.rotation = l1 == l2 ? 0.0 : std::arg(l1 - l2);
  return e;
}

Eigen::Matrix2cd schur_form(const Eigen::Matrix2cd& a, const char* function) {
  const Eigen::ComplexSchur<Eigen::Matrix2cd> schur(a, /*computeU=*/false);
  if (schur.info() != Eigen::Success) {
    throw std::runtime_error(std::string(function) + ": the Schur iteration did not converge");
  }
  return schur.matrixT();
}

// The face of the convex hull of two sets from their faces at θ: the higher one, or, when the
// two support values agree to `tie`, the segment spanning both.
SupportFace higher_face(const SupportFace& f, const SupportFace& g, double theta, double tie) {
  if (f.support > g.support + tie) return f;
  if (g.support > f.support + tie) return g;
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  SupportFace out{std::max(f.support, g.support), f.first, f.last};
  for (const Complex z : {g.first, g.last}) {
    if (tangential(z, c, s) < tangential(out.first, c, s)) out.first = z;
    if (tangential(z, c, s) > tangential(out.last, c, s)) out.last = z;
  }
  return out;
}

double isotropy_departure(const Eigen::MatrixXcd& a) {
  const Eigen::Index m = a.rows() / 2;
  const double diagonal = (a.topLeftCorner(m, m) - a.bottomRightCorner(m, m)).squaredNorm();
  const double off = (a.topRightCorner(m, m) + a.bottomLeftCorner(m, m)).squaredNorm();
  return std::sqrt(0.5 * (diagonal + off));
}

NumericalRange isotropic_range(const Eigen::MatrixXcd& a, const NumericalRangeOptions& options) {
  const Eigen::Index m = a.rows() / 2;
  const Complex i(0.0, 1.0);
  const Eigen::MatrixXcd p = 0.5 * (a.topLeftCorner(m, m) + a.bottomRightCorner(m, m));
  const Eigen::MatrixXcd q = 0.5 * (a.topRightCorner(m, m) - a.bottomLeftCorner(m, m));
  const Eigen::MatrixXcd plus = p + i * q;
  const Eigen::MatrixXcd minus = p - i * q;
  if (m == 1) {
    return exact_polygon({plus(0, 0), minus(0, 0)}, NumericalRange::Method::kIsotropic, options);
  }
  const double tie = kFlatTolerance * a.norm();
  if (m == 2) {
    const Ellipse e1 = ellipse_from_schur(schur_form(plus, "numerical_range_isotropic"));
    const Ellipse e2 = ellipse_from_schur(schur_form(minus, "numerical_range_isotropic"));
    return from_refined(
        refine_support(
            [&](double theta) { return higher_face(e1.face(theta), e2.face(theta), theta, tie); },
            options.refinement),
        NumericalRange::Method::kIsotropic);
  }
  const auto split = [&](auto& s1, auto& s2) {
    return refine_support(
        [&](double theta) {
          SupportFace f1;
          SupportFace f2;
          s1.faces(theta, &f1, nullptr);
          s2.faces(theta, &f2, nullptr);
          return higher_face(f1, f2, theta, tie);
        },
        options.refinement);
  };
  RefinedSet r;
  if (m <= kSmallSize) {
    PencilSampler<kSmallSize> s1(plus);
    PencilSampler<kSmallSize> s2(minus);
    r = split(s1, s2);
  } else {
    PencilSampler<Eigen::Dynamic> s1(plus);
    PencilSampler<Eigen::Dynamic> s2(minus);
    r = split(s1, s2);
  }
  return from_refined(std::move(r), NumericalRange::Method::kIsotropic);
}

}  // namespace

NumericalRange numerical_range(const Eigen::MatrixXcd& a, const NumericalRangeOptions& options) {
  const char* f = "numerical_range";
  require_matrix(a, f);
  options.validate();
  if (!options.exploit_structure) {
    return from_refined(adaptive_any(a, options.refinement), NumericalRange::Method::kAdaptive);
  }
  const Eigen::Index n = a.rows();
  const double norm = a.norm();
  const double allowed = options.structure_tolerance * norm;
  if (n == 1) return exact_polygon({a(0, 0)}, NumericalRange::Method::kPoint, options);

  const Eigen::MatrixXcd skew = a - a.adjoint();
  if (0.5 * skew.norm() <= allowed) {
    const Eigen::MatrixXcd hermitian = 0.5 * (a + a.adjoint());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eig(hermitian, Eigen::EigenvaluesOnly);
    if (eig.info() != Eigen::Success) {
      throw std::runtime_error(
          "numerical_range: the Hermitian eigenvalue iteration did not "
          "converge");
    }
    return exact_polygon({eig.eigenvalues()(0), eig.eigenvalues()(n - 1)},
                         NumericalRange::Method::kHermitian, options);
  }

  // Normality is decided on the Schur form A = Q(D + N)Qᴴ: W(A) lies between hull(λ) and
  // hull(λ) + disc(‖N‖₂), so ‖N‖_F bounds the error of the eigenvalue hull, whereas a small
  // commutator does not (‖AᴴA − AAᴴ‖ can be of order ‖N‖²). The commutator still rules the Schur
  // form out cheaply: ‖AᴴA − AAᴴ‖_F ≤ 6‖A‖_F‖N‖_F, plus its own rounding of ~2nε‖A‖_F².
  const Eigen::MatrixXcd commutator = a.adjoint() * a - a * a.adjoint();
  const double norm2 = norm * norm;
  const double rounding = 4.0 * static_cast<double>(n) * kEpsilon * norm2;
  if (n == 2 || commutator.norm() <= 6.0 * options.structure_tolerance * norm2 + rounding) {
    const Eigen::ComplexSchur<Eigen::MatrixXcd> schur(a, /*computeU=*/false);
    if (schur.info() != Eigen::Success) {
      throw std::runtime_error("numerical_range: the Schur iteration did not converge");
    }
    const Eigen::MatrixXcd& t = schur.matrixT();
    const double departure = t.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().norm();
    if (departure <= allowed) {
      std::vector<Complex> eigenvalues(static_cast<std::size_t>(n));
      for (Eigen::Index k = 0; k < n; ++k) eigenvalues[static_cast<std::size_t>(k)] = t(k, k);
      return exact_polygon(std::move(eigenvalues), NumericalRange::Method::kNormal, options);
    }
    if (n == 2) {
      const Ellipse e = ellipse_from_schur(t);
      return from_refined(
          refine_support([&e](double theta) { return e.face(theta); }, options.refinement),
          NumericalRange::Method::kEllipse);
    }
  }
  if (n % 2 == 0 && isotropy_departure(a) <= allowed) return isotropic_range(a, options);
  return from_refined(adaptive_any(a, options.refinement), NumericalRange::Method::kAdaptive);
}

NumericalRange numerical_range_fixed_angles(const Eigen::MatrixXcd& a, int angles) {
  const char* f = "numerical_range_fixed_angles";
  require_matrix(a, f);
  if (angles < 2) {
    throw std::invalid_argument(std::string(f) +
                                ": needs at least 2 angles (4 directions, so that the tangent "
                                "lines enclose a bounded polygon), but got " +
                                std::to_string(angles));
  }
  const auto run = [&](auto& sampler) {
    std::vector<SupportSample> samples;
    samples.reserve(2 * static_cast<std::size_t>(angles));
    // Direction k of the 2·angles is π(k − angles/2)/angles: α_j for k = j, α_j + π for
    // k = j + angles (a zero offset gives exactly 0, not −π/2 + π/2 rounded to ±ε).
    const double half = 0.5 * angles;
    for (int j = 0; j < angles; ++j) {
      const double alpha = kPi * (j - half) / angles;
      SupportFace top;
      SupportFace bottom;
      sampler.faces(alpha, &top, &bottom);
      samples.push_back({reduce_angle(alpha), top.support, top.first, top.last});
      samples.push_back({reduce_angle(kPi * (j + angles - half) / angles), bottom.support,
                         bottom.first, bottom.last});
    }
    std::sort(samples.begin(), samples.end(),
              [](const SupportSample& x, const SupportSample& y) { return x.angle < y.angle; });
    return ConvexSet::from_samples(samples);
  };
  NumericalRange out;
  if (a.rows() <= kSmallSize) {
    PencilSampler<kSmallSize> sampler(a);
    out.set = run(sampler);
  } else {
    PencilSampler<Eigen::Dynamic> sampler(a);
    out.set = run(sampler);
  }
  out.status = NumericalRange::Status::kFixedAngles;
  out.method = NumericalRange::Method::kFixedAngles;
  out.gap = out.set.hausdorff_gap();
  out.tolerance = 0.0;
  out.evaluations = angles;
  return out;
}

Ellipse numerical_range_ellipse(const Eigen::Matrix2cd& a) {
  if (!a.allFinite()) {
    throw std::invalid_argument("numerical_range_ellipse: A has a non-finite entry");
  }
  return ellipse_from_schur(schur_form(a, "numerical_range_ellipse"));
}

bool is_isotropic(const Eigen::MatrixXcd& a, double relative_tolerance) {
  require_matrix(a, "is_isotropic");
  if (!(relative_tolerance >= 0.0) || !std::isfinite(relative_tolerance)) {
    throw std::invalid_argument(
        "is_isotropic: relative_tolerance must be nonnegative and "
        "finite, but is " +
        std::to_string(relative_tolerance));
  }
  if (a.rows() % 2 != 0) return false;
  return isotropy_departure(a) <= relative_tolerance * a.norm();
}

NumericalRange numerical_range_isotropic(const Eigen::MatrixXcd& a,
                                         const NumericalRangeOptions& options) {
  const char* f = "numerical_range_isotropic";
  require_matrix(a, f);
  options.validate();
  if (!is_isotropic(a, options.structure_tolerance)) {
    throw std::invalid_argument(std::string(f) + ": A (" + shape(a) +
                                ") is not of the form [[P, Q], [−Q, P]] to structure_tolerance");
  }
  return isotropic_range(a, options);
}

namespace {

// λ_max of the 2×2 Hermitian part of e^{−iθ}M: (a + d)/2 + √(((a − d)/2)² + |b|²).
double support_2x2(const Eigen::Matrix2cd& m, double theta) {
  const Complex e = std::polar(1.0, -theta);
  const double a = (e * m(0, 0)).real();
  const double d = (e * m(1, 1)).real();
  const Complex b = 0.5 * (e * m(0, 1) + std::conj(e * m(1, 0)));
  return 0.5 * (a + d) + std::hypot(0.5 * (a - d), std::abs(b));
}

double support_by_eigenvalues(const Eigen::MatrixXcd& a, double theta) {
  const Complex e = std::polar(1.0, -theta);
  const Eigen::MatrixXcd h = 0.5 * (e * a + (e * a).adjoint());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(h, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

}  // namespace

double numerical_range_support(const Eigen::MatrixXcd& a, double theta) {
  require_matrix(a, "numerical_range_support");
  if (a.rows() == 2) return support_2x2(a, theta);
  if (!is_isotropic(a)) return support_by_eigenvalues(a, theta);
  const Eigen::Index m = a.rows() / 2;
  const Eigen::MatrixXcd p = 0.5 * (a.topLeftCorner(m, m) + a.bottomRightCorner(m, m));
  const Eigen::MatrixXcd q = 0.5 * (a.topRightCorner(m, m) - a.bottomLeftCorner(m, m));
  const Complex i(0.0, 1.0);
  if (m == 2) return std::max(support_2x2(p + i * q, theta), support_2x2(p - i * q, theta));
  return std::max(support_by_eigenvalues(p + i * q, theta),
                  support_by_eigenvalues(p - i * q, theta));
}

}  // namespace ambra::geometry
