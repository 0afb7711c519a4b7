#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/state_space.hpp"
#include "ambra/lti/transfer_function.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::models {

/// Where the loop is broken for the open-loop transfer matrix L0 (negative feedback
/// convention, I + L0 is the return difference):
/// - kBearingInput: L0 = G_C K_S G_R G_B, n_u×n_u with n_u = 2 n_b, from the current reference
///   back to itself — where paper 000 puts the current-stiffness uncertainty K_B.
/// - kSensorOutput: L0 = K_S G_R G_B G_C, n_y×n_y with n_y = 2 n_s.
enum class LoopBreakPoint { kBearingInput, kSensorOutput };

/// The machine's loop at one spin speed, prepared for fast evaluation block by block
/// (paper 000 eqs. A1–A4):
///   G_B(s) = diag(k_C k_I/(L_dyn s + k_I))             bearing force per current reference
///   G_R(s) = C (Z(s))⁻¹ B,  Z(s) = the 2n×2n matrix of A2  sensor position per bearing force
///   K_S = diag(sensor gains)
///   G_C(s) = blockdiag(coupling·diag(c_j(s)), coupling·diag(c_j(s)))   (A4, sign excluded)
/// Each evaluation solves one 2n×2n complex system; nothing is cached between frequencies, so
/// one object may be shared by threads.
class MachineLoop {
 public:
  MachineLoop(const AmbMachine& machine, double speed_rad_s);

  double speed_rad_s() const { return speed_rad_s_; }
  const AmbMachine& machine() const { return machine_; }

  /// Plant P(s) = K_S G_R(s) G_B(s), n_y×n_u [m/A]. status (optional) is kAtPole when s is a
  /// pole of a block (Z(s) singular or a current-loop pole); the matrix is then empty.
  Eigen::MatrixXcd plant(std::complex<double> s, lti::ResponseStatus* status = nullptr) const;
  /// Controller G_C(s), n_u×n_y [A/m], without the feedback sign.
  Eigen::MatrixXcd controller(std::complex<double> s, lti::ResponseStatus* status = nullptr) const;
  /// Open loop L0(s) at the chosen break point.
  Eigen::MatrixXcd open_loop(std::complex<double> s, LoopBreakPoint at,
                             lti::ResponseStatus* status = nullptr) const;

  /// Whether L0 has the isotropic form [[L₁₁, L₁₂], [−L₁₂, L₁₁]] exactly: every sensor gain of
  /// plane j is the same in x and y (the rotor, the bearings and the controller are built alike
  /// in both directions by the model).
  bool is_isotropic() const { return isotropic_; }

  /// The two halves L₊, L₋ (n_b×n_b at the bearing input, n_s×n_s at the sensor output) of an
  /// isotropic loop: with U = [[I, I], [iI, −iI]]/√2, Uᴴ L0 U = blockdiag(L₊, L₋), because U
  /// turns Z(s) = [[Z_d, Z_c], [−Z_c, Z_d]] of A2 into blockdiag(Z_d + iZ_c, Z_d − iZ_c) and
  /// commutes with every block-diagonal factor blockdiag(X, X). L₊ = L₁₁ + iL₁₂ and L₋ = L₁₁ −
  /// iL₁₂, so W(L0) = hull(W(L₊) ∪ W(L₋)) and eig(L0) = eig(L₊) ∪ eig(L₋). Each evaluation
  /// solves two n×n systems instead of one 2n×2n, without heap allocation for n ≤ 8 modes and
  /// ≤ 4 bearings and sensors. Throws std::logic_error when !is_isotropic(); status as
  /// open_loop() (both halves are then empty).
  void isotropic_open_loop(std::complex<double> s, LoopBreakPoint at, Eigen::MatrixXcd& plus,
                           Eigen::MatrixXcd& minus, lti::ResponseStatus* status = nullptr) const;

  /// What isotropic_open_loop() multiplies: the plant halves P± = K_S₁ C (Z_d ± iZ_c)⁻¹ B G_B
  /// (n_s×n_b [m/A], K_S₁ the sensor gains of one direction) and the controller's one-direction
  /// block G_C₁ = coupling·diag(c_j(s)) (n_b×n_s [A/m]): L± = G_C₁ P± at the bearing input,
  /// P± G_C₁ at the sensor output. A sweep over sensor gains scales the rows of P± and reuses
  /// one evaluation. Throws and reports as isotropic_open_loop().
  void isotropic_plant_and_controller(std::complex<double> s, Eigen::MatrixXcd& plant_plus,
                                      Eigen::MatrixXcd& plant_minus,
                                      Eigen::MatrixXcd& controller_block,
                                      lti::ResponseStatus* status = nullptr) const;

 private:
  AmbMachine machine_;
  double speed_rad_s_;
  Eigen::MatrixXd effective_stiffness_;                              // K − B_b diag(k_p) B_bᵀ
  std::vector<std::vector<lti::RationalFunction>> channel_factors_;  // c_j(s) as factors
  bool isotropic_ = false;
};

/// State space of the plant P = K_S G_R G_B at speed Ω: states [q_x, q_y, q̇_x, q̇_y, i_x, i_y]
/// (4n + 2n_b), inputs the 2n_b current references [A], outputs the 2n_s sensor signals [m].
lti::StateSpace plant_state_space(const AmbMachine& machine, double speed_rad_s);

/// State space of the controller G_C (without the feedback sign): inputs the 2n_s sensor
/// signals, outputs the 2n_b current references.
lti::StateSpace controller_state_space(const AmbMachine& machine);

/// State space of L0 at the break point (series connection of plant and controller).
lti::StateSpace open_loop_state_space(const AmbMachine& machine, double speed_rad_s,
                                      LoopBreakPoint at);

/// State space of the closed loop with negative feedback, inputs the disturbance added to the
/// current references (2n_b) and outputs the sensor signals (2n_s); its A matrix carries the
/// closed-loop poles.
lti::StateSpace closed_loop_state_space(const AmbMachine& machine, double speed_rad_s);

/// The same closed loop with a real gain matrix K (2n_b×2n_b) between the controller and the
/// bearings, f = G_B K i_ref: paper 000's current-stiffness uncertainty K_B (section 3).
lti::StateSpace closed_loop_state_space(const AmbMachine& machine, double speed_rad_s,
                                        const Eigen::MatrixXd& bearing_gain);

}  // namespace ambra::models
