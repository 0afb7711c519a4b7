// `ambra simulate`: paper 000's large-signal experiments in the time domain (issue 9).
#include <cmath>
#include <iostream>
#include <memory>
#include <mutex>
#include <vector>

#include "ambra/io/simulation_report.hpp"
#include "ambra/simulation/gain_study.hpp"
#include "ambra/simulation/time_simulation.hpp"
#include "commands.hpp"
#include "machine_arguments.hpp"

namespace ambra::cli {

namespace {

struct SimulateArguments {
  std::string scenario = "hammer";
  std::vector<double> gains;
  std::optional<double> duration_s;
  double impulse_n_s = 1.0;
  double pulse_ms = 0.5;
  int bearing = 1;
  std::string direction = "x";
  double step_force_n = 100.0;
  double from_rpm = 0.0;
  std::optional<double> to_rpm;
  double ramp_s = 5.0;
  double balance_grade_mm_s = 2.5;
  std::optional<double> sample_rate_hz;
  double delay_us = 0.0;
  double noise_um = 0.0;
  double gravity_m_s2 = 9.81;
  bool linear = false;
  bool no_touchdown = false;
};

}  // namespace

std::function<int()> add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<MachineArguments>();
  auto sim = std::make_shared<SimulateArguments>();
  CLI::App* command = app.add_subcommand(
      "simulate",
      "Time-domain simulation with the nonlinear bearings (magnetic circuit, current and voltage "
      "limits, touchdown contact): paper 000's hammer test and run-up over a sweep of controller "
      "gain factors, or a force step; peaks, verdict (stable/limit_cycle/unstable/contact) and "
      "the linear limit beside it.");
  add_machine_arguments(*command, *args, true);
  command->add_option("--scenario", sim->scenario, "hammer (default), runup or step")
      ->check(CLI::IsMember({"hammer", "runup", "step"}));
  command
      ->add_option("--gain", sim->gains,
                   "Controller gain factor, repeatable (default: 0.5, 0.6, ..., 2.4 as in the "
                   "paper's tests; step: 1)")
      ->check(number_above(0.0, 100.0, ""));
  command
      ->add_option("--duration", sim->duration_s,
                   "Simulated time [s] (default: hammer 0.5, step 0.3, runup ramp + 0.5)")
      ->check(number_above(0.0, 60.0, "s"));
  command
      ->add_option("--impulse", sim->impulse_n_s,
                   "Hammer impulse [N*s] (1 is a hard blow, ~3 kN peak over 0.5 ms)")
      ->capture_default_str()
      ->check(number_above(0.0, 1e4, "N*s"));
  command->add_option("--pulse-ms", sim->pulse_ms, "Hammer pulse duration [ms]")
      ->capture_default_str()
      ->check(number_above(0.0, 1e3, "ms"));
  command->add_option("--bearing", sim->bearing, "Bearing hit or stepped, 1-based")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command->add_option("--direction", sim->direction, "x (default) or y")
      ->check(CLI::IsMember({"x", "y"}));
  command->add_option("--step-force", sim->step_force_n, "Step force [N]")
      ->capture_default_str()
      ->check(number_in(-1e7, 1e7, "N"));
  command->add_option("--from-rpm", sim->from_rpm, "Run-up start speed [1/min]")
      ->capture_default_str()
      ->check(number_in(0.0, kMaxSpeedRpm, "1/min"));
  command
      ->add_option("--to-rpm", sim->to_rpm,
                   "Run-up end speed [1/min] (default machine.max_speed_rpm)")
      ->check(number_in(0.0, kMaxSpeedRpm, "1/min"));
  command->add_option("--ramp-s", sim->ramp_s, "Run-up ramp time [s]")
      ->capture_default_str()
      ->check(number_above(0.0, 600.0, "s"));
  command
      ->add_option("--balance-grade", sim->balance_grade_mm_s,
                   "Run-up unbalance: ISO 1940-1 grade G [mm/s] at machine.max_speed_rpm")
      ->capture_default_str()
      ->check(number_in(0.0, 4000.0, "mm/s"));
  command
      ->add_option("--sampled", sim->sample_rate_hz,
                   "Sample the controller at this rate [Hz] (bilinear transform; default: "
                   "continuous)")
      ->check(number_above(0.0, 1e7, "Hz"));
  command->add_option("--delay-us", sim->delay_us, "Sampled controller's delay [us]")
      ->capture_default_str()
      ->check(number_in(0.0, 1e5, "us"));
  command->add_option("--noise-um", sim->noise_um, "Sensor noise, standard deviation [um]")
      ->check(number_in(0.0, 1e4, "um"));
  command->add_option("--gravity", sim->gravity_m_s2, "Gravity along -y [m/s^2]")
      ->capture_default_str()
      ->check(number_in(0.0, 1e3, "m/s^2"));
  command->add_flag("--linear", sim->linear,
                    "Linear bearings (eq. A1 with the file's k_C, k_p, L_dyn; no limits)");
  command->add_flag("--no-touchdown", sim->no_touchdown, "Ignore the touchdown bearings");

  return [args, sim] {
    return run_reporting_input_errors([&] {
      const LoadedMachine m = load_machine(*args);
      const models::AmbMachine& machine = m.file.machine;
      if (!sim->linear) {
        if (const auto b = simulation::first_bearing_without_magnetics(machine)) {
          throw UsageError(m.file.source + ": bearings[" + std::to_string(*b) +
                           "]: the nonlinear simulation needs a [bearings.magnetics] table for "
                           "every bearing (docs/machine-files.md), or use --linear");
        }
      }
      if (sim->bearing > machine.rotor.num_bearings()) {
        throw UsageError("--bearing " + std::to_string(sim->bearing) + ": the machine has " +
                         std::to_string(machine.rotor.num_bearings()) + " bearings");
      }
      simulation::SimulationOptions o;
      o.actuator =
          sim->linear ? simulation::ActuatorModel::kLinear : simulation::ActuatorModel::kNonlinear;
      o.gravity_m_s2 = sim->gravity_m_s2;
      o.use_touchdown = !sim->no_touchdown;
      o.sensor_noise_m = sim->noise_um * 1e-6;
      if (sim->sample_rate_hz) {
        o.timing = simulation::ControllerTiming::kSampled;
        o.sample_rate_hz = *sim->sample_rate_hz;
        o.delay_s = sim->delay_us * 1e-6;
      } else if (sim->delay_us > 0.0) {
        throw UsageError("--delay-us needs --sampled RATE (a continuous controller has no delay)");
      }
      const int bearing = sim->bearing - 1;
      const int direction = sim->direction == "x" ? 0 : 1;
      o.speed.start_rad_s = o.speed.end_rad_s = m.speed_rad_s;
      if (sim->scenario == "hammer") {
        const simulation::SimulationOptions hammer =
            simulation::hammer_test_options(m.speed_rad_s, sim->impulse_n_s, sim->pulse_ms * 1e-3,
                                            bearing, direction, sim->duration_s.value_or(0.5));
        o.duration_s = hammer.duration_s;
        o.pulses = hammer.pulses;
      } else if (sim->scenario == "step") {
        o.duration_s = sim->duration_s.value_or(0.3);
        o.steps.push_back({bearing, direction, sim->step_force_n, 0.01});
      } else {
        const double top = sim->to_rpm.value_or(models::rad_s_to_rpm(machine.max_speed_rad_s));
        o.speed.start_rad_s = models::rpm_to_rad_s(sim->from_rpm);
        o.speed.end_rad_s = models::rpm_to_rad_s(top);
        o.speed.ramp_start_s = 0.0;
        o.speed.ramp_end_s = sim->ramp_s;
        o.duration_s = sim->duration_s.value_or(sim->ramp_s + 0.5);
        // ISO 1940-1 gives the permissible eccentricity at the maximum service speed: the
        // machine's, whatever part of the range this run covers.
        const double grade_speed = machine.max_speed_rad_s > 0.0
                                       ? machine.max_speed_rad_s
                                       : std::max(o.speed.start_rad_s, o.speed.end_rad_s);
        if (grade_speed <= 0.0) throw UsageError("--to-rpm: the run-up needs a top speed > 0");
        o.unbalance = simulation::iso1940_unbalance(machine, sim->balance_grade_mm_s, grade_speed);
      }
      std::vector<double> gain_factors = sim->gains;
      if (gain_factors.empty()) {
        gain_factors =
            sim->scenario == "step" ? std::vector<double>{1.0} : simulation::paper_gain_factors();
      }
      std::mutex progress_mutex;
      int last_percent = -1;
      o.progress = [&](double fraction) {
        const std::lock_guard lock(progress_mutex);
        const int percent = static_cast<int>(std::floor(100.0 * fraction));
        if (percent / 10 != last_percent / 10) {
          std::cerr << "ambra simulate: " << sim->scenario << " " << percent << " % of "
                    << gain_factors.size() << " runs\n";
          last_percent = percent;
        }
      };
      simulation::GainStudy study;
      try {
        study = simulation::run_gain_study(machine, sim->scenario, o, std::move(gain_factors));
      } catch (const std::invalid_argument& e) {
        throw UsageError(m.file.source + ": " + e.what());
      }
      return deliver(make_output(io::format_simulation_summary(study), io::to_json(study),
                                 m.file.source, io::render_simulation_files(study)),
                     args->out_dir, "simulate.json", args->json, args->format);
    });
  };
}

}  // namespace ambra::cli
