// The rotor–bearing–controller commands (paper 000 machines): poles, campbell, loci,
// sensitivity. Each reads a machine file, runs one analysis and delivers summary/JSON/files.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/analysis/machine_frequency.hpp"
#include "ambra/analysis/machine_poles.hpp"
#include "ambra/analysis/machine_stability.hpp"
#include "ambra/io/amb_machine_file.hpp"
#include "ambra/io/machine_report.hpp"
#include "ambra/io/overrides.hpp"
#include "commands.hpp"
#include "machine_arguments.hpp"

namespace ambra::cli {

void add_machine_arguments(CLI::App& command, MachineArguments& args, bool with_speed,
                           bool with_break) {
  command
      .add_option("FILE", args.file, "Machine file (TOML), e.g. examples/lantto-compressor.toml")
      ->required();
  command
      .add_option("--set", args.assignments,
                  "Override a value of the file: path=value, e.g. --set bearings[0].kc=110 "
                  "(repeatable)")
      ->type_name("PATH=VALUE");
  if (with_speed) {
    command
        .add_option("--speed", args.speed_rpm, "Spin speed [1/min] (default: machine.speed_rpm)")
        ->type_name("RPM")
        ->check(number_in(0.0, kMaxSpeedRpm, "1/min"));
  }
  if (with_break) {
    command
        .add_option("--break", args.break_point,
                    "Where the loop is broken: bearing-input (default) or sensor-output")
        ->check(CLI::IsMember({"bearing-input", "sensor-output"}));
  }
  command.add_flag("--json", args.json, "Print one JSON document instead of the summary");
  command
      .add_option("--out", args.out_dir,
                  "Also write summary.txt, the JSON and the command's figures and data into DIR")
      ->type_name("DIR")
      ->check(non_empty_folder_name());
  add_figure_format_option(command, args.format);
}

double speed_from_rpm_argument(double rpm) {
  if (!(rpm >= 0.0) || !std::isfinite(rpm)) {
    throw UsageError("--speed " + std::to_string(rpm) + ": expected a finite speed >= 0 [1/min]");
  }
  return models::rpm_to_rad_s(rpm);
}

LoadedMachine load_machine(const MachineArguments& args) {
  const std::vector<io::Override> overrides = io::parse_overrides(args.assignments);
  LoadedMachine loaded{io::read_amb_machine_file(args.file, overrides), 0.0,
                       args.break_point == "sensor-output" ? models::LoopBreakPoint::kSensorOutput
                                                           : models::LoopBreakPoint::kBearingInput};
  loaded.speed_rad_s = loaded.file.machine.nominal_speed_rad_s;
  if (args.speed_rpm) loaded.speed_rad_s = speed_from_rpm_argument(*args.speed_rpm);
  return loaded;
}

CommandOutput make_output(std::string summary, nlohmann::json json, const std::string& source,
                          std::vector<io::ReportFile> files) {
  json["ambra_version"] = AMBRA_VERSION;
  json["source"] = source;
  CommandOutput output{std::move(summary), json.dump(2) + "\n", {}};
  for (io::ReportFile& f : files)
    output.files.emplace_back(std::move(f.name), std::move(f.content));
  return output;
}

std::function<int()> add_poles_command(CLI::App& app) {
  auto args = std::make_shared<MachineArguments>();
  CLI::App* command = app.add_subcommand(
      "poles",
      "Nominal stability of a rotor-bearing-controller machine (paper 000) at one speed: "
      "closed-loop poles with mode and whirl, open-loop RHP poles, and the generalized Nyquist "
      "criterion checked against the eigenvalues.");
  add_machine_arguments(*command, *args, true);
  return [args] {
    return run_reporting_input_errors([&] {
      const LoadedMachine m = load_machine(*args);
      analysis::MachineStabilityOptions options;
      options.break_point = m.break_point;
      const analysis::MachineStability r =
          analysis::analyze_machine_stability(m.file.machine, m.speed_rad_s, options);
      const int status = deliver(make_output(io::format_stability_summary(r), io::to_json(r),
                                             m.file.source, io::render_stability_figures(r)),
                                 args->out_dir, "poles.json", args->json, args->format);
      if (!r.nyquist_consistent) {
        return report_inconclusive(
            "the closed-loop eigenvalues and the Nyquist criterion disagree (nyquist.status, "
            "closed_loop_rhp_poles in the JSON)");
      }
      return status;
    });
  };
}

std::function<int()> add_campbell_command(CLI::App& app) {
  auto args = std::make_shared<MachineArguments>();
  auto speeds = std::make_shared<int>(51);
  auto max_rpm = std::make_shared<std::optional<double>>();
  CLI::App* command = app.add_subcommand(
      "campbell",
      "Closed-loop poles of a machine from standstill to top speed (Campbell diagram with "
      "damping, forward and backward whirl).");
  add_machine_arguments(*command, *args, false);
  command->add_option("--speeds", *speeds, "Number of speeds from 0 to the top speed")
      ->capture_default_str()
      ->check(CLI::Range(2, kMaxCampbellSpeeds));
  command->add_option("--max-speed", *max_rpm, "Top speed [1/min] (default: machine.max_speed_rpm)")
      ->type_name("RPM")
      ->check(number_above(0.0, kMaxSpeedRpm, "1/min"));
  return [args, speeds, max_rpm] {
    return run_reporting_input_errors([&] {
      const LoadedMachine m = load_machine(*args);
      analysis::CampbellOptions options;
      options.speeds = *speeds;
      if (*max_rpm) options.max_speed_rad_s = models::rpm_to_rad_s(**max_rpm);
      const analysis::CampbellResult r = analysis::sweep_campbell(m.file.machine, options);
      return deliver(make_output(io::format_campbell_summary(r), io::to_json(r), m.file.source,
                                 io::render_campbell_figures(r)),
                     args->out_dir, "campbell.json", args->json, args->format);
    });
  };
}

namespace {

struct FrequencyArguments {
  double min_hz = 1.0;
  double max_hz = 2000.0;
  int points = 400;
};

void add_frequency_arguments(CLI::App& command, FrequencyArguments& f) {
  command.add_option("--fmin", f.min_hz, "Lowest frequency [Hz]")
      ->capture_default_str()
      ->check(number_in(kMinFrequencyHz, kMaxFrequencyHz, "Hz"));
  command.add_option("--fmax", f.max_hz, "Highest frequency [Hz]")
      ->capture_default_str()
      ->check(number_in(kMinFrequencyHz, kMaxFrequencyHz, "Hz"));
  command
      .add_option("--points", f.points,
                  "Log-spaced background points; lightly damped poles add clusters")
      ->capture_default_str()
      ->check(CLI::Range(2, kMaxFrequencyPoints));
}

analysis::MachineFrequencyOptions frequency_options(const FrequencyArguments& f,
                                                    models::LoopBreakPoint at) {
  if (!(f.max_hz > f.min_hz)) {
    throw UsageError("--fmin " + std::to_string(f.min_hz) + " --fmax " + std::to_string(f.max_hz) +
                     ": expected fmin < fmax [Hz]");
  }
  analysis::MachineFrequencyOptions o;
  o.min_frequency_hz = f.min_hz;
  o.max_frequency_hz = f.max_hz;
  o.base_points = f.points;
  o.break_point = at;
  return o;
}

}  // namespace

std::function<int()> add_loci_command(CLI::App& app) {
  auto args = std::make_shared<MachineArguments>();
  auto f = std::make_shared<FrequencyArguments>();
  CLI::App* command = app.add_subcommand(
      "loci",
      "Characteristic loci of L0 with crossovers and margins, principal gains and phases, "
      "Gershgorin bands with Mees' optimal scaling, and the normality of L0.");
  add_machine_arguments(*command, *args, true);
  add_frequency_arguments(*command, *f);
  return [args, f] {
    return run_reporting_input_errors([&] {
      const LoadedMachine m = load_machine(*args);
      const analysis::MachineLoci r = analysis::analyze_machine_loci(
          m.file.machine, m.speed_rad_s, frequency_options(*f, m.break_point));
      return deliver(make_output(io::format_loci_summary(r), io::to_json(r), m.file.source,
                                 io::render_loci_figures(r)),
                     args->out_dir, "loci.json", args->json, args->format);
    });
  };
}

std::function<int()> add_sensitivity_command(CLI::App& app) {
  auto args = std::make_shared<MachineArguments>();
  auto f = std::make_shared<FrequencyArguments>();
  CLI::App* command = app.add_subcommand(
      "sensitivity",
      "Singular values of S and T at the plant input and output, per-channel sensitivity with "
      "the other loops closed, and the ISO 14839-3 zone.");
  add_machine_arguments(*command, *args, true);
  add_frequency_arguments(*command, *f);
  return [args, f] {
    return run_reporting_input_errors([&] {
      const LoadedMachine m = load_machine(*args);
      const analysis::MachineSensitivity r = analysis::analyze_machine_sensitivity(
          m.file.machine, m.speed_rad_s, frequency_options(*f, m.break_point));
      return deliver(make_output(io::format_sensitivity_summary(r), io::to_json(r), m.file.source,
                                 io::render_sensitivity_figures(r)),
                     args->out_dir, "sensitivity.json", args->json, args->format);
    });
  };
}

std::function<int()> add_nyquist_command(CLI::App& app) {
  auto args = std::make_shared<MachineArguments>();
  auto speeds = std::make_shared<std::vector<double>>();
  auto structured = std::make_shared<bool>(false);
  auto f = std::make_shared<FrequencyArguments>();
  CLI::App* command = app.add_subcommand(
      "nyquist",
      "Generalized Nyquist diagram of paper 000: eigenvalue regions of L0 (with the sensor "
      "corners, D-scaled in the structured band) times the gain set of K_B; certified gain and "
      "phase intervals against the exact k*I limits, performance circle, Figure 4.");
  add_machine_arguments(*command, *args, false);
  command
      ->add_option("--speed", *speeds,
                   "Spin speed [1/min], repeatable (default: machine.speed_rpm)")
      ->type_name("RPM")
      ->check(number_in(0.0, kMaxSpeedRpm, "1/min"));
  command->add_flag("--structured", *structured,
                    "Use D-scaled (structured) regions in [uncertainty] structured_band_hz");
  add_frequency_arguments(*command, *f);
  return [args, speeds, structured, f] {
    return run_reporting_input_errors([&] {
      const LoadedMachine m = load_machine(*args);
      std::vector<double> rpms = *speeds;
      if (rpms.empty()) rpms.push_back(models::rad_s_to_rpm(m.speed_rad_s));
      analysis::GeneralizedNyquistOptions options;
      options.frequency = frequency_options(*f, models::LoopBreakPoint::kBearingInput);
      options.structured = *structured;
      if (!args->out_dir.empty() || args->json) {
        options.region_frequencies_hz = analysis::figure4_frequencies_hz();
      }
      std::vector<analysis::GeneralizedNyquistResult> results;
      nlohmann::json list = nlohmann::json::array();
      for (double rpm : rpms) {
        const double speed = speed_from_rpm_argument(rpm);
        std::cerr << "ambra nyquist: " << rpm << " 1/min\n";
        results.push_back(analysis::analyze_generalized_nyquist(m.file.machine, speed, options));
        list.push_back(io::to_json(results.back()));
      }
      nlohmann::json json = list.size() == 1 ? list.front() : nlohmann::json{{"speeds", list}};
      const auto& u = m.file.machine.uncertainty;
      return deliver(make_output(io::format_generalized_nyquist_summary(results, u), json,
                                 m.file.source, io::render_generalized_nyquist_figures(results, u)),
                     args->out_dir, "nyquist.json", args->json, args->format);
    });
  };
}

}  // namespace ambra::cli
