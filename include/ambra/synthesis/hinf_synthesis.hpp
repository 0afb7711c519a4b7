#pragma once

#include <string>
#include <vector>

#include "ambra/lti/state_space.hpp"

namespace ambra::synthesis {

/// A generalized plant for output-feedback synthesis, partitioned as
///   ẋ = A x + B1 w + B2 u
///   z = C1 x + D11 w + D12 u
///   y = C2 x + D21 w + D22 u,
/// with the exogenous inputs w first and the controls u last among the inputs, and the
/// performance outputs z first and the measurements y last among the outputs. The controller
/// closes u = K y (no sign: any negative feedback is part of the plant).
struct GeneralizedPlant {
  lti::StateSpace system = lti::StateSpace::Gain(Eigen::MatrixXd::Zero(2, 2));
  int num_controls = 1;      ///< n_u, the trailing inputs
  int num_measurements = 1;  ///< n_y, the trailing outputs

  int num_exogenous() const { return system.num_inputs() - num_controls; }
  int num_performance() const { return system.num_outputs() - num_measurements; }
  /// Throws std::invalid_argument when a partition is empty or does not fit the system
  /// (n_u ≥ 1, n_y ≥ 1, n_w ≥ n_y, n_z ≥ n_u: the shapes D12 full column rank and D21 full row
  /// rank need), or the plant has no states.
  void validate() const;
};

/// Lower linear fractional transformation F_l(P, K): the closed loop from w to z with u = K y.
/// States [x; x_K]. Throws std::invalid_argument when the dimensions do not fit or I - D22 D_K is
/// singular (the loop is not well posed).
lti::StateSpace close_loop(const GeneralizedPlant& plant, const lti::StateSpace& controller);

/// The assumptions of the Glover–Doyle (1988) / DGKF (1989) two-Riccati solution, checked on
/// the plant before any Riccati equation is solved.
struct RankConditions {
  double d12_min_singular_value = 0.0;  ///< σ_min(D12); > 0 required (A2)
  double d21_min_singular_value = 0.0;  ///< σ_min(D21); > 0 required (A2)
  /// The invariant zeros of (A, B2, C1, D12) (A3) and of (A, B1, C2, D21) (A4) must lie off the
  /// imaginary axis: the smallest |Re z| / max(1, |z|) over each set (+∞ when there is none).
  double control_axis_zero_distance = 0.0;
  double measurement_axis_zero_distance = 0.0;
  bool d12_full_column_rank = false;
  bool d21_full_row_rank = false;
  bool control_no_axis_zeros = false;      ///< (A3)
  bool measurement_no_axis_zeros = false;  ///< (A4)
  bool satisfied() const {
    return d12_full_column_rank && d21_full_row_rank && control_no_axis_zeros &&
           measurement_no_axis_zeros;
  }
  /// One line per failed condition, saying what to change in the plant (empty when satisfied).
  std::vector<std::string> failures() const;
};

/// Evaluates RankConditions. D12 and D21 pass when σ_min/σ_max exceeds `tolerance` (default √ε,
/// the rank tolerance SLICOT's SB10PD applies to them); (A3) and (A4) pass when no invariant zero
/// lies within `tolerance` (relative, as above) of the imaginary axis.
RankConditions check_rank_conditions(const GeneralizedPlant& plant, double tolerance = 1.49e-8);

/// Options of synthesize_hinf().
struct HinfSynthesisOptions {
  /// Sub-optimal synthesis at this γ when > 0 (gamma_iteration off), else the γ-iteration.
  double gamma = 0.0;
  bool gamma_iteration = true;
  /// γ-iteration: bracket [gamma_min, gamma_max]; gamma_max ≤ 0 means found by doubling from 1.
  double gamma_min = 0.0;
  double gamma_max = 0.0;
  /// Stop when (γ_feasible - γ_infeasible) ≤ relative_tolerance · γ_feasible.
  double relative_tolerance = 1e-4;
  int max_iterations = 80;
  /// A result counts as admissible only when SB10FD succeeds, the closed loop is internally
  /// stable (every pole with Re < -stability_margin·max(1, |λ|)) and its H∞ norm, computed
  /// independently, is ≤ γ (1 + norm_tolerance).
  double stability_margin = 1e-9;
  double norm_tolerance = 1e-6;
  /// Time scale ω0 [rad/s] of the Riccati solution (s = ω0 s'); 0 = the geometric mean of the
  /// smallest and largest nonzero |λ(A)|. The controller is returned in real time.
  double frequency_scale_rad_s = 0.0;
  void validate() const;
};

/// One γ tried by the iteration, with its outcome.
struct GammaTrial {
  double gamma = 0.0;
  bool admissible = false;
  /// Not admissible by SB10FD's own existence conditions (info 6–8); false when SB10FD returned
  /// a controller that ambra's checks rejected, or for another failure.
  bool infeasible = false;
  std::string outcome;  ///< "admissible", or why not (SB10FD's diagnosis, "closed loop
                        ///< unstable", "norm above gamma")
};

/// Result of synthesize_hinf().
struct HinfSynthesisResult {
  enum class Status {
    kOk,                    ///< an admissible controller at `gamma`
    kRankConditionsFailed,  ///< the plant violates (A2)–(A4): see rank_conditions.failures()
    kNoAdmissibleGamma,     ///< no γ up to gamma_max (or the given γ) was admissible
  };
  Status status = Status::kNoAdmissibleGamma;
  RankConditions rank_conditions;
  double gamma = 0.0;             ///< the smallest admissible γ found
  /// The largest γ tried that SB10FD found not admissible by the Glover–Doyle existence
  /// conditions (a Riccati equation without a stabilizing solution, or X, Y not positive
  /// semidefinite with ρ(XY) < γ²: SB10FD info 6–8), 0 if none: below the optimum to SB10FD's
  /// numerics.
  double gamma_infeasible = 0.0;
  /// The largest γ tried, above gamma_infeasible, where SB10FD returned a controller that ambra's
  /// checks rejected (closed loop not internally stable, norm above γ, non-finite entries): near
  /// the optimum the central controller is ill-conditioned, so such a γ is "not reached", not
  /// shown infeasible (the optimum may lie below it). 0 if none.
  double gamma_not_reached = 0.0;
  lti::StateSpace controller = lti::StateSpace::Gain(Eigen::MatrixXd::Zero(1, 1));   ///< u = K y
  lti::StateSpace closed_loop = lti::StateSpace::Gain(Eigen::MatrixXd::Zero(1, 1));  ///< w → z
  double closed_loop_norm = 0.0;               ///< ‖F_l(P, K)‖∞ by the Hamiltonian method
  double closed_loop_spectral_abscissa = 0.0;  ///< max Re λ(A_cl) [1/s]
  /// Reciprocal condition numbers of the last admissible step (SB10FD's RCOND): control and
  /// measurement transformations, X and Y Riccati equations.
  double rcond[4] = {0.0, 0.0, 0.0, 0.0};
  std::vector<GammaTrial> trials;
};

/// Sub-optimal (options.gamma > 0, gamma_iteration = false) or γ-iterated H∞ output-feedback
/// synthesis: the central controller of Glover and Doyle (1988), Doyle, Glover, Khargonekar and
/// Francis (1989), as implemented by SLICOT's SB10FD (normalization by SB10PD, the X and Y
/// Riccati equations by SB02RD, general D11 and D22). The controller has the plant's order. The
/// γ-iteration bisects (geometrically while the bracket spans more than a factor 2) between the
/// largest inadmissible and the smallest admissible γ, with admissibility decided by ambra's own
/// checks (internal stability, ‖F_l(P,K)‖∞ ≤ γ) on top of SB10FD's. Throws std::invalid_argument
/// for a malformed plant or options.
HinfSynthesisResult synthesize_hinf(const GeneralizedPlant& plant,
                                    const HinfSynthesisOptions& options = {});

/// A controller reduced by balanced truncation, with the closed loop checked again.
struct ReducedController {
  lti::StateSpace controller = lti::StateSpace::Gain(Eigen::MatrixXd::Zero(1, 1));
  std::vector<double> hankel_singular_values;  ///< of the full controller's stable part
  bool closed_loop_stable = false;
  double closed_loop_norm = 0.0;  ///< ‖F_l(P, K_r)‖∞; +∞ when not stable
};

/// Balanced truncation (lti::balanced_truncation) of a synthesized controller to `order`
/// states, with internal stability and ‖F_l(P, K_r)‖∞ recomputed: the reduced controller's γ is
/// what it achieves, not what the full one was designed for.
ReducedController reduce_controller(const GeneralizedPlant& plant, const lti::StateSpace& k,
                                    int order);

}  // namespace ambra::synthesis
