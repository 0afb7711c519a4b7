// `ambra robustness`: the comparison of robustness methods of issue 6 for one machine.
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "ambra/analysis/robustness.hpp"
#include "ambra/io/robustness_report.hpp"
#include "commands.hpp"
#include "machine_arguments.hpp"

namespace ambra::cli {

std::function<int()> add_robustness_command(CLI::App& app) {
  auto args = std::make_shared<MachineArguments>();
  auto speeds = std::make_shared<std::vector<double>>();
  auto options = std::make_shared<analysis::RobustnessOptions>();
  CLI::App* command = app.add_subcommand(
      "robustness",
      "Compare robustness methods for the same real gain uncertainty: Gershgorin bands, "
      "eigenvalue regions, structured regions, complex mu, mixed mu and the exact worst case "
      "(certified current-stiffness interval, margin of the file's set, time of each).");
  add_machine_arguments(*command, *args, false);
  command
      ->add_option("--speed", *speeds,
                   "Spin speed [1/min], repeatable (default: 0 and machine.max_speed_rpm)")
      ->type_name("RPM")
      ->check(number_in(0.0, kMaxSpeedRpm, "1/min"));
  command
      ->add_option("--real-scaling-ratio", options->mu.real_scaling_ratio,
                   "Mixed mu: bound on the real-block scaling G relative to D; smaller is "
                   "smoother in frequency and more conservative")
      ->capture_default_str()
      ->check(number_in(1.0, 1e6, ""));
  command
      ->add_option("--points", options->frequency.base_points,
                   "Log-spaced frequency points before the pole clusters")
      ->capture_default_str()
      ->check(CLI::Range(20, 2000));
  return [args, speeds, options] {
    return run_reporting_input_errors([&] {
      const LoadedMachine m = load_machine(*args);
      std::vector<double> rpms = *speeds;
      if (rpms.empty()) {
        rpms = {0.0, models::rad_s_to_rpm(m.file.machine.max_speed_rad_s)};
      }
      std::vector<analysis::RobustnessComparison> results;
      nlohmann::json list = nlohmann::json::array();
      for (double rpm : rpms) {
        const double speed = speed_from_rpm_argument(rpm);
        std::cerr << "ambra robustness: " << rpm << " 1/min\n";
        results.push_back(analysis::compare_robustness_methods(m.file.machine, speed, *options));
        list.push_back(io::to_json(results.back()));
      }
      nlohmann::json json = list.size() == 1 ? list.front() : nlohmann::json{{"speeds", list}};
      return deliver(make_output(io::format_robustness_summary(results), json, m.file.source,
                                 io::render_robustness_figures(results)),
                     args->out_dir, "robustness.json", args->json, args->format);
    });
  };
}

}  // namespace ambra::cli
