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
/// The analysis ran and its results are written, but two routes to one verdict disagree (the
/// eigenvalues and the Nyquist criterion): the verdict is inconclusive, not a success.
inline constexpr int kExitInconclusive = 3;

/// Prints `ambra: inconclusive: <why>` to stderr and returns kExitInconclusive.
int report_inconclusive(const std::string& why);

/// A problem the user can fix that is not in a machine file (e.g. an unwritable --out folder).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `text` as one printable line: line breaks and tabs become spaces, other control characters
/// (an ANSI escape from a file, say) are written as \xHH.
std::string printable_line(const std::string& text);

/// Prints `ambra: error: <message>` to stderr as one line (line breaks in the message become
/// spaces), so that scripts can rely on the format.
void report_error(const std::string& message);

/// Writes `files` (name in the folder, content) into the folder `dir` as one transaction: a
/// target that exists as a folder (or other non-file) is refused before anything is written;
/// the files are written into a staging folder inside `dir` and renamed into place, and when
/// any step fails the previous files are put back and a folder this call created is removed, so
/// that a failed run leaves the folder as it was. Throws UsageError.
void write_output_folder(const std::string& dir,
                         const std::vector<std::pair<std::string, std::string>>& files);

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
std::function<int()> add_rotor_command(CLI::App& app);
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

/// A CLI11 check of a number option: finite (nan, inf refused) and in [lower, upper], where the
/// limits are what the analyses handle in seconds and what machines have (docs/cli.md); the
/// message names the limits in %g form and `unit`.
CLI::Validator number_in(double lower, double upper, const std::string& unit);
/// As number_in() but the lower end excluded: (lower, upper].
CLI::Validator number_above(double lower, double upper, const std::string& unit);

/// A CLI11 check of --out: an empty folder name is refused (it would silently mean "no files").
CLI::Validator non_empty_folder_name();

/// Spin speeds in 1/min: up to 10 million (the fastest rotors, dental turbines and micro gas
/// turbines, spin below 1.5 million 1/min).
inline constexpr double kMaxSpeedRpm = 1e7;
/// Frequencies in Hz of the frequency-domain commands.
inline constexpr double kMinFrequencyHz = 1e-6;
inline constexpr double kMaxFrequencyHz = 1e9;
/// Background points of a frequency grid and speeds of a Campbell sweep: the largest counts a
/// 32-state machine analyses in under ten seconds here (docs/benchmarks.md).
inline constexpr int kMaxFrequencyPoints = 20000;
inline constexpr int kMaxCampbellSpeeds = 10000;

/// Adds `--format svg|png|both` (how figures are written with --out) bound to `format`.
void add_figure_format_option(CLI::App& command, std::string& format);

}  // namespace ambra::cli
