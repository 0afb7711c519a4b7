#pragma once

#include <Eigen/Dense>

#include "ambra/geometry/convex_set.hpp"

namespace ambra::geometry {

// The numerical range (field of values) of a complex square matrix A (n×n),
//
//   W(A) = { xᴴAx / xᴴx : x ∈ ℂⁿ, x ≠ 0 },
//
// the "eigenvalue region" φ(A) of Lantto, Antila and Tommila (paper 000, eq. 3 and Figure 3): a
// compact convex set (Toeplitz–Hausdorff) containing the eigenvalues, equal to their convex hull
// when A is normal. Its support function is the largest eigenvalue of the Hermitian part of a
// rotation of A,
//
//   h(θ) = max_{z∈W(A)} Re(e^{-iθ} z) = λ_max(H(θ)),   H(θ) = (e^{-iθ}A + e^{iθ}Aᴴ)/2,
//
// attained at z = xᴴAx for a unit eigenvector x of λ_max(H(θ)) (Johnson 1978). References:
// C. R. Johnson, "Numerical determination of the field of values of a general complex matrix",
// SIAM J. Numer. Anal. 15(3):595-602, 1978; R. A. Horn, C. R. Johnson, "Topics in Matrix
// Analysis", Cambridge 1991, ch. 1 (§1.3: 2×2 matrices; §1.2: normal matrices).

/// Options of numerical_range() and numerical_range_isotropic().
struct NumericalRangeOptions {
  /// Of the adaptive sampling of h(θ) (and of the 2×2 ellipses), see refine_support().
  RefinementOptions refinement;
  /// Recognize the structures whose numerical range has a closed form (1×1, Hermitian, normal,
  /// 2×2, isotropic); false always samples h(θ) adaptively (for comparisons and tests).
  bool exploit_structure = true;
  /// A structure is taken as exact when A departs from it by at most structure_tolerance·‖A‖_F:
  /// ‖A − Aᴴ‖_F/2 (Hermitian), ‖N‖_F of the strictly upper triangular part of the Schur form
  /// (normal), the distance to the isotropic form of is_isotropic(). W(A) then moves by at most
  /// that departure (Hausdorff distance; twice it for the Hermitian case): 1e-12 is a few
  /// thousand roundings of ‖A‖ and six orders below the default refinement tolerance.
  double structure_tolerance = 1e-12;

  /// Throws std::invalid_argument naming the field: refinement.validate(), structure_tolerance
  /// finite and in [0, 1).
  void validate() const;
};

/// W(A), certified: set.inner() ⊂ W(A) ⊂ set.outer() (to rounding).
struct NumericalRange {
  enum class Status {
    kConverged,     ///< gap ≤ tolerance (always for the closed forms)
    kNotConverged,  ///< RefinementOptions::max_angles reached first: still certified, looser
    kFixedAngles,   ///< numerical_range_fixed_angles(): no tolerance was asked for
  };
  /// How W(A) was found.
  enum class Method {
    kPoint,        ///< 1×1: {a₁₁}
    kHermitian,    ///< [λ_min, λ_max] on the real axis
    kNormal,       ///< convex hull of the eigenvalues (exact polygon)
    kEllipse,      ///< 2×2: the ellipse of numerical_range_ellipse()
    kIsotropic,    ///< hull of W(P + iQ) and W(P − iQ), see numerical_range_isotropic()
    kAdaptive,     ///< adaptive sampling of h(θ)
    kFixedAngles,  ///< the paper's fixed directions
  };
  Status status = Status::kConverged;
  Method method = Method::kPoint;
  /// With its samples (angle, λ_max, boundary points) for every sampled method.
  ConvexSet set;
  double gap = 0.0;        ///< set.hausdorff_gap(): 0 for the exact polygons
  double tolerance = 0.0;  ///< relative_tolerance·max(max|z|, tiny); 0 for kFixedAngles
  int evaluations = 0;  ///< faces computed (H(θ) eigenproblems or ellipse faces); 0 for polygons
};

/// W(A) for a complex n×n matrix A (n ≥ 1). With exploit_structure: a point for n = 1; the
/// segment [λ_min(A), λ_max(A)] for Hermitian A; the convex hull of the eigenvalues for normal A
/// (Horn & Johnson, Topics, §1.2); the ellipse of numerical_range_ellipse() for n = 2; the split of
/// numerical_range_isotropic() when is_isotropic(A); otherwise (and always without
/// exploit_structure) refine_support() on the faces of W(A): at angle θ the eigenpairs of H(θ),
/// with the boundary point xᴴAx of the top eigenvector. Where λ_max(H(θ)) is repeated (to
/// 1e-12·‖A‖_F) the face is a segment, xᴴAx is not unique, and both its ends are taken: the
/// extreme eigenvectors y of the compression Vᴴ K(θ) V of the skew part K(θ) = (e^{-iθ}A −
/// e^{iθ}Aᴴ)/(2i) to the eigenspace V, which order the face along its tangent; straight pieces
/// of the boundary are then exact. The boundary point of a unit x is computed as xᴴ(A + Aᴴ)x/2 +
/// i·xᴴ(A − Aᴴ)x/(2i), both real. Throws std::invalid_argument when A is empty, not square or not
/// finite, or the options are bad (see refine_support()); std::runtime_error if an eigenvalue
/// iteration fails.
NumericalRange numerical_range(const Eigen::MatrixXcd& a,
                               const NumericalRangeOptions& options = {});

/// The paper's construction (paper 000, Figure 3), for comparisons and benchmarks: at the angles
/// α_j = −90° + j·180°/angles, j = 0..angles−1, the smallest and largest eigenvalues a, b of P =
/// (e^{-iα}A + e^{iα}Aᴴ)/2 give the tangent lines in the directions α + 180° and α, and their
/// eigenvectors the boundary points: 2·angles samples, no refinement, no special cases. The
/// default 20 angles are the paper's. Throws std::invalid_argument when A is empty, not square
/// or not finite, or angles < 2; std::runtime_error if an eigenvalue iteration fails.
NumericalRange numerical_range_fixed_angles(const Eigen::MatrixXcd& a, int angles = 20);

/// W(A) of a 2×2 matrix in closed form (Horn & Johnson, Topics, §1.3, the elliptical range
/// theorem): the ellipse with foci λ₁, λ₂ (eigenvalues), minor axis |β| and major axis sqrt(|β|² +
/// |λ₁ − λ₂|²), where A = Q[[λ₁, β], [0, λ₂]]Qᴴ is a Schur form, |β|² = tr(AᴴA) − |λ₁|² − |λ₂|²
/// (taken from the Schur form, not from that difference, which cancels for nearly normal A).
/// Returned with semi_axis_a the semi-major axis, along λ₁ − λ₂. Throws std::invalid_argument when
/// A is not finite; std::runtime_error if the Schur iteration fails.
Ellipse numerical_range_ellipse(const Eigen::Matrix2cd& a);

/// Whether A (2m×2m) has the isotropic block form [[P, Q], [−Q, P]] (m×m blocks), common in
/// rotor–bearing loops whose two radial planes are alike (x and y of each bearing, coupled by
/// gyroscopic and cross-coupled terms): whether the distance from A to the nearest matrix of that
/// form (P = (A₁₁ + A₂₂)/2, Q = (A₁₂ − A₂₁)/2), sqrt(‖A₁₁ − A₂₂‖_F² + ‖A₁₂ + A₂₁‖_F²)/√2, is at
/// most relative_tolerance·‖A‖_F. False for odd sizes. Throws std::invalid_argument when A is
/// empty, not square or not finite, or the tolerance is negative or not finite.
bool is_isotropic(const Eigen::MatrixXcd& a, double relative_tolerance = 1e-12);

/// W(A) for isotropic A = [[P, Q], [−Q, P]] (2m×2m): with the unitary U = [[I, I], [iI, −iI]]/√2,
///
///   Uᴴ A U = blockdiag(P + iQ, P − iQ),
///
/// so W(A) = hull(W(P + iQ) ∪ W(P − iQ)) (unitary invariance and the direct-sum property, Horn &
/// Johnson §1.2), h_A(θ) = max of the two blocks' support functions. For m = 1 that is a segment,
/// for m = 2 the hull of two exact ellipses (numerical_range_ellipse()), refined without any
/// eigenproblem; for m ≥ 3 the two m×m blocks are sampled as in numerical_range(). P and Q are
/// taken from the nearest isotropic matrix, P = (A₁₁ + A₂₂)/2, Q = (A₁₂ − A₂₁)/2. Throws
/// std::invalid_argument as numerical_range(), and when A is not isotropic to
/// NumericalRangeOptions::structure_tolerance.
NumericalRange numerical_range_isotropic(const Eigen::MatrixXcd& a,
                                         const NumericalRangeOptions& options = {});

/// h_W(θ) = λ_max((e^{−iθ}A + e^{iθ}Aᴴ)/2), the support function of the numerical range of a
/// square complex A at angle θ [rad] (C. R. Johnson, "Numerical determination of the field of
/// values of a general complex matrix", SIAM J. Numer. Anal. 15(3), 1978). For isotropic A =
/// [[P, Q], [−Q, P]] (is_isotropic(), an isotropic rotor loop) it is max(h_{W(P+iQ)},
/// h_{W(P−iQ)}) (see numerical_range_isotropic()), for 2×2 blocks in closed form:
/// λ_max of [[a, b], [b̄, d]] is (a + d)/2 + √(((a − d)/2)² + |b|²). Throws
/// std::invalid_argument when A is empty, not square or not finite.
double numerical_range_support(const Eigen::MatrixXcd& a, double theta);

}  // namespace ambra::geometry
