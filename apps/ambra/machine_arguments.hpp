#pragma once

// Arguments and loading shared by the machine commands (poles, campbell, loci, sensitivity).

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/io/limits_report.hpp"
#include "ambra/models/amb_loop.hpp"
#include "commands.hpp"

namespace ambra::cli {

struct MachineArguments {
  std::string file;
  std::vector<std::string> assignments;
  std::optional<double> speed_rpm;
  std::string break_point = "bearing-input";
  bool json = false;
  std::string out_dir;
  std::string format = "svg";  ///< figures with --out: svg, png or both
};

struct LoadedMachine {
  io::AmbMachineFile file;
  double speed_rad_s = 0.0;
  models::LoopBreakPoint break_point = models::LoopBreakPoint::kBearingInput;
};

/// The FILE, --set, --speed (with_speed), --break (with_break), --json, --out and --format
/// options of a machine command.
void add_machine_arguments(CLI::App& command, MachineArguments& args, bool with_speed,
                           bool with_break = true);

/// A --speed value [1/min] in rad/s; throws UsageError unless it is finite and ≥ 0.
double speed_from_rpm_argument(double rpm);

/// Reads the file with the overrides and resolves --speed (rpm at the edge, rad/s inside).
LoadedMachine load_machine(const MachineArguments& args);

/// The command's output with ambra_version and source added to its JSON.
CommandOutput make_output(std::string summary, nlohmann::json json, const std::string& source,
                          std::vector<io::ReportFile> files);

}  // namespace ambra::cli
