#pragma once

// μ over frequency for a gain box: the robust stability margin, its peak and the destabilizing
// member found by the lower bound.

#include <complex>
#include <vector>

#include "ambra/analysis/machine_frequency.hpp"
#include "ambra/analysis/structured_singular_value.hpp"
#include "ambra/analysis/uncertain_loop.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::analysis {

/// Options of sweep_structured_singular_value().
struct MuSweepOptions {
  MachineFrequencyOptions frequency;  ///< the pole-aware grid
  /// μ at the peak; real_scaling_ratio 3 (−3D ⪯ G ⪯ 3D) keeps mixed μ's upper bound continuous
  /// in frequency around a real crossing (docs/robustness-methods.md, "the cusp of real μ").
  MuOptions mu{.relative_tolerance = 1e-4, .real_scaling_ratio = 3.0};
  /// Relative tolerance of the upper bound at the grid points (the peak is refined to
  /// mu.relative_tolerance); lower bounds only at the grid's highest local maxima.
  double grid_relative_tolerance = 1e-2;
  int lower_bound_points = 6;
  bool mixed = true;          ///< false: complex μ of the complexified structure
  int peak_refinements = 12;  ///< golden-section steps on μ's upper bound around the peak

  /// Throws std::invalid_argument naming the field: frequency and mu valid,
  /// grid_relative_tolerance in (0, 1), lower_bound_points and peak_refinements in [0, 10⁴].
  void validate() const;
};

struct MuFrequencyPoint {
  double frequency_hz = 0.0;
  double lower = 0.0;
  double upper = 0.0;
};

/// μ_𝚫(M(jω)) over frequency for a box: the robust stability margin 1/peak (the box may be
/// scaled about its centre by that factor and stay stable, at the grid frequencies and the
/// refined peak), and the destabilizing parameters of the lower bound with the check that
/// puts them back into the machine: a closed-loop eigenvalue at j·2π·lower_peak_frequency_hz.
struct MuSweep {
  bool mixed = true;
  bool centre_stable = false;
  std::vector<MuFrequencyPoint> points;
  double peak_upper = 0.0;
  double peak_upper_frequency_hz = 0.0;
  double peak_lower = 0.0;
  double peak_lower_frequency_hz = 0.0;
  double margin = 0.0;  ///< 1/peak_upper: certified scaling of the box about its centre
  /// Real parameters of the lower bound's Δ (mixed only; empty otherwise) and the closed-loop
  /// eigenvalue nearest j·2π·peak_lower_frequency_hz with them [1/s].
  GainParameters destabilizing;
  std::complex<double> destabilizing_pole;
  int lmi_solves = 0;
  /// Upper bounds of the sweep that stopped at MuOptions::max_lmi_solves before reaching the
  /// relative tolerance (MuBounds::Status::kSolveLimit): still certified, only looser.
  int solve_limited_bounds = 0;
};

MuSweep sweep_structured_singular_value(const models::AmbMachine& machine, double speed_rad_s,
                                        const GainBox& box, const MuSweepOptions& options = {});

}  // namespace ambra::analysis
