#pragma once

// Test-only: runs the ambra program as a user would (through the shell, stdout and stderr
// captured to files) for the CLI tests of every subcommand.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace ambra::testing {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// One scratch folder per test process, removed with everything in it when the process ends
// (the suite runs each test in a process of its own: 1400 folders a run were left in /tmp).
inline fs::path scratch_dir() {
  struct Scratch {
    fs::path dir = fs::temp_directory_path() / ("ambra_cli_test_" + std::to_string(::getpid()));
    Scratch() { fs::create_directories(dir); }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
    ~Scratch() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  };
  static const Scratch scratch;
  fs::create_directories(scratch.dir);
  return scratch.dir;
}

inline CliRun run_cli(const std::vector<std::string>& args) {
  static int counter = 0;
  const fs::path dir = scratch_dir();
  const std::string id = std::to_string(counter++);
  const fs::path out = dir / ("stdout" + id);
  const fs::path err = dir / ("stderr" + id);
  // Built by appending only: `" " + std::string` trips GCC 12's false -Wrestrict at -O3.
  std::string command = shell_quote(AMBRA_CLI_PATH);
  for (const auto& arg : args) {
    command += ' ';
    command += shell_quote(arg);
  }
  command += " > ";
  command += shell_quote(out.string());
  command += " 2> ";
  command += shell_quote(err.string());
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_text(out);
  run.err = read_text(err);
  return run;
}

}  // namespace ambra::testing
