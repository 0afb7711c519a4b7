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
  /// γ > 0 bounds the real-block scaling relative to D, −γD ⪯ G ⪯ γD, instead of by
  /// scaling_bound: the bound stays an upper bound of mixed μ but becomes continuous in
  /// frequency (real μ of a frequency response is not: it jumps where an eigenvalue of MΔ
  /// becomes real), with peaks about 1/γ rad of loop phase wide that a frequency grid resolves
  /// (docs/robustness-methods.md). 0: unbounded (μ of a single matrix).
  double real_scaling_ratio = 0.0;
  /// Lower bound: alignment (power) iterations per start and random starts after the first.
  int lower_iterations = 100;
  int lower_starts = 4;
  /// Mixed lower bound: grid points of each one-coordinate sweep for real eigenvalues of MΔ.
  int sweep_points = 32;
  /// false: skip the lower bound (lower = 0), for sweeps that need it only near the peak.
  bool compute_lower = true;
  /// Most semidefinite programs per bound (each a DSDP solve); the bound stays certified.
  int max_lmi_solves = 40;

  /// Throws std::invalid_argument naming the field: relative_tolerance in [1e-12, 1),
  /// scaling_bound finite and > 1, real_scaling_ratio finite and ≥ 0, the iteration counts and
  /// max_lmi_solves within their ranges (at most 10⁵).
  void validate() const;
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
  /// blocks) with M̃ᴴDM̃ + j(GM̃ − M̃ᴴG) − upper²·D ⪯ 0 for the balanced M̃ = D₀MD₀⁻¹, re-checked
  /// with Eigen: the Fan–Tits–Doyle certificate of the upper bound (M. Fan, A. Tits, J. Doyle,
  /// "Robustness in the presence of mixed parametric uncertainty and unmodeled dynamics", IEEE
  /// TAC 36(1), 1991). G = 0 for purely complex structures, where it is the D-scaling bound
  /// inf_D σ̄(DMD⁻¹) with D² ↦ D. D₀ = diag(balance) is positive and constant on each block
  /// (so μ(M̃) = μ(M)): Osborne's balancing, which takes the physical units out of M (an AMB
  /// loop mixes m/A and A/m entries 10⁹ apart) before DSDP sees it.
  Eigen::VectorXd balance;
  Eigen::MatrixXcd d_scaling;
  Eigen::MatrixXcd g_scaling;
  int lmi_solves = 0;  ///< semidefinite programs solved by the bisection
  /// kConverged: the upper-bound bisection closed to MuOptions::relative_tolerance.
  /// kSolveLimit: it stopped at MuOptions::max_lmi_solves first; `upper` is still a certified
  /// upper bound, only looser than asked: the bracket the bisection had left is
  /// [bisection_floor, upper] (μ itself may lie below bisection_floor too; `lower` bounds it).
  enum class Status { kConverged, kSolveLimit };
  Status status = Status::kConverged;
  double bisection_floor = 0.0;  ///< lowest β the bisection had not excluded (same scale as upper)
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

/// Scalings that certify μ_𝚫(M) < β (as in MuBounds).
struct MuCertificate {
  bool certified = false;
  Eigen::VectorXd balance;  ///< D₀ as in MuBounds; the scalings are for D₀MD₀⁻¹
  Eigen::MatrixXcd d_scaling;
  Eigen::MatrixXcd g_scaling;
};

/// The upper bound that a certificate (of this or a nearby M) gives for M:
/// certified_mu_upper_bound(D₀MD₀⁻¹, D, G) with its D₀, D, G; ∞ without scalings.
double mu_upper_bound_with(const Eigen::MatrixXcd& m, const MuCertificate& certificate);

/// σ̄(D₀MD₀⁻¹) with Osborne's block balancing D₀ (the cheapest D-scaling bound, no SDP) and
/// that certificate (D = I, G = 0).
MuCertificate balanced_norm_certificate(const Eigen::MatrixXcd& m, const BlockStructure& structure);

/// The decision μ_𝚫(M) < β by the upper bound, cheapest first: the scalings of `hint` (a
/// certificate of a nearby M, e.g. the same frequency in a previous box), then D = I, then one
/// LMI at β solved by DSDP; every acceptance is certified_mu_upper_bound(M, D, G) < β. False
/// means the upper bound cannot show it (μ itself may still be below β).
MuCertificate certify_mu_below(const Eigen::MatrixXcd& m, const BlockStructure& structure,
                               double beta, const MuCertificate* hint = nullptr,
                               const MuOptions& options = {});

}  // namespace ambra::analysis
