// `ambra rotor FILE`: the rotor of a machine file given by its geometry (issue 20): mass
// properties, mesh, free-free frequencies, the kept modes a sensor sees in antiphase with its
// bearing, the modal rotor the machine analyses use and its truncation error.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "ambra/analysis/rotor_analysis.hpp"
#include "ambra/io/overrides.hpp"
#include "ambra/io/rotor_geometry_file.hpp"
#include "ambra/io/rotor_report.hpp"
#include "commands.hpp"
#include "machine_arguments.hpp"

namespace ambra::cli {

std::function<int()> add_rotor_command(CLI::App& app) {
  auto args = std::make_shared<MachineArguments>();
  auto listed = std::make_shared<int>(10);
  auto write_modal = std::make_shared<std::string>();
  auto campbell = std::make_shared<bool>(false);
  auto speeds = std::make_shared<int>(51);
  auto max_rpm = std::make_shared<std::optional<double>>();
  auto speed_rpm = std::make_shared<std::optional<double>>();
  auto max_hz = std::make_shared<double>(5000.0);
  CLI::App* command = app.add_subcommand(
      "rotor",
      "The rotor of a machine file given by its geometry ([rotor] model = \"beam\"): mass, "
      "inertias, mesh, free-free bending frequencies, non-collocated modes, the reduced modal "
      "rotor and its truncation error at standstill and top speed.");
  add_machine_arguments(*command, *args, /*with_speed=*/false, /*with_break=*/false);
  command->add_option("--modes", *listed, "How many free-free bending frequencies to list")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  command
      ->add_option("--write-modal", *write_modal,
                   "Also write the machine file in today's modal form (its [rotor] as the "
                   "reduced modal matrices) to this file, for hand-tuning")
      ->type_name("OUT.toml")
      ->check(non_empty_folder_name());
  command->add_flag("--campbell", *campbell,
                    "Also the Campbell diagram of the full finite-element rotor on its passive "
                    "supports ([[rotor.supports]]), from standstill to the top speed");
  command->add_option("--speeds", *speeds, "Number of speeds of --campbell")
      ->capture_default_str()
      ->check(CLI::Range(2, kMaxCampbellSpeeds));
  command
      ->add_option("--max-speed", *max_rpm,
                   "Top speed of --campbell [1/min] (default: machine.max_speed_rpm)")
      ->type_name("RPM")
      ->check(number_above(0.0, kMaxSpeedRpm, "1/min"));
  command
      ->add_option("--speed", *speed_rpm,
                   "Also the poles of the full finite-element rotor on its passive supports at "
                   "this speed [1/min]")
      ->type_name("RPM")
      ->check(number_in(0.0, kMaxSpeedRpm, "1/min"));
  command
      ->add_option("--max-frequency", *max_hz,
                   "Poles of --campbell and --speed up to this natural frequency [Hz]")
      ->capture_default_str()
      ->type_name("HZ")
      ->check(number_in(1e-3, 1e7, "Hz"));
  return [args, listed, write_modal, campbell, speeds, max_rpm, speed_rpm, max_hz] {
    return run_reporting_input_errors([&] {
      const LoadedMachine m = load_machine(*args);
      if (!m.file.rotor_geometry) {
        throw UsageError(args->file +
                         ": its rotor is given as modal matrices; `ambra rotor` needs the rotor "
                         "by its geometry ([rotor] model = \"beam\", docs/machine-files.md)");
      }
      const io::RotorGeometryInput& g = *m.file.rotor_geometry;
      if ((*campbell || *speed_rpm) && g.geometry.supports.empty()) {
        throw UsageError(args->file +
                         ": --campbell and --speed analyse the rotor on its passive supports, "
                         "and the file has no [[rotor.supports]] (docs/machine-files.md); the "
                         "machine's own Campbell diagram, on its AMBs, is `ambra campbell`");
      }
      analysis::RotorAnalysisOptions options;
      options.listed_modes = *listed;
      options.supported_max_frequency_hz = *max_hz;
      if (*speed_rpm) options.supported_speed_rad_s = models::rpm_to_rad_s(**speed_rpm);
      if (*campbell) {
        analysis::CampbellOptions& c = options.supported_campbell.emplace();
        c.speeds = *speeds;
        c.max_frequency_hz = *max_hz;
        c.max_speed_rad_s = *max_rpm ? models::rpm_to_rad_s(**max_rpm) : 0.0;
        if (c.max_speed_rad_s == 0.0 && !(m.file.machine.max_speed_rad_s > 0.0)) {
          throw UsageError(args->file +
                           ": --campbell needs a top speed: give --max-speed or "
                           "machine.max_speed_rpm");
        }
      }
      const analysis::RotorAnalysis r = analysis::analyze_rotor(
          m.file.machine, g.geometry, g.finite_elements, g.modes, g.reduction, options);
      if (!write_modal->empty()) {
        const std::filesystem::path target(*write_modal);
        const std::string text = io::modal_machine_text(
            args->file, io::parse_overrides(args->assignments), m.file.machine.rotor);
        write_output_folder(target.has_parent_path() ? target.parent_path().string() : ".",
                            {{target.filename().string(), text}});
      }
      return deliver(make_output(io::format_rotor_summary(r, m.file.machine.name),
                                 io::to_json(r, m.file.machine.rotor), m.file.source,
                                 io::render_rotor_figures(r, g.geometry, m.file.machine)),
                     args->out_dir, "rotor.json", args->json, args->format);
    });
  };
}

}  // namespace ambra::cli
