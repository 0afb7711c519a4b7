#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "ambra/analysis/root.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::analysis {

/// Direction of whirl of a closed-loop mode of a rotor, from its eigenvector (see ModalPole).
enum class Whirl {
  kForward,         ///< orbit turning with the spin (x toward y for Ω > 0)
  kBackward,        ///< against the spin
  kMixed,           ///< elliptic orbit without a clear sense (|whirl ratio| < 0.5)
  kDegenerate,      ///< x and y modes coincide (standstill, isotropic machine): no defined sense
  kNotOscillatory,  ///< real pole
};

/// A closed-loop pole of the machine with the rotor mode that dominates it.
/// For the eigenvector v of λ (Im λ > 0) with modal parts q_x, q_y, the dominant mode k maximizes
/// M_kk (|q_x,k|² + |q_y,k|²); its whirl ratio is
///   r = (|q_x,k + j q_y,k|² − |q_x,k − j q_y,k|²) / (|q_x,k + j q_y,k|² + |q_x,k − j q_y,k|²),
/// +1 for a circular forward orbit (q_y = −j q_x: x = cos ωt, y = sin ωt) and −1 backward.
struct ModalPole {
  Root root;
  int mode = -1;          ///< dominant rotor mode (0-based), −1 for controller/current states
  std::string mode_name;  ///< "translation", "bending", ..., or "controller"
  double whirl_ratio = 0.0;
  Whirl whirl = Whirl::kNotOscillatory;
};

/// Closed-loop poles of the machine at one speed with mode and whirl labels, sorted by natural
/// frequency; complex poles are listed once, with Im λ > 0.
std::vector<ModalPole> closed_loop_modal_poles(const models::AmbMachine& machine,
                                               double speed_rad_s);

/// Sets pole.whirl_ratio and pole.whirl from the x and y parts q_x, q_y of its dominant mode (the
/// ratio r above; |r| > 0.5 forward or backward, else mixed), or kDegenerate where another of
/// `eigenvalues` lies within 1e-6 relative of eigenvalues(self), the pole's own: an x–y pair
/// of an isotropic rotor at standstill, whose eigenvectors may be any combination.
void label_whirl(ModalPole& pole, std::complex<double> qx, std::complex<double> qy,
                 const Eigen::VectorXcd& eigenvalues, Eigen::Index self);

/// Campbell-like sweep of the closed-loop poles over speed.
struct CampbellOptions {
  int speeds = 51;                   ///< equally spaced speeds from 0 to the top speed, ≥ 2
  double max_speed_rad_s = 0.0;      ///< top speed; 0 = the machine's max_speed_rpm
  double max_frequency_hz = 5000.0;  ///< poles above this natural frequency are not reported

  /// Throws std::invalid_argument naming the field: speeds in [2, 10⁵], max_speed_rad_s finite and
  /// ≥ 0, max_frequency_hz finite and > 0.
  void validate() const;
};

struct CampbellPoint {
  double speed_rad_s = 0.0;
  double speed_rpm = 0.0;
  /// lti::classify_poles() of every closed-loop pole with lti::imaginary_axis_band() of the
  /// closed-loop A: a pole within the band (a mode without stiffness) is marginal.
  lti::StabilityVerdict stability = lti::StabilityVerdict::kUnstable;
  /// stability is kStable: every closed-loop pole has Re λ < -band.
  bool stable = false;
  /// Oscillatory poles (Im λ > 0) up to max_frequency_hz, and every pole that is not stable.
  std::vector<ModalPole> poles;
};

struct CampbellResult {
  std::string machine;
  std::vector<CampbellPoint> points;
  bool stable_over_range = false;
  double first_unstable_speed_rpm = -1.0;  ///< −1 when stable at every speed swept
  double min_damping = 0.0;                ///< over all listed poles and speeds
  double min_damping_speed_rpm = 0.0;
  double min_damping_frequency_hz = 0.0;
  std::string min_damping_mode;
};

CampbellResult sweep_campbell(const models::AmbMachine& machine, const CampbellOptions& options);

/// Appends the point at speed_rad_s to a sweep: `poles` are every pole at that speed (Im λ ≥ 0
/// for pairs), `band` [rad/s] the half-width of the imaginary axis (a pole with Re λ ≥ −band is
/// not stable); the listed poles, the verdict and the sweep's least damped pole as in
/// sweep_campbell.
void append_campbell_point(CampbellResult& result, double speed_rad_s,
                           const std::vector<ModalPole>& poles, double band,
                           double max_frequency_hz);

}  // namespace ambra::analysis
