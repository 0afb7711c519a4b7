#include "ambra/geometry/convex_set.hpp"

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

namespace ambra::geometry {
namespace {

using numerics::kInf;
using numerics::kPi;
using testing::kI;

// Coordinates of order one combined by a few products and sums (supports, crossings, shoelace
// terms of polygons with O(10) vertices): rounding ≈ 10ε ≈ 2e-15; 1e-13 leaves a wide margin.
constexpr double kRounding = 1e-13;
// The polygons are cleaned at 1e-12·max|z| (rounding_slack()); comparisons of vertex positions
// and of bounds that may have been moved by the cleaning use a few times that.
constexpr double kSlack = 5e-12;

using testing::along;

using testing::cross;

std::vector<Complex> random_points(std::mt19937& gen, int count, double spread = 1.0) {
  std::normal_distribution<double> normal(0.0, spread);
  std::vector<Complex> p(static_cast<std::size_t>(count));
  for (Complex& z : p) z = Complex(normal(gen), normal(gen));
  return p;
}

// Hull vertices by brute force: (i, j) is a counter-clockwise hull edge when every other point is
// strictly to its left (points in general position).
std::vector<Complex> brute_force_hull_vertices(const std::vector<Complex>& p) {
  std::vector<Complex> v;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (i == j) continue;
      bool edge = true;
      for (std::size_t k = 0; k < p.size() && edge; ++k) {
        if (k != i && k != j && cross(p[j] - p[i], p[k] - p[i]) <= 0.0) edge = false;
      }
      if (edge) v.push_back(p[i]);
    }
  }
  return v;
}

double brute_force_support(const std::vector<Complex>& p, double theta) {
  double h = -kInf;
  for (const Complex& z : p) h = std::max(h, along(z, theta));
  return h;
}

using testing::has_vertex_near;

// Counter-clockwise, convex and free of repeated vertices.
void expect_clean_convex(const std::vector<Complex>& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n && n >= 2; ++i) {
    EXPECT_GT(std::abs(p[(i + 1) % n] - p[i]), 0.0) << "repeated vertex " << i;
  }
  for (std::size_t i = 0; i < n && n >= 3; ++i) {
    const Complex a = p[i];
    const Complex b = p[(i + 1) % n];
    const Complex c = p[(i + 2) % n];
    EXPECT_GT(cross(b - a, c - a), 0.0) << "vertex " << (i + 1) % n << " is not a left turn";
  }
}

Ellipse disc(Complex centre, double radius) { return {centre, radius, radius, 0.0}; }

double ellipse_support(const Ellipse& e, double theta) {
  const double psi = theta - e.rotation;
  return along(e.centre, theta) +
         std::hypot(e.semi_axis_a * std::cos(psi), e.semi_axis_b * std::sin(psi));
}

// ---- Construction ---------------------------------------------------------------------------

TEST(ConvexSetPoints, HullMatchesBruteForceAndSupportIsExact) {
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<Complex> p = random_points(gen, 5 + trial);
    const ConvexSet set = ConvexSet::from_points(p);
    const std::vector<Complex> expected = brute_force_hull_vertices(p);
    ASSERT_EQ(set.inner().size(), expected.size()) << "trial " << trial;
    for (const Complex& v : expected) EXPECT_TRUE(has_vertex_near(set.inner(), v, 0.0));
    EXPECT_EQ(set.inner(), set.outer());
    EXPECT_EQ(set.hausdorff_gap(), 0.0);
    expect_clean_convex(set.inner());
    for (int k = 0; k < 50; ++k) {
      const double theta = angle(gen);
      EXPECT_NEAR(set.support(theta), brute_force_support(p, theta), kRounding);
      EXPECT_NEAR(set.inner_support(theta), brute_force_support(p, theta), kRounding);
    }
    // The samples are faces: each end attains the support value of its angle.
    for (const SupportSample& s : set.samples()) {
      EXPECT_NEAR(along(s.first, s.angle), s.support, kRounding);
      EXPECT_NEAR(along(s.last, s.angle), s.support, kRounding);
      EXPECT_NEAR(brute_force_support(p, s.angle), s.support, kRounding);
      EXPECT_EQ(set.support(s.angle), s.support);
    }
    for (const Complex& z : p) EXPECT_NE(set.contains(z), Containment::kOutside);
    Complex centroid(0.0, 0.0);
    for (const Complex& v : set.inner()) centroid += v / static_cast<double>(set.inner().size());
    EXPECT_EQ(set.contains(centroid), Containment::kInside);
    EXPECT_EQ(set.contains(Complex(100.0, 0.0)), Containment::kOutside);
  }
}

TEST(ConvexSetPoints, DegenerateSetsHaveNoSpuriousVertices) {
  EXPECT_TRUE(ConvexSet::from_points({}).empty());
  const std::vector<Complex> point = {Complex(1, 2), Complex(1, 2), Complex(1, 2)};
  const ConvexSet p = ConvexSet::from_points(point);
  ASSERT_EQ(p.inner().size(), 1u);
  EXPECT_EQ(p.inner()[0], Complex(1, 2));
  EXPECT_NEAR(p.support(0.3), along(Complex(1, 2), 0.3), kRounding);
  EXPECT_EQ(p.area().upper, 0.0);

  // Collinear points along a rotated line, with duplicates and rounding-level perturbations: a
  // segment of two vertices, its two ends.
  const Complex u = std::polar(1.0, 0.7);
  std::vector<Complex> line;
  for (int k = 0; k <= 10; ++k) line.push_back(Complex(0.5, -1) + (0.3 * k) * u);
  line.push_back(line[3]);
  line.push_back(line[10] * (1.0 + 1e-16));
  line.push_back(line[5] + Complex(1e-17, -1e-17));
  const ConvexSet seg = ConvexSet::from_points(line);
  ASSERT_EQ(seg.inner().size(), 2u);
  EXPECT_TRUE(has_vertex_near(seg.inner(), line[0], kRounding));
  EXPECT_TRUE(has_vertex_near(seg.inner(), line[10], kRounding));
  for (double theta = 0.0; theta < 2.0 * kPi; theta += 0.1) {
    EXPECT_NEAR(seg.support(theta), std::max(along(line[0], theta), along(line[10], theta)),
                kRounding);
  }
  // The outer polygon of a segment is the segment: bounded, of zero area.
  EXPECT_EQ(seg.outer().size(), 2u);
  EXPECT_EQ(seg.area().upper, 0.0);
  EXPECT_NE(seg.contains(line[4]), Containment::kOutside);
  EXPECT_EQ(seg.contains(line[4] + 1e-3 * kI * u), Containment::kOutside);

  // A square with points on its edges and doubled corners: four vertices.
  std::vector<Complex> square = {
      Complex(0, 0),    Complex(1, 0),   Complex(1, 1),    Complex(0, 1), Complex(0.5, 0),
      Complex(1, 0.25), Complex(0.5, 1), Complex(0, 0.75), Complex(1, 1), Complex(1 + 1e-17, 1)};
  const ConvexSet sq = ConvexSet::from_points(square);
  EXPECT_EQ(sq.inner().size(), 4u);
  expect_clean_convex(sq.inner());
  EXPECT_NEAR(sq.area().lower, 1.0, kRounding);
  EXPECT_NEAR(sq.area().upper, 1.0, kRounding);
}

TEST(ConvexSetSupport, FromSupportOfASquareGivesTheSquare) {
  // The unit square sampled at 8 angles: the 4 edge normals (faces given by one corner each) and
  // the 4 diagonals (the corners).
  std::vector<double> angles;
  std::vector<double> support;
  std::vector<Complex> points;
  const Complex corner[4] = {Complex(1, 1), Complex(-1, 1), Complex(-1, -1), Complex(1, -1)};
  for (int k = 0; k < 8; ++k) {
    const double theta = kPi * k / 4.0;
    angles.push_back(theta);
    Complex best = corner[0];
    for (const Complex& c : corner) {
      if (along(c, theta) > along(best, theta)) best = c;
    }
    support.push_back(along(best, theta));
    points.push_back(best);
  }
  const ConvexSet set = ConvexSet::from_support(angles, support, points);
  ASSERT_EQ(set.outer().size(), 4u);
  for (const Complex& c : corner) EXPECT_TRUE(has_vertex_near(set.outer(), c, kRounding));
  for (int k = 0; k < 8; ++k) EXPECT_EQ(set.support(angles[k]), support[k]);
  // The edge normals give one corner of their edge each, the diagonals all four corners.
  EXPECT_EQ(set.inner().size(), 4u);
  EXPECT_NEAR(set.hausdorff_gap(), 0.0, kRounding);
  EXPECT_NEAR(set.area().lower, 4.0, kRounding);
  EXPECT_NEAR(set.area().upper, 4.0, kRounding);
}

TEST(ConvexSetSupport, FromSamplesRejectsInconsistentData) {
  const auto circle = [](int n) {
    std::vector<SupportSample> s;
    for (int k = 0; k < n; ++k) {
      const double t = 2.0 * kPi * k / n;
      s.push_back({t, 1.0, std::polar(1.0, t), std::polar(1.0, t)});
    }
    return s;
  };
  EXPECT_NO_THROW(ConvexSet::from_samples(circle(8)));
  EXPECT_THROW(ConvexSet::from_samples(circle(2)), std::invalid_argument);  // too few
  std::vector<SupportSample> s = circle(8);
  std::swap(s[2], s[3]);
  EXPECT_THROW(ConvexSet::from_samples(s), std::invalid_argument);  // unsorted
  s = circle(8);
  s.erase(s.begin() + 1, s.begin() + 4);  // a gap of 4·45° = 180°: unbounded
  EXPECT_THROW(ConvexSet::from_samples(s), std::invalid_argument);
  s = circle(8);
  s[3].support = 1.5;  // the point is no longer on its line
  EXPECT_THROW(ConvexSet::from_samples(s), std::invalid_argument);
  s = circle(8);
  // On its line, but the neighbours' points (projection cos 45° ≈ 0.71) stick out of it.
  s[3].support = 0.5;
  s[3].first = s[3].last = 0.5 * std::polar(1.0, s[3].angle);
  EXPECT_THROW(ConvexSet::from_samples(s), std::invalid_argument);
  s = circle(8);
  s[1].angle = 2.0 * kPi + 0.1;
  EXPECT_THROW(ConvexSet::from_samples(s), std::invalid_argument);
  s = circle(8);
  s[4].first = Complex(std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_THROW(ConvexSet::from_samples(s), std::invalid_argument);
  const std::vector<double> a = {0.0, 2.0, 4.0};
  const std::vector<double> h = {1.0, 1.0};
  const std::vector<Complex> z = {1.0, 1.0, 1.0};
  EXPECT_THROW(ConvexSet::from_support(a, h, z), std::invalid_argument);
  const std::vector<Complex> bad = {Complex(0, 0), Complex(kInf, 0)};
  EXPECT_THROW(ConvexSet::from_points(bad), std::invalid_argument);
}

// ---- Ellipses and refinement ----------------------------------------------------------------

TEST(ConvexSetEllipse, SupportIsTheClosedFormAndTheBoundsBracketTheEllipse) {
  const Ellipse e{Complex(1.0, 2.0), 3.0, 1.0, 0.7};
  RefinementOptions options;
  const ConvexSet set = ConvexSet::from_ellipse(e, options);
  const double r_max = std::abs(e.centre) + e.semi_axis_a;  // bound of max|z|, for tolerances
  // Every sample is exact: its support value the closed form, its point on the ellipse.
  for (const SupportSample& s : set.samples()) {
    EXPECT_NEAR(s.support, ellipse_support(e, s.angle), kRounding * r_max);
    const Complex w = (s.first - e.centre) * std::polar(1.0, -e.rotation);
    EXPECT_NEAR(std::norm(w.real() / e.semi_axis_a) + std::norm(w.imag() / e.semi_axis_b), 1.0,
                kRounding);
  }
  // The refinement met its tolerance: relative_tolerance · max|z| (max|z| ≤ r_max).
  EXPECT_LE(set.hausdorff_gap(), options.relative_tolerance * r_max);
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * kPi);
  for (int k = 0; k < 2000; ++k) {
    const double theta = angle(gen);
    const double exact = ellipse_support(e, theta);
    EXPECT_LE(set.inner_support(theta), exact + kRounding * r_max);
    EXPECT_GE(set.support(theta), exact - kRounding * r_max);
    // Support functions of sets at Hausdorff distance d differ by at most d.
    EXPECT_LE(set.support(theta) - set.inner_support(theta),
              set.hausdorff_gap() + kRounding * r_max);
  }
  const Bounds area = set.area();
  EXPECT_LE(area.lower, e.area());
  EXPECT_GE(area.upper, e.area());
  // The area between the polygons is at most the perimeter (< 2π·3) times the gap.
  EXPECT_LE(area.upper - area.lower, 2.0 * kPi * 3.0 * set.hausdorff_gap());
  // max|z| over the ellipse, by dense sampling of its boundary (a lower bound of the exact one,
  // within 3·(2π/1e5)²/2 ≈ 6e-9 of it).
  double r = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const double t = 2.0 * kPi * k / 100000.0;
    r = std::max(r, std::abs(e.centre + std::polar(1.0, e.rotation) *
                                            Complex(3.0 * std::cos(t), std::sin(t))));
  }
  const Bounds radius = set.numerical_radius();
  EXPECT_LE(radius.lower, r + kRounding);
  EXPECT_GE(radius.upper, r);
  EXPECT_LE(radius.upper - radius.lower, 2.0 * set.hausdorff_gap() + 1e-8);
}

TEST(ConvexSetEllipse, DegenerateEllipsesAreSegmentsAndPoints) {
  const Ellipse segment{Complex(-1.0, 0.5), 2.0, 0.0, 0.4};
  const ConvexSet s = ConvexSet::from_ellipse(segment);
  ASSERT_EQ(s.inner().size(), 2u);
  EXPECT_TRUE(has_vertex_near(s.inner(), segment.centre + 2.0 * std::polar(1.0, 0.4), kSlack));
  EXPECT_TRUE(has_vertex_near(s.inner(), segment.centre - 2.0 * std::polar(1.0, 0.4), kSlack));
  EXPECT_EQ(s.outer().size(), 2u);
  EXPECT_LE(s.hausdorff_gap(), kSlack);
  const ConvexSet p = ConvexSet::from_ellipse({Complex(3.0, -1.0), 0.0, 0.0, 1.0});
  ASSERT_EQ(p.inner().size(), 1u);
  EXPECT_EQ(p.outer().size(), 1u);
  EXPECT_EQ(p.inner()[0], Complex(3.0, -1.0));
  // The face of a segment in its normal direction is the whole segment.
  const SupportFace f = Ellipse{Complex(0.0, 0.0), 1.0, 0.0, 0.0}.face(0.5 * kPi);
  EXPECT_NEAR(std::abs(f.last - f.first), 2.0, kRounding);
  EXPECT_THROW(ConvexSet::from_ellipse({Complex(0.0, 0.0), -1.0, 1.0, 0.0}), std::invalid_argument);
}

TEST(ConvexSetRefinement, BothSplitRulesReachTheToleranceAndMaxAnglesStopsThem) {
  const Ellipse e{Complex(0.2, -0.1), 1.0, 0.05, -0.3};  // eccentric: tips of high curvature
  const auto face = [&e](double theta) { return e.face(theta); };
  for (const SplitRule rule : {SplitRule::kChordNormal, SplitRule::kBisection}) {
    RefinementOptions options;
    options.split = rule;
    options.relative_tolerance = 1e-7;
    options.max_angles = 100000;
    const RefinedSet r = refine_support(face, options);
    EXPECT_EQ(r.status, RefinedSet::Status::kConverged);
    EXPECT_LE(r.gap, r.tolerance);
    EXPECT_EQ(r.evaluations, static_cast<int>(r.set.samples().size()));
    // The tolerance is relative to max|z| ∈ [1 − |c|, 1 + |c|] ⊂ [0.77, 1.23] here.
    EXPECT_GE(r.tolerance, 1e-7 * 0.77);
    EXPECT_LE(r.tolerance, 1e-7 * 1.23);
    // Brute-force check of the reported gap: every outer vertex is within it of the inner
    // polygon, measured by the support functions over a dense set of directions.
    double worst = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const double theta = 2.0 * kPi * k / 2000.0;
      worst = std::max(worst, r.set.support(theta) - r.set.inner_support(theta));
    }
    EXPECT_LE(worst, r.gap * (1.0 + 1e-6) + kRounding);
  }
  RefinementOptions few;
  few.max_angles = 20;
  const RefinedSet r = refine_support(face, few);
  EXPECT_EQ(r.status, RefinedSet::Status::kNotConverged);
  EXPECT_EQ(r.evaluations, 20);
  EXPECT_GT(r.gap, r.tolerance);

  RefinementOptions bad;
  bad.initial_angles = 2;
  EXPECT_THROW(refine_support(face, bad), std::invalid_argument);
  bad = {};
  bad.relative_tolerance = 0.0;
  EXPECT_THROW(refine_support(face, bad), std::invalid_argument);
  bad = {};
  bad.max_angles = 10;
  EXPECT_THROW(refine_support(face, bad), std::invalid_argument);
  EXPECT_THROW(refine_support([](double) {
                 return SupportFace{std::nan(""), {}, {}};
               }),
               std::invalid_argument);
}

TEST(ConvexSetRefinement, ChordRuleMakesStraightPiecesExact) {
  // The faces of a triangle (a segment where two vertices tie): its edge normals are not among
  // the sampled angles, yet the chord rule samples each exactly once and stops with a zero gap.
  const std::vector<Complex> p = {Complex(0.3, 0.1), Complex(2.0, 0.7), Complex(-0.4, 1.9)};
  const auto face = [&p](double theta) {
    const double c = std::cos(theta);
    const double s = std::sin(theta);
    const auto t = [c, s](Complex z) { return z.imag() * c - z.real() * s; };
    SupportFace f{-kInf, {}, {}};
    for (const Complex& z : p) {
      const double h = z.real() * c + z.imag() * s;
      if (h > f.support + 1e-12) {
        f = {h, z, z};
      } else if (h >= f.support - 1e-12) {
        if (t(z) < t(f.first)) f.first = z;
        if (t(z) > t(f.last)) f.last = z;
      }
    }
    return f;
  };
  const RefinedSet chord = refine_support(face);
  EXPECT_EQ(chord.status, RefinedSet::Status::kConverged);
  EXPECT_EQ(chord.evaluations, 16 + 3);
  EXPECT_LE(chord.gap, kRounding);
  EXPECT_EQ(chord.set.inner().size(), 3u);
  EXPECT_EQ(chord.set.outer().size(), 3u);
  for (const Complex& z : p) {
    EXPECT_TRUE(has_vertex_near(chord.set.inner(), z, kRounding));
    EXPECT_TRUE(has_vertex_near(chord.set.outer(), z, kRounding));
  }
  // Bisection reaches the tolerance too, but only by closing in on the edge normals.
  RefinementOptions options;
  options.split = SplitRule::kBisection;
  const RefinedSet bisection = refine_support(face, options);
  EXPECT_EQ(bisection.status, RefinedSet::Status::kConverged);
  EXPECT_GT(bisection.evaluations, chord.evaluations);
  EXPECT_EQ(bisection.set.inner().size(), 3u);
  expect_clean_convex(bisection.set.outer());
}

// ---- Queries --------------------------------------------------------------------------------

TEST(ConvexSetQueries, RayIntervalsOfKnownSets) {
  // A disc of radius 0.5 centred at −1 cuts [−1.5, −0.5] from the negative real axis.
  const ConvexSet d = ConvexSet::from_ellipse(disc(Complex(-1.0, 0.0), 0.5));
  const IntervalBounds cut = d.negative_real_axis();
  ASSERT_FALSE(cut.inner.empty);
  ASSERT_FALSE(cut.outer.empty);
  EXPECT_GE(cut.inner.min, -1.5 - kRounding);
  EXPECT_LE(cut.inner.max, -0.5 + kRounding);
  EXPECT_LE(cut.outer.min, -1.5 + kRounding);
  EXPECT_GE(cut.outer.max, -0.5 - kRounding);
  // Both within the gap of the exact ends (the chords and tangents near the real axis).
  EXPECT_NEAR(cut.inner.min, -1.5, d.hausdorff_gap() + kRounding);
  EXPECT_NEAR(cut.outer.max, -0.5, d.hausdorff_gap() + kRounding);
  // Centred at 0: only the left half counts, [−2, 0].
  const IntervalBounds half =
      ConvexSet::from_ellipse(disc(Complex(0.0, 0.0), 2.0)).negative_real_axis();
  EXPECT_NEAR(half.inner.min, -2.0, 1e-5);
  EXPECT_EQ(half.inner.max, 0.0);
  EXPECT_EQ(half.outer.max, 0.0);
  // In the right half-plane: no cut.
  const std::vector<Complex> right = {Complex(1, -1), Complex(2, -1), Complex(2, 1), Complex(1, 1)};
  EXPECT_TRUE(ConvexSet::from_points(right).negative_real_axis().outer.empty);
  // Polygons are exact: a real segment and a triangle.
  const std::vector<Complex> seg = {Complex(-3, 0), Complex(-1, 0)};
  const IntervalBounds s = ConvexSet::from_points(seg).negative_real_axis();
  EXPECT_EQ(s.inner.min, -3.0);
  EXPECT_EQ(s.inner.max, -1.0);
  EXPECT_EQ(s.outer.min, -3.0);
  EXPECT_EQ(s.outer.max, -1.0);
  const std::vector<Complex> cross_zero = {Complex(-1, 0), Complex(2, 0)};
  const IntervalBounds z = ConvexSet::from_points(cross_zero).negative_real_axis();
  EXPECT_EQ(z.inner.min, -1.0);
  EXPECT_EQ(z.inner.max, 0.0);
  const std::vector<Complex> triangle = {Complex(0, 0), Complex(4, 0), Complex(0, 4)};
  const ConvexSet t = ConvexSet::from_points(triangle);
  // The line x = 1 (point 1, direction i) cuts y ∈ [0, 3]; the ray from (1, 1) downwards
  // cuts t ∈ [0, 1].
  const IntervalBounds line = t.line_interval(Complex(1, 0), kI);
  EXPECT_NEAR(line.inner.min, 0.0, kRounding);
  EXPECT_NEAR(line.inner.max, 3.0, kRounding);
  const IntervalBounds ray = t.ray_interval(Complex(1, 1), -kI);
  EXPECT_NEAR(ray.outer.min, 0.0, kRounding);
  EXPECT_NEAR(ray.outer.max, 1.0, kRounding);
  // Direction scaling: t is in units of the direction.
  EXPECT_NEAR(t.line_interval(Complex(1, 0), 2.0 * kI).inner.max, 1.5, kRounding);
  EXPECT_TRUE(t.line_interval(Complex(10, 0), kI).outer.empty);
  EXPECT_THROW(t.line_interval(Complex(0, 0), Complex(0, 0)), std::invalid_argument);
}

TEST(ConvexSetQueries, DistanceBoundsAndContainment) {
  const ConvexSet d = ConvexSet::from_ellipse(disc(Complex(0.0, 0.0), 1.0));
  std::mt19937 gen(3);
  for (const Complex& z : random_points(gen, 200, 2.0)) {
    const double exact = std::max(0.0, std::abs(z) - 1.0);
    const Bounds b = d.distance(z);
    EXPECT_LE(b.lower, exact + kRounding);
    EXPECT_GE(b.upper, exact - kRounding);
    EXPECT_LE(b.upper - b.lower, d.hausdorff_gap() + kRounding);
    const Containment c = d.contains(z);
    if (std::abs(z) < 1.0 - 2.0 * d.hausdorff_gap()) {
      EXPECT_EQ(c, Containment::kInside);
    }
    if (std::abs(z) > 1.0 + 2.0 * d.hausdorff_gap()) {
      EXPECT_EQ(c, Containment::kOutside);
    }
    if (c == Containment::kInside) {
      EXPECT_LE(std::abs(z), 1.0 + kRounding);
    }
    if (c == Containment::kOutside) {
      EXPECT_GT(std::abs(z), 1.0 - kRounding);
    }
  }
  // Exact polygons give equal bounds: the unit square, to an edge and to a corner.
  const std::vector<Complex> square = {Complex(0, 0), Complex(1, 0), Complex(1, 1), Complex(0, 1)};
  const ConvexSet sq = ConvexSet::from_points(square);
  EXPECT_NEAR(sq.distance(Complex(3, 0.5)).lower, 2.0, kRounding);
  EXPECT_NEAR(sq.distance(Complex(3, 0.5)).upper, 2.0, kRounding);
  EXPECT_NEAR(sq.distance(Complex(4, 5)).lower, 5.0, kRounding);
  EXPECT_NEAR(sq.distance(Complex(4, 5)).upper, 5.0, kRounding);
  EXPECT_EQ(sq.distance(Complex(0.5, 0.5)).upper, 0.0);
  // A boundary point is not certainly outside (and is in the closed inner polygon).
  EXPECT_EQ(sq.contains(Complex(1.0, 0.5)), Containment::kInside);
  EXPECT_EQ(sq.contains(Complex(1.0 + 1e-15, 0.5)), Containment::kUncertain);
  EXPECT_EQ(sq.contains(Complex(1.0 + 1e-6, 0.5)), Containment::kOutside);
}

TEST(ConvexSetQueries, EmptySetAnswersConsistently) {
  const ConvexSet e;
  EXPECT_TRUE(e.empty());
  EXPECT_EQ(e.support(0.3), -kInf);
  EXPECT_EQ(e.contains(Complex(0, 0)), Containment::kOutside);
  EXPECT_EQ(e.distance(Complex(0, 0)).lower, kInf);
  EXPECT_TRUE(e.negative_real_axis().outer.empty);
  EXPECT_EQ(e.area().upper, 0.0);
  EXPECT_EQ(e.hausdorff_gap(), 0.0);
  EXPECT_TRUE(e.scaled(Complex(2, 1)).empty());
}

// ---- Operations -----------------------------------------------------------------------------

TEST(ConvexSetOperations, HullOfSetsIsTheHullOfTheirUnionAndTakesTheLargestSupport) {
  std::mt19937 gen(21);
  const std::vector<Complex> p = random_points(gen, 12);
  std::vector<Complex> q = random_points(gen, 9);
  for (Complex& z : q) z += Complex(2.0, 1.0);
  std::vector<Complex> all = p;
  all.insert(all.end(), q.begin(), q.end());
  const ConvexSet h = convex_hull(ConvexSet::from_points(p), ConvexSet::from_points(q));
  const std::vector<Complex> expected = brute_force_hull_vertices(all);
  ASSERT_EQ(h.outer().size(), expected.size());
  for (const Complex& v : expected) EXPECT_TRUE(has_vertex_near(h.outer(), v, 0.0));
  EXPECT_NEAR(h.hausdorff_gap(), 0.0, kRounding);

  // Two discs and a point: support of the hull = max of the supports.
  const ConvexSet a = ConvexSet::from_ellipse(disc(Complex(0.0, 0.0), 1.0));
  const ConvexSet b = ConvexSet::from_ellipse(disc(Complex(3.0, 0.0), 0.5));
  const Complex tip_point(1.0, 3.0);
  const ConvexSet c = ConvexSet::from_points(std::vector<Complex>{tip_point});
  const ConvexSet sets[] = {a, b, c, ConvexSet()};
  const ConvexSet hull = convex_hull(sets);
  for (int k = 0; k < 720; ++k) {
    const double theta = 2.0 * kPi * k / 720.0;
    const double exact =
        std::max({1.0, along(Complex(3.0, 0.0), theta) + 0.5, along(tip_point, theta)});
    EXPECT_LE(hull.inner_support(theta), exact + kRounding);
    EXPECT_GE(hull.support(theta), exact - kRounding);
    EXPECT_NEAR(hull.support(theta),
                std::max({a.support(theta), b.support(theta), c.support(theta)}), kRounding);
  }
  EXPECT_LE(hull.hausdorff_gap(), std::max(a.hausdorff_gap(), b.hausdorff_gap()) + kRounding);
  EXPECT_TRUE(convex_hull(std::span<const ConvexSet>()).empty());
}

TEST(ConvexSetOperations, IntersectionOfTwoDiscsBracketsTheLens) {
  // Unit discs centred at 0 and 1: a lens of area 2·acos(1/2) − (1/2)·sqrt(3).
  const ConvexSet a = ConvexSet::from_ellipse(disc(Complex(0.0, 0.0), 1.0));
  const ConvexSet b = ConvexSet::from_ellipse(disc(Complex(1.0, 0.0), 1.0));
  const ConvexSet lens = intersection(a, b);
  const double exact_area = 2.0 * std::acos(0.5) - 0.5 * std::sqrt(3.0);
  EXPECT_LE(lens.area().lower, exact_area);
  EXPECT_GE(lens.area().upper, exact_area);
  // At most the perimeter (≈ 4.2) times the gaps (≤ 2e-6).
  EXPECT_NEAR(lens.area().upper - lens.area().lower, 0.0, 5e-5);
  EXPECT_TRUE(lens.samples().empty());
  // Every inner point is in both discs; every point of both is inside the outer polygon.
  for (const Complex& v : lens.inner()) {
    EXPECT_LE(std::abs(v), 1.0 + kSlack);
    EXPECT_LE(std::abs(v - 1.0), 1.0 + kSlack);
  }
  std::mt19937 gen(8);
  for (const Complex& z : random_points(gen, 2000, 1.0)) {
    const bool in_both = std::abs(z) <= 1.0 && std::abs(z - 1.0) <= 1.0;
    const Containment c = lens.contains(z);
    if (in_both) {
      EXPECT_NE(c, Containment::kOutside) << z;
    }
    if (c == Containment::kInside) {
      EXPECT_TRUE(std::abs(z) <= 1.0 + kSlack && std::abs(z - 1.0) <= 1.0 + kSlack);
    }
  }
  // Its support is at most the smaller of the two; the lens corners are at 1/2 ± i·sqrt(3)/2.
  for (int k = 0; k < 360; ++k) {
    const double theta = 2.0 * kPi * k / 360.0;
    EXPECT_LE(lens.support(theta), std::min(a.support(theta), b.support(theta)) + kSlack);
  }
  EXPECT_NEAR(lens.support(0.5 * kPi), std::sqrt(3.0) / 2.0, 1e-5);
  EXPECT_NEAR(lens.negative_real_axis().outer.min, 0.0, kSlack);  // touches 0 only
  // Disjoint discs: certainly empty.
  const ConvexSet far = ConvexSet::from_ellipse(disc(Complex(5.0, 0.0), 1.0));
  EXPECT_TRUE(intersection(a, far).empty());
  // A disc and a real segment [−2, 2]: the segment [−1, 1].
  const std::vector<Complex> seg = {Complex(-2, 0), Complex(2, 0)};
  const ConvexSet cut = intersection(a, ConvexSet::from_points(seg));
  ASSERT_EQ(cut.outer().size(), 2u);
  EXPECT_NEAR(cut.outer()[0].real(), -1.0, kSlack);
  EXPECT_NEAR(cut.outer()[1].real(), 1.0, kSlack);
  ASSERT_EQ(cut.inner().size(), 2u);
  EXPECT_NEAR(std::abs(cut.inner()[0].real()), 1.0, a.hausdorff_gap() * 10.0);
  EXPECT_THROW(intersection(std::span<const ConvexSet>()), std::invalid_argument);
}

TEST(ConvexSetOperations, MinkowskiSumAddsSupports) {
  std::mt19937 gen(31);
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<Complex> p = random_points(gen, 6 + trial);
    const std::vector<Complex> q = random_points(gen, 4 + trial);
    std::vector<Complex> sums;
    for (const Complex& x : p)
      for (const Complex& y : q) sums.push_back(x + y);
    const ConvexSet s = minkowski_sum(ConvexSet::from_points(p), ConvexSet::from_points(q));
    const std::vector<Complex> expected = brute_force_hull_vertices(sums);
    ASSERT_EQ(s.outer().size(), expected.size()) << "trial " << trial;
    for (const Complex& v : expected) EXPECT_TRUE(has_vertex_near(s.outer(), v, kRounding));
    expect_clean_convex(s.outer());
  }
  // Two segments: a parallelogram; a point: a translation.
  const std::vector<Complex> s1 = {Complex(0, 0), Complex(2, 0)};
  const std::vector<Complex> s2 = {Complex(0, 0), Complex(1, 1)};
  const ConvexSet par = minkowski_sum(ConvexSet::from_points(s1), ConvexSet::from_points(s2));
  EXPECT_EQ(par.outer().size(), 4u);
  EXPECT_NEAR(par.area().upper, 2.0, kRounding);
  const ConvexSet d = ConvexSet::from_ellipse(disc(Complex(0.0, 0.0), 1.0));
  const ConvexSet shifted =
      minkowski_sum(d, ConvexSet::from_points(std::vector<Complex>{Complex(-1.0, 0.0)}));
  const IntervalBounds cut = shifted.negative_real_axis();
  EXPECT_NEAR(cut.inner.min, -2.0, 1e-5);
  EXPECT_NEAR(cut.outer.max, 0.0, 1e-5);
  // A square plus a disc: h = h_square + h_disc.
  const std::vector<Complex> square = {Complex(0, 0), Complex(1, 0), Complex(1, 1), Complex(0, 1)};
  const ConvexSet sq = ConvexSet::from_points(square);
  const ConvexSet rounded = minkowski_sum(sq, d);
  for (int k = 0; k < 720; ++k) {
    const double theta = 2.0 * kPi * k / 720.0;
    const double exact = brute_force_support(square, theta) + 1.0;
    EXPECT_LE(rounded.inner_support(theta), exact + kRounding);
    EXPECT_GE(rounded.support(theta), exact - kRounding);
  }
  EXPECT_LE(rounded.hausdorff_gap(), d.hausdorff_gap() + kRounding);
  EXPECT_TRUE(minkowski_sum(sq, ConvexSet()).empty());
}

TEST(ConvexSetOperations, ScalingRotatesTheSupportFunction) {
  const Ellipse e{Complex(0.5, -0.2), 2.0, 0.5, 0.3};
  const ConvexSet set = ConvexSet::from_ellipse(e);
  const Complex c = std::polar(1.5, 2.0);
  const ConvexSet scaled = set.scaled(c);
  for (const SupportSample& s : scaled.samples()) {
    EXPECT_NEAR(s.support, 1.5 * ellipse_support(e, s.angle - 2.0), kRounding);
    EXPECT_EQ(scaled.support(s.angle), s.support);
  }
  for (int k = 0; k < 360; ++k) {
    const double theta = 2.0 * kPi * k / 360.0;
    EXPECT_NEAR(scaled.support(theta), 1.5 * set.support(theta - 2.0), kRounding);
  }
  EXPECT_NEAR(scaled.area().lower, 2.25 * set.area().lower, kRounding);
  EXPECT_NEAR(scaled.hausdorff_gap(), 1.5 * set.hausdorff_gap(), kRounding);
  const ConvexSet zero = set.scaled(Complex(0.0, 0.0));
  ASSERT_EQ(zero.inner().size(), 1u);
  EXPECT_EQ(zero.inner()[0], Complex(0.0, 0.0));
  EXPECT_THROW(set.scaled(Complex(kInf, 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::geometry
