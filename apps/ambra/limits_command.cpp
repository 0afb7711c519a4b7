#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/analysis/limits.hpp"
#include "ambra/io/input_error.hpp"
#include "ambra/io/levitation_bearing_file.hpp"
#include "ambra/io/limits_report.hpp"
#include "ambra/io/overrides.hpp"
#include "commands.hpp"

namespace ambra::cli {

namespace {

struct LimitsArguments {
  std::string file;
  std::vector<std::string> assignments;
  std::optional<double> bandwidth_rad_s;
  std::optional<double> level;
  std::optional<int> relative_degree;
  bool json = false;
  std::string out_dir;
  std::string format = "svg";
};

}  // namespace

analysis::LimitsResult analyze_bearing_limits(io::LevitationBearingFile file,
                                              std::optional<double> bandwidth_rad_s,
                                              std::optional<double> level,
                                              std::optional<int> relative_degree) {
  if (bandwidth_rad_s || level || relative_degree) {
    if (!bandwidth_rad_s) throw UsageError("--rho and --k need --wc (the bandwidth in rad/s)");
    if (relative_degree && *relative_degree < 2) {
      throw UsageError("--k " + std::to_string(*relative_degree) +
                       ": Theorem 3 needs a relative degree k >= 2 (its roll-off integral "
                       "diverges otherwise); every position-sensed loop has k >= 3");
    }
    file.limits.constraint = analysis::HighFrequencyConstraint{
        *bandwidth_rad_s, level.value_or(1.0), relative_degree.value_or(2)};
    try {
      file.limits.constraint->validate();
    } catch (const std::invalid_argument& error) {
      throw UsageError(std::string("--wc/--rho/--k: ") + error.what());
    }
  }
  try {
    return analysis::analyze_limits(file.name, file.bearing, file.limits);
  } catch (const std::invalid_argument& error) {
    // The constraint was checked above and every field of the file against its range: what is
    // left is a bearing whose parameters, each in range, make a model that cannot be analysed.
    // That is about the file, not about the command line.
    const std::string with = file.limits.constraint ? " with the given --wc/--rho/--k" : "";
    throw io::InputError(file.source, 0, "", "",
                         "the bearing cannot be analysed" + with + ": " + error.what());
  }
}

namespace {

int run_limits(const LimitsArguments& args) {
  return run_reporting_input_errors([&] {
    const std::vector<io::Override> overrides = io::parse_overrides(args.assignments);
    const io::LevitationBearingFile machine =
        io::read_levitation_bearing_file(args.file, overrides);
    const analysis::LimitsResult result =
        analyze_bearing_limits(machine, args.bandwidth_rad_s, args.level, args.relative_degree);
    nlohmann::json json = io::to_json(result);
    json["ambra_version"] = AMBRA_VERSION;
    json["source"] = machine.source;
    CommandOutput output{io::format_limits_summary(result), json.dump(2) + "\n", {}};
    for (io::ReportFile& f : io::render_limits_figures(result)) {
      output.files.emplace_back(std::move(f.name), std::move(f.content));
    }
    return deliver(output, args.out_dir, "limits.json", args.json, args.format);
  });
}

}  // namespace

std::function<int()> add_limits_command(CLI::App& app) {
  auto args = std::make_shared<LimitsArguments>();
  CLI::App* command = app.add_subcommand(
      "limits",
      "Controller-independent robustness limits of a 1-DOF levitation bearing, position-sensed "
      "and self-sensing (paper 003): p0, z0, lower bounds on ||S|| and ||T||, Theorems 3-6, "
      "parameter sweeps and the best and worst case over a tolerance box.");
  command->add_option("FILE", args->file, "Bearing file (TOML), e.g. examples/mbc500.toml")
      ->required();
  command
      ->add_option("--set", args->assignments,
                   "Override a value of the file: path=value, e.g. --set bearing.R=3.3 "
                   "(repeatable)")
      ->type_name("PATH=VALUE");
  command
      ->add_option("--wc", args->bandwidth_rad_s,
                   "Closed-loop bandwidth wc of Constraint 1 [rad/s]: adds Theorems 3-6")
      ->type_name("RAD_S")
      ->check(number_above(0.0, 1e9, "rad/s"));
  command->add_option("--rho", args->level, "Roll-off level rho in (0, 1] (default 1)")
      ->check(number_above(0.0, 1.0, ""));
  command->add_option("--k", args->relative_degree, "Relative degree k of L (default 2)")
      ->check(CLI::Range(2, 8));
  command->add_flag("--json", args->json, "Print one JSON document instead of the summary");
  command
      ->add_option("--out", args->out_dir,
                   "Also write summary.txt, limits.json, the figures (SVG) and CSV data into DIR")
      ->type_name("DIR")
      ->check(non_empty_folder_name());
  add_figure_format_option(*command, args->format);
  return [args] { return run_limits(*args); };
}

}  // namespace ambra::cli
