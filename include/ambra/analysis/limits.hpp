#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ambra/analysis/sensitivity_bounds.hpp"
#include "ambra/models/levitation_bearing.hpp"

namespace ambra::analysis {

/// The physical parameters that paper 003 sweeps (Figures 7 and 8) and boxes (eq. 18).
enum class BearingParameter {
  kResistance,        ///< R
  kBiasCurrent,       ///< I0
  kGap,               ///< G0
  kMass,              ///< m
  kTurnsSquaredArea,  ///< N²A_g (only the product enters the model)
  kDerating,          ///< γ
};

/// Short name used in files, JSON and plots: "R", "I0", "G0", "m", "N2Ag", "gamma".
const char* parameter_name(BearingParameter p);
/// Unit of the parameter's value: "ohm", "A", "m", "kg", "m^2", "-".
const char* parameter_unit(BearingParameter p);
/// The parameter's value in a parameter set (N²A_g as the product).
double parameter_value(const models::LevitationBearingParameters& b, BearingParameter p);
/// A copy with the parameter set to `value` (N²A_g by scaling A_g at fixed N).
models::LevitationBearingParameters with_parameter(models::LevitationBearingParameters b,
                                                   BearingParameter p, double value);

/// One side of the tolerance box: the parameter ranges over [lower, upper] in absolute units.
struct ParameterInterval {
  BearingParameter parameter = BearingParameter::kResistance;
  double lower = 0.0;
  double upper = 0.0;
};

/// Options of analyze_limits().
struct LimitsOptions {
  /// One-at-a-time sweeps (Figure 7): each of R, I0, G0, m, N²A_g over nominal·[1-f, 1+f].
  double sweep_fraction = 0.5;
  int sweep_points = 41;
  /// Derating sweep (Figure 8): γ over [lower, upper].
  double derating_lower = 0.5;
  double derating_upper = 1.0;
  /// Tolerance box (eq. 18). Empty: every parameter at nominal·[0.5, 1.5] and γ ∈ [0.5, 1].
  std::vector<ParameterInterval> box;
  /// Interior points of the box checked (Halton sequence) on top of its vertices.
  int box_interior_samples = 4096;
  /// Theorems 3–6 at one (ω_c, ρ, k), when given (the CLI's --wc --rho --k).
  std::optional<HighFrequencyConstraint> constraint;
  /// Bound surfaces (Figures 3–6): ω_c log-spaced over [min, max] at every ρ and k listed.
  double surface_bandwidth_min_rad_s = 100.0;
  double surface_bandwidth_max_rad_s = 1e4;
  int surface_points = 49;
  std::vector<double> surface_levels{0.1, 0.5, 1.0};
  std::vector<int> surface_degrees{2, 3, 4};

  /// Throws std::invalid_argument naming the field for an empty or inverted interval, a box
  /// entry that lies outside the parameter's physical range, or a non-positive count.
  void validate() const;
};

/// Linearized constants and the pole and zero that limit robustness.
struct PlantSummary {
  double inductance_h = 0.0;           ///< L [H]
  double current_gain = 0.0;           ///< k_I [m/(A·s²)]
  double position_gain = 0.0;          ///< k_x [1/s²]
  double electrical_pole_rad_s = 0.0;  ///< R/L [rad/s]
  double p0_rad_s = 0.0;               ///< unstable pole
  double z0_rad_s = 0.0;               ///< self-sensing NMP zero
};

/// A lower bound on a closed-loop peak and what it means for robustness.
struct BoundMeaning {
  double bound = 0.0;  ///< lower bound on ‖S‖∞ or ‖T‖∞ [-]
  /// For ‖S‖∞: the Nyquist curve comes within 1/bound of -1. For ‖T‖∞: an output multiplicative
  /// perturbation of size 1/bound can destabilize (Remark 2). Either way 1/bound [-].
  double margin = 0.0;
  /// ISO 14839-3 zone the bound forces at best ('A'..'D'); for ‖T‖∞ bounds the same limits are
  /// applied, as a reading of the peak, not a norm requirement.
  char best_zone = 'A';
};

/// The unconstrained bounds of Table 3 and eqs. 10–16.
struct UnconstrainedLimits {
  double bode_integral = 0.0;     ///< π p0 [rad/s], eq. 10
  BoundMeaning sensitivity_pm;    ///< eq. 11: ‖S_PM‖∞ > 1
  BoundMeaning complementary_pm;  ///< eq. 12: ‖T_PM‖∞ > 1
  BoundMeaning sensitivity_cm;    ///< eq. 13: ‖S_CM‖∞ ≥ B_CM
  BoundMeaning complementary_cm;  ///< eq. 14: ‖T_CM‖∞ ≥ B_CM
  double b_cm = 0.0;              ///< eq. 16
};

/// Theorems 3–6 at one constraint. Each bound is the larger of the theorem and the unconstrained
/// bound (the theorem alone can fall below it, e.g. Theorem 3 below 1 at wide bandwidth).
struct ConstrainedLimits {
  HighFrequencyConstraint constraint;
  std::optional<BoundMeaning> sensitivity_pm;  ///< Theorem 3; absent when k < 2
  BoundMeaning complementary_pm;               ///< Theorem 4
  BoundMeaning sensitivity_cm;                 ///< Theorem 5
  BoundMeaning complementary_cm;               ///< Theorem 6
  std::optional<double> theorem3_raw;          ///< the theorem's own value before taking the max
  double theorem4_raw = 0.0, theorem5_raw = 0.0, theorem6_raw = 0.0;
};

/// B_CM along one parameter (Figure 7 or 8).
struct ParameterSweep {
  BearingParameter parameter = BearingParameter::kResistance;
  std::vector<double> values;  ///< absolute, in parameter_unit()
  std::vector<double> b_cm;
};

/// One corner found in the tolerance box.
struct BoxCase {
  double b_cm = 0.0;
  double p0_rad_s = 0.0;
  double z0_rad_s = 0.0;
  models::LevitationBearingParameters bearing;
};

/// Best and worst B_CM over the box.
struct BoxLimits {
  std::vector<ParameterInterval> intervals;
  BoxCase best;
  BoxCase worst;
  int vertices_checked = 0;
  int interior_samples = 0;
  /// True when no interior sample was better than `best` or worse than `worst` (it must be:
  /// B_CM is monotone in every parameter, see docs/limits.md).
  bool vertices_are_extreme = false;
};

/// One curve of Figures 3–6: a bound against ω_c at fixed ρ and k.
struct BoundCurve {
  std::string bound;  ///< "S_PM", "T_PM", "S_CM" or "T_CM"
  double level = 0.0;
  int relative_degree = 0;
  std::vector<double> bandwidth_rad_s;
  std::vector<double> value;  ///< the theorem's value (max with the unconstrained bound)
};

/// Everything paper 003 computes for one bearing.
struct LimitsResult {
  std::string name;
  models::LevitationBearingParameters bearing;
  PlantSummary plant;
  UnconstrainedLimits unconstrained;
  std::optional<ConstrainedLimits> theorems;
  std::vector<ParameterSweep> sweeps;  ///< R, I0, G0, m, N²A_g
  ParameterSweep derating_sweep;
  /// B_CM(γ = 0.6)/B_CM(γ = 1) - 1: the "21 % increase" of section 6.1.2 [-].
  double derating_0_6_increase = 0.0;
  BoxLimits box;
  std::vector<BoundCurve> surfaces;
  /// One sentence answering "can this bearing be run self-sensing, and how robust can it be?".
  std::string verdict;
};

/// Paper 003 in full for one bearing: constants, p0 and z0 from the model, Table 3's bounds, the
/// theorems at options.constraint, Figures 3–8 data and eq. 18's box. Throws
/// std::invalid_argument for invalid parameters or options.
LimitsResult analyze_limits(const std::string& name, const models::LevitationBearingParameters& b,
                            const LimitsOptions& options);

/// B_CM of a parameter set, from the model's p0 and z0.
double self_sensing_bound(const models::LevitationBearingParameters& b);

}  // namespace ambra::analysis
