#pragma once

#include "ambra/lti/state_space.hpp"

namespace ambra::lti {

/// Options of hinf_norm().
struct HinfNormOptions {
  double relative_tolerance = 1e-10;  ///< stop when (upper - lower) ≤ tol · lower
  int max_iterations = 100;

  /// Throws std::invalid_argument naming the field: relative_tolerance in [1e-15, 1] (below the
  /// rounding of the bisection it could never be met), max_iterations in [1, 10⁴].
  void validate() const;
};

/// Result of hinf_norm().
struct HinfNorm {
  enum class Status {
    kOk,           ///< value within relative_tolerance of ‖G‖∞
    kUnstable,     ///< A has a pole with Re λ ≥ -imaginary_axis_band(A) (poles_zeros.hpp: on
                   ///< the axis to working precision, or right of it): the norm is infinite /
                   ///< undefined, value is +∞
    kNotConverged  ///< max_iterations reached; value is the best lower bound
  };
  Status status = Status::kOk;
  double value = 0.0;                 ///< ‖G‖∞ = sup_ω σ_max(G(jω))
  double peak_frequency_rad_s = 0.0;  ///< ω where the supremum is attained; a supremum
                                      ///< approached as ω → ∞ (σ_max(D)) gives
                                      ///< std::numeric_limits<double>::max()
  int iterations = 0;
};

/// H∞ norm of a stable continuous-time system by the quadratically convergent level-set method of
/// Boyd–Balakrishnan (1990) and Bruinsma–Steinbuch (1990): for a level γ > σ_max(D) the
/// Hamiltonian
///   H(γ) = [A - B R⁻¹ Dᵀ C        -γ B R⁻¹ Bᵀ      ]
///          [γ Cᵀ S⁻¹ C          -(A - B R⁻¹ Dᵀ C)ᵀ ],  R = DᵀD - γ²I, S = DDᵀ - γ²I,
/// has an eigenvalue jω exactly when γ is a singular value of G(jω). Starting from the lower
/// bound max(σ_max(D), σ_max(G(0)), σ_max(G(jω_p))) at the poles' frequencies, each step takes
/// the midpoints of the imaginary-axis intervals and raises the lower bound to the largest σ_max
/// there, until no imaginary eigenvalue remains at γ(1 + tol). Because rounding can push a pair
/// of nearly coalesced crossings off the axis, the midpoints between the imaginary parts of all
/// eigenvalues are tried too; the iteration stops when no tried frequency exceeds γ(1 + tol).
/// The system is balanced (diagonal state scaling) first; σ_max is evaluated by
/// HessenbergRealization, so the value is as accurate as that evaluation (about ε·κ, κ the
/// condition number of jωI - A at the peak). Throws std::invalid_argument for
/// relative_tolerance ≤ 0 or max_iterations < 1.
HinfNorm hinf_norm(const StateSpace& sys, const HinfNormOptions& options = {});

}  // namespace ambra::lti
