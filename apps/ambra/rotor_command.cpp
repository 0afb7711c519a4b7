// `ambra rotor FILE`: the rotor of a machine file given by its geometry (issue 20): mass
// properties, mesh, free-free frequencies, the kept modes a sensor sees in antiphase with its
// bearing, the modal rotor the machine analyses use and its truncation error.
#include <filesystem>
#include <memory>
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
  return [args, listed, write_modal] {
    return run_reporting_input_errors([&] {
      const LoadedMachine m = load_machine(*args);
      if (!m.file.rotor_geometry) {
        throw UsageError(args->file +
                         ": its rotor is given as modal matrices; `ambra rotor` needs the rotor "
                         "by its geometry ([rotor] model = \"beam\", docs/machine-files.md)");
      }
      analysis::RotorAnalysisOptions options;
      options.listed_modes = *listed;
      const io::RotorGeometryInput& g = *m.file.rotor_geometry;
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
                                 io::to_json(r, m.file.machine.rotor), m.file.source, {}),
                     args->out_dir, "rotor.json", args->json, args->format);
    });
  };
}

}  // namespace ambra::cli
