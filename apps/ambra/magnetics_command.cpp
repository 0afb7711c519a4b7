// `ambra magnetics`: the nonlinear magnetic circuit of each bearing that has [bearings.magnetics]
// (docs/large-signal.md): its centred linearization beside the machine file's linear values, its
// load capacity, and paper 000's Figure 1 sweep over airgap and static load with the spread of
// k_C, k_p and L_dyn that the [uncertainty] bearing_gain must cover. The analysis is
// analysis::analyze_bearing_magnetics, the presentation io/magnetics_report.hpp.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/analysis/bearing_magnetics.hpp"
#include "ambra/io/amb_machine_file.hpp"
#include "ambra/io/magnetics_report.hpp"
#include "ambra/io/overrides.hpp"
#include "commands.hpp"
#include "machine_arguments.hpp"

namespace ambra::cli {

namespace {

struct MagneticsArguments {
  std::string file;
  std::vector<std::string> assignments;
  bool json = false;
  std::string out_dir;
  std::string format = "svg";
};

}  // namespace

std::function<int()> add_magnetics_command(CLI::App& app) {
  auto args = std::make_shared<MagneticsArguments>();
  CLI::App* command = app.add_subcommand(
      "magnetics",
      "The nonlinear magnetic circuit of each bearing with [bearings.magnetics]: centred k_C, "
      "k_p, L_dyn beside the file's linear values, load capacity, and paper 000's Figure 1 "
      "sweep over airgap and static load with the spread of k_C against [uncertainty].");
  command
      ->add_option("FILE", args->file, "Machine file (TOML), e.g. examples/lantto-compressor.toml")
      ->required();
  command
      ->add_option("--set", args->assignments,
                   "Override a value of the file: path=value, e.g. "
                   "--set bearings[0].magnetics.nominal_gap_m=0.45e-3 (repeatable)")
      ->type_name("PATH=VALUE");
  command->add_flag("--json", args->json, "Print one JSON document instead of the summary");
  command
      ->add_option("--out", args->out_dir,
                   "Also write summary.txt, magnetics.json and magnetics.svg into DIR")
      ->type_name("DIR")
      ->check(non_empty_folder_name());
  add_figure_format_option(*command, args->format);
  return [args] {
    return run_reporting_input_errors([&] {
      if (!io::is_amb_machine_file(args->file)) {
        throw UsageError(args->file +
                         ": not a rotor-bearing-controller machine file (it has no [rotor] "
                         "table); ambra magnetics reads the machines of docs/machine-files.md");
      }
      const io::AmbMachineFile file =
          io::read_amb_machine_file(args->file, io::parse_overrides(args->assignments));
      analysis::BearingMagneticsResult r;
      try {
        r = analysis::analyze_bearing_magnetics(file.machine);
      } catch (const std::invalid_argument& e) {
        // The options are the defaults and the file was validated as it was read: what is left
        // is the machine itself, e.g. no bearing with a magnetic circuit.
        throw UsageError(file.source + ": " + e.what());
      }
      return deliver(make_output(io::format_magnetics_summary(r), io::to_json(r), file.source,
                                 io::render_magnetics_figures(r)),
                     args->out_dir, "magnetics.json", args->json, args->format);
    });
  };
}

}  // namespace ambra::cli
