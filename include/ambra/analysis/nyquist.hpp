#pragma once

#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <span>
#include <vector>

#include "ambra/lti/state_space.hpp"

namespace ambra::analysis {

/// The open loop L(s), m×m, evaluated at a point s of the complex plane.
using LoopFunction = std::function<Eigen::MatrixXcd(std::complex<double>)>;

/// Options of evaluate_nyquist_criterion().
struct NyquistOptions {
  /// Range [rad/s] of the dense, pole-aware base grid on the imaginary axis; 0 picks each end
  /// automatically (lti::default_frequency_range() of the open-loop poles). The contour itself
  /// always runs from the indentation at s = 0 (or ω = 0) up to a radius that encloses every
  /// pole and zero of det(I + L): sparse log grids (10 points per decade) cover what lies
  /// outside this range.
  double omega_min_rad_s = 0.0;
  double omega_max_rad_s = 0.0;
  /// Log-spaced points of the base grid over [omega_min, omega_max]; lightly damped poles
  /// (|ζ| < 0.3) add 41 points each (lti::pole_aware_grid()).
  int base_points = 2000;
  /// Adaptive refinement: a step of the contour is bisected until the change of arg det(I + L)
  /// across it is below this [rad] and |det(I + L)| changes by less than max_magnitude_ratio.
  /// Must lie in (0, π): the winding sums principal values of the steps.
  double max_phase_step_rad = 0.3;
  double max_magnitude_ratio = 10.0;  ///< > 1
  /// Bisection depth per base step. 50 halvings take a base step of the default grid below the
  /// rounding resolution of ω, i.e. refinement stops only where it cannot go further.
  int max_refinements = 50;
  /// Evaluations of L in all (a guard against a loop that never resolves).
  int max_evaluations = 1'000'000;
  /// An open-loop pole p lies on the imaginary axis when |Re p| ≤ axis_pole_tolerance·|p|, or
  /// at the origin when |p| ≤ axis_pole_tolerance·max|p| (the eigenvalues of a k-fold
  /// integrator scatter over about ε^(1/k)·‖A‖, 1.5e-8 relative for a double one).
  double axis_pole_tolerance = 1e-6;
  /// Radius of the half-circle indentation to the right of each group of axis poles centred at
  /// jω_c: indentation_radius_rel·max(|ω_c|, ω_small), where ω_small is the smallest nonzero
  /// pole magnitude (1 rad/s when there is none), but at least four times the spread of the
  /// group about jω_c and 1e-9·max|p| (so that L is evaluated far from its poles compared with
  /// their rounding).
  double indentation_radius_rel = 1e-6;
  /// det(I + L) counts as zero, i.e. a closed-loop pole lies on the contour, where
  ///   ρ(s) = min_i |1 + λ_i(s)| / (1 + |λ_i(s)|) ≤ det_zero_tolerance,
  /// λ_i(s) being the characteristic loci (eigenvalues of L(s); for SISO ρ = |1 + L|/(1 + |L|)).
  /// ρ ∈ [0, 1] is the relative distance of the nearest locus from -1: it does not depend on the
  /// scaling of L, stays of order one near the open-loop poles (where one locus is huge) and is
  /// rounding-small, ~1e-16 times the loci's condition, at an exact closed-loop pole. The
  /// tolerance also sets how close to the axis a closed-loop pole may come: one at a relative
  /// distance well above it is resolved by the refinement.
  double det_zero_tolerance = 1e-10;
  /// The loop is real, L(s̄) = conj L(s), and the poles come in conjugate pairs: only the upper
  /// half of the contour is evaluated and the lower half is its mirror image (half the cost).
  /// Otherwise (the default, right for any complex loop function) the whole contour is
  /// evaluated. The lti::StateSpace overload always uses the symmetry.
  bool real_system = false;

  /// Throws std::invalid_argument naming the field: frequencies finite and ≥ 0, base_points in
  /// [2, 10⁷], max_phase_step_rad in (0, π), max_magnitude_ratio finite and > 1, refinements and
  /// evaluations within their ranges, the tolerances in their documented intervals.
  void validate() const;
};

enum class NyquistStatus {
  kOk,                    ///< the encirclements were resolved; the counts hold
  kClosedLoopPoleOnAxis,  ///< det(I + L) is zero on the contour (within det_zero_tolerance)
  kNotWellPosed,          ///< det(I + L(∞)) = 0: the closed loop (I + L)⁻¹ is improper
  /// The winding could not be resolved: a step still too coarse after refinement (a pole of L
  /// on the contour that is not among the given poles, or the evaluation budget spent), a
  /// non-finite L, det(I + L) not settling to a constant as |s| → ∞ (an improper L), or
  /// P − N < 0 (the given poles are not those of L).
  kNotResolved,
};

/// Result of evaluate_nyquist_criterion(). The counts (encirclements, closed-loop poles,
/// stability) are meaningful when status is kOk; closed_loop_stable is false otherwise.
struct NyquistResult {
  NyquistStatus status = NyquistStatus::kOk;
  /// P: open-loop poles in the open right half plane, those inside an indentation excepted.
  int open_loop_rhp_poles = 0;
  /// Open-loop poles on the imaginary axis (inside an indentation, excluded from the contour).
  int open_loop_axis_poles = 0;
  /// (1/2π) Σ arg(det_{k+1}/det_k) over the closed contour: an integer up to rounding.
  double winding_number_ccw = 0.0;
  /// N: anticlockwise encirclements of the origin by det(I + L(s)), the rounded winding.
  int encirclements_ccw = 0;
  /// Z = P − N: closed-loop poles in the open right half plane.
  int closed_loop_rhp_poles = 0;
  bool closed_loop_stable = false;  ///< status kOk and Z = 0
  /// min ρ(s) over the evaluated contour (see NyquistOptions::det_zero_tolerance): how close
  /// the closed loop came to a pole on the contour.
  double min_relative_det = 0.0;
  /// Radius R [rad/s] of the closing half circle; the contour runs up the axis from -jR to jR.
  double contour_radius_rad_s = 0.0;
  /// Steps of the final contour whose change of arg det still exceeds max_phase_step_rad.
  int unresolved_steps = 0;
  /// The evaluated closed contour in the order traversed (clockwise: from -jR up the axis,
  /// around the indentations, to jR, then the half circle back towards -jR; the first point is
  /// not repeated at the end), with ω = Im s and det(I + L(s)) at each point, for plots. With
  /// real_system the lower half is the mirror image of the evaluated upper half.
  std::vector<std::complex<double>> contour;
  std::vector<double> omega_rad_s;
  std::vector<std::complex<double>> det_values;
  int evaluations = 0;  ///< calls of the loop function
};

/// Generalized Nyquist stability criterion (MacFarlane and Postlethwaite, Int. J. Control 25,
/// 1977; Maciejowski, Multivariable Feedback Design, 1989, §2.9). For the square open loop L
/// under negative feedback, closed loop (I + L)⁻¹, with P open-loop poles in the open right half
/// plane, the closed loop has
///   Z = P − N
/// poles there, N being the anticlockwise encirclements of the origin by det(I + L(s)) as s
/// traverses the Nyquist D-contour clockwise: up the imaginary axis, indented to the right
/// around the open-loop poles on it (s = 0 included), and closed by a large half circle in the
/// right half plane. det(I + L) = Π_i (1 + λ_i(s)), so N is also the total number of
/// anticlockwise encirclements of -1 by the characteristic loci λ_i. The argument principle gives
/// it from det(I + L) = det(I + D)·φ_cl/φ_ol for a realization with characteristic polynomials
/// φ_ol, φ_cl; both count uncontrollable and unobservable modes alike, so Z counts every
/// closed-loop eigenvalue in the right half plane as long as `open_loop_poles` are all the
/// eigenvalues of the realization.
///
/// The winding is accumulated as Σ arg(det_{k+1}/det_k) over a pole-aware frequency grid
/// refined by bisection until every step is below max_phase_step_rad (no phase unwrapping).
/// The half circle has radius R ≥ max(10·max|p|, omega_max), increased by decades (up to 12) until
/// det(I + L) is constant on it to 1e-2 relative: then every pole and zero of det(I + L) lies
/// inside and the half circle at infinity adds nothing. L must therefore be proper. Closed-loop
/// poles inside an indentation (within about indentation_radius_rel of an open-loop axis pole) are
/// not counted.
///
/// `loop` evaluates L(s) (the fast path: a block-by-block product needs no realization);
/// `open_loop_poles` are its poles, with multiplicity. Throws std::invalid_argument for an
/// empty function, a pole that is not finite, poles not closed under conjugation when
/// real_system is set, a non-square or empty L or one whose size changes, or bad options.
NyquistResult evaluate_nyquist_criterion(const LoopFunction& loop,
                                         std::span<const std::complex<double>> open_loop_poles,
                                         const NyquistOptions& options = {});

/// The criterion for a state-space loop: poles from lti::poles(), L(s) by
/// lti::HessenbergRealization of the diagonally balanced realization (exact, powers of two: a
/// badly scaled companion form would otherwise have its pole-proximity test swallow the
/// indentations), the conjugate symmetry of a real system used (real_system is set whatever
/// `options` says). det(I + D) = 0 gives kNotWellPosed without evaluating the
/// contour. Throws std::invalid_argument for a non-square or empty loop.
NyquistResult evaluate_nyquist_criterion(const lti::StateSpace& loop,
                                         const NyquistOptions& options = {});

}  // namespace ambra::analysis
