#pragma once

#include <complex>
#include <functional>
#include <span>
#include <vector>

namespace ambra::geometry {

// Compact convex sets C of the complex plane, certified by a pair of convex polygons
//
//   inner ⊂ C ⊂ outer,
//
// built from the support function h(θ) = max_{z∈C} Re(e^{-iθ} z) of C sampled at angles θ_k:
// the inner polygon is the convex hull of boundary points attaining h(θ_k), the outer polygon the
// intersection of the half-planes Re(e^{-iθ_k} z) ≤ h(θ_k). This is the representation of the
// eigenvalue regions (numerical ranges) of Lantto, Antila and Tommila's generalized Nyquist
// diagram, and of the sets derived from them (convex hulls over parameter variations, sums,
// scalings). References: C. R. Johnson, "Numerical determination of the field of values of a
// general complex matrix", SIAM J. Numer. Anal. 15(3):595-602, 1978; G. Rote, "The convergence
// rate of the sandwich algorithm for approximating convex functions", Computing 48:337-361, 1992;
// R. T. Rockafellar, "Convex Analysis", Princeton 1970, §13 (support functions).

using Complex = std::complex<double>;

/// Lower and upper bound of a quantity of C: lower ≤ exact ≤ upper.
struct Bounds {
  double lower = 0.0;
  double upper = 0.0;
};

/// A closed interval [min, max] of the real line, or the empty set.
struct Interval {
  bool empty = true;
  double min = 0.0;
  double max = 0.0;
};

/// An interval cut from C, certified from both sides: inner ⊂ exact ⊂ outer. inner is computed
/// from the inner polygon, outer from the outer polygon (an empty inner interval does not prove
/// that the exact one is empty; an empty outer one does).
struct IntervalBounds {
  Interval inner;
  Interval outer;
};

/// Tri-state membership of a point in C.
enum class Containment {
  kInside,     ///< in the (closed) inner polygon, hence in C
  kOutside,    ///< farther than rounding (ConvexSet::rounding_slack()) from the outer polygon
  kUncertain,  ///< between the two polygons (or on their boundary)
};

/// The face F(θ) = {z ∈ C : Re(e^{-iθ} z) = h(θ)} of C in the outward direction e^{iθ}: a point
/// or a segment of the boundary. first and last are its ends in counter-clockwise order along
/// the boundary, i.e. first has the smaller coordinate Im(e^{-iθ} z) along the tangent
/// direction i·e^{iθ}; they are equal when the face is a point.
struct SupportFace {
  double support = 0.0;  ///< h(θ)
  Complex first;
  Complex last;
};

/// A sample of the support function: the face of C at the angle θ ∈ [0, 2π).
struct SupportSample {
  double angle = 0.0;
  double support = 0.0;
  Complex first;
  Complex last;
};

/// The ellipse {centre + e^{iφ}(a·x + i·b·y) : x² + y² ≤ 1} (φ = rotation, a along the rotated
/// real axis, b along the rotated imaginary axis; a = b is a disc, b = 0 a segment, a = b = 0 a
/// point). Its support function is exact in closed form:
///
///   h(θ) = Re(e^{-iθ} centre) + sqrt(a² cos²ψ + b² sin²ψ),   ψ = θ − φ,
///
/// attained at centre + e^{iφ}(a² cos ψ + i b² sin ψ)/sqrt(a² cos²ψ + b² sin²ψ).
struct Ellipse {
  Complex centre;
  double semi_axis_a = 0.0;  ///< a ≥ 0, along the direction e^{iφ}
  double semi_axis_b = 0.0;  ///< b ≥ 0, along the direction i·e^{iφ}
  double rotation = 0.0;     ///< φ [rad]

  /// The face at angle θ (both ends of the segment when the ellipse degenerates to one along a
  /// direction orthogonal to e^{iθ}). Requires finite fields and a, b ≥ 0 (not checked here;
  /// ConvexSet::from_ellipse() checks them).
  SupportFace face(double theta) const;
  /// π·a·b.
  double area() const;
};

/// How refine_support() chooses the new angle inside the interval (θ_k, θ_{k+1}) it splits.
enum class SplitRule {
  /// The outward normal of the chord between the faces at θ_k and θ_{k+1} (Rote's chord rule),
  /// falling back to the midpoint when rounding puts it outside the interval. A straight piece
  /// of the boundary between two sampled points is then found in one step, and recognized as
  /// exact, whatever its direction.
  kChordNormal,
  /// The midpoint (θ_k + θ_{k+1})/2. Straight pieces are exact only when their normal is one of
  /// the dyadic angles reached.
  kBisection,
};

/// Options of refine_support() (and of the adaptive numerical range).
struct RefinementOptions {
  /// Equally spaced starting angles 2πj/initial_angles, j = 0..initial_angles−1 (at least 3, so
  /// that the outer polygon is bounded from the start).
  int initial_angles = 16;
  /// The refinement stops when the Hausdorff gap between the inner and the outer polygon is at
  /// most relative_tolerance·max(r, tiny), r = max |z| over the boundary points found (a lower
  /// bound of max_{z∈C} |z|), tiny the smallest normal double. Must be positive.
  double relative_tolerance = 1e-6;
  /// Most support evaluations (samples); reaching it first gives kNotConverged. A disc centred
  /// at the origin, where a tolerance relative to max |z| is the most demanding, needs about
  /// π/sqrt(relative_tolerance) samples (the gap of a chord spanning Δ is rΔ²/4): 3100 to 4100 at
  /// the default tolerance, depending on how the splits fall, so the default leaves a factor 2.
  int max_angles = 8192;
  SplitRule split = SplitRule::kChordNormal;

  /// Throws std::invalid_argument naming the field: initial_angles in [3, max_angles], max_angles at
  /// most 10⁷, relative_tolerance finite and > 0.
  void validate() const;
};

struct RefinedSet;

/// A compact convex set C ⊂ ℂ, certified by an inner polygon (points of C) and an outer polygon
/// (containing C). Both polygons are convex, their vertices are listed counter-clockwise without
/// repetitions and without (to rounding) collinear vertices; one vertex is a point and two a
/// segment. The default-constructed set is empty. Sets built from support samples also keep
/// them (samples()), and their support() is then exact at the sampled angles.
///
/// All results hold to rounding: the polygons are cleaned of vertices closer than
/// rounding_slack() to a neighbour or to the line through their neighbours, which moves each
/// polygon by at most that much.
class ConvexSet {
 public:
  /// The empty set.
  ConvexSet() = default;

  /// C from faces of its support function, sorted by strictly increasing angle in [0, 2π), with
  /// every gap between consecutive angles (including the one across 2π) below π so that the outer
  /// polygon is bounded. inner = hull of the face ends, outer = ∩_k {Re(e^{-iθ_k} z) ≤ h(θ_k)},
  /// whose vertex between the lines k and k+1 is their intersection. Throws
  /// std::invalid_argument when a value is not finite, the angles are not sorted, in [0, 2π) or
  /// too sparse, or the faces are not those of a convex set: an end off its line, or outside the
  /// half-plane of a neighbouring angle, by more than 1e-9·max(|z_k|, |h_k|).
  static ConvexSet from_samples(std::span<const SupportSample> samples);
  /// The same from angles θ_k, support values h(θ_k) and one boundary point z_k per angle with
  /// Re(e^{-iθ_k} z_k) = h(θ_k) (faces that are points); the three spans have equal sizes.
  static ConvexSet from_support(std::span<const double> angles, std::span<const double> support,
                                std::span<const Complex> points);
  /// The convex hull of finitely many points, exact: inner = outer = the hull. No points give the
  /// empty set. Throws std::invalid_argument for a non-finite point.
  static ConvexSet from_points(std::span<const Complex> points);
  /// An ellipse, from its exact support function refined by refine_support() with the given
  /// options (the polygons are within hausdorff_gap() of the ellipse). Throws
  /// std::invalid_argument for a non-finite field, a negative semi-axis or bad options.
  static ConvexSet from_ellipse(const Ellipse& ellipse, const RefinementOptions& options = {});

  /// True when C is certainly empty (the outer polygon is empty).
  bool empty() const { return outer_.empty(); }
  /// Vertices of the inner polygon, counter-clockwise (may be empty for a derived set, e.g. an
  /// intersection whose inner polygons do not meet).
  const std::vector<Complex>& inner() const { return inner_; }
  /// Vertices of the outer polygon, counter-clockwise.
  const std::vector<Complex>& outer() const { return outer_; }
  /// The support samples C was built from, by increasing angle (empty for derived sets: hulls,
  /// intersections, sums).
  const std::vector<SupportSample>& samples() const { return samples_; }

  /// Upper bound of h(θ) for any θ: the support function of the outer polygon, or h(θ_k) itself
  /// when θ (reduced to [0, 2π)) is a sampled angle. −∞ for the empty set.
  double support(double theta) const;
  /// Lower bound of h(θ): the support function of the inner polygon (−∞ when it is empty).
  double inner_support(double theta) const;
  /// Hausdorff distance between the inner and the outer polygon, max_{v ∈ outer} dist(v, inner)
  /// (the inner one lying inside the outer one): every point of C is within this of the inner
  /// polygon, every point of the outer polygon within this of C. For sets built from samples it
  /// is max_k dist(c_k, [z_k, z_{k+1}]) over the outer vertices c_k (O(n)), for derived sets it is
  /// computed on demand in O(n·m). +∞ when the inner polygon is empty but the outer one is not.
  double hausdorff_gap() const;
  /// rounding_slack() = 1e-12·max |z| over the vertices: the resolution of the cleaning of the
  /// polygons and the margin of Containment::kOutside.
  double rounding_slack() const;

  /// Whether z is in C (see Containment).
  Containment contains(Complex z) const;
  /// Distance from z to C: lower = distance to the outer polygon, upper = distance to the inner
  /// polygon (+∞ when it is empty). 0 inside.
  Bounds distance(Complex z) const;
  /// The values of t with point + t·direction in C (direction ≠ 0, not normalized).
  IntervalBounds line_interval(Complex point, Complex direction) const;
  /// The same, restricted to the ray t ≥ 0.
  IntervalBounds ray_interval(Complex origin, Complex direction) const;
  /// The real values x ≤ 0 with x ∈ C: [min, max] of C ∩ (−∞, 0] (the critical part of the real
  /// axis in a Nyquist diagram: −1/k ∈ C for the gains k with −1/k in the interval).
  IntervalBounds negative_real_axis() const;
  /// Area: lower = area of the inner polygon, upper = area of the outer polygon.
  Bounds area() const;
  /// max_{z∈C} |z| (the numerical radius when C is a numerical range): lower = max |z| over the
  /// inner vertices (0 when there are none), upper = max |z| over the outer vertices.
  Bounds numerical_radius() const;

  /// c·C = {c·z : z ∈ C}: h_{cC}(θ) = |c|·h_C(θ − arg c). c = 0 gives {0}. Throws
  /// std::invalid_argument for a non-finite c.
  ConvexSet scaled(Complex c) const;

  friend ConvexSet convex_hull(std::span<const ConvexSet> sets);
  friend ConvexSet intersection(std::span<const ConvexSet> sets);
  friend ConvexSet minkowski_sum(const ConvexSet& a, const ConvexSet& b);
  friend RefinedSet refine_support(const std::function<SupportFace(double)>& face,
                                   const RefinementOptions& options);

 private:
  // From samples already checked (or computed) to be those of a convex set.
  static ConvexSet build_from_samples(std::vector<SupportSample> samples);
  // From an inner and an outer vertex set (any order; hulls are taken), computed from sets of
  // magnitude up to input_scale (their rounding sets the resolution when the result is smaller).
  static ConvexSet build_from_polygons(std::vector<Complex> inner, std::vector<Complex> outer,
                                       double input_scale);

  std::vector<Complex> inner_;
  std::vector<Complex> outer_;
  std::vector<SupportSample> samples_;
  double scale_ = 0.0;  // max |z| over the vertices of both polygons
  double gap_ = -1.0;   // the Hausdorff gap when known at construction, else < 0
};

/// Result of refine_support().
struct RefinedSet {
  enum class Status {
    kConverged,     ///< gap ≤ tolerance
    kNotConverged,  ///< RefinementOptions::max_angles reached first (or an interval too narrow
                    ///< to split in doubles); set is still a certified pair, only looser
  };
  Status status = Status::kConverged;
  ConvexSet set;           ///< with its samples
  double gap = 0.0;        ///< set.hausdorff_gap()
  double tolerance = 0.0;  ///< relative_tolerance·max(r, tiny), with the final r
  int evaluations = 0;     ///< calls of the face function (= samples)
};

/// Adaptive sampling of a support function (Johnson 1978, with the sandwich refinement of Rote
/// 1992): face(θ) must return the exact face of a compact convex set at θ (see SupportFace).
/// Starting from RefinementOptions::initial_angles equally spaced angles, the interval
/// (θ_k, θ_{k+1}) with the largest local gap — the distance from the corner c_k of the tangent
/// lines at θ_k and θ_{k+1} to the chord from the last end of the face at θ_k to the first end
/// of the face at θ_{k+1} — is split (SplitRule), until the largest local gap, which equals the
/// Hausdorff distance between the inner and the outer polygon, is within the tolerance or
/// max_angles faces were evaluated. Throws std::invalid_argument for bad options (initial_angles
/// < 3, max_angles < initial_angles, relative_tolerance not positive and finite) and when face
/// returns a non-finite value.
RefinedSet refine_support(const std::function<SupportFace(double)>& face,
                          const RefinementOptions& options = {});

/// Convex hull of the union of several sets: its support function is the largest of theirs. The
/// inner polygon is the hull of the inner polygons, the outer one the hull of the outer polygons.
/// Certainly empty sets are skipped; no sets give the empty set.
ConvexSet convex_hull(std::span<const ConvexSet> sets);
ConvexSet convex_hull(const ConvexSet& a, const ConvexSet& b);

/// Intersection of several sets (at least one). Its support function is at most the smallest of
/// theirs (in general less: the minimum of support functions is not a support function), so the
/// result is built from polygons: outer = the intersection of the outer polygons (contains the
/// exact intersection), inner = the intersection of the inner polygons (every point of it is in
/// every set). The inner polygon may be empty while the outer one is not (the sets may or may not
/// meet). Throws std::invalid_argument for an empty span.
ConvexSet intersection(std::span<const ConvexSet> sets);
ConvexSet intersection(const ConvexSet& a, const ConvexSet& b);

/// Minkowski sum A + B = {a + b}: h_{A+B} = h_A + h_B. inner = inner(A) + inner(B), outer =
/// outer(A) + outer(B) (polygon sums, merged by edge direction). Empty if either set is.
ConvexSet minkowski_sum(const ConvexSet& a, const ConvexSet& b);

}  // namespace ambra::geometry
