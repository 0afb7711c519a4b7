#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ambra/analysis/sensitivity_bounds.hpp"
#include "ambra/lti/state_space.hpp"
#include "ambra/models/levitation_bearing.hpp"
#include "ambra/synthesis/hinf_synthesis.hpp"
#include "ambra/synthesis/mixed_sensitivity.hpp"

namespace ambra::synthesis {

/// Which signal the controller of the 1-DOF bearing sees (paper 003, section 2): the position x
/// (PM, eq. 4) or the coil current I_c (CM, self-sensing, eq. 5). Input V_c in both.
enum class BearingConfiguration { kPositionSensed, kSelfSensing };
/// Which peak the design minimizes.
enum class SynthesisTarget { kSensitivity, kComplementary };

/// Constraint 1 of paper 003 as one controller meets it: k the relative degree of L = P C, and
/// for the reported ω_c the smallest level ρ with |T(jω)| ≤ ρ (ω_c/ω)^k for all ω ≥ ω_c.
struct MeasuredConstraint {
  analysis::HighFrequencyConstraint constraint;
  /// ‖T‖ beyond ω_c weighted by (ω/ω_c)^k was sampled on this many points per decade from ω_c to
  /// 10⁶ ω_c (and refined by golden section at the largest sample).
  int points_per_decade = 0;
  /// -3 dB bandwidth of T (first ω where |T| falls below 1/√2 for good) [rad/s], for the report.
  double t_bandwidth_rad_s = 0.0;
};

/// Options of synthesize_bearing_controller().
struct BearingSynthesisOptions {
  BearingConfiguration configuration = BearingConfiguration::kSelfSensing;
  SynthesisTarget target = SynthesisTarget::kSensitivity;
  /// ε: the constant weight on the control, W2 = ε (on the plant normalized to |P(j p0)| = 1).
  /// The minimal peak is approached as ε → 0 at the price of controller bandwidth.
  double control_weight = 1e-5;
  HinfSynthesisOptions hinf;
  /// ω_c candidates for the measured Constraint 1, log-spaced over [p0/100, max(10⁴ p0, 100 ×
  /// the fastest closed-loop pole)]; the best is then refined by golden section.
  int bandwidth_candidates = 61;
  /// Reduce the controller to this many states by balanced truncation before it is analysed
  /// (every reported number is then the reduced controller's); absent: keep the full order.
  std::optional<int> controller_order;
  int points_per_decade = 200;
  void validate() const;
};

/// Result of synthesize_bearing_controller(): the controller and the paper's comparison.
struct BearingSynthesisResult {
  BearingSynthesisOptions options;
  models::UnstablePoleAndZero pole_zero;
  /// The controller C(s) in the physical units of the loop (V/m for PM, V/A for CM), negative
  /// feedback V_c = -C·measurement.
  lti::StateSpace controller = lti::StateSpace::Gain(Eigen::MatrixXd::Zero(1, 1));
  HinfSynthesisResult hinf;  ///< of the normalized problem
  /// Hankel singular values of the full controller when controller_order reduced it.
  std::vector<double> hankel_singular_values;
  LoopNorms loop;         ///< of P and C, both in physical units
  double achieved = 0.0;  ///< ‖S‖∞ or ‖T‖∞, the minimized one
  /// Eqs. 11–14: 1 (PM) or B_CM = |(p0 + z0)/(p0 - z0)| (CM), no high-frequency constraint.
  double unconstrained_bound = 0.0;
  /// Constraint 1 as this controller meets it, and Theorem 3/4/5/6 at it (maxed with the
  /// unconstrained bound): the bound this controller's own roll-off implies. Absent when ρ ≤ 1
  /// holds for no ω_c candidate (or k < 2 for Theorem 3).
  std::optional<MeasuredConstraint> measured;
  std::optional<double> constrained_bound;
  std::string theorem;  ///< "Theorem 3" … "Theorem 6"
  /// achieved ≥ max(unconstrained, constrained) bound to the norm's accuracy: a violation is a
  /// bug in the synthesis check or in the bound.
  bool bound_respected = false;
};

/// Paper 003 Table 3: a controller for the bearing in PM or CM configuration that minimizes
/// ‖S‖∞ or ‖T‖∞ (γ-iterated H∞ mixed sensitivity, [S; εKS] or [T; εKS]), compared with the
/// paper's lower bounds. Throws std::invalid_argument for invalid parameters or options; a
/// synthesis that finds no controller is reported in hinf.status.
BearingSynthesisResult synthesize_bearing_controller(const models::LevitationBearingParameters& b,
                                                     const BearingSynthesisOptions& options = {});

/// Constraint 1 measured on the loop of `plant` and `controller` (SISO, negative feedback):
/// k = relative degree of L = P C (the sum of the factors' relative degrees, which no
/// cancellation changes), and among the ω_c candidates (log grid over [lo, hi]) the one whose
/// Theorem bound `bound_of` is largest among those with ρ(ω_c) ≤ 1. `bound_of` may throw
/// std::invalid_argument (Theorem 3 with k < 2): such a candidate is skipped.
struct ConstraintSearch {
  std::optional<MeasuredConstraint> measured;
  double bound = 0.0;
};
ConstraintSearch measure_constraint(
    const lti::StateSpace& plant, const lti::StateSpace& controller, double lo_rad_s,
    double hi_rad_s, int candidates, int points_per_decade,
    const std::function<double(const analysis::HighFrequencyConstraint&)>& bound_of);

/// ρ(ω_c) = sup_{ω ≥ ω_c} |T(jω)| (ω/ω_c)^k (sampled as MeasuredConstraint says), with
/// T = L/(1 + L) and L(jω) = P(jω) C(jω) evaluated factor by factor (a realization of T
/// itself loses all accuracy where |T| is below ε times its state-space scale).
double constraint_level(const lti::StateSpace& plant, const lti::StateSpace& controller,
                        double bandwidth_rad_s, int relative_degree, int points_per_decade);

/// Relative degree of a SISO system: poles minus finite transmission zeros of its minimal
/// realization (0 for a nonzero D). For a product, take the sum over the factors: a product's
/// realization spans many decades and its rank decisions are less reliable than each factor's.
int relative_degree(const lti::StateSpace& siso);

}  // namespace ambra::synthesis
