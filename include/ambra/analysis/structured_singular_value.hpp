#pragma once

#include <Eigen/Dense>
#include <limits>
#include <string>
#include <vector>

namespace ambra::analysis {

/// One block of the uncertainty structure 𝚫 = {blockdiag(Δ₁, …, Δ_K)} of the structured singular
/// value (J. Doyle, "Analysis of feedback systems with structured uncertainties", IEE Proc. D
/// 129(6), 1982; A. Packard, J. Doyle, "The complex structured singular value", Automatica 29(1),
/// 1993): a repeated real scalar δI_r (δ ∈ ℝ, the gains of an AMB: K_B's diagonal, K_S with
/// k₁₁ = k₃₃), a repeated complex scalar δI_r (δ ∈ ℂ), or a full complex m×m block.
struct UncertaintyBlock {
  enum class Kind { kRepeatedReal, kRepeatedComplex, kFullComplex };
  Kind kind = Kind::kFullComplex;
  int size = 1;  ///< r of δI_r, or m of an m×m full block
};

/// The blocks in order along the diagonal; their sizes add up to the size of M.
using BlockStructure = std::vector<UncertaintyBlock>;

/// The same structure with every real block made complex: complex μ of a real-parametric problem.
BlockStructure complexified(const BlockStructure& structure);

/// Whether the structure has a repeated real scalar block (mixed μ).
bool has_real_blocks(const BlockStructure& structure);

/// The upper bound that given scalings certify, exactly (Eigen's Hermitian eigensolver):
///   β(D, G) = sqrt(λ_max(D^{−1/2} (MᴴDM + j(GM − MᴴG)) D^{−1/2})),
/// the smallest β with MᴴDM + j(GM − MᴴG) − β²D ⪯ 0; ∞ when D is not positive definite. D
/// must commute with the structure and G vanish outside its real blocks (Hermitian both; the
/// caller's duty — this function only evaluates). G empty: 0.
double certified_mu_upper_bound(const Eigen::MatrixXcd& m, const Eigen::MatrixXcd& d,
                                const Eigen::MatrixXcd& g);

/// Options of structured_singular_value().
struct MuOptions {
  /// The upper-bound bisection stops when (upper − β_infeasible)/upper is at most this.
  double relative_tolerance = 1e-4;
  /// Bounds on the scalings of the LMI, I ⪯ D ⪯ κI and −γI ⪯ G ⪯ γI: they keep DSDP's problem
  /// bounded; a bound they exclude is only less tight, never wrong.
  double scaling_bound = 1e6;
  /// Lower bound: alignment (power) iterations per start and random starts after the first.
  int lower_iterations = 100;
  int lower_starts = 8;
  /// Mixed lower bound: grid points of each one-coordinate sweep for real eigenvalues of MΔ.
  int sweep_points = 48;
  /// Most semidefinite programs per bound (each a DSDP solve); the bound stays certified.
  int max_lmi_solves = 40;
};

/// Bounds lower ≤ μ_𝚫(M) ≤ upper of the structured singular value
///
///   μ_𝚫(M) = 1 / min{σ̄(Δ) : Δ ∈ 𝚫, det(I − MΔ) = 0}   (0 when no Δ makes I − MΔ singular),
///
/// each with its certificate.
struct MuBounds {
  double lower = 0.0;
  double upper = std::numeric_limits<double>::infinity();
  /// Δ ∈ 𝚫 with σ̄(Δ) = 1/lower and I − MΔ singular (σ_min(I − MΔ) is in singularity); empty when
  /// lower = 0.
  Eigen::MatrixXcd perturbation;
  double singularity = 0.0;
  /// D (Hermitian positive definite, commuting with 𝚫) and G (Hermitian, zero outside the real
  /// blocks) with MᴴDM + j(GM − MᴴG) − upper²·D ⪯ 0, re-checked with Eigen: the Fan–Tits–Doyle
  /// certificate of the upper bound (M. Fan, A. Tits, J. Doyle, "Robustness in the presence of
  /// mixed parametric uncertainty and unmodeled dynamics", IEEE TAC 36(1), 1991). G = 0 for
  /// purely complex structures, where it is the D-scaling bound inf_D σ̄(DMD⁻¹) with D² ↦ D.
  Eigen::MatrixXcd d_scaling;
  Eigen::MatrixXcd g_scaling;
  int lmi_solves = 0;  ///< semidefinite programs solved by the bisection
};

/// μ_𝚫(M) bounds for a square complex M (n×n, n = total block size). Upper bound: the LMI above
/// (with G for the real blocks, i.e. mixed μ), bisected on β between the lower bound and σ̄(M)
/// with DSDP, each accepted β certified by an eigenvalue check of the LMI with the returned D
/// and G (β is raised to the exact value at which that check holds). Lower bound: an
/// alignment iteration of Packard–Doyle type on the eigenvalue of MΔ (full blocks aligned with
/// the left and right eigenvectors, complex scalars with the phase, real scalars with the sign),
/// from several starts; for structures with real blocks a real eigenvalue is required (the
/// complex blocks' phase is swept to find one). Throws std::invalid_argument when M is not
/// square, not finite, or does not match the structure.
MuBounds structured_singular_value(const Eigen::MatrixXcd& m, const BlockStructure& structure,
                                   const MuOptions& options = {});

}  // namespace ambra::analysis
