#pragma once

#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <span>
#include <vector>

namespace ambra::analysis {

// Classical multivariable frequency-domain tools for a square open loop L(jω) (n×n, complex),
// given on a frequency grid, under negative feedback: the closed loop at the loop-breaking point
// is S = (I + L)⁻¹. References: J. M. Maciejowski, "Multivariable Feedback Design",
// Addison-Wesley 1989 (ch. 2 and 3); A. I. Mees, "Achieving diagonal dominance", Systems &
// Control Letters 1:155-158, 1981; I. Postlethwaite, J. M. Edmunds, A. G. J. MacFarlane,
// "Principal gains and principal phases in the analysis of linear multivariable feedback
// systems", IEEE Trans. Automatic Control 26(1):32-46, 1981.

// ---- Assignment ----------------------------------------------------------------------------

/// Minimum-cost assignment of rows to columns of a square cost matrix (n×n, finite entries):
/// the permutation p minimizing Σ_i cost(i, p[i]), exact for every n, found by the Hungarian
/// (Kuhn-Munkres) algorithm with potentials in O(n³). Returns p (p[i] = column of row i); empty
/// for a 0×0 matrix. Throws std::invalid_argument when cost is not square or not finite.
std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost);

// ---- Characteristic loci -------------------------------------------------------------------

/// Options of track_characteristic_loci().
struct LociTrackingOptions {
  /// Predict each branch at ω_k by linear extrapolation in ω from the two previous frequencies
  /// (when both are valid), so that branches that cross in value continue straight through the
  /// crossing instead of bouncing off it.
  bool predict = true;
  /// Weight w of the eigenvector term of the matching cost (see track_characteristic_loci()),
  /// in units of the typical step of the eigenvalues: a pair of orthogonal eigenvectors costs as
  /// much as w steps of eigenvalue distance. 0 matches on eigenvalues only.
  double eigenvector_weight = 1.0;

  /// Throws std::invalid_argument naming the field: eigenvector_weight finite and ≥ 0.
  void validate() const;
};

/// Eigenvalues λ_b(jω_k) of L(jω_k), b = 0..n-1, ordered into continuous branches across
/// frequency: the characteristic loci of the generalized Nyquist criterion (Maciejowski §2.9).
struct CharacteristicLoci {
  int size = 0;                     ///< n: the loop's dimension (0 when no matrix was given)
  std::vector<double> omega_rad_s;  ///< ω_k, as given
  /// valid[k] is false where values[k] was empty ("at a pole"): branches[b][k] is then 0.
  std::vector<bool> valid;
  std::vector<std::vector<std::complex<double>>> branches;  ///< branches[b][k], n × K
};

/// Tracks the eigenvalues of L(jω_k) across frequency. At the first valid frequency the branches
/// are numbered by ascending real part (then imaginary part); at each later valid ω_k the new
/// eigenvalues μ_j (with unit eigenvectors u_j) are assigned to the branches b by the exact
/// minimum-cost assignment (min_cost_assignment()) of
///
///   cost(b, j) = |λ̂_b − μ_j| + w·s·(1 − |v_bᴴ u_j|),
///
/// where λ̂_b is the prediction of branch b (its previous value, or the linear extrapolation of
/// LociTrackingOptions::predict), v_b its unit eigenvector at the previous valid frequency, w
/// the eigenvector weight and s the typical step (the largest branch step of the previous
/// interval, scaled by the ratio of the interval lengths, or, without a previous interval, the
/// largest distance from a previous eigenvalue to its nearest new one). Tracking continues across
/// invalid frequencies from the last valid one, without prediction. values[k] is n×n, or empty
/// (0×0) to mark ω_k as invalid (a pole of L on the axis). Throws std::invalid_argument when the
/// sizes of omega_rad_s and values differ, when ω is not finite and strictly increasing, or when a
/// matrix is not square, not n×n or not finite; std::runtime_error if an eigenvalue iteration does
/// not converge.
CharacteristicLoci track_characteristic_loci(std::span<const double> omega_rad_s,
                                             std::span<const Eigen::MatrixXcd> values,
                                             const LociTrackingOptions& options = {});

// ---- Gershgorin bands and diagonal dominance ------------------------------------------------

/// Gershgorin discs of one L(jω) (n×n): disc i has centre l_ii and radius Σ_{j≠i}|l_ij| (row) or
/// Σ_{j≠i}|l_ji| (column); swept over frequency they form the Gershgorin bands of the inverse
/// Nyquist / Nyquist array methods (Maciejowski §2.10). The eigenvalues of L lie in the union of
/// the row discs and in the union of the column discs. Ratios are r_i / |l_ii| (against the
/// origin: L is diagonally dominant iff < 1) and r_i / |1 + l_ii| (against the critical point:
/// the discs exclude −1 iff < 1), maximized over i; a zero denominator gives +∞.
struct GershgorinBands {
  Eigen::VectorXcd centre;        ///< l_ii, n
  Eigen::VectorXd row_radius;     ///< Σ_{j≠i}|l_ij|, n
  Eigen::VectorXd column_radius;  ///< Σ_{j≠i}|l_ji|, n
  double row_ratio_origin = 0.0;  ///< max_i row_radius_i / |l_ii|
  double column_ratio_origin = 0.0;
  double row_ratio_critical = 0.0;  ///< max_i row_radius_i / |1 + l_ii|: < 1 iff −1 excluded
  double column_ratio_critical = 0.0;
};

/// Gershgorin discs of L (n×n, n ≥ 1). Throws std::invalid_argument when L is empty, not square
/// or not finite.
GershgorinBands gershgorin_bands(const Eigen::MatrixXcd& l);
/// Gershgorin discs of D L D⁻¹, D = diag(d) with d (n) positive and finite: same centres, radii
/// Σ_{j≠i} d_i|l_ij|/d_j (row) and Σ_{j≠i} d_j|l_ji|/d_i (column). Throws std::invalid_argument
/// as the unscaled overload, and when d has the wrong size or a non-positive entry.
GershgorinBands gershgorin_bands(const Eigen::MatrixXcd& l, const Eigen::VectorXd& d);

/// The point the discs are measured against: the origin (diagonal dominance of L) or the
/// critical point −1 (diagonal dominance of I + L, which decides whether the bands exclude −1).
enum class DominanceReference { kOrigin, kCriticalPoint };
/// Row discs or column discs of D L D⁻¹.
enum class DominanceSide { kRows, kColumns };

/// Options of optimal_dominance_scaling().
struct DominanceScalingOptions {
  /// Relative floor φ of the perturbation used when Z is reducible: the scaling is the Perron
  /// scaling of Z + φ·max(Z)·(J − I), J the all-ones matrix (positive, hence irreducible).
  double reducible_floor = 1e-10;

  /// Throws std::invalid_argument naming the field: reducible_floor in (0, 1).
  void validate() const;
};

/// Result of optimal_dominance_scaling().
struct DominanceScaling {
  enum class Status {
    kPerronVector,  ///< Z irreducible: d from its Perron vector attains the infimum
    kPerturbed,     ///< Z reducible (or its Perron vector not representable in doubles): the
                    ///< infimum ρ(Z) is in general not attained; d comes from the perturbed Z
                    ///< (DominanceScalingOptions::reducible_floor)
    kUnbounded,     ///< some |l_ii| (or |1 + l_ii|) is 0, so that a disc contains the point for
                    ///< every D, or so small that Z overflows; perron_root and achieved_ratio
                    ///< are +∞, d is all ones
  };
  Status status = Status::kPerronVector;
  /// ρ(Z), the infimum over positive diagonal D of the largest ratio of D L D⁻¹ [-].
  double perron_root = 0.0;
  /// The largest ratio of D L D⁻¹ with the returned d: equal to perron_root (to rounding) for
  /// kPerronVector, in [ρ(Z), ρ(Z + perturbation)] (to rounding) for kPerturbed [-].
  double achieved_ratio = 0.0;
  Eigen::VectorXd d;  ///< D = diag(d), n, positive, normalized to d_0 = 1
};

/// The diagonal scaling D > 0 that gives the thinnest Gershgorin bands of D L D⁻¹ at one
/// frequency (Mees 1981). For rows, with c_i = l_ii (origin) or 1 + l_ii (critical point) and
/// the nonnegative matrix Z_ij = |l_ij|/|c_i| (j ≠ i), Z_ii = 0,
///
///   min_{D>0} max_i Σ_{j≠i} |d_i l_ij / d_j| / |c_i| = ρ(Z)   (Perron root of Z),
///
/// attained for irreducible Z by d_i = 1/x_i with Z x = ρ x, x > 0 the right Perron vector. For
/// columns, with Z_ij = |l_ij|/|c_j|, the optimum is the left Perron vector: dᵀZ = ρ dᵀ (the two
/// Perron roots are equal, the two matrices being similar). For reducible Z, ρ(Z) is the largest
/// Perron root of its strongly connected components (exact) and d comes from the perturbed
/// matrix of DominanceScalingOptions. L is n×n, n ≥ 1. Throws std::invalid_argument when L is
/// empty, not square or not finite; std::runtime_error if an eigenvalue iteration fails.
DominanceScaling optimal_dominance_scaling(const Eigen::MatrixXcd& l, DominanceReference reference,
                                           DominanceSide side,
                                           const DominanceScalingOptions& options = {});

// ---- Principal gains and phases, normality ---------------------------------------------------

/// Principal gains and phases of one L(jω) (Postlethwaite, Edmunds, MacFarlane 1981).
struct PrincipalGainsPhases {
  Eigen::VectorXd gains;  ///< singular values σ_i(L), descending, n
  /// Arguments of the eigenvalues of U in the polar decomposition L = U H (U unitary, H
  /// Hermitian positive semidefinite), ascending [rad]: in (−π, π] from principal_gains_phases(),
  /// unwrapped across frequency by unwrap_principal_phases() and analyze_mimo_frequency(). The
  /// i-th phase is in general not paired with the i-th gain (U and H need not commute).
  Eigen::VectorXd phases_rad;
};

/// σ_i(L) and the principal phases, with U = W Vᴴ from the SVD L = W Σ Vᴴ (for singular L the
/// unitary factor is not unique and this is one of them). L is n×n, n ≥ 1. Throws
/// std::invalid_argument when L is empty, not square or not finite; std::runtime_error if an
/// eigenvalue iteration fails.
PrincipalGainsPhases principal_gains_phases(const Eigen::MatrixXcd& l);

/// Unwraps a sequence of principal phase sets (phases[k], n each, or empty to mark an invalid
/// frequency, passed through empty): each set, wrapped to (−π, π] and sorted, is continued from
/// the last nonempty one by the cyclic shift and multiple of 2π that minimize
/// Σ_i |φ_i(k) − φ_i(k_prev)|, so every set stays ascending, spans less than 2π and follows its
/// phases continuously past ±π and through one another. Where the spread of a set would reach
/// 2π (its largest phase catches up with its smallest one around the circle) no ascending set of
/// span below 2π is continuous and the set is re-cut: its entries jump by a cyclic relabelling.
/// Throws std::invalid_argument when the nonempty sets differ in size or are not finite.
std::vector<Eigen::VectorXd> unwrap_principal_phases(std::span<const Eigen::VectorXd> phases);

/// Measures of how far L is from normal (LᴴL = LLᴴ), which is when the characteristic loci and
/// the principal gains and phases tell the same story (Maciejowski §3.6; Postlethwaite et al.).
struct NormalityMeasures {
  /// Henrici's relative departure from normality sqrt(max(0, ‖L‖_F² − Σ|λ_i|²)) / ‖L‖_F, in
  /// [0, 1]: 0 iff L is normal. Computed as ‖N‖_F/‖L‖_F from the Schur form L = Q(Λ + N)Qᴴ (the
  /// same number without the cancellation of the difference of squares).
  double henrici_departure = 0.0;
  /// ‖LᴴL − LLᴴ‖_F / ‖L‖_F², in [0, √2]: 0 iff L is normal.
  double commutator = 0.0;
};

/// Normality measures of L (n×n, n ≥ 1); both are 0 for L = 0. Throws std::invalid_argument
/// when L is empty, not square or not finite; std::runtime_error if the Schur iteration fails.
NormalityMeasures normality_measures(const Eigen::MatrixXcd& l);

// ---- Sensitivities at the loop-breaking point ------------------------------------------------

/// Sensitivity S = (I + L)⁻¹ and complementary sensitivity T = L(I + L)⁻¹ = I − S at the point
/// where the loop L was broken (Maciejowski §3.3), at one frequency.
struct LoopSensitivities {
  enum class Status {
    kOk,
    kSingular,  ///< σ_min(I + L) ≤ tolerance·σ_max(I + L): a closed-loop pole on the axis; only
                ///< min_return_difference is set, the rest is empty or 0
  };
  Status status = Status::kOk;
  double min_return_difference = 0.0;             ///< σ_min(I + L) = 1/σ̄(S) [-]
  Eigen::MatrixXcd sensitivity;                   ///< S, n×n
  Eigen::MatrixXcd complementary;                 ///< T (computed as L·S), n×n
  Eigen::VectorXd sensitivity_singular_values;    ///< σ_i(S), descending
  Eigen::VectorXd complementary_singular_values;  ///< σ_i(T), descending
  double max_sensitivity = 0.0;                   ///< σ̄(S)
  double max_complementary = 0.0;                 ///< σ̄(T)
  /// S_ii = [(I + L)⁻¹]_ii: the sensitivity of channel i with all the other loops closed.
  Eigen::VectorXcd channel_sensitivity;
};

/// Default relative singularity tolerance of loop_sensitivities(): σ̄(S) above ~1e12/σ̄(I + L)
/// is a closed-loop pole on the axis to working precision.
inline constexpr double kDefaultSingularTolerance = 1e-12;

/// S, T and their singular values for one L (n×n, n ≥ 1). Throws std::invalid_argument when L
/// is empty, not square or not finite, or the tolerance is negative.
LoopSensitivities loop_sensitivities(const Eigen::MatrixXcd& l,
                                     double singular_tolerance = kDefaultSingularTolerance);

// ---- Sequence-level analysis -----------------------------------------------------------------

/// Options of analyze_mimo_frequency().
struct MimoFrequencyOptions {
  LociTrackingOptions loci;
  DominanceScalingOptions dominance;
  /// A constant diagonal scaling d (n, positive): the analysis then also holds the Gershgorin
  /// bands of D L D⁻¹. Empty: no scaled bands.
  Eigen::VectorXd band_scaling;
  double singular_tolerance = kDefaultSingularTolerance;  ///< of loop_sensitivities()

  /// Throws std::invalid_argument naming the field: loci and dominance valid, every band_scaling
  /// entry finite and > 0, singular_tolerance finite and > 0.
  void validate() const;
};

/// Everything of this module at one frequency ω_k; all fields but omega_rad_s and valid are
/// default (empty) when valid is false.
struct MimoFrequencyPoint {
  double omega_rad_s = 0.0;
  bool valid = false;
  GershgorinBands bands;
  std::optional<GershgorinBands> scaled_bands;  ///< of D L D⁻¹, when band_scaling was given
  DominanceScaling rows_origin;                 ///< optimal_dominance_scaling() for each
  DominanceScaling columns_origin;              ///< reference and side
  DominanceScaling rows_critical;
  DominanceScaling columns_critical;
  PrincipalGainsPhases principal;  ///< phases unwrapped across the grid
  NormalityMeasures normality;
  LoopSensitivities sensitivities;
};

/// The largest value of a quantity over the valid grid points and where it is attained.
struct GridPeak {
  enum class Status {
    kOk,
    kUnbounded,  ///< I + L is singular at some grid point: value +∞ at the first such ω
    kNoData,     ///< no valid grid point: value 0, omega_rad_s 0
  };
  Status status = Status::kNoData;
  double value = 0.0;
  double omega_rad_s = 0.0;
};

/// Result of analyze_mimo_frequency().
struct MimoFrequencyAnalysis {
  int size = 0;  ///< n
  CharacteristicLoci loci;
  std::vector<MimoFrequencyPoint> points;           ///< one per ω_k
  GridPeak sensitivity_peak;                        ///< of σ̄(S)
  GridPeak complementary_peak;                      ///< of σ̄(T)
  std::vector<GridPeak> channel_sensitivity_peaks;  ///< of |S_ii|, n
};

/// All of this module over a frequency grid: the tracked characteristic loci, and at each valid
/// ω_k the Gershgorin bands (also of D L D⁻¹ for MimoFrequencyOptions::band_scaling), the four
/// optimal dominance scalings, principal gains and (unwrapped) phases, normality measures and
/// sensitivities, plus the peaks of σ̄(S), σ̄(T) and |S_ii| over the grid. Inputs as for
/// track_characteristic_loci(); also throws std::invalid_argument when band_scaling has the wrong
/// size or a non-positive entry.
MimoFrequencyAnalysis analyze_mimo_frequency(std::span<const double> omega_rad_s,
                                             std::span<const Eigen::MatrixXcd> values,
                                             const MimoFrequencyOptions& options = {});

}  // namespace ambra::analysis
