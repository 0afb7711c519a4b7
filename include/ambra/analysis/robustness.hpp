#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "ambra/analysis/machine_frequency.hpp"
#include "ambra/analysis/structured_singular_value.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/models/amb_loop.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::analysis {

using models::GainBox;

/// The parameters of one member of a GainBox: 2n_b bearing factors, then n_s sensor factors.
using GainParameters = Eigen::VectorXd;

/// The corners of the box's sensor factors, each a vector of `planes` factors (one per sensor
/// plane, x and y alike): all 2^planes combinations of sensor_lower and sensor_upper, or the one
/// vector when the two are equal.
std::vector<Eigen::VectorXd> sensor_factor_corners(const GainBox& box, int planes);

/// The machine with K_S applied to its sensor gains (plane j's factor on both directions).
models::AmbMachine machine_with_sensor_factors(const models::AmbMachine& machine,
                                               const Eigen::VectorXd& sensor_factors);

/// Largest real part [1/s] of the closed-loop eigenvalues with the given parameters (< 0:
/// stable), from the closed-loop state space (models::closed_loop_state_space with K_B).
double closed_loop_abscissa(const models::AmbMachine& machine, double speed_rad_s,
                            const GainParameters& parameters);

/// The uncertainty pulled out of the loop as Δ, M(s) the linear fractional transformation with
///   det(I − M(s)Δ) = det(I + L(s; K_B, K_S)) / det(I + L(s; centre)),
/// so that the box (centred, K_B = c_B(I + w_B Δ_B), K_S = c_S(I + w_S Δ_S), Δ real with
/// |δ| ≤ 1) keeps the closed loop stable iff the centre does and μ_𝚫(M(jω)) < 1 at every ω.
/// With the bearing-input loop L = c_B G_C P, P = c_S K_S⁰ G_R G_B and S_i = (I + L)⁻¹:
///   M = [[−w_B S_i L, −w_S S_i G_C], [c_B w_B P S_i, −c_B w_S P S_i G_C]],
/// rows and columns of the sensor part ordered plane by plane (x then y), 𝚫 = 2n_b real scalars
/// then n_s repeated real scalars of size 2 (no sensor blocks when the sensor range is a point).
/// docs/robustness-methods.md derives it.
class UncertaintyLft {
 public:
  UncertaintyLft(const models::AmbMachine& machine, double speed_rad_s, const GainBox& box);

  const BlockStructure& structure() const { return structure_; }
  /// M(s), (2n_b + 2n_s)×(…) or 2n_b×2n_b without sensor blocks; empty at a pole of the loop
  /// (status kAtPole).
  Eigen::MatrixXcd evaluate(std::complex<double> s, lti::ResponseStatus* status = nullptr) const;
  /// The parameters of a real structured Δ (its diagonal in the order of structure()).
  GainParameters parameters_of(const Eigen::MatrixXcd& delta) const;
  /// The centre of the box, where Δ = 0.
  GainParameters centre() const;
  const models::AmbMachine& centre_machine() const { return loop_.machine(); }

 private:
  models::MachineLoop loop_;  // sensor gains at the box centre
  BlockStructure structure_;
  double bearing_centre_ = 1.0, bearing_weight_ = 0.0;
  double sensor_centre_ = 1.0, sensor_weight_ = 0.0;
  int bearing_channels_ = 0, sensor_planes_ = 0;
  bool sensor_blocks_ = false;
};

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

/// A certified bracket of the stability boundary along p(t) = origin + t·direction: p(t) is
/// stable for every t in [0, stable] checked (steps of max_t/steps, then bisection) and p(unstable)
/// is not (closed-loop eigenvalue in Re ≥ 0). unstable = ∞ when no instability up to max_t.
struct StabilityBoundary {
  double stable = 0.0;
  double unstable = 0.0;
};

StabilityBoundary stability_boundary_along(const models::AmbMachine& machine, double speed_rad_s,
                                           const GainParameters& origin,
                                           const GainParameters& direction, double max_t,
                                           int steps = 64);

/// The worst member of a box: the largest closed-loop abscissa over its vertices, points on
/// every edge, random interior points, and a coordinate-wise golden-section ascent from the best
/// three — the ground truth the certified methods are judged by (a search, so an unstable
/// member it finds is a proof, a stable verdict is the best of a dense search).
struct WorstCase {
  double abscissa = 0.0;  ///< largest real part of a closed-loop eigenvalue found [1/s]
  GainParameters parameters;
  int evaluations = 0;
};

/// stop_at_instability: return as soon as an unstable member is found.
WorstCase find_worst_case(const models::AmbMachine& machine, double speed_rad_s, const GainBox& box,
                          bool stop_at_instability = false);

/// Options of compare_robustness_methods().
struct RobustnessOptions {
  MachineFrequencyOptions frequency{1.0, 2000.0, 200};
  MuOptions mu{.relative_tolerance = 1e-4, .real_scaling_ratio = 3.0};
  /// Relative precision of the interval ends and margins (bisection).
  double relative_tolerance = 1e-4;

  /// Throws std::invalid_argument naming the field: frequency and mu valid, relative_tolerance
  /// in [1e-12, 1).
  void validate() const;
};

/// One method's answer for the same uncertainty: the certified current-stiffness interval of
/// independent bearing gains (sensors nominal) — lower: the smallest a with every K_B of
/// [a, 1]^{2n_b} certified; upper: the largest b with [1, b]^{2n_b} — and the margin of the
/// file's full set (K_B in [gain_lower, gain_upper], K_S in [sensor_lower, sensor_upper]): the
/// largest factor on both half-widths, about the set's centre, that the method certifies.
struct MethodComparison {
  std::string name;
  std::string description;
  double lower = 1.0;
  double upper = 1.0;
  double margin = 0.0;
  double seconds = 0.0;
  bool certified = true;  ///< a guarantee (false: `exact`, a search, and lower bounds)
};

struct RobustnessComparison {
  std::string machine;
  double speed_rpm = 0.0;
  GainBox full_set;                       ///< from the machine file
  std::vector<MethodComparison> methods;  ///< gershgorin, regions, structured_regions,
                                          ///< mu_complex, mu_mixed, exact
  MuSweep mu_mixed_full;                  ///< the full set's μ sweep (peak, destabilizing Δ)
  WorstCase exact_full;                   ///< the worst member of the full set
  double mu_lower_margin = 0.0;  ///< 1/peak of mixed μ's lower bound: the margin is below it
};

RobustnessComparison compare_robustness_methods(const models::AmbMachine& machine,
                                                double speed_rad_s,
                                                const RobustnessOptions& options = {});

}  // namespace ambra::analysis
