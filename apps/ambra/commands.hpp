#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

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

/// Adds the `lti` subcommand to `app`; the returned function runs it after parsing and gives the
/// exit status.
std::function<int()> add_lti_command(CLI::App& app);

/// Adds the `limits` subcommand (paper 003's achievable-robustness limits of a 1-DOF bearing).
std::function<int()> add_limits_command(CLI::App& app);

}  // namespace ambra::cli
