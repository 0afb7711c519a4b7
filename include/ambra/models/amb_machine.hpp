#pragma once

#include <Eigen/Dense>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ambra/models/controller_block.hpp"
#include "ambra/models/magnetic_bearing.hpp"

namespace ambra::models {

/// Modal rotor model of paper 000 eq. A2–A3: n modal coordinates per lateral direction (rigid
/// translation, rigid tilt, bending modes, ...), the same in x and in y.
///
/// With q_x, q_y ∈ ℝⁿ the modal coordinates, f_x, f_y ∈ ℝ^{n_b} the bearing forces and Ω the
/// spin speed [rad/s] (positive rotating x toward y), the equations of motion are (A2 as
/// printed, reading "ΩG_S" as ΩG·s and "ΩD" as the circulatory term of rotating damping — see
/// docs/machine-model.md):
///
///   [Ms² + Ds + K_e      ΩGs + ΩD     ] [q_x]   [B_b f_x]
///   [−ΩGs − ΩD        Ms² + Ds + K_e  ] [q_y] = [B_b f_y],   K_e = K − B_b diag(k_p) B_bᵀ,
///
/// and the sensor-plane displacements are p_x = C_S q_x, p_y = C_S q_y.
struct ModalRotor {
  Eigen::MatrixXd mass;                 ///< M, n×n, symmetric positive definite [modal kg]
  Eigen::MatrixXd damping;              ///< D, n×n, symmetric PSD [N·s/m modal]
  Eigen::MatrixXd stiffness;            ///< K, n×n, symmetric PSD [N/m modal]
  Eigen::MatrixXd gyroscopic;           ///< G, n×n, symmetric [kg·m² modal] (A3 prints G·10³)
  Eigen::MatrixXd bearing_input;        ///< B_b, n×n_b: modal forces per bearing force [-]
  Eigen::MatrixXd sensor_output;        ///< C_S, n_s×n: sensor displacement per modal coordinate
  bool circulatory_damping = true;      ///< include the ±ΩD terms of A2 (rotating damping)
  std::vector<std::string> mode_names;  ///< n names ("translation", ...); empty: "mode 1", ...

  /// The name of mode k (0-based): mode_names[k] or "mode k+1".
  std::string mode_name(int k) const {
    return k < static_cast<int>(mode_names.size()) ? mode_names[k]
                                                   : "mode " + std::to_string(k + 1);
  }

  int num_modes() const { return static_cast<int>(mass.rows()); }
  int num_bearings() const { return static_cast<int>(bearing_input.cols()); }
  int num_sensors() const { return static_cast<int>(sensor_output.rows()); }
};

/// One radial bearing axis pair (x and y identical) with a current-controlled amplifier,
/// paper 000 eq. A1: f = G_B1(s) i_ref, G_B1 = k_C k_I / (L_dyn s + k_I), and the negative
/// stiffness k_p entering the rotor as K − B_b k_p B_bᵀ.
struct RadialBearing {
  std::string name;
  double current_stiffness_n_per_a = 0.0;   ///< k_C [N/A]
  double negative_stiffness_n_per_m = 0.0;  ///< k_p [N/m], ≥ 0
  double dynamic_inductance_h = 0.0;        ///< L_dyn [H]
  double current_feedback_v_per_a = 0.0;    ///< k_I [V/A], the current-loop gain
  /// The nonlinear magnetic circuit of each of the bearing's two axes (x and y alike), for the
  /// time-domain simulation (issue 9); absent: the bearing is known by its linear values only.
  std::optional<RadialBearingAxisParameters> magnetics;
  /// Bandwidth of the current loop k_I/L_dyn [rad/s].
  double current_loop_pole_rad_s() const { return current_feedback_v_per_a / dynamic_inductance_h; }
};

/// Decentralized-plus-coupling controller of paper 000 eq. A4, per direction:
///   i_ref,dir = −coupling · diag(c_1(s), …, c_{n_c}(s)) · T_S · p_dir      (dir = x, y)
/// where c_j is the series product of the blocks that apply to controller channel j and T_S
/// (n_c×n_s) maps the sensor planes to the controller's channels: the identity for the paper's
/// decentralized controller (channel j = sensor plane j), the inverse of C_S's rigid-body
/// columns for a modal (translatory/rotary) controller, whose coupling is then the inverse of
/// B_b's rigid-body rows (paper 000, section 5: "separate the controller into translatory and
/// rotary mode controllers"). The overall controller is blockdiag(x, y); the minus sign is the
/// negative feedback convention. Channels of the whole machine are ordered
/// [x_1 … x_{n_s}, y_1 … y_{n_s}] for sensors and [x_1 … x_{n_b}, y_1 … y_{n_b}] for bearings
/// (the same blocks in x and y).
struct CrossCoupledController {
  std::vector<ControllerBlock> blocks;  ///< in series, input side first
  Eigen::MatrixXd coupling;             ///< n_b×n_c static matrix (A4: [[1, 0.36], [0.36, 1]])
  Eigen::MatrixXd sensor_transform;     ///< T_S, n_c×n_s; empty: the identity (n_c = n_s)
  /// Names of the controller channels for reports ("translation", "tilt"); may be empty.
  std::vector<std::string> channel_names;
  int num_channels(int num_sensors) const {
    return sensor_transform.size() == 0 ? num_sensors : static_cast<int>(sensor_transform.rows());
  }
};

/// The modal (translatory/rotary) structure for the rotor's rigid-body modes: T_S = inverse of
/// the columns of C_S of those modes (sensor planes → modal displacements [m, rad]) and
/// coupling = inverse of the rows of B_b of those modes (modal force demands → bearing
/// currents), so that channel j of the blocks controls rigid mode j alone (to the extent the
/// flexible modes stay out of the sensors). `rigid_modes` are mode indices (0-based); their
/// number must equal n_s and n_b. Throws MachineFieldError("controller.structure") when the
/// counts differ or either matrix is singular.
struct ModalStructure {
  Eigen::MatrixXd sensor_transform;
  Eigen::MatrixXd coupling;
  std::vector<std::string> channel_names;  ///< the rigid modes' names ("mode 3" when unnamed)
};
ModalStructure modal_structure(const ModalRotor& rotor, const std::vector<int>& rigid_modes);

/// The modes with zero modal stiffness (K's row and column zero): the rigid-body modes of a
/// free-free modal rotor.
std::vector<int> rigid_body_modes(const ModalRotor& rotor);

/// The real-parametric uncertainty of an AMB machine (paper 000, section "UNCERTAINTY MODEL"):
///   K_B = diag(k_1, …, k_{2n_b}),  k_i ∈ [bearing_lower, bearing_upper]  independent,
///   K_S = diag(s_1, …, s_{n_s}, s_1, …, s_{n_s}),  s_j ∈ [sensor_lower, sensor_upper],
/// K_B between controller and bearings (current-stiffness factors), K_S multiplying the nominal
/// sensor gains, the x and y channels of one sensor plane equal (k₁₁ = k₃₃, k₂₂ = k₄₄). Factors
/// are dimensionless. The box every robustness method of ambra treats alike.
struct GainBox {
  double bearing_lower = 1.0;
  double bearing_upper = 1.0;
  double sensor_lower = 1.0;
  double sensor_upper = 1.0;
};

/// The uncertainty of paper 000 section 3, for the generalized Nyquist diagram: the box of
/// diagonal real factors (paper: K_B factors in [0.5, 1.5], sensors ±10 %), and beyond it a phase
/// error of K_B's diagonal up to ±phase and x–y cross-coupling within each bearing up to
/// cross_coupling × the smaller diagonal entry.
struct GainUncertainty {
  GainBox gains{0.5, 1.5, 0.9, 1.1};
  double phase_rad = 0.0;            ///< |phase| of the diagonal factors [rad] (paper: ≈ 5° lag)
  double cross_coupling = 0.0;       ///< ratio of the x–y terms (paper: 0.15, NSNS bearing)
  double structured_min_hz = 800.0;  ///< band where D-scaled regions are used (Figure 4)
  double structured_max_hz = 1100.0;
  double performance_radius = 0.5;  ///< radius of the circle around −1 (Figure 4)
};

/// The touchdown (retainer) bearings, one at each bearing plane, for the time-domain simulation:
/// the rotor's bearing-plane displacement r = |(x, y)| (x = (B_bᵀ q_x)_b) touches when
/// r > clearance, and the contact pushes back radially with max(0, stiffness·(r − clearance) +
/// damping·ṙ) (penalty contact, never pulling; no friction).
struct TouchdownBearing {
  double clearance_m = 0.0;                ///< radial clearance, > 0 and below the magnetic gap
  double contact_stiffness_n_per_m = 0.0;  ///< > 0 [N/m]
  double contact_damping_n_s_per_m = 0.0;  ///< ≥ 0 [N·s/m]
};

/// The whole machine: rotor, bearings (one per column of B_b), sensor gains and controller.
/// Plain data; use validate_machine() (or the file reader, which calls it) before analysis.
struct AmbMachine {
  std::string name;
  ModalRotor rotor;
  std::vector<RadialBearing> bearings;  ///< n_b entries
  std::vector<double> sensor_gains;     ///< 2·n_s entries in channel order, nominal 1 [-]
  CrossCoupledController controller;
  double nominal_speed_rad_s = 0.0;           ///< Ω used when no speed is given
  double max_speed_rad_s = 0.0;               ///< top of the speed range (Campbell sweeps)
  GainUncertainty uncertainty;                ///< for the generalized Nyquist diagram (issue 5)
  std::optional<TouchdownBearing> touchdown;  ///< the same at every bearing plane; may be absent

  int num_inputs() const { return 2 * rotor.num_bearings(); }  ///< bearing current channels
  int num_outputs() const { return 2 * rotor.num_sensors(); }  ///< sensor channels
  /// "x1", "x2", …, "y1", … for bearing channels (named after the bearings when they are).
  std::vector<std::string> bearing_channel_names() const;
  std::vector<std::string> sensor_channel_names() const;
};

/// A machine description that breaks a rule of validate_machine(); field() names the offending
/// field as machine files spell it ("rotor.M", "bearings[1].kc", "sensors.gains", ...).
class MachineFieldError : public std::invalid_argument {
 public:
  MachineFieldError(std::string field, const std::string& expectation)
      : std::invalid_argument("machine: " + field + ": " + expectation),
        field_(std::move(field)),
        expectation_(expectation) {}
  const std::string& field() const noexcept { return field_; }
  const std::string& expectation() const noexcept { return expectation_; }

 private:
  std::string field_;
  std::string expectation_;
};

/// Checks dimensions and physics: M symmetric positive definite, D and K symmetric positive
/// semidefinite, G symmetric, B_b n×n_b, C_S n_s×n, n_b bearings with positive k_C, L_dyn, k_I
/// and non-negative k_p, 2·n_s positive finite sensor gains, a sensor transform of n_c×n_s (or
/// none) and a coupling of n_b×n_c, block channels below n_c, finite
/// entries everywhere, and non-negative speeds. Throws MachineFieldError naming the field.
void validate_machine(const AmbMachine& machine);

/// Converts between rpm (1/min, used at the edges) and rad/s (used inside).
constexpr double rpm_to_rad_s(double rpm) { return rpm * 3.14159265358979323846 / 30.0; }
constexpr double rad_s_to_rpm(double rad_s) { return rad_s * 30.0 / 3.14159265358979323846; }

}  // namespace ambra::models
