#include "ambra/simulation/time_simulation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/io/enum_names.hpp"
#include "ambra/models/amb_loop.hpp"
#include "ambra/numerics/check.hpp"

namespace ambra::simulation {
namespace {

// The compressor of paper 000 as bundled, with the magnetic circuit the file derives from the
// appendix on both bearings, and no touchdown bearings unless a test adds them.
models::AmbMachine compressor_without_touchdown() {
  models::AmbMachine m =
      io::read_amb_machine_file(AMBRA_SOURCE_DIR "/examples/lantto-compressor.toml").machine;
  AMBRA_DEMAND(m.bearings.size() == 2 && m.bearings[0].magnetics && m.bearings[1].magnetics);
  m.touchdown.reset();
  return m;
}

SimulationOptions hammer(double impulse_n_s, double duration_s) {
  SimulationOptions o;
  o.duration_s = duration_s;
  o.pulses.push_back({0, 0, impulse_n_s, 5e-4, 0.0});
  return o;
}

// The linear closed loop's response at bearing A in x to the same half-sine pulse, by matrix
// exponentials of closed_loop_state_space (states [plant; controller], plant states
// [q_x, q_y, q̇_x, q̇_y, i_x, i_y]): an independent path to the linear answer. The pulse is made by
// a sine oscillator appended to the state over [0, τ] and dropped after it.
//
// With `motion_voltage`, the current loop also sees the voltage the moving rotor induces, which
// eq. A1 leaves out: coil m has ψ(i_m, g_m), dψ/dt = L di/dt + ∂ψ/∂g ġ, and with g1,2 = g0 ∓ x cos
// α the control current obeys L di_c/dt = k_I (i_ref − i_c) + (∂ψ/∂g) cos α ẋ at the centre. That
// is the linearization of the simulated circuit; A1's form differs from it by ~4 % of the response.
std::vector<double> linear_hammer_response(const models::AmbMachine& m, double impulse_n_s,
                                           double pulse_s, const std::vector<double>& times,
                                           bool motion_voltage = false) {
  const lti::StateSpace closed = models::closed_loop_state_space(m, 0.0);
  const Eigen::Index nx = closed.num_states();
  const int n = m.rotor.num_modes();
  const int nb = m.rotor.num_bearings();
  Eigen::MatrixXd a = closed.a();
  if (motion_voltage) {
    for (int b = 0; b < nb; ++b) {
      const models::RadialBearingAxisParameters& p = *m.bearings[b].magnetics;
      const models::AxisState centre = models::evaluate_axis(p, 0.0, 0.0);
      const double per_speed = centre.magnet1.dflux_linkage_dgap * std::cos(p.pole_angle_rad) /
                               m.bearings[b].dynamic_inductance_h;
      for (int d = 0; d < 2; ++d) {
        a.block(4 * n + d * nb + b, (2 + d) * n, 1, n) +=
            per_speed * m.rotor.bearing_input.col(b).transpose();
      }
    }
  }
  const lti::StateSpace cl(a, closed.b(), closed.c(), closed.d());
  Eigen::VectorXd force_column = Eigen::VectorXd::Zero(nx);
  force_column.segment(2 * n, n) = m.rotor.mass.llt().solve(m.rotor.bearing_input.col(0));
  const double omega = std::numbers::pi / pulse_s;
  const double peak = std::numbers::pi * impulse_n_s / (2.0 * pulse_s);
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(nx + 2, nx + 2);
  aug.topLeftCorner(nx, nx) = cl.a();
  aug.block(0, nx, nx, 1) = peak * force_column;
  aug(nx, nx + 1) = omega;
  aug(nx + 1, nx) = -omega;
  Eigen::VectorXd start = Eigen::VectorXd::Zero(nx + 2);
  start(nx + 1) = 1.0;  // w1 = sin(ωt), w2 = cos(ωt)
  const Eigen::VectorXd after_pulse = (aug * pulse_s).exp() * start;
  const Eigen::RowVectorXd bearing_a = [&] {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(nx);
    row.head(n) = m.rotor.bearing_input.col(0).transpose();
    return row;
  }();
  std::vector<double> out;
  for (double t : times) {
    if (t <= pulse_s) {
      out.push_back(bearing_a * ((aug * t).exp() * start).head(nx));
    } else {
      out.push_back(bearing_a * ((cl.a() * (t - pulse_s)).exp() * after_pulse.head(nx)));
    }
  }
  return out;
}

// Small-amplitude agreement: a 1e-4 N·s hammer moves bearing A by ~10 nm, 2e-5 of the airgap, so
// the nonlinear circuit's deviation from its linearization (second order in x/g0 and i_c/i0) is
// ~1e-5 of the response, and the integration at rtol 1e-8 adds less. 1e-3 of the peak holds both
// with margin and is 30× below the differences that A1 without the motion-induced voltage and the
// file's own k_C = 220 N/A (vs the circuit's 226.5) make, checked below so that the comparison is
// known to discriminate.
TEST(TimeSimulation, SmallHammerMatchesTheLinearizedLoop) {
  const models::AmbMachine m = compressor_without_touchdown();
  SimulationOptions o = hammer(1e-4, 0.05);
  o.relative_tolerance = 1e-8;
  o.absolute_tolerance = 1e-8;
  const SimulationResult r = simulate(m, o);
  ASSERT_EQ(r.status, IntegrationStatus::kCompleted);
  EXPECT_EQ(r.verdict, Verdict::kStable);
  std::vector<double> times;
  std::vector<double> simulated;
  for (std::size_t k = 0; k < r.trace.time_s.size(); k += 5) {
    times.push_back(r.trace.time_s[k]);
    simulated.push_back(r.trace.bearing_displacement_m(static_cast<Eigen::Index>(k), 0));
  }
  const models::AmbMachine centre = linearized_at_centre(m);
  const std::vector<double> linear = linear_hammer_response(centre, 1e-4, 5e-4, times, true);
  const std::vector<double> without_motion_voltage =
      linear_hammer_response(centre, 1e-4, 5e-4, times);
  const std::vector<double> file_values = linear_hammer_response(m, 1e-4, 5e-4, times);
  double peak = 0.0, error = 0.0, a1_error = 0.0, file_error = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    peak = std::max(peak, std::abs(linear[k]));
    error = std::max(error, std::abs(simulated[k] - linear[k]));
    a1_error = std::max(a1_error, std::abs(simulated[k] - without_motion_voltage[k]));
    file_error = std::max(file_error, std::abs(simulated[k] - file_values[k]));
  }
  EXPECT_GT(peak, 5e-9);
  EXPECT_LT(error, 1e-3 * peak) << "peak " << peak;
  EXPECT_GT(a1_error, 3e-2 * peak);
  EXPECT_GT(file_error, 3e-2 * peak);
}

// The linear actuator (eq. A1) follows the same linear loop: only the integrator's error remains.
TEST(TimeSimulation, LinearActuatorMatchesTheLinearLoop) {
  const models::AmbMachine m = compressor_without_touchdown();
  SimulationOptions o = hammer(0.05, 0.03);
  o.actuator = ActuatorModel::kLinear;
  o.relative_tolerance = 1e-9;
  o.absolute_tolerance = 1e-9;
  const SimulationResult r = simulate(m, o);
  std::vector<double> times(r.trace.time_s.begin(), r.trace.time_s.end());
  const std::vector<double> linear = linear_hammer_response(m, 0.05, 5e-4, times);
  double peak = 0.0, error = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    peak = std::max(peak, std::abs(linear[k]));
    error = std::max(
        error,
        std::abs(r.trace.bearing_displacement_m(static_cast<Eigen::Index>(k), 0) - linear[k]));
  }
  EXPECT_LT(error, 1e-5 * peak) << "peak " << peak;
}

// The free rotor (no bearing forces, no damping) at 50 000 1/min: gyroscopic forces do no work,
// so E = ½ q̇ᵀMq̇ + ½ qᵀKq is constant, and the translation (no stiffness, no gyroscopic
// coupling: G's first row is zero) drifts at its initial speed. Tolerances: local error control
// at rtol 1e-10 over the run's ~10⁴ steps accumulates to 1.7e-8 of the energy (measured); 1e-7
// bounds that, while a missing or wrong-signed gyroscopic or circulatory term changes it by O(1).
TEST(TimeSimulation, FreeRotorConservesEnergyAndMomentum) {
  models::AmbMachine m = compressor_without_touchdown();
  m.rotor.damping.setZero();
  SimulationOptions o;
  o.duration_s = 0.2;
  o.actuator = ActuatorModel::kNone;
  o.speed.start_rad_s = models::rpm_to_rad_s(50000.0);
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-10;
  const int n = m.rotor.num_modes();
  o.initial_displacement = Eigen::VectorXd::Zero(2 * n);
  o.initial_displacement(2) = 1e-6;      // bending in x
  o.initial_displacement(n + 1) = 2e-6;  // tilt in y
  o.initial_velocity = Eigen::VectorXd::Zero(2 * n);
  o.initial_velocity(0) = 1e-3;  // translation in x
  o.initial_velocity(1) = 2e-3;  // tilt in x
  o.initial_velocity(n + 2) = -1e-3;
  const SimulationResult r = simulate(m, o);
  ASSERT_EQ(r.status, IntegrationStatus::kCompleted);
  const auto energy = [&](Eigen::Index k) {
    double e = 0.0;
    for (int d = 0; d < 2; ++d) {
      const Eigen::VectorXd q = r.trace.modal_displacement.row(k).segment(d * n, n).transpose();
      const Eigen::VectorXd v = r.trace.modal_velocity.row(k).segment(d * n, n).transpose();
      e += 0.5 * v.dot(m.rotor.mass * v) + 0.5 * q.dot(m.rotor.stiffness * q);
    }
    return e;
  };
  const double e0 = energy(0);
  const Eigen::Index last = r.trace.modal_displacement.rows() - 1;
  for (Eigen::Index k = 0; k <= last; k += 97) EXPECT_NEAR(energy(k), e0, 1e-7 * e0);
  EXPECT_NEAR(energy(last), e0, 1e-7 * e0);
  EXPECT_NEAR(r.trace.modal_velocity(last, 0), 1e-3, 1e-12);
  EXPECT_NEAR(r.trace.modal_displacement(last, 0), 1e-3 * r.trace.time_s.back(), 1e-12);
}

// A blow far beyond the bearing's capacity: coil references clip at max_current_a, the
// amplifiers at ±max_voltage_v, and no coil current reverses (unipolar amplifiers).
TEST(TimeSimulation, SaturationLimitsCurrentsAndVoltages) {
  const models::AmbMachine m = compressor_without_touchdown();
  const models::RadialBearingAxisParameters p = *m.bearings[0].magnetics;
  const SimulationResult r = simulate(m, hammer(2.0, 0.1));
  EXPECT_GT(r.peaks.current_limited_fraction, 0.0);
  EXPECT_GT(r.peaks.voltage_saturated_fraction, 0.0);
  EXPECT_LE(r.peaks.coil_voltage_v, p.max_voltage_v);
  // The current loop follows the clipped reference with the lag L/k_I; 2 % over the limit is the
  // overshoot that lag allows at these slew rates.
  EXPECT_LE(r.peaks.coil_current_a, 1.02 * p.max_current_a);
  EXPECT_GE(r.trace.coil_current_a.minCoeff(), -1e-9);
  EXPECT_EQ(r.verdict, Verdict::kStable);
}

// Touchdown: with a 20 µm clearance the same blow ends in contact; the contact is detected, its
// time lies inside the run after the blow, and the penetration is what the contact force says.
TEST(TimeSimulation, ContactIsDetectedAtTheTouchdownBearing) {
  models::AmbMachine m = compressor_without_touchdown();
  m.touchdown = models::TouchdownBearing{20e-6, 2e7, 2000.0};
  const SimulationResult r = simulate(m, hammer(0.5, 0.05));
  EXPECT_EQ(r.verdict, Verdict::kContact);
  EXPECT_GE(r.peaks.contact_events, 1);
  ASSERT_TRUE(r.peaks.first_contact_s.has_value());
  EXPECT_GT(*r.peaks.first_contact_s, 0.0);
  EXPECT_LT(*r.peaks.first_contact_s, 0.01);
  EXPECT_GT(r.peaks.contact_force_n, 0.0);
  // Penetration ≤ the contact force over the spring (damping only adds force while entering).
  EXPECT_LE(r.peaks.bearing_radius_m[0], 20e-6 + r.peaks.contact_force_n / 2e7 + 1e-9);
  m.touchdown.reset();
  const SimulationResult free = simulate(m, hammer(0.5, 0.05));
  EXPECT_EQ(free.peaks.contact_events, 0);
  EXPECT_GT(free.peaks.bearing_radius_m[0], 20e-6);
}

// A fast sampled controller (50 kHz, no delay) gives the continuous answer to within its
// half-sample lag (ωT/2 ≈ 0.02 rad at the 300 Hz of the rigid modes: a few % of the response);
// a 2-sample delay at 5 kHz (0.4 ms, 43° at 300 Hz) must change it far more.
TEST(TimeSimulation, SampledControllerApproachesTheContinuousOne) {
  const models::AmbMachine m = compressor_without_touchdown();
  SimulationOptions o = hammer(0.05, 0.03);
  const SimulationResult cont = simulate(m, o);
  o.timing = ControllerTiming::kSampled;
  o.sample_rate_hz = 50000.0;
  const SimulationResult fast = simulate(m, o);
  o.sample_rate_hz = 5000.0;
  o.delay_s = 4e-4;
  const SimulationResult slow = simulate(m, o);
  ASSERT_EQ(cont.trace.time_s.size(), fast.trace.time_s.size());
  const Eigen::VectorXd x = cont.trace.bearing_displacement_m.col(0);
  const double peak = x.cwiseAbs().maxCoeff();
  EXPECT_LT((fast.trace.bearing_displacement_m.col(0) - x).cwiseAbs().maxCoeff(), 0.05 * peak);
  EXPECT_GT((slow.trace.bearing_displacement_m.col(0) - x).cwiseAbs().maxCoeff(), 0.2 * peak);
}

// Gravity: the run starts in the static equilibrium, so without any forcing nothing moves (the
// bearing planes sit 0.22 µm below the sensors' zero: the bending mode's static sag, the sensors
// held at zero by the integral action); the bearing-plane masses add up to the translational mass.
TEST(TimeSimulation, GravityStartsInEquilibrium) {
  const models::AmbMachine m = compressor_without_touchdown();
  const std::vector<double> masses = bearing_plane_masses(m);
  ASSERT_EQ(masses.size(), 2u);
  EXPECT_NEAR(masses[0] + masses[1], 40.7, 1e-9);
  SimulationOptions o;
  o.duration_s = 0.05;
  o.gravity_m_s2 = 9.81;
  const SimulationResult r = simulate(m, o);
  // 1 pm: the static solve's residual (1e-9 relative) and the integrator's tolerance (1 pm).
  const Eigen::MatrixXd& x = r.trace.bearing_displacement_m;
  EXPECT_LT((x.rowwise() - x.row(0)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(r.trace.sensor_signal_m.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(x.row(0).cwiseAbs().maxCoeff(), 1e-8);
  // The lower coils carry less than bias, the upper more: magnet 1 of the y axes pulls up.
  EXPECT_GT(r.trace.coil_current_a(0, 4), 2.0);
  EXPECT_LT(r.trace.coil_current_a(0, 5), 2.0);
}

// Above the linear limit (2.13 at 50 000 1/min for the circuit's linearization) the blow's
// motion does not decay; well below it, it does.
TEST(TimeSimulation, VerdictSeparatesDecayFromSustainedMotion) {
  const models::AmbMachine m = compressor_without_touchdown();
  SimulationOptions o = hammer(0.05, 0.5);
  o.speed.start_rad_s = models::rpm_to_rad_s(50000.0);
  o.gain_factor = 1.0;
  EXPECT_EQ(simulate(m, o).verdict, Verdict::kStable);
  o.gain_factor = 2.4;
  const SimulationResult high = simulate(m, o);
  EXPECT_TRUE(high.verdict == Verdict::kLimitCycle || high.verdict == Verdict::kUnstable)
      << io::verdict_name(high.verdict);
  EXPECT_GT(high.late_amplitude_m, 1e-6);
}

// Sensor noise: the same seed gives the same run, another seed another one; at these amplitudes
// (nm) the loop is linear, so doubling σ doubles the motion it causes (to 1e-3: the circuit's
// second-order terms are ~1e-5 of it), in the continuous and in the sampled controller.
TEST(TimeSimulation, SensorNoiseIsReproducibleAndScales) {
  const models::AmbMachine m = compressor_without_touchdown();
  for (const ControllerTiming timing :
       {ControllerTiming::kContinuous, ControllerTiming::kSampled}) {
    SimulationOptions o;
    o.duration_s = 0.05;
    o.timing = timing;
    o.sensor_noise_m = 1e-7;
    const SimulationResult a = simulate(m, o);
    const SimulationResult again = simulate(m, o);
    EXPECT_EQ(a.trace.bearing_displacement_m, again.trace.bearing_displacement_m);
    o.noise_seed = 2;
    EXPECT_NE(simulate(m, o).trace.bearing_displacement_m, a.trace.bearing_displacement_m);
    o.noise_seed = 1;
    o.sensor_noise_m = 2e-7;
    const SimulationResult doubled = simulate(m, o);
    const double motion = a.trace.bearing_displacement_m.cwiseAbs().maxCoeff();
    EXPECT_GT(motion, 1e-10);
    EXPECT_NEAR(doubled.trace.bearing_displacement_m.cwiseAbs().maxCoeff(), 2.0 * motion,
                2e-3 * motion);
  }
}

TEST(TimeSimulation, GainSweepRunsInParallelInOrder) {
  const models::AmbMachine m = compressor_without_touchdown();
  const SimulationOptions o = hammer(0.05, 0.02);
  const std::vector<double> gains = {0.5, 1.0, 2.0};
  const std::vector<SimulationResult> sweep = simulate_gain_sweep(m, o, gains, 2);
  ASSERT_EQ(sweep.size(), 3u);
  for (std::size_t k = 0; k < gains.size(); ++k) {
    SimulationOptions one = o;
    one.gain_factor = gains[k];
    EXPECT_EQ(sweep[k].trace.bearing_displacement_m, simulate(m, one).trace.bearing_displacement_m);
  }
}

TEST(TimeSimulation, RejectsOptionsThatMakeNoSense) {
  models::AmbMachine m = compressor_without_touchdown();
  SimulationOptions o;
  o.duration_s = 0.0;
  EXPECT_THROW(simulate(m, o), std::invalid_argument);
  o = SimulationOptions{};
  o.pulses.push_back({5, 0, 1.0, 5e-4, 0.0});
  EXPECT_THROW(simulate(m, o), std::invalid_argument);
  o = SimulationOptions{};
  o.delay_s = 1e-4;  // continuous controller
  EXPECT_THROW(simulate(m, o), std::invalid_argument);
  o = SimulationOptions{};
  o.duration_s = 1e6;  // 1e10 recorded rows (limit 2e6): refused before any memory is taken
  EXPECT_THROW(simulate(m, o), std::invalid_argument);
  o = SimulationOptions{};
  o.steps.push_back({0, 0, std::nan(""), 0.0});
  EXPECT_THROW(simulate(m, o), std::invalid_argument);
  o = SimulationOptions{};
  m.bearings[1].magnetics.reset();
  EXPECT_THROW(simulate(m, o), std::invalid_argument);
  o.actuator = ActuatorModel::kLinear;
  EXPECT_NO_THROW(simulate(m, o));
}

}  // namespace
}  // namespace ambra::simulation
