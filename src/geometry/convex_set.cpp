#include "ambra/geometry/convex_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"
#include "plane_coordinates.hpp"

namespace ambra::geometry {

namespace {

using numerics::kInf;
using numerics::kPi;
using numerics::kTiny;
using numerics::kTwoPi;
// Resolution of the polygons relative to max |z|: vertices within this of a neighbour, or of the
// line through their neighbours, are dropped. Coordinates computed from eigenvectors, corners of
// tangent lines and clipped edges carry errors of a few ε·max|z| ≈ 1e-15·max|z| (a corner of two
// lines at an angle Δ apart moves by ε/Δ along them, but at most ε across them), so 1e-12 merges
// every pair of points that rounding alone split, while it is six orders below any tolerance a
// refinement can reach and changes each polygon by at most that much.
constexpr double kCleanTolerance = 1e-12;
// Faces given to from_samples() must be consistent to this, relative to max(|z|, |h|): far above
// the rounding of any computed face (1e-15), far below a genuine inconsistency.
constexpr double kConsistencyTolerance = 1e-9;

double cross(Complex a, Complex b) { return a.real() * b.imag() - a.imag() * b.real(); }
double dot(Complex a, Complex b) { return a.real() * b.real() + a.imag() * b.imag(); }
using internal::along;
using internal::reduce_angle;
using internal::tangential;

bool finite(Complex z) { return std::isfinite(z.real()) && std::isfinite(z.imag()); }

double max_abs(const std::vector<Complex>& points) {
  double m = 0.0;
  for (const Complex& z : points) m = std::max(m, std::abs(z));
  return m;
}

// Convex hull, counter-clockwise from the lexicographically smallest point (Andrew's monotone
// chain), dropping every point within tol of the line through its neighbours on the hull (in
// particular near-duplicates): the tolerance is what keeps rounding from producing spurious
// cusps and doubled vertices on straight pieces and at corners.
std::vector<Complex> clean_hull(std::vector<Complex> points, double tol) {
  const auto less = [](Complex a, Complex b) {
    return a.real() < b.real() || (a.real() == b.real() && a.imag() < b.imag());
  };
  std::sort(points.begin(), points.end(), less);
  points.erase(std::unique(points.begin(), points.end()), points.end());
  const std::size_t n = points.size();
  if (n <= 1) return points;
  // The middle point a of o → a → b is kept only for a left turn by more than tol.
  const auto flat = [tol](Complex o, Complex a, Complex b) {
    return cross(a - o, b - o) <= tol * std::abs(b - o);
  };
  std::vector<Complex> hull(2 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && flat(hull[k - 2], hull[k - 1], points[i])) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = n - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && flat(hull[k - 2], hull[k - 1], points[i])) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  // Near-duplicates across the start of the cycle (the chains cannot see them).
  while (hull.size() >= 2 && std::abs(hull.back() - hull.front()) <= tol) hull.pop_back();
  return hull;
}

double distance_to_segment(Complex z, Complex a, Complex b) {
  const Complex d = b - a;
  const double length2 = std::norm(d);
  if (!(length2 > 0.0)) return std::abs(z - a);
  const double t = std::clamp(dot(z - a, d) / length2, 0.0, 1.0);
  return std::abs(z - (a + t * d));
}

// Membership in the closed polygon, without tolerance.
bool closed_contains(const std::vector<Complex>& p, Complex z) {
  const std::size_t n = p.size();
  if (n == 0) return false;
  if (n == 1) return z == p[0];
  if (n == 2) {
    const Complex d = p[1] - p[0];
    return cross(d, z - p[0]) == 0.0 && dot(z - p[0], d) >= 0.0 && dot(z - p[1], -d) >= 0.0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (cross(p[(i + 1) % n] - p[i], z - p[i]) < 0.0) return false;
  }
  return true;
}

double distance_to_polygon(const std::vector<Complex>& p, Complex z) {
  const std::size_t n = p.size();
  if (n == 0) return kInf;
  if (n == 1) return std::abs(z - p[0]);
  if (n == 2) return distance_to_segment(z, p[0], p[1]);
  if (closed_contains(p, z)) return 0.0;
  double d = kInf;
  for (std::size_t i = 0; i < n; ++i) d = std::min(d, distance_to_segment(z, p[i], p[(i + 1) % n]));
  return d;
}

// {t : point + t·direction ∈ P}: the parameters where the boundary of P meets the line.
Interval line_cut(const std::vector<Complex>& p, Complex point, Complex direction) {
  Interval out;
  const std::size_t n = p.size();
  if (n == 0) return out;
  const double length2 = std::norm(direction);
  const auto include = [&out](double t) {
    if (out.empty) {
      out = {false, t, t};
    } else {
      out.min = std::min(out.min, t);
      out.max = std::max(out.max, t);
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Complex a = p[i] - point;
    const double sa = cross(direction, a);
    const double ta = dot(direction, a) / length2;
    if (sa == 0.0) include(ta);
    if (n == 1) break;
    const Complex b = p[(i + 1) % n] - point;
    const double sb = cross(direction, b);
    if ((sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0)) {
      const double tb = dot(direction, b) / length2;
      include(ta + (tb - ta) * (sa / (sa - sb)));
    }
  }
  return out;
}

Interval clip_to_ray(Interval i) {
  if (i.empty || i.max < 0.0) return {};
  i.min = std::max(i.min, 0.0);
  return i;
}

double polygon_area(const std::vector<Complex>& p) {
  const std::size_t n = p.size();
  if (n < 3) return 0.0;
  double twice = 0.0;
  for (std::size_t i = 0; i < n; ++i) twice += cross(p[i] - p[0], p[(i + 1) % n] - p[0]);
  return 0.5 * twice;
}

// A closed half-plane Re(conj(normal)·z) ≤ offset, normal a unit vector.
struct HalfPlane {
  Complex normal;
  double offset = 0.0;
};

// Half-planes whose intersection is the polygon (also for a point or a segment, whose edge lines
// alone would leave a strip or the whole plane).
std::vector<HalfPlane> half_planes(const std::vector<Complex>& p) {
  std::vector<HalfPlane> h;
  const std::size_t n = p.size();
  const auto add = [&h](Complex normal, Complex through) {
    h.push_back({normal, dot(normal, through)});
  };
  if (n == 1) {
    for (const Complex normal : {Complex(1, 0), Complex(0, 1), Complex(-1, 0), Complex(0, -1)}) {
      add(normal, p[0]);
    }
  } else if (n == 2) {
    const Complex u = (p[1] - p[0]) / std::abs(p[1] - p[0]);
    add(Complex(0, -1) * u, p[0]);
    add(Complex(0, 1) * u, p[0]);
    add(u, p[1]);
    add(-u, p[0]);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const Complex e = p[(i + 1) % n] - p[i];
      add(Complex(0, -1) * e / std::abs(e), p[i]);  // outward: the edge turned clockwise
    }
  }
  return h;
}

// Sutherland–Hodgman clipping of a convex vertex cycle (one or two vertices included) by a
// half-plane widened by tol: the widening keeps points that rounding put just outside a shared
// line (zero-width intersections of segments and points).
std::vector<Complex> clip(const std::vector<Complex>& p, const HalfPlane& h, double tol) {
  std::vector<Complex> out;
  const std::size_t n = p.size();
  const double limit = h.offset + tol;
  for (std::size_t i = 0; i < n; ++i) {
    const Complex a = p[i];
    const Complex b = p[(i + 1) % n];
    const double fa = dot(h.normal, a) - limit;
    const double fb = dot(h.normal, b) - limit;
    if (fa <= 0.0) out.push_back(a);
    if ((fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0))
      out.push_back(a + (b - a) * (fa / (fa - fb)));
  }
  return out;
}

std::vector<Complex> polygon_intersection(std::vector<Complex> p, const std::vector<Complex>& q,
                                          double tol) {
  for (const HalfPlane& h : half_planes(q)) {
    if (p.empty()) break;
    p = clip(p, h, tol);
  }
  return p;
}

// Edges of a convex polygon from its lowest (then leftmost) vertex, with their directions in
// [0, 2π): increasing along the boundary, which is what lets two polygons be merged by sorting.
struct Edge {
  double angle = 0.0;
  Complex vector;
};

std::size_t lowest_vertex(const std::vector<Complex>& p) {
  std::size_t s = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (p[i].imag() < p[s].imag() || (p[i].imag() == p[s].imag() && p[i].real() < p[s].real())) {
      s = i;
    }
  }
  return s;
}

void append_edges(const std::vector<Complex>& p, std::vector<Edge>& edges) {
  const std::size_t n = p.size();
  const std::size_t s = lowest_vertex(p);
  for (std::size_t k = 0; k < n; ++k) {
    const Complex e = p[(s + k + 1) % n] - p[(s + k) % n];
    double angle = std::atan2(e.imag(), e.real());
    if (angle < 0.0) angle += kTwoPi;
    edges.push_back({angle, e});
  }
}

// Minkowski sum of two convex polygons: starting from the sum of their lowest vertices, the edges
// of both in order of direction.
std::vector<Complex> polygon_sum(const std::vector<Complex>& p, const std::vector<Complex>& q) {
  if (p.empty() || q.empty()) return {};
  if (p.size() == 1 || q.size() == 1) {
    const Complex shift = p.size() == 1 ? p[0] : q[0];
    std::vector<Complex> out = p.size() == 1 ? q : p;
    for (Complex& z : out) z += shift;
    return out;
  }
  std::vector<Edge> edges;
  edges.reserve(p.size() + q.size());
  append_edges(p, edges);
  append_edges(q, edges);
  std::stable_sort(edges.begin(), edges.end(),
                   [](const Edge& a, const Edge& b) { return a.angle < b.angle; });
  std::vector<Complex> out;
  out.reserve(edges.size());
  Complex z = p[lowest_vertex(p)] + q[lowest_vertex(q)];
  for (std::size_t k = 0; k < edges.size(); ++k) {
    out.push_back(z);
    z += edges[k].vector;
  }
  return out;
}

// Faces of an exact polygon (inner = outer): one sample per edge normal, plus samples at the
// vertices wherever consecutive normals are more than π/2 apart (so that a point or a segment has
// a bounded outer polygon and every corner is well conditioned).
std::vector<SupportSample> polygon_samples(const std::vector<Complex>& hull) {
  std::vector<SupportSample> s;
  const std::size_t n = hull.size();
  if (n == 0) return s;
  const auto vertex_sample = [](double angle, Complex z) {
    return SupportSample{angle, along(z, std::cos(angle), std::sin(angle)), z, z};
  };
  if (n == 1) {
    for (int k = 0; k < 4; ++k) s.push_back(vertex_sample(0.5 * kPi * k, hull[0]));
    return s;
  }
  std::vector<double> normal(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Complex e = hull[(i + 1) % n] - hull[i];
    normal[i] = reduce_angle(std::arg(e) - 0.5 * kPi);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double c = std::cos(normal[i]);
    const double sn = std::sin(normal[i]);
    const Complex a = hull[i];
    const Complex b = hull[(i + 1) % n];
    s.push_back({normal[i], std::max(along(a, c, sn), along(b, c, sn)), a, b});
    // The vertex b between edge i and edge i+1.
    double turn = normal[(i + 1) % n] - normal[i];
    if (turn <= 0.0) turn += kTwoPi;
    const int extra = static_cast<int>(std::ceil(turn / (0.5 * kPi))) - 1;
    for (int k = 1; k <= extra; ++k) {
      s.push_back(vertex_sample(reduce_angle(normal[i] + turn * k / (extra + 1)), b));
    }
  }
  std::sort(s.begin(), s.end(),
            [](const SupportSample& x, const SupportSample& y) { return x.angle < y.angle; });
  s.erase(std::unique(
              s.begin(), s.end(),
              [](const SupportSample& x, const SupportSample& y) { return x.angle == y.angle; }),
          s.end());
  return s;
}

// The corner of the tangent lines at a and b (b following a counter-clockwise, delta = their
// angular distance in (0, π)) and its distance to the chord [a.last, b.first]. The corner is
// found from a.last, moved onto its line, along the line's direction i·e^{iθ_a}: a distance
// (h_b − Re(e^{-iθ_b} p))/sin Δ, whose numerator is small and accurate where the chord is short,
// instead of solving the 2×2 system of the two lines, which loses accuracy as Δ → 0.
struct Corner {
  Complex point;
  double gap = 0.0;
};

// (c, s) = (cos θ, sin θ) of a sample, computed once: the refinement needs them for every
// corner it looks at.
struct Direction {
  double c = 1.0;
  double s = 0.0;
};

Direction direction(double theta) { return {std::cos(theta), std::sin(theta)}; }

Corner corner_between(const SupportSample& a, Direction da, const SupportSample& b, Direction db,
                      double delta) {
  const double ca = da.c;
  const double sa = da.s;
  const double cb = db.c;
  const double sb = db.s;
  const Complex p = a.last + (a.support - along(a.last, ca, sa)) * Complex(ca, sa);
  const double lift = std::max(0.0, b.support - along(p, cb, sb));
  const Complex corner = p + (lift / std::sin(delta)) * Complex(-sa, ca);
  return {corner, distance_to_segment(corner, a.last, b.first)};
}

double angular_width(double from, double to) {
  const double d = to - from;
  return d > 0.0 ? d : d + kTwoPi;
}

}  // namespace

void RefinementOptions::validate() const {
  numerics::require_count(max_angles, 3, 10'000'000, "refinement.max_angles");
  numerics::require_count(initial_angles, 3, max_angles, "refinement.initial_angles");
  numerics::require_positive(relative_tolerance, "refinement.relative_tolerance");
}

// ---- Ellipse --------------------------------------------------------------------------------

SupportFace Ellipse::face(double theta) const {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const double psi = theta - rotation;
  const double a_cos = semi_axis_a * std::cos(psi);
  const double b_sin = semi_axis_b * std::sin(psi);
  const double h = std::hypot(a_cos, b_sin);
  const Complex axis = std::polar(1.0, rotation);
  // A segment (one semi-axis 0) has a whole face only where its support vanishes, at a normal
  // that an angle in doubles misses by ~ε (cos(π/2) ≈ 6e-17): within 4ε of it the face is taken
  // as the segment, so that its ends are both sampled.
  const double longer = std::max(semi_axis_a, semi_axis_b);
  const bool segment_face = std::min(semi_axis_a, semi_axis_b) == 0.0 &&
                            h <= 4.0 * std::numeric_limits<double>::epsilon() * longer;
  if (h > 0.0 && !segment_face) {
    const Complex z = centre + axis * Complex(semi_axis_a * a_cos, semi_axis_b * b_sin) / h;
    return {std::max(along(centre, c, s) + h, along(z, c, s)), z, z};
  }
  // A point, or a segment orthogonal to e^{iθ} that is the whole face.
  const Complex half = semi_axis_a > 0.0 ? semi_axis_a * axis : Complex(0, 1) * semi_axis_b * axis;
  Complex first = centre - half;
  Complex last = centre + half;
  if (tangential(first, c, s) > tangential(last, c, s)) std::swap(first, last);
  return {std::max({along(centre, c, s) + h, along(first, c, s), along(last, c, s)}), first, last};
}

double Ellipse::area() const { return kPi * semi_axis_a * semi_axis_b; }

// ---- Construction ---------------------------------------------------------------------------

ConvexSet ConvexSet::build_from_samples(std::vector<SupportSample> samples) {
  ConvexSet set;
  const std::size_t n = samples.size();
  std::vector<Complex> points;
  std::vector<Complex> corners;
  points.reserve(2 * n);
  corners.reserve(n);
  double gap = 0.0;
  std::vector<Direction> d(n);
  for (std::size_t k = 0; k < n; ++k) d[k] = direction(samples[k].angle);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t j = (k + 1) % n;
    const SupportSample& a = samples[k];
    const SupportSample& b = samples[j];
    const Corner c = corner_between(a, d[k], b, d[j], angular_width(a.angle, b.angle));
    corners.push_back(c.point);
    gap = std::max(gap, c.gap);
    points.push_back(a.first);
    if (a.last != a.first) points.push_back(a.last);
  }
  set.scale_ = std::max(max_abs(points), max_abs(corners));
  const double tol = kCleanTolerance * set.scale_;
  set.inner_ = clean_hull(std::move(points), tol);
  set.outer_ = clean_hull(std::move(corners), tol);
  set.samples_ = std::move(samples);
  set.gap_ = gap;
  return set;
}

ConvexSet ConvexSet::build_from_polygons(std::vector<Complex> inner, std::vector<Complex> outer,
                                         double input_scale) {
  ConvexSet set;
  set.scale_ = std::max({max_abs(inner), max_abs(outer), input_scale});
  const double tol = kCleanTolerance * set.scale_;
  set.inner_ = clean_hull(std::move(inner), tol);
  set.outer_ = clean_hull(std::move(outer), tol);
  if (set.outer_.empty()) set.inner_.clear();
  return set;
}

ConvexSet ConvexSet::from_samples(std::span<const SupportSample> samples) {
  const std::size_t n = samples.size();
  if (n < 3) {
    throw std::invalid_argument(
        "ConvexSet::from_samples: needs at least 3 samples (gaps below π), but has " +
        std::to_string(n));
  }
  // The message is built only on failure: the checks run for every sample.
  const auto fail = [](std::size_t k, const std::string& what) {
    throw std::invalid_argument("ConvexSet::from_samples: samples[" + std::to_string(k) + "]" +
                                what);
  };
  double scale = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const SupportSample& s = samples[k];
    if (!std::isfinite(s.angle) || !std::isfinite(s.support) || !finite(s.first) ||
        !finite(s.last)) {
      fail(k, " has a non-finite value");
    }
    if (s.angle < 0.0 || s.angle >= kTwoPi) {
      fail(k, ".angle = " + std::to_string(s.angle) + " is not in [0, 2π)");
    }
    if (k > 0 && !(s.angle > samples[k - 1].angle)) {
      fail(k, ": the angles must be strictly increasing");
    }
    scale = std::max({scale, std::abs(s.first), std::abs(s.last), std::abs(s.support)});
  }
  const double tol = kConsistencyTolerance * scale;
  for (std::size_t k = 0; k < n; ++k) {
    const SupportSample& a = samples[k];
    const SupportSample& b = samples[(k + 1) % n];
    if (!(angular_width(a.angle, b.angle) < kPi)) {
      fail(k, " and the next are π or more apart: the outer polygon would be unbounded");
    }
    const double ca = std::cos(a.angle);
    const double sa = std::sin(a.angle);
    const double cb = std::cos(b.angle);
    const double sb = std::sin(b.angle);
    if (std::abs(along(a.first, ca, sa) - a.support) > tol ||
        std::abs(along(a.last, ca, sa) - a.support) > tol) {
      fail(k, ": a face end is off its line Re(e^{-iθ}z) = h(θ)");
    }
    if (tangential(a.first, ca, sa) > tangential(a.last, ca, sa) + tol) {
      fail(k, ": first and last are not in counter-clockwise order");
    }
    if (along(a.last, cb, sb) > b.support + tol || along(b.first, ca, sa) > a.support + tol) {
      fail(k, " and the next are not faces of one convex set");
    }
  }
  return build_from_samples(std::vector<SupportSample>(samples.begin(), samples.end()));
}

ConvexSet ConvexSet::from_support(std::span<const double> angles, std::span<const double> support,
                                  std::span<const Complex> points) {
  if (angles.size() != support.size() || angles.size() != points.size()) {
    throw std::invalid_argument("ConvexSet::from_support: " + std::to_string(angles.size()) +
                                " angles, " + std::to_string(support.size()) +
                                " support values and " + std::to_string(points.size()) +
                                " points: the sizes must be equal");
  }
  std::vector<SupportSample> s(angles.size());
  for (std::size_t k = 0; k < s.size(); ++k) s[k] = {angles[k], support[k], points[k], points[k]};
  return from_samples(s);
}

ConvexSet ConvexSet::from_points(std::span<const Complex> points) {
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!finite(points[k])) {
      throw std::invalid_argument("ConvexSet::from_points: points[" + std::to_string(k) +
                                  "] is not finite");
    }
  }
  std::vector<Complex> p(points.begin(), points.end());
  ConvexSet set;
  set.scale_ = max_abs(p);
  set.inner_ = clean_hull(std::move(p), kCleanTolerance * set.scale_);
  set.outer_ = set.inner_;
  set.samples_ = polygon_samples(set.inner_);
  set.gap_ = 0.0;
  return set;
}

ConvexSet ConvexSet::from_ellipse(const Ellipse& e, const RefinementOptions& options) {
  if (!finite(e.centre) || !std::isfinite(e.semi_axis_a) || !std::isfinite(e.semi_axis_b) ||
      !std::isfinite(e.rotation)) {
    throw std::invalid_argument("ConvexSet::from_ellipse: the ellipse has a non-finite field");
  }
  if (e.semi_axis_a < 0.0 || e.semi_axis_b < 0.0) {
    throw std::invalid_argument(
        "ConvexSet::from_ellipse: the semi-axes must be nonnegative, but "
        "are " +
        std::to_string(e.semi_axis_a) + " and " + std::to_string(e.semi_axis_b));
  }
  options.validate();
  return refine_support([&e](double theta) { return e.face(theta); }, options).set;
}

// ---- Queries --------------------------------------------------------------------------------

double ConvexSet::support(double theta) const {
  if (outer_.empty()) return -kInf;
  if (!samples_.empty()) {
    const double t = reduce_angle(theta);
    const auto it =
        std::lower_bound(samples_.begin(), samples_.end(), t,
                         [](const SupportSample& s, double angle) { return s.angle < angle; });
    if (it != samples_.end() && it->angle == t) return it->support;
  }
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  double h = -kInf;
  for (const Complex& v : outer_) h = std::max(h, along(v, c, s));
  return h;
}

double ConvexSet::inner_support(double theta) const {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  double h = -kInf;
  for (const Complex& v : inner_) h = std::max(h, along(v, c, s));
  return h;
}

double ConvexSet::hausdorff_gap() const {
  if (gap_ >= 0.0) return gap_;
  if (outer_.empty()) return 0.0;
  if (inner_.empty()) return kInf;
  double gap = 0.0;
  for (const Complex& v : outer_) gap = std::max(gap, distance_to_polygon(inner_, v));
  return gap;
}

double ConvexSet::rounding_slack() const { return kCleanTolerance * scale_; }

Containment ConvexSet::contains(Complex z) const {
  if (closed_contains(inner_, z)) return Containment::kInside;
  if (outer_.empty() || distance_to_polygon(outer_, z) > rounding_slack()) {
    return Containment::kOutside;
  }
  return Containment::kUncertain;
}

Bounds ConvexSet::distance(Complex z) const {
  if (outer_.empty()) return {kInf, kInf};
  return {distance_to_polygon(outer_, z), distance_to_polygon(inner_, z)};
}

IntervalBounds ConvexSet::line_interval(Complex point, Complex direction) const {
  if (!finite(point) || !finite(direction) || direction == Complex(0.0, 0.0)) {
    throw std::invalid_argument(
        "ConvexSet::line_interval: the point and the direction must be finite and the direction "
        "nonzero");
  }
  return {line_cut(inner_, point, direction), line_cut(outer_, point, direction)};
}

IntervalBounds ConvexSet::ray_interval(Complex origin, Complex direction) const {
  const IntervalBounds line = line_interval(origin, direction);
  return {clip_to_ray(line.inner), clip_to_ray(line.outer)};
}

IntervalBounds ConvexSet::negative_real_axis() const {
  // The ray from 0 in the direction −1: x = −t.
  const IntervalBounds ray = ray_interval(Complex(0.0, 0.0), Complex(-1.0, 0.0));
  const auto flip = [](Interval i) {
    return i.empty ? Interval{} : Interval{false, -i.max, -i.min};
  };
  return {flip(ray.inner), flip(ray.outer)};
}

Bounds ConvexSet::area() const { return {polygon_area(inner_), polygon_area(outer_)}; }

Bounds ConvexSet::numerical_radius() const { return {max_abs(inner_), max_abs(outer_)}; }

// ---- Operations -----------------------------------------------------------------------------

ConvexSet ConvexSet::scaled(Complex c) const {
  if (!finite(c)) throw std::invalid_argument("ConvexSet::scaled: the factor is not finite");
  if (outer_.empty()) return *this;
  if (c == Complex(0.0, 0.0)) {
    const Complex zero(0.0, 0.0);
    return from_points(std::span<const Complex>(&zero, 1));
  }
  ConvexSet out = *this;
  const double modulus = std::abs(c);
  const double turn = std::arg(c);
  for (Complex& z : out.inner_) z *= c;
  for (Complex& z : out.outer_) z *= c;
  for (SupportSample& s : out.samples_) {
    s.angle = reduce_angle(s.angle + turn);
    s.support *= modulus;
    s.first *= c;
    s.last *= c;
  }
  std::sort(out.samples_.begin(), out.samples_.end(),
            [](const SupportSample& x, const SupportSample& y) { return x.angle < y.angle; });
  out.samples_.erase(std::unique(out.samples_.begin(), out.samples_.end(),
                                 [](const SupportSample& x, const SupportSample& y) {
                                   return x.angle == y.angle;
                                 }),
                     out.samples_.end());
  out.scale_ *= modulus;
  if (out.gap_ >= 0.0) out.gap_ *= modulus;
  return out;
}

ConvexSet convex_hull(std::span<const ConvexSet> sets) {
  std::vector<Complex> inner;
  std::vector<Complex> outer;
  double scale = 0.0;
  for (const ConvexSet& s : sets) {
    if (s.empty()) continue;
    scale = std::max(scale, s.scale_);
    inner.insert(inner.end(), s.inner_.begin(), s.inner_.end());
    outer.insert(outer.end(), s.outer_.begin(), s.outer_.end());
  }
  return ConvexSet::build_from_polygons(std::move(inner), std::move(outer), scale);
}

ConvexSet convex_hull(const ConvexSet& a, const ConvexSet& b) {
  const ConvexSet both[] = {a, b};
  return convex_hull(both);
}

ConvexSet intersection(std::span<const ConvexSet> sets) {
  if (sets.empty()) {
    throw std::invalid_argument(
        "intersection: needs at least one set (the intersection of none "
        "is the whole plane)");
  }
  double scale = 0.0;
  for (const ConvexSet& s : sets) {
    if (s.empty()) return {};
    scale = std::max(scale, s.scale_);
  }
  // The widening of the clipping half-planes stays well inside the cleaning resolution, so that a
  // zero-width intersection (segments, points) comes out as a segment or a point.
  const double tol = 0.25 * kCleanTolerance * scale;
  std::vector<Complex> inner = sets[0].inner_;
  std::vector<Complex> outer = sets[0].outer_;
  for (std::size_t k = 1; k < sets.size(); ++k) {
    outer = polygon_intersection(std::move(outer), sets[k].outer_, tol);
    inner = sets[k].inner_.empty() ? std::vector<Complex>{}
                                   : polygon_intersection(std::move(inner), sets[k].inner_, tol);
  }
  return ConvexSet::build_from_polygons(std::move(inner), std::move(outer), scale);
}

ConvexSet intersection(const ConvexSet& a, const ConvexSet& b) {
  const ConvexSet both[] = {a, b};
  return intersection(both);
}

ConvexSet minkowski_sum(const ConvexSet& a, const ConvexSet& b) {
  if (a.empty() || b.empty()) return {};
  return ConvexSet::build_from_polygons(polygon_sum(a.inner_, b.inner_),
                                        polygon_sum(a.outer_, b.outer_),
                                        std::max(a.scale_, b.scale_));
}

// ---- Refinement -----------------------------------------------------------------------------

RefinedSet refine_support(const std::function<SupportFace(double)>& face,
                          const RefinementOptions& options) {
  options.validate();
  // Samples in a cyclic list by angle: a bisection inserts after its left end, and each interval
  // is split at most once, so a max-heap of (gap, left end) never holds a stale interval.
  struct Node {
    SupportSample sample;
    Direction direction;
    int next = 0;
  };
  std::vector<Node> nodes;
  nodes.reserve(static_cast<std::size_t>(options.max_angles));
  double radius = 0.0;
  const auto evaluate = [&](double angle, int next) {
    const SupportFace f = face(angle);
    if (!std::isfinite(f.support) || !finite(f.first) || !finite(f.last)) {
      throw std::invalid_argument(
          "refine_support: the face function returned a non-finite value "
          "at θ = " +
          std::to_string(angle));
    }
    nodes.push_back({{angle, f.support, f.first, f.last}, direction(angle), next});
    radius = std::max({radius, std::abs(f.first), std::abs(f.last)});
  };
  const int initial = options.initial_angles;
  for (int j = 0; j < initial; ++j) evaluate(kTwoPi * j / initial, (j + 1) % initial);

  using Entry = std::pair<double, int>;
  std::vector<Entry> storage;
  storage.reserve(static_cast<std::size_t>(options.max_angles));
  std::priority_queue<Entry> heap(std::less<Entry>(), std::move(storage));
  const auto width = [&](int i) {
    return angular_width(nodes[i].sample.angle, nodes[nodes[i].next].sample.angle);
  };
  const auto push = [&](int i) {
    const Node& a = nodes[i];
    const Node& b = nodes[a.next];
    heap.push({corner_between(a.sample, a.direction, b.sample, b.direction, width(i)).gap, i});
  };
  for (int i = 0; i < initial; ++i) push(i);

  RefinedSet result;
  result.status = RefinedSet::Status::kConverged;
  while (!(heap.top().first <= options.relative_tolerance * std::max(radius, kTiny))) {
    if (static_cast<int>(nodes.size()) >= options.max_angles) {
      result.status = RefinedSet::Status::kNotConverged;
      break;
    }
    const int i = heap.top().second;
    const int j = nodes[i].next;
    const double from = nodes[i].sample.angle;
    const double delta = width(i);
    double offset = 0.5 * delta;
    if (options.split == SplitRule::kChordNormal) {
      const Complex chord = nodes[j].sample.first - nodes[i].sample.last;
      if (chord != Complex(0.0, 0.0)) {
        const double normal = reduce_angle(std::arg(chord) - 0.5 * kPi - from);
        if (normal > 0.0 && normal < delta) offset = normal;
      }
    }
    const double angle = reduce_angle(from + offset);
    if (angle == from || angle == nodes[j].sample.angle) {  // too narrow to split in doubles
      result.status = RefinedSet::Status::kNotConverged;
      break;
    }
    heap.pop();
    const int k = static_cast<int>(nodes.size());
    evaluate(angle, j);
    nodes[i].next = k;
    push(i);
    push(k);
  }

  std::vector<SupportSample> samples;
  samples.reserve(nodes.size());
  for (int i = 0, count = 0; count < static_cast<int>(nodes.size()); ++count, i = nodes[i].next) {
    samples.push_back(nodes[i].sample);
  }
  result.set = ConvexSet::build_from_samples(std::move(samples));
  result.gap = result.set.hausdorff_gap();
  result.tolerance = options.relative_tolerance * std::max(radius, kTiny);
  result.evaluations = static_cast<int>(nodes.size());
  return result;
}

}  // namespace ambra::geometry
