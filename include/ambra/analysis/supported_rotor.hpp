#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ambra/analysis/machine_poles.hpp"
#include "ambra/models/finite_element_rotor.hpp"

namespace ambra::analysis {

/// How the poles of the full finite-element rotor on its passive supports were computed.
enum class SupportedRotorMethod {
  /// Shift-and-invert Arnoldi about s = 0 (Spectra's GenEigsRealShiftSolver: implicitly
  /// restarted Arnoldi, Lehoucq and Sorensen 1996) on the state matrix, each step one sparse
  /// LU solve with the supported stiffness: the poles nearest to the origin, every one below
  /// the sweep's frequency.
  kShiftInvert,
  /// Every pole, by a dense eigensolve of the 4n-state matrix: when the supports leave a
  /// rigid-body motion free (the stiffness is singular, s = 0 is a pole) or Arnoldi did not
  /// converge.
  kDense,
};

struct SupportedRotorSecondOrderSystem;  // M q̈ + C q̇ + K q = 0 with K's LU (the .cpp)

/// The full finite-element rotor (every node, both planes) on its passive supports, spinning:
///   [M 0; 0 M] q̈ + (Ω[0 P; −P 0] + [C 0; 0 C] + C_s) q̇ + ([K 0; 0 K] + K_s) q = 0,
/// q = [w_x, θ_x, …; w_y, θ_y, …] (2n = 4 × nodes), C the shaft's modal damping in physical
/// coordinates (models::physical_damping of models::keep_every_mode: the damping ratios the
/// machine file gives its kept modes, the smallest of them for every other mode), C_s and K_s
/// the supports (models::PassiveSupport) at their nodes. Built once; poles() at any speed.
class SupportedRotorEigenproblem {
 public:
  /// `modes` are the rotor's free-free modes (every one: the modal coordinates of the poles'
  /// dominant modes), `reduction` the machine file's (its damping ratios).
  SupportedRotorEigenproblem(const models::FiniteElementRotor& rotor,
                             const models::FreeFreeModes& modes,
                             const models::ModalReductionOptions& reduction);
  ~SupportedRotorEigenproblem();
  SupportedRotorEigenproblem(const SupportedRotorEigenproblem&) = delete;
  SupportedRotorEigenproblem& operator=(const SupportedRotorEigenproblem&) = delete;

  /// Whether s = 0 is not a pole (the supports hold every rigid-body motion), so that the
  /// shift-and-invert method applies.
  bool stiffness_is_regular() const { return coupled_ != nullptr; }

  /// The poles at spin speed Ω [rad/s] with |λ| ≤ 2π·max_frequency_hz at least (the dense
  /// method: all of them), one per conjugate pair (Im λ ≥ 0), labelled with the free-free mode
  /// that dominates each (the largest |η_x,k|² + |η_y,k|², η = ΦᵀMq, names "translation",
  /// "tilt", "bending 1", …) and its whirl (label_whirl of η_x,k, η_y,k), sorted by natural
  /// frequency. `band` receives the half-width [rad/s] of the imaginary axis for the verdict:
  /// 1e-8 of the largest |λ| computed (shift-and-invert; its eigenvalues are accurate to about
  /// 1e-10 relative) or lti::imaginary_axis_band of the state matrix (dense). `method` receives
  /// the method used. Throws std::runtime_error when neither method converges.
  std::vector<ModalPole> poles(double speed_rad_s, double max_frequency_hz, double& band,
                               SupportedRotorMethod& method) const;

  int num_dofs() const { return 2 * plane_dofs_; }  ///< both planes
  bool has_supports() const { return has_supports_; }

 private:
  using SecondOrderSystem = SupportedRotorSecondOrderSystem;

  std::optional<std::vector<ModalPole>> shift_invert_poles(double speed_rad_s,
                                                           double max_frequency_hz,
                                                           double& band) const;
  std::vector<ModalPole> dense_poles(double speed_rad_s, double& band) const;
  std::vector<ModalPole> label(const Eigen::VectorXcd& values, const Eigen::MatrixXcd& shapes,
                               double max_frequency_rad_s) const;

  int plane_dofs_ = 0;
  bool has_supports_ = false;
  Eigen::SparseMatrix<double> polar_;           // [0 P; −P 0], per unit speed
  std::unique_ptr<SecondOrderSystem> coupled_;  // both planes; null: K singular
  // Each plane alone, for a rotor whose planes decouple at standstill (no cross-coupled
  // support): Krylov methods find a double eigenvalue (the x and y copy) only once.
  std::unique_ptr<SecondOrderSystem> plane_x_, plane_y_;
  bool cross_coupled_ = false;
  bool identical_planes_ = false;
  Eigen::MatrixXd shaft_damping_;     // one plane's C (empty: undamped)
  Eigen::MatrixXd mass_times_modes_;  // one plane's MΦ: η = (MΦ)ᵀ w
  Eigen::VectorXd free_free_rad_s_;
  std::vector<std::string> mode_names_;
  Eigen::MatrixXd dense_mass_, dense_stiffness_, dense_damping_;  // both planes, for kDense
};

/// The Campbell diagram of the full finite-element rotor on its passive supports: the poles
/// (SupportedRotorEigenproblem::poles) at options.speeds equally spaced speeds from 0 to
/// options.max_speed_rad_s (which must be given, > 0), with append_campbell_point's verdict and
/// least damped pole. `name` is the result's machine name; `dense_points` (when given) receives
/// how many speeds needed the dense method. Throws std::invalid_argument when the rotor has no
/// supports (a free-free rotor has no Campbell diagram of its own: its rigid-body modes stay at
/// s = 0) or no top speed is given, std::runtime_error when the eigensolvers fail.
CampbellResult sweep_supported_rotor_campbell(const SupportedRotorEigenproblem& problem,
                                              const CampbellOptions& options,
                                              const std::string& name, int* dense_points = nullptr);

}  // namespace ambra::analysis
