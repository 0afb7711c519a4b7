#pragma once

#include <complex>
#include <vector>

#include "ambra/models/amb_machine.hpp"

namespace ambra::analysis {

/// Options of sweep_fixed_angle_regions().
struct RegionSweepOptions {
  /// Directions α_j = −90° + j·180°/angles, j = 0..angles−1 (the paper's 20: 9° steps).
  int angles = 20;
  /// Use the split of models::MachineLoop::isotropic_open_loop() when the loop allows it (two
  /// 2×2 closed-form eigenproblems per direction instead of one 4×4); false always solves the
  /// n_u×n_u Hermitian eigenproblem (for comparisons and tests). Both give the same set.
  bool exploit_isotropy = true;

  /// Throws std::invalid_argument naming the field: angles in [2, 10⁵].
  void validate() const;
};

/// Where the boundary polygon of one region meets the real axis.
struct RealAxisCut {
  bool meets = false;  ///< the polygon reaches the real axis
  double lower = 0.0;  ///< leftmost crossing of the real axis [-]
  double upper = 0.0;  ///< rightmost crossing [-]
  /// The polygon cuts (−∞, 0) in [lower, min(upper, 0)] when meets and lower < 0.
  bool cuts_negative_axis() const { return meets && lower < 0.0; }
};

/// The paper's eigenvalue regions over a frequency grid (workload W1 of the benchmarks): at every
/// ω_f and direction α_j, the extreme eigenvalues λ_min ≤ λ_max of the Hermitian part
/// H(α) = (e^{−iα}L0 + e^{iα}L0ᴴ)/2 of the open loop L0(jω) at the bearing input (negative
/// feedback), and the boundary points xᴴL0x of their unit eigenvectors (paper 000, Figure 3).
/// Point k of frequency f is at index f·2·angles + k: k < angles is the λ_max point of α_k (outward
/// normal α_k), k ≥ angles the λ_min point of α_{k−angles} (normal α + 180°), so the 2·angles
/// points run counter-clockwise around W(L0(jω_f)) with no sorting.
struct RegionSweep {
  double speed_rpm = 0.0;
  int angles = 0;
  bool isotropic = false;  ///< the split of isotropic_open_loop() was used
  std::vector<double> frequency_hz;
  /// Support values: h(α_k) = λ_max(H(α_k)) for k < angles, h(α + 180°) = −λ_min for k ≥ angles.
  std::vector<double> support;
  std::vector<std::complex<double>> boundary;  ///< the boundary points, as above
  std::vector<RealAxisCut> real_axis;          ///< per frequency, of the boundary polygon
};

/// The regions of RegionSweep at the angular frequencies omega [rad/s] (each > 0, not a pole of the
/// loop) and speed [rad/s]. The boundary polygon of each frequency is the paper's inner
/// approximation of W(L0(jω)); the tangent lines h give its outer one. Throws
/// std::invalid_argument for angles < 2, a frequency that is not positive and finite, or one at a
/// pole of L0; the machine as models::validate_machine().
RegionSweep sweep_fixed_angle_regions(const models::AmbMachine& machine, double speed_rad_s,
                                      const std::vector<double>& omega,
                                      const RegionSweepOptions& options = {});

}  // namespace ambra::analysis
