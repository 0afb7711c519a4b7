#pragma once

#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace ambra::geometry {

// Gain sets of the generalized Nyquist diagram of paper 000 (Lantto, Antila, Tommila,
// "Robustness analysis of AMB suspension", section "New generalized Nyquist diagram", eqs. 1-3,
// and section 3 for the matrices K_B and K_S).
//
// An uncertain gain matrix K (n×n, invertible) multiplies the nominal loop L0. For an eigenpair
// K L0 x = λ x, multiplying by xᴴK⁻¹ gives xᴴL0x = λ·xᴴK⁻¹x (eq. 2), so
//
//   λ = (xᴴL0x / xᴴx) · (xᴴx / xᴴK⁻¹x) ∈ φ(K)·W(L0),
//
// W(L0) the numerical range ("eigenvalue region") and φ(K) = {xᴴx/xᴴK⁻¹x} the gain set (eq. 3).
// This module works with the inverse gain set V = ∪_K W(K⁻¹), φ(K) = {1/v : v ∈ V}: the
// critical point −1 is an eigenvalue of some K L0 only if a = −v for some a ∈ W(L0), v ∈ V, i.e.
//
//   −1 ∈ φ(K)·W(L0)  ⇔  W(L0) ∩ (−V) ≠ ∅,
//
// which stays meaningful when 0 ∈ V (φ unbounded). With V replaced by its convex hull (the
// conservative step the paper takes for K_S) both sets are convex and compact, and they are
// disjoint iff a line separates them: iff h_W(θ) + h_V(θ) < 0 for some θ, where
// h_C(θ) = max_{z∈C} Re(e^{-iθ} z) is the support function. Everything here is therefore a
// support function that can be evaluated exactly at any angle.

/// A closed real interval [lower, upper].
struct RealInterval {
  double lower = 0.0;
  double upper = 0.0;
};

/// The convex hull of the inverse gain set V = ∪_K W(K⁻¹) ⊂ ℂ of an uncertainty class of gain
/// matrices K (paper 000, eq. 3: the gain set is φ(K) = {1/v : v ∈ V}), held as the hull of a
/// finite list of points, circular arcs centred on the origin and numerical ranges W(M) of
/// matrices M = K_i⁻¹, so that its support function h_V(θ) = max_{v∈V} Re(e^{-iθ} v) is exact
/// (to rounding) at every angle. A value type: copy freely. Default-constructed, it is the
/// nominal gain K = I, V = {1}.
///
/// The reports (phase_limit_rad(), magnitude_range(), real_interval()) describe the gain set of
/// the hull, φ̂ = {1/v : v ∈ conv V} ⊇ φ(K), the set the separation test uses. Each factory
/// documents where conv V is larger than V and whether that changes a reported number.
class InverseGainSet {
 public:
  /// The nominal gain K = I: V = φ = {1}.
  InverseGainSet();

  /// Class 1 (paper 000, section "New generalized Nyquist diagram"): K = diag(k_i), any number
  /// of channels, each k_i real in [c, d], 0 < c ≤ d. W(K⁻¹) = [min 1/k_i, max 1/k_i], so
  /// V = [1/d, 1/c] (already convex, exact) and φ = [c, d], the paper's statement. Throws
  /// std::invalid_argument unless 0 < c ≤ d < ∞.
  static InverseGainSet diagonal_real(double c, double d);

  /// Class 2: K = diag(k_i), k_i = |k_i| e^{jφ_i} with |k_i| ∈ [c, d] and the phase error
  /// φ_i ∈ [phase_min_rad, phase_max_rad] [rad] (a lag is negative; the paper's ±ψ is
  /// [−ψ, ψ]), −π/2 < phase_min_rad ≤ phase_max_rad < π/2. Each 1/k_i lies in the annular sector
  /// A = {ρ e^{−jφ} : ρ ∈ [1/d, 1/c], φ ∈ [phase_min, phase_max]}; W of the normal matrix K⁻¹ is
  /// the convex hull of its eigenvalues, so V = conv A: the outer arc of radius 1/c, the two
  /// radial edges and the chord between the inner corners (1/d)e^{−jφ_min}, (1/d)e^{−jφ_max}.
  /// For n ≥ 2 channels that is V exactly (Fenchel-Bunt: every point of the hull of a connected
  /// plane set is on a segment between two of its points); for n = 1, V = A and the hull adds
  /// the region between the inner arc and the chord. Gain-set facts: the largest phase is
  /// max(|phase_min|, |phase_max|), the paper's statement "the maximum phase of the elements of
  /// φ(K) equals the maximum phase of the diagonal elements"; but the magnitudes of φ reach
  /// d / cos((phase_max − phase_min)/2) > d (n ≥ 2: K = diag(d e^{jφ_max}, d e^{jφ_min}),
  /// x = (1, 1)). Throws std::invalid_argument on c, d as diagonal_real() and unless
  /// −π/2 < phase_min_rad ≤ phase_max_rad < π/2.
  static InverseGainSet diagonal_with_phase(double c, double d, double phase_min_rad,
                                            double phase_max_rad);

  /// Class 3: real 2×2 blocks K = [[k11, k12], [k21, k22]] with k11, k22 ∈ [c, d] and
  /// |k12|, |k21| ≤ k·min(k11, k22) (cross-coupling ratio k relative to the smaller diagonal
  /// element, the paper's wording), 0 < c ≤ d, 0 ≤ k < 1.
  ///
  /// W(K⁻¹) of a real 2×2 K is the ellipse with centre tr(K⁻¹)/2, real semi-axis
  /// ½√((k11 − k22)² + (k12 + k21)²)/det K and imaginary semi-axis |k12 − k21|/(2 det K). The hull
  /// of V is exactly the hull of the six ellipses of the corners (k11, k22) ∈ {(c, c), (c, d),
  /// (d, d)}, (k12, k21) ∈ {(L, L), (L, −L)}, L = k·min(k11, k22) (a proof, not a sampling; it
  /// is written out in gain_set.cpp and checked in the tests on a 9⁴ grid and random blocks): for
  /// fixed (k11, k22) the support at angle θ is a convex function of (k12, k21) over a positive
  /// bilinear one, quasi-convex in each of k12, k21, hence maximal at a vertex of the coupling
  /// square; it is homogeneous of degree −1 in K, so the maximum over (k11, k22) lies on the edge
  /// min(k11, k22) = c (positive values) or max(k11, k22) = d (negative values), and quasi-
  /// convexity along those edges puts it at an end. The largest phase of φ is exactly arctan(k)
  /// (15 % → 8.53°, the paper's claim), attained
  /// only with k11 = k22 and a skew coupling k12 = −k21 = ±k·k11 (K a scaled rotation): tan of
  /// the largest phase of W(K⁻¹) is |k12 − k21| / √(4 k11 k22 − (k12 + k21)²) ≤
  /// k·min(k11, k22)/√(k11 k22). A bound relative to the larger diagonal element would give
  /// arctan(k·√(d/c)) instead. The gain magnitudes are exactly [c(1 − k), d(1 + k)], the
  /// eigenvalues of the symmetric corners c[[1, k], [k, 1]] and d[[1, k], [k, 1]]: every allowed
  /// K has σ_min(K) ≥ min(k11, k22)(1 − k) (Weyl), so |v| ≤ ‖K⁻¹‖ ≤ 1/(c(1 − k)); and the least
  /// real part over the six corner ellipses is 1/(d(1 + k)), attained on the real axis. conv V
  /// adds to V regions between the ellipses, but no reported number changes. Throws
  /// std::invalid_argument unless 0 < c ≤ d < ∞ and 0 ≤ k < 1.
  static InverseGainSet real_coupled_block(double c, double d, double k);

  /// Class 4: K = blockdiag(K_1, …, K_m), K_j from the set of blocks[j], varying independently
  /// (any permutation of the channels changes nothing: W is invariant under unitary similarity,
  /// so the paper's K_B, coupled at (1,3) and (2,4), is blockdiag of two 2×2 blocks). W of a
  /// block-diagonal matrix is the hull of the blocks' W, so conv V = conv ∪_j conv V_j. Throws
  /// std::invalid_argument when blocks is empty.
  static InverseGainSet block_diagonal(std::span<const InverseGainSet> blocks);

  /// Class 5: a finite list of gain matrices K_i (each n×n, the same n, complex or real): V is
  /// the hull of ∪_i W(K_i⁻¹), with h_{W(M)}(θ) = λ_max((e^{-iθ}M + e^{iθ}Mᴴ)/2) exact per
  /// angle. Exact for the listed matrices only: a continuum of gains is covered only where the
  /// union's hull is attained at listed ones (true for the corners of classes 1 and 3, not in
  /// general). Throws std::invalid_argument when the list is empty, a matrix is empty, not
  /// square, of another size than the first, not finite, or singular to working precision
  /// (σ_min ≤ 1e-12·σ_max).
  static InverseGainSet from_gain_matrices(std::span<const Eigen::MatrixXcd> gains);
  /// Real overload of from_gain_matrices().
  static InverseGainSet from_gain_matrices(std::span<const Eigen::MatrixXd> gains);

  /// Class 6: the set of the scaled gains s·K, s > 0: V/s, φ·s; h_{V/s}(θ) = h_V(θ)/s. Throws
  /// std::invalid_argument unless s is positive and finite.
  InverseGainSet scaled(double s) const;

  /// h_V(θ) = max_{v ∈ conv V} Re(e^{-iθ} v), θ [rad] any finite angle. Throws
  /// std::invalid_argument when θ is not finite.
  double support(double theta) const;
  /// A point v of conv V with Re(e^{-iθ} v) = support(θ) (a boundary point; one of them where
  /// the boundary has an edge normal to e^{iθ}). Throws as support().
  std::complex<double> support_point(double theta) const;
  /// support_point() at θ_k = 2πk/points, k = 0..points−1: a counter-clockwise polygon inscribed
  /// in conv V, for plots. Throws std::invalid_argument unless points ≥ 3.
  std::vector<std::complex<double>> boundary(int points) const;
  /// 1/v for the points of boundary(): points on the boundary of φ̂ = 1/conv V (inversion maps
  /// boundary to boundary; the segments between them are not the image curves). Throws
  /// std::invalid_argument unless points ≥ 3, and when conv V contains the origin (φ unbounded).
  std::vector<std::complex<double>> gain_boundary(int points) const;

  /// Whether 0 ∈ conv V (boundary included): then some allowed gain is unbounded and the
  /// reports below are +∞ or π.
  bool contains_origin() const;
  /// max |arg b| over b ∈ φ̂ [rad], in [0, π]: 0 for a positive real set, π when conv V meets
  /// the negative real axis or contains the origin. Computed from the two tangents from the
  /// origin, the zeros of h_V found by bisection to rounding (exact 0 for real sets).
  double phase_limit_rad() const;
  /// [min |b|, max |b|] over b ∈ φ̂: [1/max_{v} |v|, 1/min_{v} |v|] over conv V, upper = +∞ when
  /// conv V contains the origin. max |v| = max_θ h_V(θ), min |v| = −min_θ h_V(θ), each found by a
  /// 1440-angle scan refined by golden-section search (to ~1e-13 relative; exact for real sets).
  RealInterval magnitude_range() const;
  /// φ̂ = [1/v_max, 1/v_min] when conv V = [v_min, v_max] is a real interval not containing 0
  /// (all points real, all matrices Hermitian); std::nullopt otherwise.
  std::optional<RealInterval> real_interval() const;

 private:
  struct Arc {  // {radius·e^{jα} : α ∈ [lower_rad, upper_rad]}, upper − lower < π
    double radius = 0.0;
    double lower_rad = 0.0;
    double upper_rad = 0.0;
  };
  struct Inverse {  // M = K⁻¹
    Eigen::MatrixXcd matrix;
    bool hermitian = false;  // then W(M) = [λ_min, λ_max] is real
  };

  bool is_real() const;
  RealInterval real_extent() const;  // [v_min, v_max] of a real set
  double min_support() const;        // ≈ min_θ h_V(θ), an attained value

  std::vector<std::complex<double>> points_;
  std::vector<Arc> arcs_;
  std::vector<Inverse> inverses_;
};

/// min over θ_k = 2πk/angles, k = 0..angles−1, of h_W(θ_k) + h_V(θ_k), W the convex compact set
/// whose support function is region_support (e.g. W(L0), h(θ) = λ_max((e^{-iθ}L0 + e^{iθ}L0ᴴ)/2))
/// and V the inverse gain set v. A negative value certifies −1 ∉ φ·W (a separating line at that
/// angle); a nonnegative one proves nothing (conv V ⊇ V, and the angles are sampled). The exact
/// minimum over all θ is −dist(W, −conv V) when the sets are disjoint (the penetration depth of 0
/// in W + conv V otherwise); the sampled minimum is not below it and exceeds it by at most (R_W +
/// R_V)·π/angles, R the largest modulus of each set. Throws std::invalid_argument unless angles ≥
/// 1, or when region_support returns a non-finite value.
double separation(const std::function<double(double)>& region_support, const InverseGainSet& v,
                  int angles);

/// Result of separation_scale_range(): the open interval (lower, upper) of scale factors s of
/// the gain (s·K, inverse set V/s) for which separation() certifies −1 ∉ s·φ·W.
struct ScaleRange {
  enum class Status {
    kInterval,      ///< s0 is certified; (lower, upper) is the certified interval around it
    kNotSeparated,  ///< s0 is not certified at the sampled angles; lower = upper = 0
  };
  Status status = Status::kNotSeparated;
  double lower = 0.0;  ///< 0 when every smaller s > 0 is certified
  double upper = 0.0;  ///< +∞ when every larger s is certified
};

/// The connected interval of scale factors s > 0 around s0 for which h_W(θ_k) + h_V(θ_k)/s < 0
/// at some sampled angle θ_k = 2πk/angles, i.e. separation() certifies s·K (the gain margins
/// k_lo, k_hi of the family s·K at one frequency). Per angle, with a = h_W(θ), b = h_V(θ), the
/// condition a + b/s < 0 holds for
///   a < 0, b > 0: s > b/(−a);    a < 0, b ≤ 0: every s;
///   a > 0, b < 0: s < (−b)/a;    a = 0, b < 0: every s;    a ≥ 0, b ≥ 0: no s.
/// The union over the angles is (0, H) ∪ (L, ∞), L the least lower bound and H the largest upper
/// bound (everything when L < H); fewer angles only shrink it (conservative). Throws
/// std::invalid_argument unless angles ≥ 1 and s0 is positive and finite, or when
/// region_support returns a non-finite value.
ScaleRange separation_scale_range(const std::function<double(double)>& region_support,
                                  const InverseGainSet& v, int angles, double s0 = 1.0);

/// The corner matrices of a real diagonal gain K = diag(k_0, …, k_{n−1}), k_i ∈ channel_ranges[i],
/// where the channels of each group of shared_groups share one value (paper 000, section 3: the
/// sensor gains K_S in [0.9, 1.1] with k11 = k33, k22 = k44 are channel_ranges = 4 × [0.9, 1.1],
/// shared_groups = {{0, 2}, {1, 3}}: 4 corners). Channels in no group vary on their own. Each
/// group or free channel whose interval has lower < upper doubles the count; the corners are
/// ordered by binary counting, the group or free channel with the smallest first channel as the
/// least significant digit, lower bound before upper. Expressions linear in K (the Rayleigh
/// quotient xᴴ A K B x / xᴴx of the paper's region φ(G_C K_S G_R G_B)) attain the hull of their
/// values over the box at these corners. Returns n×n diagonal matrices. Throws
/// std::invalid_argument when channel_ranges is empty, an interval is not finite or has
/// lower > upper, a channel index is out of range or in two groups, a group is empty, the channels
/// of a group have different intervals, or there would be more than 2^16 corners (16 free
/// parameters).
std::vector<Eigen::MatrixXd> corner_gain_matrices(
    std::span<const RealInterval> channel_ranges,
    const std::vector<std::vector<int>>& shared_groups);

}  // namespace ambra::geometry
