#pragma once

// The uncertain loop of paper 000's uncertainty model: a member of the gain box as parameters,
// the machine it makes, its closed-loop stability, and the uncertainty pulled out as an LFT.

#include <Eigen/Dense>
#include <complex>
#include <vector>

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

}  // namespace ambra::analysis
