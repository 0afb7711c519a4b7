#include "ambra/geometry/numerical_range.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "ambra/numerics/constants.hpp"
#include "support/plane_geometry.hpp"
#include "support/random_matrix.hpp"

namespace ambra::geometry {
namespace {

using numerics::kPi;
using testing::kI;
using Method = NumericalRange::Method;
using Status = NumericalRange::Status;

// Hermitian eigenvalues and Schur forms of the matrices below (n ≤ 8, entries of order one) are
// backward stable to a few n·ε·‖A‖ ≈ 1e-15·‖A‖; 1e-13·‖A‖ leaves a margin of 100.
constexpr double kEigenTolerance = 1e-13;
// Polygon vertices may move by the cleaning resolution 1e-12·max|z| (ConvexSet); 5e-12 covers
// it with the eigenvalue rounding on top.
constexpr double kVertexTolerance = 5e-12;
// A face taken as a segment has ends within the flat tolerance 1e-12·‖A‖_F of the tangent line
// (numerical_range.cpp); 2e-12 covers it.
constexpr double kFaceTolerance = 2e-12;

using testing::along;

// λ_max(H(θ)) computed directly from the definition.
double lambda_max(const Eigen::MatrixXcd& a, double theta) {
  const Complex w = std::polar(1.0, -theta);
  const Eigen::MatrixXcd h = 0.5 * (w * a + std::conj(w) * a.adjoint());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(h, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

using testing::has_vertex_near;

using testing::cross;

// Distance from z to a convex polygon (counter-clockwise; 1 or 2 vertices allowed), brute force.
double distance_to_polygon(const std::vector<Complex>& p, Complex z) {
  const std::size_t n = p.size();
  const auto segment = [z](Complex a, Complex b) {
    const Complex d = b - a;
    const double t = std::norm(d) > 0.0
                         ? std::clamp(std::real(std::conj(d) * (z - a)) / std::norm(d), 0.0, 1.0)
                         : 0.0;
    return std::abs(z - (a + t * d));
  };
  if (n == 1) return std::abs(z - p[0]);
  bool inside = n >= 3;
  for (std::size_t i = 0; i < n && inside; ++i) {
    if (cross(p[(i + 1) % n] - p[i], z - p[i]) < 0.0) inside = false;
  }
  if (inside) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) d = std::min(d, segment(p[i], p[(i + 1) % n]));
  return d;
}

double hausdorff(const std::vector<Complex>& p, const std::vector<Complex>& q) {
  double d = 0.0;
  for (const Complex& v : p) d = std::max(d, distance_to_polygon(q, v));
  for (const Complex& v : q) d = std::max(d, distance_to_polygon(p, v));
  return d;
}

// The two certified sets enclose the same region: each one's inner polygon lies in the other's
// outer polygon (support functions over a dense set of directions, to rounding).
void expect_same_region(const ConvexSet& x, const ConvexSet& y, double slack) {
  for (int k = 0; k < 1440; ++k) {
    const double theta = 2.0 * kPi * k / 1440.0;
    EXPECT_LE(x.inner_support(theta), y.support(theta) + slack) << "θ = " << theta;
    EXPECT_LE(y.inner_support(theta), x.support(theta) + slack) << "θ = " << theta;
  }
}

// Every sample is a face of W(A): its support value is λ_max(H(θ)), its ends attain it; every
// inner vertex is one of these ends.
void expect_exact_samples(const Eigen::MatrixXcd& a, const ConvexSet& set) {
  const double norm = a.norm();
  std::vector<Complex> ends;
  for (const SupportSample& s : set.samples()) {
    const double lambda = lambda_max(a, s.angle);
    EXPECT_NEAR(s.support, lambda, kEigenTolerance * norm) << "θ = " << s.angle;
    for (const Complex z : {s.first, s.last}) {
      EXPECT_LE(along(z, s.angle), lambda + kEigenTolerance * norm);
      EXPECT_GE(along(z, s.angle), lambda - kFaceTolerance * norm);
      ends.push_back(z);
    }
  }
  for (const Complex& v : set.inner()) {
    EXPECT_TRUE(std::find(ends.begin(), ends.end(), v) != ends.end()) << v;
  }
}

NumericalRangeOptions adaptive_only() {
  NumericalRangeOptions o;
  o.exploit_structure = false;
  return o;
}

// ---- Closed forms ---------------------------------------------------------------------------

TEST(NumericalRangeClosedForm, PointAndHermitianSegment) {
  Eigen::MatrixXcd one(1, 1);
  one(0, 0) = Complex(2.0, -1.0);
  const NumericalRange p = numerical_range(one);
  EXPECT_EQ(p.method, Method::kPoint);
  ASSERT_EQ(p.set.inner().size(), 1u);
  EXPECT_EQ(p.set.inner()[0], Complex(2.0, -1.0));

  std::mt19937 gen(1);
  for (int n = 2; n <= 6; ++n) {
    const Eigen::MatrixXcd b = testing::random_complex_matrix(gen, n);
    const Eigen::MatrixXcd h = 0.5 * (b + b.adjoint());
    const NumericalRange r = numerical_range(h);
    EXPECT_EQ(r.method, Method::kHermitian);
    EXPECT_EQ(r.status, Status::kConverged);
    ASSERT_EQ(r.set.inner().size(), 2u);
    ASSERT_EQ(r.set.outer().size(), 2u);
    // Eigenvalues from the general (non-Hermitian) solver, independently.
    const Eigen::VectorXcd lambda = Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(h).eigenvalues();
    const double lo = lambda.real().minCoeff();
    const double hi = lambda.real().maxCoeff();
    EXPECT_EQ(r.set.inner()[0].imag(), 0.0);
    EXPECT_EQ(r.set.inner()[1].imag(), 0.0);
    EXPECT_NEAR(r.set.inner()[0].real(), lo, kEigenTolerance * h.norm());
    EXPECT_NEAR(r.set.inner()[1].real(), hi, kEigenTolerance * h.norm());
    EXPECT_EQ(r.gap, 0.0);
    // The general algorithm agrees: a segment, the same ends.
    const NumericalRange g = numerical_range(h, adaptive_only());
    EXPECT_EQ(g.set.inner().size(), 2u);
    expect_same_region(r.set, g.set, kVertexTolerance * h.norm());
  }
}

TEST(NumericalRangeClosedForm, NormalMatrixIsTheEigenvalueHull) {
  std::mt19937 gen(2);
  struct Case {
    std::vector<Complex> eigenvalues;
    std::vector<Complex> hull;  // expected vertices
  };
  const std::vector<Case> cases = {
      // A quadrilateral with an interior eigenvalue.
      {{Complex(1, 1), Complex(-1, 0.5), Complex(-0.5, -1), Complex(2, -0.2), Complex(0.1, 0.1)},
       {Complex(1, 1), Complex(-1, 0.5), Complex(-0.5, -1), Complex(2, -0.2)}},
      // Collinear eigenvalues: a segment.
      {{Complex(1, 1), Complex(2, 2), Complex(3, 3), Complex(1.5, 1.5)},
       {Complex(1, 1), Complex(3, 3)}},
      // Repeated eigenvalues: a triangle.
      {{1.0, 1.0, kI, kI, -1.0, 0.2 * kI}, {1.0, kI, -1.0}},
  };
  for (const Case& c : cases) {
    const int n = static_cast<int>(c.eigenvalues.size());
    Eigen::VectorXcd d(n);
    for (int k = 0; k < n; ++k) d(k) = c.eigenvalues[static_cast<std::size_t>(k)];
    const Eigen::MatrixXcd u = testing::random_unitary_matrix(gen, n);
    const Eigen::MatrixXcd a = u * d.asDiagonal() * u.adjoint();
    const double tol = kEigenTolerance * a.norm();
    const NumericalRange r = numerical_range(a);
    EXPECT_EQ(r.method, Method::kNormal);
    ASSERT_EQ(r.set.inner().size(), c.hull.size());
    for (const Complex& v : c.hull) EXPECT_TRUE(has_vertex_near(r.set.inner(), v, tol)) << v;
    EXPECT_EQ(r.set.inner(), r.set.outer());
    // The adaptive algorithm finds the same polygon, without spurious vertices: its corners are
    // sampled points, its edges found exactly by the chord rule.
    const NumericalRange g = numerical_range(a, adaptive_only());
    EXPECT_EQ(g.status, Status::kConverged);
    EXPECT_EQ(g.set.inner().size(), c.hull.size());
    EXPECT_EQ(g.set.outer().size(), c.hull.size());
    for (const Complex& v : c.hull) {
      EXPECT_TRUE(has_vertex_near(g.set.inner(), v, kVertexTolerance * a.norm())) << v;
      EXPECT_TRUE(has_vertex_near(g.set.outer(), v, kVertexTolerance * a.norm())) << v;
    }
    EXPECT_LE(g.gap, kVertexTolerance * a.norm());
  }
}

TEST(NumericalRangeClosedForm, TwoByTwoEllipse) {
  // The nilpotent [[0, 1], [0, 0]]: the disc of radius 1/2 about 0 (Horn & Johnson §1.3).
  Eigen::Matrix2cd nil;
  nil << 0.0, 1.0, 0.0, 0.0;
  const Ellipse e0 = numerical_range_ellipse(nil);
  EXPECT_NEAR(std::abs(e0.centre), 0.0, 1e-16);
  EXPECT_NEAR(e0.semi_axis_a, 0.5, 1e-16);
  EXPECT_NEAR(e0.semi_axis_b, 0.5, 1e-16);

  std::mt19937 gen(3);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Matrix2cd a = testing::random_complex_matrix(gen, 2);
    const Ellipse e = numerical_range_ellipse(a);
    const double norm = a.norm();
    // The ellipse's support function is λ_max(H(θ)) at every θ: it is W(A).
    for (int k = 0; k < 360; ++k) {
      const double theta = 2.0 * kPi * k / 360.0;
      EXPECT_NEAR(e.face(theta).support, lambda_max(a, theta), kEigenTolerance * norm);
    }
    // Foci at the eigenvalues: c² = a² − b² with 2c = |λ₁ − λ₂|.
    const Eigen::Vector2cd lambda = Eigen::ComplexEigenSolver<Eigen::Matrix2cd>(a).eigenvalues();
    EXPECT_NEAR(std::abs(lambda(0) - lambda(1)),
                2.0 * std::sqrt(e.semi_axis_a * e.semi_axis_a - e.semi_axis_b * e.semi_axis_b),
                1e-12 * norm);
    EXPECT_NEAR(std::abs(e.centre - 0.5 * (lambda(0) + lambda(1))), 0.0, kEigenTolerance * norm);
    // Minor axis² = tr(AᴴA) − |λ₁|² − |λ₂|² (well conditioned for these random A).
    EXPECT_NEAR(4.0 * e.semi_axis_b * e.semi_axis_b,
                (a.adjoint() * a).trace().real() - std::norm(lambda(0)) - std::norm(lambda(1)),
                1e-12 * norm * norm);
    // The closed form and the adaptive algorithm give the same region: the Hausdorff distance
    // of their inner polygons is within the sum of their gaps.
    const NumericalRange closed = numerical_range(Eigen::MatrixXcd(a));
    const NumericalRange sampled = numerical_range(Eigen::MatrixXcd(a), adaptive_only());
    EXPECT_EQ(closed.method, Method::kEllipse);
    EXPECT_EQ(sampled.method, Method::kAdaptive);
    EXPECT_EQ(closed.status, Status::kConverged);
    EXPECT_EQ(sampled.status, Status::kConverged);
    EXPECT_LE(hausdorff(closed.set.inner(), sampled.set.inner()),
              closed.gap + sampled.gap + kVertexTolerance * norm);
    expect_same_region(closed.set, sampled.set, kEigenTolerance * norm);
    expect_exact_samples(Eigen::MatrixXcd(a), sampled.set);
  }
  // Nearly normal: the minor axis |β| = 1e-9 comes from the Schur form, not from the cancelling
  // difference tr(AᴴA) − |λ₁|² − |λ₂|² (which would lose it to ~sqrt(ε) ≈ 1e-8).
  Eigen::Matrix2cd t;
  t << Complex(1.0, 0.0), 1e-9, 0.0, Complex(0.0, 2.0);
  const Eigen::Matrix2cd q = testing::random_unitary_matrix(gen, 2);
  const Ellipse thin = numerical_range_ellipse(q * t * q.adjoint());
  EXPECT_NEAR(thin.semi_axis_b, 0.5e-9, 1e-14);
}

// ---- Adaptive sampling ----------------------------------------------------------------------

TEST(NumericalRangeAdaptive, ShiftMatrixIsTheDiscOfRadiusCosPiOverNPlusOne) {
  for (int n = 2; n <= 8; ++n) {
    Eigen::MatrixXcd s = Eigen::MatrixXcd::Zero(n, n);
    for (int k = 0; k + 1 < n; ++k) s(k, k + 1) = 1.0;
    const double r = std::cos(kPi / (n + 1));
    const NumericalRange w = numerical_range(s);
    EXPECT_EQ(w.method, n == 2 ? Method::kEllipse : Method::kAdaptive);
    EXPECT_EQ(w.status, Status::kConverged) << "n = " << n;
    EXPECT_LE(w.gap, w.tolerance);
    EXPECT_NEAR(w.tolerance, 1e-6 * r, 1e-6 * r * 1e-12);
    for (const SupportSample& x : w.set.samples()) {
      EXPECT_NEAR(x.support, r, kEigenTolerance) << "n = " << n;
      EXPECT_NEAR(std::abs(x.first), r, kEigenTolerance) << "n = " << n;
    }
    const Bounds radius = w.set.numerical_radius();
    EXPECT_LE(radius.lower, r + kEigenTolerance);
    EXPECT_GE(radius.upper, r - kEigenTolerance);
    // Round about 0: the inner support is within the gap of r in every direction.
    for (int k = 0; k < 720; ++k) {
      EXPECT_GE(w.set.inner_support(2.0 * kPi * k / 720.0), r - w.gap - kEigenTolerance);
    }
    if (n > 2) expect_exact_samples(s, w.set);
  }
}

TEST(NumericalRangeAdaptive, FlatPiecesAreExactWithoutSpuriousVertices) {
  // blockdiag(J, J + 3I), J = [[0, 2], [0, 0]]: W(J) is the unit disc, W(A) the stadium hull of
  // the discs about 0 and 3, whose top and bottom are segments [i, 3 + i] and [−i, 3 − i] with
  // normals π/2 and 3π/2 (sampled: 16 initial angles) and λ_max(H(θ)) double there.
  Eigen::MatrixXcd a = Eigen::MatrixXcd::Zero(4, 4);
  a(0, 1) = 2.0;
  a(2, 3) = 2.0;
  a(2, 2) = a(3, 3) = 3.0;
  for (const SplitRule rule : {SplitRule::kChordNormal, SplitRule::kBisection}) {
    NumericalRangeOptions options;
    options.refinement.split = rule;
    const NumericalRange w = numerical_range(a, options);
    EXPECT_EQ(w.method, Method::kAdaptive);
    EXPECT_EQ(w.status, Status::kConverged);
    for (const double side : {1.0, -1.0}) {
      // Exactly the two ends on each straight line, in both polygons.
      std::vector<Complex> in;
      std::vector<Complex> out;
      for (const Complex& v : w.set.inner()) {
        if (std::abs(v.imag() - side) <= 1e-9) in.push_back(v);
      }
      for (const Complex& v : w.set.outer()) {
        if (std::abs(v.imag() - side) <= 1e-9) out.push_back(v);
      }
      ASSERT_EQ(in.size(), 2u);
      EXPECT_TRUE(has_vertex_near(in, Complex(0.0, side), kVertexTolerance));
      EXPECT_TRUE(has_vertex_near(in, Complex(3.0, side), kVertexTolerance));
      ASSERT_EQ(out.size(), 2u);
      // The outer corners lie on the same line, just beyond the ends (the next tangent lines).
      for (const Complex& v : out) {
        EXPECT_NEAR(v.imag(), side, kVertexTolerance);
        EXPECT_TRUE((v.real() <= 0.0 && v.real() > -0.01) || (v.real() >= 3.0 && v.real() < 3.01))
            << v;
      }
    }
    // The face at π/2 is the whole segment, first and last counter-clockwise (leftwards).
    const auto top = std::find_if(w.set.samples().begin(), w.set.samples().end(),
                                  [](const SupportSample& s) { return s.angle == 0.5 * kPi; });
    ASSERT_NE(top, w.set.samples().end());
    EXPECT_NEAR(std::abs(top->first - Complex(3.0, 1.0)), 0.0, kVertexTolerance);
    EXPECT_NEAR(std::abs(top->last - Complex(0.0, 1.0)), 0.0, kVertexTolerance);
    expect_exact_samples(a, w.set);
  }

  // blockdiag(J, diag(3, 1 + 2.5i)): the segment from 3 to 1 + 2.5i is an edge of W(A) whose
  // normal is no sampled angle; the chord rule samples it once and makes it exact.
  Eigen::MatrixXcd b = Eigen::MatrixXcd::Zero(4, 4);
  b(0, 1) = 2.0;
  b(2, 2) = 3.0;
  b(3, 3) = Complex(1.0, 2.5);
  const Complex p(3.0, 0.0);
  const Complex q(1.0, 2.5);
  const NumericalRange w = numerical_range(b);
  EXPECT_EQ(w.method, Method::kAdaptive);
  EXPECT_EQ(w.status, Status::kConverged);
  const double normal = std::arg(-kI * (q - p));
  EXPECT_NEAR(w.set.support(normal) - w.set.inner_support(normal), 0.0, kVertexTolerance);
  for (const std::vector<Complex>* poly : {&w.set.inner(), &w.set.outer()}) {
    int at_p = 0;
    int at_q = 0;
    for (const Complex& v : *poly) {
      at_p += std::abs(v - p) <= 1e-9 ? 1 : 0;
      at_q += std::abs(v - q) <= 1e-9 ? 1 : 0;
      // Nothing else on or near the edge's line between its ends. (Outer corners on the
      // neighbouring tangent lines may come as close to the ends as the refinement put them:
      // 1e-6 keeps clear of those.)
      const double off_line = std::abs(cross(q - p, v - p)) / std::abs(q - p);
      const double t = std::real(std::conj(q - p) * (v - p)) / std::norm(q - p);
      if (t > 0.0 && t < 1.0 && std::abs(v - p) > 1e-6 && std::abs(v - q) > 1e-6) {
        EXPECT_GT(off_line, 1e-6) << v;
      }
    }
    EXPECT_EQ(at_p, 1);
    EXPECT_EQ(at_q, 1);
  }
  expect_exact_samples(b, w.set);
}

TEST(NumericalRangeAdaptive, RayleighQuotientsNeverLeaveTheOuterPolygon) {
  std::mt19937 gen(4);
  const Eigen::MatrixXcd a = testing::random_complex_matrix(gen, 4);
  const NumericalRange w = numerical_range(a);
  ASSERT_EQ(w.method, Method::kAdaptive);
  ASSERT_EQ(w.status, Status::kConverged);
  expect_exact_samples(a, w.set);
  // 10⁵ random unit x: xᴴAx/xᴴx is never certainly outside.
  std::normal_distribution<double> normal;
  int outside = 0;
  int inside = 0;
  for (int k = 0; k < 100000; ++k) {
    Eigen::VectorXcd x(4);
    for (int i = 0; i < 4; ++i) x(i) = Complex(normal(gen), normal(gen));
    const Complex z = x.dot(a * x) / x.squaredNorm();
    const Containment c = w.set.contains(z);
    outside += c == Containment::kOutside ? 1 : 0;
    inside += c == Containment::kInside ? 1 : 0;
  }
  EXPECT_EQ(outside, 0);
  EXPECT_GT(inside, 99000);  // the uncertain band is about 1e-6 wide
  // x concentrated near the top eigenvectors of H(θ): Rayleigh quotients on and just inside the
  // boundary, where a wrong outer polygon would show.
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
  outside = 0;
  for (int k = 0; k < 20000; ++k) {
    const double theta = angle(gen);
    const Complex rot = std::polar(1.0, -theta);
    const Eigen::MatrixXcd h = 0.5 * (rot * a + std::conj(rot) * a.adjoint());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eig(h);
    const double spread = std::pow(10.0, -(k % 9));  // 1 … 1e-8
    Eigen::VectorXcd x = eig.eigenvectors().col(3);
    for (int i = 0; i < 4; ++i) x(i) += spread * Complex(normal(gen), normal(gen));
    const Complex z = x.dot(a * x) / x.squaredNorm();
    outside += w.set.contains(z) == Containment::kOutside ? 1 : 0;
    EXPECT_LE(along(z, theta), w.set.support(theta) + kVertexTolerance * a.norm());
  }
  EXPECT_EQ(outside, 0);
}

TEST(NumericalRangeAdaptive, RefinementReachesTheToleranceOrReportsNotConverged) {
  std::mt19937 gen(5);
  for (int n = 3; n <= 6; ++n) {
    for (const double tol : {1e-4, 1e-6, 1e-8}) {
      NumericalRangeOptions options;
      options.refinement.relative_tolerance = tol;
      options.refinement.max_angles = 50000;
      const Eigen::MatrixXcd a = testing::random_complex_matrix(gen, n);
      const NumericalRange w = numerical_range(a, options);
      EXPECT_EQ(w.status, Status::kConverged) << "n = " << n << ", tol = " << tol;
      EXPECT_LE(w.gap, w.tolerance);
      EXPECT_NEAR(w.tolerance / tol, w.set.numerical_radius().lower, kVertexTolerance * a.norm());
      EXPECT_EQ(w.evaluations, static_cast<int>(w.set.samples().size()));
      // The reported gap is the Hausdorff distance of the polygons, checked by brute force.
      if (tol >= 1e-6) {
        EXPECT_LE(hausdorff(w.set.inner(), w.set.outer()), w.gap + kVertexTolerance * a.norm());
      }
    }
  }
  NumericalRangeOptions few;
  few.refinement.max_angles = 24;
  const Eigen::MatrixXcd a = testing::random_complex_matrix(gen, 4);
  const NumericalRange w = numerical_range(a, few);
  EXPECT_EQ(w.status, Status::kNotConverged);
  EXPECT_EQ(w.evaluations, 24);
  EXPECT_GT(w.gap, w.tolerance);
  // Still certified: a converged computation's inner polygon is inside this outer one.
  const NumericalRange fine = numerical_range(a);
  for (const Complex& v : fine.set.inner()) EXPECT_NE(w.set.contains(v), Containment::kOutside);
}

// ---- Isotropic matrices ---------------------------------------------------------------------

Eigen::MatrixXcd isotropic(const Eigen::MatrixXcd& p, const Eigen::MatrixXcd& q) {
  const Eigen::Index m = p.rows();
  Eigen::MatrixXcd a(2 * m, 2 * m);
  a << p, q, -q, p;
  return a;
}

TEST(NumericalRangeIsotropic, UnitarySimilarityToTheTwoBlocks) {
  std::mt19937 gen(6);
  for (int m = 1; m <= 3; ++m) {
    const Eigen::MatrixXcd p = testing::random_complex_matrix(gen, m);
    const Eigen::MatrixXcd q = testing::random_complex_matrix(gen, m);
    const Eigen::MatrixXcd a = isotropic(p, q);
    const Eigen::MatrixXcd id = Eigen::MatrixXcd::Identity(m, m);
    Eigen::MatrixXcd u(2 * m, 2 * m);
    u << id, id, kI * id, -kI * id;
    u /= std::sqrt(2.0);
    EXPECT_LE((u.adjoint() * u - Eigen::MatrixXcd::Identity(2 * m, 2 * m)).norm(), 1e-15 * m);
    Eigen::MatrixXcd blocks = Eigen::MatrixXcd::Zero(2 * m, 2 * m);
    blocks.topLeftCorner(m, m) = p + kI * q;
    blocks.bottomRightCorner(m, m) = p - kI * q;
    EXPECT_LE((u.adjoint() * a * u - blocks).norm(), kEigenTolerance * a.norm());
    EXPECT_TRUE(is_isotropic(a));
    Eigen::MatrixXcd off = a;
    off(0, 0) += 1e-6;
    EXPECT_FALSE(is_isotropic(off));
    EXPECT_TRUE(is_isotropic(off, 1e-5));
  }
  EXPECT_FALSE(is_isotropic(Eigen::MatrixXcd::Identity(3, 3)));
  EXPECT_THROW(is_isotropic(Eigen::MatrixXcd::Identity(2, 2), -1.0), std::invalid_argument);
}

TEST(NumericalRangeIsotropic, SplitEqualsTheGeneralAlgorithm) {
  std::mt19937 gen(7);
  for (int m = 1; m <= 3; ++m) {
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::MatrixXcd a =
          isotropic(testing::random_complex_matrix(gen, m), testing::random_complex_matrix(gen, m));
      const NumericalRange split = numerical_range_isotropic(a);
      const NumericalRange general = numerical_range(a, adaptive_only());
      EXPECT_EQ(split.method, Method::kIsotropic);
      EXPECT_EQ(split.status, Status::kConverged);
      EXPECT_EQ(general.status, Status::kConverged);
      // Same region: cross-containment of the two certified pairs, and the support functions
      // agree within the gaps.
      const double norm = a.norm();
      expect_same_region(split.set, general.set, kEigenTolerance * norm);
      for (int k = 0; k < 360; ++k) {
        const double theta = 2.0 * kPi * k / 360.0;
        const double exact = lambda_max(a, theta);
        EXPECT_LE(split.set.inner_support(theta), exact + kEigenTolerance * norm);
        EXPECT_GE(split.set.support(theta), exact - kEigenTolerance * norm);
        EXPECT_NEAR(split.set.support(theta), general.set.support(theta),
                    split.gap + general.gap + kEigenTolerance * norm);
      }
      if (m >= 2) {
        // The split samples are exact faces of W(A) too.
        expect_exact_samples(a, split.set);
      }
      // numerical_range() recognizes the structure ([[p, q], [−q, p]] = pI + qJ with J real
      // skew is even normal).
      EXPECT_EQ(numerical_range(a).method, m == 1 ? Method::kNormal : Method::kIsotropic);
    }
  }
  std::mt19937 gen2(8);
  EXPECT_THROW(numerical_range_isotropic(testing::random_complex_matrix(gen2, 4)),
               std::invalid_argument);
}

// The support function by its shortcuts (2×2 closed form; the isotropic split into P ± iQ, with
// 2×2 blocks in closed form or larger ones by eigenvalues) against λ_max of the whole Hermitian
// part, for isotropic and general matrices of sizes 2 to 6. Tolerance: both are backward-stable
// eigenvalue computations of matrices of norm ‖A‖, a few ε·‖A‖ apart (1e-13·‖A‖).
TEST(NumericalRangeSupport, ShortcutsEqualTheHermitianEigenvalue) {
  std::mt19937 gen(11);
  for (int m = 1; m <= 3; ++m) {
    const Eigen::MatrixXcd iso =
        isotropic(testing::random_complex_matrix(gen, m), testing::random_complex_matrix(gen, m));
    const Eigen::MatrixXcd general = testing::random_complex_matrix(gen, 2 * m);
    for (const Eigen::MatrixXcd* a : {&iso, &general}) {
      for (int k = 0; k < 72; ++k) {
        const double theta = 2.0 * kPi * k / 72.0;
        EXPECT_NEAR(numerical_range_support(*a, theta), lambda_max(*a, theta), 1e-13 * a->norm())
            << "m = " << m << ", theta = " << theta;
      }
    }
  }
  EXPECT_THROW(numerical_range_support(Eigen::MatrixXcd(2, 3), 0.0), std::invalid_argument);
}

// ---- The paper's method and bad input -------------------------------------------------------

TEST(NumericalRangeFixedAngles, TwentyAnglesGiveFortyBoundaryPoints) {
  std::mt19937 gen(9);
  const Eigen::MatrixXcd a = testing::random_complex_matrix(gen, 4);
  const NumericalRange f = numerical_range_fixed_angles(a);
  EXPECT_EQ(f.status, Status::kFixedAngles);
  EXPECT_EQ(f.method, Method::kFixedAngles);
  EXPECT_EQ(f.evaluations, 20);
  ASSERT_EQ(f.set.samples().size(), 40u);
  // Equally spaced directions, 9° apart, −90° included.
  for (std::size_t k = 0; k < 40; ++k) {
    EXPECT_NEAR(
        std::remainder(f.set.samples()[k].angle - kPi * static_cast<double>(k) / 20.0, 2.0 * kPi),
        0.0, 1e-14);
  }
  expect_exact_samples(a, f.set);
  // Certified as well, only looser than the adaptive result.
  const NumericalRange w = numerical_range(a);
  for (const Complex& v : w.set.inner()) EXPECT_NE(f.set.contains(v), Containment::kOutside);
  for (const Complex& v : f.set.inner()) EXPECT_NE(w.set.contains(v), Containment::kOutside);
  EXPECT_GT(f.gap, w.gap);
  EXPECT_EQ(numerical_range_fixed_angles(a, 7).set.samples().size(), 14u);
  EXPECT_THROW(numerical_range_fixed_angles(a, 1), std::invalid_argument);
}

TEST(NumericalRangeInput, RejectsBadMatricesAndOptions) {
  EXPECT_THROW(numerical_range(Eigen::MatrixXcd(0, 0)), std::invalid_argument);
  EXPECT_THROW(numerical_range(Eigen::MatrixXcd::Zero(2, 3)), std::invalid_argument);
  Eigen::MatrixXcd nan = Eigen::MatrixXcd::Zero(3, 3);
  nan(1, 2) = Complex(std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_THROW(numerical_range(nan), std::invalid_argument);
  EXPECT_THROW(numerical_range_fixed_angles(nan), std::invalid_argument);
  EXPECT_THROW(numerical_range_isotropic(Eigen::MatrixXcd::Zero(2, 3)), std::invalid_argument);
  Eigen::Matrix2cd bad2 = Eigen::Matrix2cd::Zero();
  bad2(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(numerical_range_ellipse(bad2), std::invalid_argument);
  const Eigen::MatrixXcd a = Eigen::MatrixXcd::Identity(3, 3);
  NumericalRangeOptions o;
  o.refinement.initial_angles = 2;
  EXPECT_THROW(numerical_range(a, o), std::invalid_argument);
  o = {};
  o.refinement.relative_tolerance = -1.0;
  EXPECT_THROW(numerical_range(a, o), std::invalid_argument);
  o = {};
  o.structure_tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(numerical_range(a, o), std::invalid_argument);
  // The zero matrix is the point 0.
  const NumericalRange z = numerical_range(Eigen::MatrixXcd::Zero(3, 3));
  ASSERT_EQ(z.set.inner().size(), 1u);
  EXPECT_EQ(z.set.inner()[0], Complex(0.0, 0.0));
}

}  // namespace
}  // namespace ambra::geometry
