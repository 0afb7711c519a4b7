#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ambra/analysis/limits.hpp"
#include "ambra/io/levitation_bearing_file.hpp"

namespace ambra::cli {

/// Exit statuses of the ambra program.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternalError = 1;  ///< a bug: an exception nobody expected
inline constexpr int kExitBadInput = 2;       ///< bad arguments, machine file or output folder

/// A problem the user can fix that is not in a machine file (e.g. an unwritable --out folder).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Prints `ambra: error: <message>` to stderr as one line (line breaks in the message become
/// spaces), so that scripts can rely on the format.
void report_error(const std::string& message);

/// Creates the --out folder (and its parents) if missing and returns it. Throws UsageError.
std::filesystem::path prepare_output_folder(const std::string& dir);

/// Writes `text` to `path` through a temporary file in the same folder and a rename, so that a
/// reader never sees a half-written file. Throws UsageError.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

/// Runs a subcommand's body: an io::InputError or UsageError becomes one `ambra: error: ...`
/// line on stderr and exit status kExitBadInput; anything else propagates (exit 1 in main).
int run_reporting_input_errors(const std::function<int()>& body);

/// What a subcommand produced: the human summary, the JSON document and further report files.
struct CommandOutput {
  std::string summary;
  std::string json_text;
  std::vector<std::pair<std::string, std::string>> files;  ///< name in --out DIR, content
};

/// Writes summary.txt, `json_name` and the files into `out_dir` (when not empty; figures in
/// output.figure_format), then prints the
/// JSON (`json` true) or the summary. Files go first, so that when they cannot be written nothing
/// is printed as if all went well. Returns kExitOk; throws UsageError.
/// Figures (*.svg files) are written as figure_format says: "svg", "png" (rendered instead of
/// the SVG) or "both".
int deliver(const CommandOutput& output, const std::string& out_dir, const std::string& json_name,
            bool json, const std::string& figure_format = "svg");

/// Adds the `lti` subcommand to `app`; the returned function runs it after parsing and gives the
/// exit status.
std::function<int()> add_lti_command(CLI::App& app);

/// Adds the `limits` subcommand (paper 003's achievable-robustness limits of a 1-DOF bearing).
std::function<int()> add_limits_command(CLI::App& app);

/// Paper 003's limits of a bearing file, with the roll-off constraint of --wc/--rho/--k when
/// given (replacing the file's). Throws UsageError for --rho/--k without --wc, k < 2 or a
/// constraint analyze_limits() rejects.
analysis::LimitsResult analyze_bearing_limits(io::LevitationBearingFile file,
                                              std::optional<double> bandwidth_rad_s,
                                              std::optional<double> level,
                                              std::optional<int> relative_degree);

/// The rotor–bearing–controller commands of paper 000 machines.
std::function<int()> add_poles_command(CLI::App& app);
std::function<int()> add_campbell_command(CLI::App& app);
std::function<int()> add_loci_command(CLI::App& app);
std::function<int()> add_sensitivity_command(CLI::App& app);
std::function<int()> add_nyquist_command(CLI::App& app);
/// `robustness`: the comparison of methods for real gain uncertainty (issue 6).
std::function<int()> add_robustness_command(CLI::App& app);
/// `report`: the HTML design-review report of a machine or bearing file (issue 7).
std::function<int()> add_report_command(CLI::App& app);

/// `synthesize`: H-infinity controller synthesis (issue 8).
std::function<int()> add_synthesize_command(CLI::App& app);

/// `magnetics`: the nonlinear magnetic circuit of a machine's bearings (issue 9): centred
/// linearization, load capacity and paper 000's airgap x load sweep.
std::function<int()> add_magnetics_command(CLI::App& app);

/// `simulate`: time-domain large-signal experiments (issue 9): hammer, run-up, step.
std::function<int()> add_simulate_command(CLI::App& app);

/// Adds `--format svg|png|both` (how figures are written with --out) bound to `format`.
void add_figure_format_option(CLI::App& command, std::string& format);

}  // namespace ambra::cli
