#pragma once

#include <complex>
#include <string>
#include <vector>

#include "ambra/analysis/machine_frequency.hpp"
#include "ambra/geometry/gain_set.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::analysis {

/// Options of the generalized Nyquist diagram of paper 000 (section "NEW GENERALIZED NYQUIST
/// DIAGRAM", derivations in docs/generalized-nyquist.md).
struct GeneralizedNyquistOptions {
  MachineFrequencyOptions frequency;  ///< grid; the break point is always the bearing input
  /// Grid of support-function angles over [0, 2π) for the certificates and circle distances
  /// (2° steps); both are refined between the grid angles, so the margins do not depend on it
  /// (docs/generalized-nyquist.md). The drawn regions always use 360 (1°).
  int angles = 180;
  bool structured = false;  ///< D-scaled regions in the machine's structured band
  /// d of D = diag(1, d, 1, d): the support of the structured region is the minimum over these
  /// values per angle. Empty (default): over the whole range [scaling_min, scaling_max] — exactly
  /// (golden section on a quasiconvex function, docs/generalized-nyquist.md) for isotropic
  /// two-bearing loops, on 41 log-spaced values otherwise.
  std::vector<double> scalings;
  double scaling_min = 0.1;                                  ///< the paper's D range, lower end [-]
  double scaling_max = 10.0;                                 ///< upper end [-]
  std::vector<double> performance_scales = {1.0, 0.7, 1.8};  ///< loop scalings for the circle
  /// Frequencies [Hz] whose regions are returned as polygons (Figure 4); empty: none.
  std::vector<double> region_frequencies_hz;
  /// Also compute the answers the certificate is judged by: the exact k·I interval (closed-loop
  /// eigenvalue bisection) and the sampled K_B of the certified box. False leaves exact_gain at
  /// [1, 1] and sampled_gain_matrices at 0 (benchmarks of the certificate alone).
  bool compare_with_eigenvalues = true;

  /// Throws std::invalid_argument naming the field: frequency.validate(), angles in [8, 10⁵],
  /// every scaling, performance scale and region frequency finite and > 0, 0 < scaling_min ≤
  /// scaling_max.
  void validate() const;
};

/// Figure 4's frequencies: 5, 10, 20, 40, 60, …, 200, 250, 300, …, 800 Hz, then 800–1100 Hz in
/// steps of 1 Hz (the bending view).
std::vector<double> figure4_frequencies_hz();

/// One eigenvalue region as drawn: the outer polygon of the half-planes
/// Re(e^{−iθ_j} z) ≤ h(θ_j) (sensor-corner hull, D-scaled when structured), counter-clockwise.
struct RegionPolygon {
  double frequency_hz = 0.0;
  bool structured = false;
  std::vector<std::complex<double>> vertices;
};

/// The range a gain interval is searched in: factors from kGainSearchLowest to kGainSearchHighest.
inline constexpr double kGainSearchLowest = 0.01;
inline constexpr double kGainSearchHighest = 50.0;

/// A gain interval [lower, upper] ∋ 1 of the current-stiffness factors with the frequencies
/// where each end is limited.
struct GainInterval {
  /// kFound: both ends are boundaries (just beyond each, to the bisection's relative 1e-7, a
  /// factor is not stable, or not certified). kNotReached: at least one end is still stable
  /// (certified) at the search limit kGainSearchLowest or kGainSearchHighest and is reported as
  /// that limit (lower_reached/upper_reached say which): the true interval extends beyond it.
  /// kNominalNotStable: the factor 1 itself is not stable (not certified); lower = upper = 1 then
  /// carry no meaning.
  enum class Status { kFound, kNotReached, kNominalNotStable };
  Status status = Status::kNominalNotStable;
  double lower = 1.0;
  double upper = 1.0;
  bool lower_reached = false;       ///< lower is a boundary, not the search limit
  bool upper_reached = false;       ///< upper is a boundary, not the search limit
  double lower_frequency_hz = 0.0;  ///< where the region first touches the critical set
  double upper_frequency_hz = 0.0;
};

/// Penetration of the regions s·W(L0(jω)) into the performance circle |z + 1| < r.
struct PerformancePenetration {
  double scale = 1.0;
  double depth = 0.0;         ///< r − min_ω dist(−1, s·W) (> 0: inside the circle)
  double frequency_hz = 0.0;  ///< where the regions come closest to −1
};

struct GeneralizedNyquistResult {
  std::string machine;
  double speed_rpm = 0.0;
  bool nominal_stable = false;     ///< closed-loop eigenvalues (the diagram presumes it)
  bool nominal_certified = false;  ///< −1 outside φ(K_B)·W at the nominal gain set {1}
  bool structured = false;
  std::string gain_set;           ///< which class of K_B was used
  GainInterval robust_gain;       ///< certified by the regions (independent channel gains)
  GainInterval exact_gain;        ///< k·I on all channels, from closed-loop eigenvalues
                                  ///< (status kNominalNotStable when not computed)
  double robust_phase_deg = 0.0;  ///< largest ±ψ of a unit-magnitude diagonal K_B certified
  /// false: ψ = 89° (the search limit) is still certified and robust_phase_deg is that limit.
  bool robust_phase_reached = false;
  bool design_covered = false;    ///< robust_gain ⊇ the file's [gain_lower, gain_upper]
  int sampled_gain_matrices = 0;  ///< K_B sampled in the certified box (vertices + interior)
  int sampled_unstable = 0;  ///< of those, closed loops with an eigenvalue in Re ≥ 0 (must be 0)
  std::vector<PerformancePenetration> performance;
  std::vector<double> frequency_hz;
  std::vector<RegionPolygon> regions;  ///< at options.region_frequencies_hz
};

/// The exact interval of a common current-stiffness factor k on every bearing channel (K_B = k·I)
/// for which the closed loop at speed Ω is stable: bisection (to 1e-7 relative) on the
/// eigenvalues of closed_loop_state_space from k = 1 up to 50 and down to 0.01. Both ends 1 (and
/// no search) when k = 1 is unstable. The frequency fields are left 0.
GainInterval exact_common_gain_interval(const models::AmbMachine& machine, double speed_rad_s);

/// The generalized Nyquist diagram's margins for one machine at one speed.
GeneralizedNyquistResult analyze_generalized_nyquist(const models::AmbMachine& machine,
                                                     double speed_rad_s,
                                                     const GeneralizedNyquistOptions& options = {});

}  // namespace ambra::analysis
