#pragma once

#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "ambra/models/amb_machine.hpp"
#include "ambra/models/rotor_geometry.hpp"

namespace ambra::models {

/// The matrices of one Timoshenko beam element in one lateral plane, degrees of freedom
/// [w₁, θ₁, w₂, θ₂] (deflection [m] and cross-section rotation [rad] at its two ends, θ
/// positive where w grows along z). With Φ = 12EI/(κGAL²) (0 without shear deformation):
///
///   K = EI/((1 + Φ)L³)·[12, 6L, −12, 6L; 6L, (4 + Φ)L², −6L, (2 − Φ)L²; …],
///   M = M_t + M_r, translational M_t = μL/(1 + Φ)²·[...], rotary M_r = j/((1 + Φ)²L)·[...],
///   P = the rotary matrix with the polar inertia per length p in place of j,
///
/// μ the mass per length [kg/m], j and p the diametral and polar inertia per length [kg·m]
/// (Przemieniecki, "Theory of Matrix Structural Analysis", 1968; Friedman and Kosmatka 1993,
/// "An improved two-node Timoshenko beam finite element", Computers & Structures 47(3); as in
/// Friswell, Penny, Garvey, Lees, "Dynamics of Rotating Machines", 2010, chapter 5). The gyroscopic
/// matrix of the two-plane model is ±ΩP between the planes (see FiniteElementRotor).
struct BeamElementMatrices {
  Eigen::Matrix4d stiffness;
  Eigen::Matrix4d mass;
  Eigen::Matrix4d polar;
};

/// The element of length L with bending stiffness EI [N·m²], shear stiffness κGA [N] (infinite
/// or 0 → no shear deformation), mass, diametral and polar inertia per length.
BeamElementMatrices timoshenko_element(double length_m, double bending_stiffness_n_m2,
                                       double shear_stiffness_n, double mass_per_length_kg_m,
                                       double diametral_inertia_per_length_kg_m,
                                       double polar_inertia_per_length_kg_m);

/// The assembled finite-element rotor in one lateral plane (the same in x–z and y–z), free-free.
/// Degrees of freedom [w₀, θ₀, w₁, θ₁, …] at nodes z₀ = 0 < z₁ < … < z_N = length. In the
/// two-plane form with x = [w_x; θ_x], y = [w_y; θ_y] the equations are those of ModalRotor
/// with these matrices in place of the modal ones:
///   M ẍ + Ω P ẏ + K x = f_x,   M ÿ − Ω P ẋ + K y = f_y.
struct FiniteElementRotor {
  Eigen::VectorXd node_positions_m;
  Eigen::MatrixXd mass;  ///< M, 2(N+1) square, symmetric positive definite [kg, kg·m, kg·m²]
  Eigen::MatrixXd stiffness;       ///< K, symmetric positive semidefinite, two rigid-body modes
  Eigen::MatrixXd polar;           ///< P, symmetric PSD: the gyroscopic matrix per unit speed
  std::vector<int> bearing_nodes;  ///< the node of each bearing plane
  std::vector<int> sensor_nodes;   ///< the node of each sensor plane
  std::vector<PassiveSupport> supports;  ///< RotorGeometry::supports
  std::vector<int> support_nodes;        ///< the node of each support

  int num_nodes() const { return static_cast<int>(node_positions_m.size()); }
  int num_dofs() const { return 2 * num_nodes(); }
};

/// Meshes and assembles the rotor: nodes at every section end, disk, support, bearing and sensor
/// position,
/// intervals between them divided into equal elements no longer than max_element_length_m. A
/// conical section's element takes the diameters at its midpoint (the stepped approximation;
/// its error falls as the square of the element length). Validates the geometry first.
FiniteElementRotor build_finite_element_rotor(const RotorGeometry& geometry);

/// The full finite-element rotor on its passive supports in both planes,
/// q = [w_x, θ_x, …; w_y, θ_y, …] (2 × num_dofs):
///   M₂ q̈ + (Ω G₂ + C_s) q̇ + (K₂ + K_s) q = 0,
/// M₂ = [M 0; 0 M], K₂ = [K 0; 0 K], G₂ = [0 P; −P 0], and the supports' K_s and C_s
/// (PassiveSupport's coefficients at their nodes' deflections) [kg, N/m, N·s/m, kg·m²].
struct SupportedRotorMatrices {
  Eigen::MatrixXd mass;               ///< M₂
  Eigen::MatrixXd stiffness;          ///< K₂, the shaft's alone
  Eigen::MatrixXd support_stiffness;  ///< K_s
  Eigen::MatrixXd support_damping;    ///< C_s
  Eigen::MatrixXd gyroscopic;         ///< G₂, per unit speed
};

SupportedRotorMatrices supported_rotor_matrices(const FiniteElementRotor& rotor);

/// The poles of the full finite-element rotor on its passive supports at spin speed Ω [rad/s]:
/// the eigenvalues of the two-plane model
///   [M 0; 0 M][ẍ; ÿ] + (Ω[0 P; −P 0] + C_s)[ẋ; ẏ] + ([K 0; 0 K] + K_s)[x; y] = 0,
/// C_s and K_s the supports' coefficients at their nodes' deflections, sorted by imaginary part
/// then real part. Without supports the rigid-body modes give poles at 0 (and, spinning, the
/// free tilt's nutation at ±jI_pΩ/I_d).
/// None when the eigenvalue iteration does not converge.
std::optional<std::vector<std::complex<double>>> supported_rotor_poles(
    const FiniteElementRotor& rotor, double speed_rad_s);

/// Mass, centre of gravity and inertias of the rigid rotor from the finite-element mass matrix
/// (rigid translation t and rotation r about z = 0: m = tᵀMt, z_cg = tᵀMr/m,
/// I_d = rᵀMr − m z_cg², about the centre of gravity), and the polar inertia (tᵀ... of P).
struct RotorMassProperties {
  double mass_kg = 0.0;
  double center_of_gravity_m = 0.0;
  double diametral_inertia_kg_m2 = 0.0;  ///< about the centre of gravity
  double polar_inertia_kg_m2 = 0.0;
  double length_m = 0.0;
};

RotorMassProperties rotor_mass_properties(const FiniteElementRotor& rotor);

/// The free-free modes of Kφ = ω²Mφ at standstill, mass normalized (ΦᵀMΦ = I): the two
/// rigid-body modes first (translation and tilt about the centre of gravity, built exactly, at
/// ω = 0), then the bending modes by increasing frequency.
struct FreeFreeModes {
  Eigen::VectorXd frequencies_rad_s;  ///< ω_k, the first two 0
  Eigen::MatrixXd shapes;             ///< Φ, num_dofs × modes [1/√kg per unit]
};

/// None when the generalized eigensolver fails: masses and stiffnesses spanning so many decades
/// that M is not positive definite to rounding, or a result that is not finite.
std::optional<FreeFreeModes> free_free_modes(const FiniteElementRotor& rotor);

/// How the finite-element rotor is reduced to the modal rotor of the machine model.
struct ModalReductionOptions {
  /// Bending modes kept after the two rigid-body modes; or, when max_frequency_hz > 0, every
  /// bending mode below that frequency.
  int bending_modes = 2;
  double max_frequency_hz = 0.0;
  /// Modal damping ratio of each kept bending mode (D_kk = 2ζ_kω_k); one value applies to all,
  /// none: undamped. The rigid-body modes have no structural damping.
  std::vector<double> damping_ratios;
  /// Rayleigh damping of the shaft instead, C = αM + βK on its bending modes:
  /// D_kk = α + βω_k² (ζ_k = α/(2ω_k) + βω_k/2); α [1/s], β [s]. The rigid-body modes get none
  /// (α on them would be damping against the ground, which a free rotor does not have). Not
  /// with damping_ratios.
  double rayleigh_mass_per_s = 0.0;
  double rayleigh_stiffness_s = 0.0;
  bool circulatory_damping = true;  ///< ModalRotor::circulatory_damping

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// The modal rotor of the machine model: the kept free-free modes Φ_r, M = I, K = diag(ω²),
/// D = diag(2ζω), G = Φ_rᵀPΦ_r, B_b and C_S the modal deflections at the bearing and sensor
/// nodes (B_b(k, j) = Φ(w at bearing j, k), C_S = its sensor-node rows). Mode names
/// "translation", "tilt", "bending 1", ….
ModalRotor reduce_to_modal_rotor(const FiniteElementRotor& rotor, const FreeFreeModes& modes,
                                 const ModalReductionOptions& options);

/// The options that keep all `bending_modes` bending modes of a mesh: the full finite-element
/// model in modal coordinates (an exact change of basis). The modes `reduction` keeps have its
/// damping ratios; the others the smallest of them (none given: undamped), so that the full
/// model is damped no more than the reduced one says.
ModalReductionOptions keep_every_mode(const ModalReductionOptions& reduction, int bending_modes);

/// The modal damping of `modal` (its D, in the coordinates of `modes`) in the finite-element
/// coordinates of one plane: C = (MΦ) D (MΦ)ᵀ, which Φᵀ C Φ = D inverts because ΦᵀMΦ = I. Needs
/// every mode (a square Φ).
Eigen::MatrixXd physical_damping(const FiniteElementRotor& rotor, const FreeFreeModes& modes,
                                 const ModalRotor& modal);

}  // namespace ambra::models
