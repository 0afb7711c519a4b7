#pragma once

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ambra/lti/state_space.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::simulation {

/// How the bearing forces are computed.
/// - kNonlinear: every bearing's magnetic circuit (RadialBearing::magnetics, required) with the
///   pole fluxes as states, Faraday's law per coil, unipolar coils clipped at zero current, the
///   current loop u = k_I (i_ref − i) saturated at ±max_voltage_v and the references clipped to
///   [0, max_current_a] (docs/large-signal.md, "Time-domain model").
/// - kLinear: paper 000 eq. A1 exactly, f = k_C i + k_p x with L_dyn di/dt = k_I (i_ref − i) and
///   no limits: the model the frequency-domain analyses use, for validation.
/// - kNone: no bearing forces (the free rotor: energy and momentum checks).
enum class ActuatorModel { kNonlinear, kLinear, kNone };

/// The controller in continuous time (its states integrated with the rest) or sampled: discretized
/// by the bilinear (Tustin) transform at the sample rate, the sensors read at t_k = k/f_s, the
/// command held from t_k + delay until the next one is applied (zero-order hold).
enum class ControllerTiming { kContinuous, kSampled };

/// A half-sine force pulse at a bearing plane ("hammer"): F(t) = (π J / (2τ)) sin(π (t − t0)/τ)
/// for t0 ≤ t ≤ t0 + τ, so that ∫F dt = J.
struct ForcePulse {
  int bearing = 0;           ///< 0-based bearing index
  int direction = 0;         ///< 0 = x, 1 = y
  double impulse_n_s = 0.0;  ///< J [N·s]
  double duration_s = 5e-4;  ///< τ [s], > 0
  double start_s = 0.0;      ///< t0 [s]
};

/// A force step at a bearing plane: F(t) = force for t ≥ start.
struct ForceStep {
  int bearing = 0;
  int direction = 0;
  double force_n = 0.0;
  double start_s = 0.0;
};

/// Spin speed: constant start_rad_s before ramp_start_s, linear to end_rad_s at ramp_end_s,
/// constant after (ramp_end_s ≤ ramp_start_s: no ramp, the start speed throughout).
struct SpeedProfile {
  double start_rad_s = 0.0;
  double end_rad_s = 0.0;
  double ramp_start_s = 0.0;
  double ramp_end_s = 0.0;
  double speed_rad_s(double t) const;
  double acceleration_rad_s2(double t) const;
  double angle_rad(double t) const;  ///< ∫₀ᵗ Ω dt
};

/// Residual unbalance at the bearing planes: mass × eccentricity U_b [kg·m] at angle φ_b in the
/// rotor frame. It forces bearing plane b with U_b (Ω² cos(θ+φ_b) + Ω̇ sin(θ+φ_b)) in x and
/// U_b (Ω² sin(θ+φ_b) − Ω̇ cos(θ+φ_b)) in y, θ = ∫Ω dt.
struct Unbalance {
  std::vector<double> unbalance_kg_m;  ///< n_b entries, or empty for none
  std::vector<double> angle_rad;       ///< n_b entries (empty: all 0)
};

/// Everything a run needs besides the machine.
struct SimulationOptions {
  double duration_s = 0.2;
  /// Factor on the controller's output (paper 000's hammer and run-up tests vary it) [-].
  double gain_factor = 1.0;
  ActuatorModel actuator = ActuatorModel::kNonlinear;
  ControllerTiming timing = ControllerTiming::kContinuous;
  double sample_rate_hz = 10000.0;  ///< kSampled only [Hz]
  double delay_s = 0.0;             ///< kSampled only: computation delay, ≥ 0 [s]
  /// Standard deviation of white sensor noise [m], drawn independently per sensor channel and
  /// held over each period of noise_rate_hz (the sample rate when sampled); 0: none.
  double sensor_noise_m = 0.0;
  double noise_rate_hz = 20000.0;
  unsigned noise_seed = 1;
  SpeedProfile speed;
  std::vector<ForcePulse> pulses;
  std::vector<ForceStep> steps;
  Unbalance unbalance;
  /// Gravity [m/s²] acting along −y on the rigid rotor; the run starts in the static
  /// equilibrium it implies (rotor levitated where the integral action puts it).
  double gravity_m_s2 = 0.0;
  bool use_touchdown = true;  ///< contact with the machine's touchdown bearings when it has them
  /// Initial modal displacements and velocities added to the equilibrium (empty: none), each 2n
  /// entries [q_x, q_y] / [q̇_x, q̇_y].
  Eigen::VectorXd initial_displacement;
  Eigen::VectorXd initial_velocity;
  double output_rate_hz = 10000.0;  ///< rate of the recorded trace [Hz]; ≤ 2e6 rows per run
  double relative_tolerance = 1e-6;
  /// Absolute tolerance in units of each state's scale (1 µm modal displacement, 1 mm/s, the
  /// bias flux, 1 mA, the controller's response to 1 µm): 1e-6 is 1 pm.
  double absolute_tolerance = 1e-6;
  long max_steps = 20'000'000;  ///< accepted plus rejected steps before giving up
  /// Called now and then with the fraction of the duration done (for progress on stderr); may be
  /// empty. Must be safe to call from the simulating thread.
  std::function<void(double)> progress;

  /// Throws std::invalid_argument naming the field for what needs no machine: durations, rates,
  /// tolerances and the trace size (≤ 2·10⁶ rows) finite and positive, every speed, force, time
  /// and initial state finite, a delay only with the sampled controller. simulate() also checks
  /// the bearing indices and sizes against the machine.
  void validate() const;
};

/// The recorded run, one row per output instant. Channel order as elsewhere: x of bearings
/// 1..n_b, then y; coil columns per axis [magnet 1 (pulls +), magnet 2 (pulls −)].
struct SimulationTrace {
  std::vector<double> time_s;
  Eigen::MatrixXd modal_displacement;      ///< rows × 2n: [q_x, q_y] [modal m]
  Eigen::MatrixXd modal_velocity;          ///< rows × 2n: [q̇_x, q̇_y] [modal m/s]
  Eigen::MatrixXd bearing_displacement_m;  ///< rows × 2n_b: B_bᵀ q at the bearing planes
  Eigen::MatrixXd sensor_signal_m;         ///< rows × 2n_s: K_S C_S q (+ noise)
  Eigen::MatrixXd control_current_a;       ///< rows × 2n_b: the controller's command i_c
  Eigen::MatrixXd coil_current_a;          ///< rows × 4n_b (kNonlinear) or 2n_b (kLinear)
  Eigen::MatrixXd coil_voltage_v;          ///< rows × 4n_b (kNonlinear) or 2n_b (kLinear)
  Eigen::MatrixXd contact_force_n;         ///< rows × n_b: radial touchdown force
  std::vector<double> speed_rad_s;
};

/// The large-signal verdict of paper 000 section 5's experiments.
/// - kContact: the rotor touched a touchdown bearing.
/// - kUnstable: the motion grows (or leaves the magnetic gap, or the states stop being finite).
/// - kLimitCycle: a sustained oscillation after the forcing has ended (with unbalance: a sustained
///   oscillation besides the synchronous response).
/// - kStable: the motion decays (with unbalance: all but the synchronous response decays).
enum class Verdict { kStable, kLimitCycle, kUnstable, kContact };

enum class IntegrationStatus { kCompleted, kStepLimit, kStepTooSmall, kNonFinite };

/// Peaks over the whole run (evaluated at every accepted step, not only the recorded rows).
struct SimulationPeaks {
  std::vector<double> bearing_radius_m;  ///< n_b: max |(x, y)| at each bearing plane
  double coil_current_a = 0.0;           ///< max |coil current| (kLinear: |i_c| + i0 unknown: |i|)
  double control_current_a = 0.0;        ///< max |i_c| commanded
  double coil_voltage_v = 0.0;           ///< max |amplifier voltage|
  double contact_force_n = 0.0;
  /// Fraction of the run with some coil reference at max_current_a / some amplifier at
  /// ±max_voltage_v (kNonlinear only) [-].
  double current_limited_fraction = 0.0;
  double voltage_saturated_fraction = 0.0;
  int contact_events = 0;                 ///< separate touchdowns
  std::optional<double> first_contact_s;  ///< interpolated between steps
};

struct SimulationResult {
  IntegrationStatus status = IntegrationStatus::kCompleted;
  Verdict verdict = Verdict::kStable;
  SimulationTrace trace;
  SimulationPeaks peaks;
  /// Motion amplitude (max over bearings of the largest radial excursion from the window's mean)
  /// in the last fifth of the run and in the fifth before it [m]: the verdict's evidence. With
  /// unbalance, the part periodic with the rotor fitted out (least squares on 1, cos hθ, sin hθ of
  /// the rotor angle θ, h = 1..3) and fifths of the constant-speed dwell after the speed ramp (when
  /// there is one).
  double late_amplitude_m = 0.0;
  double previous_amplitude_m = 0.0;
  long accepted_steps = 0;
  long rejected_steps = 0;
  double final_time_s = 0.0;
};

/// The first bearing (0-based) without a magnetic circuit, which the nonlinear actuator needs;
/// none when every bearing has one.
std::optional<int> first_bearing_without_magnetics(const models::AmbMachine& machine);

/// Paper 000's hammer test (section 5): a half-sine blow of `impulse_n_s` lasting `pulse_s` at
/// `bearing` (0-based) in `direction` (0 = x) 10 ms into a run of `duration_s` at constant speed,
/// with gravity 9.81 m/s² along −y, the continuous controller and the nonlinear bearings.
/// Defaults: 1 N·s over 0.5 ms (a hard blow, ~3 kN peak), 0.5 s.
SimulationOptions hammer_test_options(double speed_rad_s, double impulse_n_s = 1.0,
                                      double pulse_s = 5e-4, int bearing = 0, int direction = 0,
                                      double duration_s = 0.5);

/// The gain factors of paper 000's tests, 0.5, 0.6, …, 2.4 (20 runs).
std::vector<double> paper_gain_factors();

/// Simulates the machine in time (issue 9): the modal rotor of paper 000 eq. A2 with the speed
/// Ω(t) of the options (gyroscopic Ω G q̇ and Ω̇ G q, circulatory ΩD), the bearings as
/// options.actuator says, the controller of A4 times gain_factor (continuous or sampled),
/// sensors K_S C_S q plus noise, forces at the bearing planes (pulses, steps, unbalance,
/// gravity) and the touchdown bearings. Integrated by Boost.Odeint's Dormand–Prince 5(4) with
/// error control between breakpoints (samples, pulse edges, output instants), so that no step
/// straddles a discontinuity of the inputs. Throws std::invalid_argument for options that make no
/// sense (non-positive duration, bad indices, kNonlinear without magnetics on every bearing); a
/// run that cannot finish is a status in the result.
SimulationResult simulate(const models::AmbMachine& machine, const SimulationOptions& options);

/// Runs simulate() for each gain factor, on up to `threads` threads (0: the machine's cores);
/// results in the order of the factors. options.progress is called with the fraction of runs done.
std::vector<SimulationResult> simulate_gain_sweep(const models::AmbMachine& machine,
                                                  const SimulationOptions& options,
                                                  std::span<const double> gain_factors,
                                                  unsigned threads = 0);

/// The rigid rotor's mass carried by each bearing plane [kg], n_b entries: the bearing forces
/// that hold the rotor against unit gravity with the controller's integral action keeping the
/// sensors at zero (the static equilibrium of simulate()), divided by g.
std::vector<double> bearing_plane_masses(const models::AmbMachine& machine);

/// ISO 1940-1 residual unbalance of balance grade G [mm/s] at maximum speed Ω_max: eccentricity
/// e = G/Ω_max, U_b = m_b e at each bearing plane (m_b from bearing_plane_masses), the planes'
/// angles 0 and `plane_angle_rad` alternately (90° by default: static and couple unbalance both
/// present, so every rigid-body mode is excited).
Unbalance iso1940_unbalance(const models::AmbMachine& machine, double grade_mm_s,
                            double max_speed_rad_s, double plane_angle_rad = 1.5707963267948966);

/// The machine with each bearing's k_C, k_p and L_dyn replaced by its magnetic circuit's
/// linearization at the centred, unloaded rotor (evaluate_axis at i_c = 0, x = 0): the linear
/// model the nonlinear simulation must agree with at small amplitudes. Throws
/// std::invalid_argument when a bearing has no magnetics.
models::AmbMachine linearized_at_centre(const models::AmbMachine& machine);

}  // namespace ambra::simulation
