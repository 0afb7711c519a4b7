// ambra: command-line front end. Parses arguments, calls the library, prints and writes; all
// numerics live in the library.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>
#include <utility>

#include "commands.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"ambra: robustness analysis of active magnetic bearings.", "ambra"};
  app.set_version_flag("--version", std::string("ambra ") + AMBRA_VERSION,
                       "Print the version and exit");
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 on success, 2 for bad arguments or a bad input file (one line\n"
      "`ambra: error: ...` on stderr), 3 when the results are written but two routes to one\n"
      "verdict disagree (`ambra: inconclusive: ...`), 1 for an internal error.\n"
      "Machine-file format: docs/machine-files.md.");
  const auto run_lti = ambra::cli::add_lti_command(app);
  const auto run_limits = ambra::cli::add_limits_command(app);
  const auto run_poles = ambra::cli::add_poles_command(app);
  const auto run_campbell = ambra::cli::add_campbell_command(app);
  const auto run_rotor = ambra::cli::add_rotor_command(app);
  const auto run_loci = ambra::cli::add_loci_command(app);
  const auto run_sensitivity = ambra::cli::add_sensitivity_command(app);
  const auto run_nyquist = ambra::cli::add_nyquist_command(app);
  const auto run_robustness = ambra::cli::add_robustness_command(app);
  const auto run_report = ambra::cli::add_report_command(app);
  const auto run_synthesize = ambra::cli::add_synthesize_command(app);
  const auto run_magnetics = ambra::cli::add_magnetics_command(app);
  const auto run_simulate = ambra::cli::add_simulate_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and --version arrive as "errors" with exit code 0: let CLI11 print them.
    if (error.get_exit_code() == 0) return app.exit(error);
    // CLI11 reports a misspelt command as a missing one; name it instead.
    if (argc > 1 && argv[1][0] != '-') {
      const auto commands =
          std::as_const(app).get_subcommands([](const CLI::App*) { return true; });
      std::string known;
      bool is_known = false;
      for (const CLI::App* command : commands) {
        known += (known.empty() ? "" : ", ") + command->get_name();
        is_known = is_known || command->get_name() == argv[1];
      }
      if (!is_known) {
        ambra::cli::report_error("unknown command '" + std::string(argv[1]) +
                                 "' (commands: " + known + "; see ambra --help)");
        return ambra::cli::kExitBadInput;
      }
    }
    ambra::cli::report_error(std::string(error.what()) + " (see ambra --help)");
    return ambra::cli::kExitBadInput;
  }
  if (app.got_subcommand("lti")) return run_lti();
  if (app.got_subcommand("limits")) return run_limits();
  if (app.got_subcommand("poles")) return run_poles();
  if (app.got_subcommand("campbell")) return run_campbell();
  if (app.got_subcommand("rotor")) return run_rotor();
  if (app.got_subcommand("loci")) return run_loci();
  if (app.got_subcommand("sensitivity")) return run_sensitivity();
  if (app.got_subcommand("nyquist")) return run_nyquist();
  if (app.got_subcommand("robustness")) return run_robustness();
  if (app.got_subcommand("report")) return run_report();
  if (app.got_subcommand("synthesize")) return run_synthesize();
  if (app.got_subcommand("magnetics")) return run_magnetics();
  if (app.got_subcommand("simulate")) return run_simulate();
  ambra::cli::report_error("no command given (see ambra --help)");
  return ambra::cli::kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& error) {
    std::cerr << "ambra: internal error: " << ambra::cli::printable_line(error.what()) << '\n';
  } catch (...) {
    std::cerr << "ambra: internal error: unknown exception\n";
  }
  return ambra::cli::kExitInternalError;
}
