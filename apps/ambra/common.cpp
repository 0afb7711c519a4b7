// Output helpers shared by the subcommands.
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <system_error>

#include "ambra/io/input_error.hpp"
#include "commands.hpp"
#include "png_export.hpp"

namespace ambra::cli {

void report_error(const std::string& message) {
  std::string line = message;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::cerr << "ambra: error: " << line << '\n';
}

std::filesystem::path prepare_output_folder(const std::string& dir) {
  const std::filesystem::path path(dir);
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error)
    throw UsageError("cannot create output folder " + path.string() + ": " + error.message());
  return path;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  // The temporary sits next to the target so that the rename stays within one file system,
  // where POSIX makes it atomic; the pid keeps two concurrent runs apart.
  const std::filesystem::path temporary =
      path.parent_path() / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw UsageError("cannot write " + path.string());
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw UsageError("cannot write " + path.string() + ": " + error.message());
  }
}

int run_reporting_input_errors(const std::function<int()>& body) {
  try {
    return body();
  } catch (const io::InputError& error) {
    report_error(error.what());
  } catch (const UsageError& error) {
    report_error(error.what());
  }
  return kExitBadInput;
}

void add_figure_format_option(CLI::App& command, std::string& format) {
  command
      .add_option("--format", format,
                  "Figures written with --out: svg (default), png (for slides) or both")
      ->check(CLI::IsMember({"svg", "png", "both"}));
}

int deliver(const CommandOutput& output, const std::string& out_dir, const std::string& json_name,
            bool json, const std::string& figure_format) {
  if (!out_dir.empty()) {
    const std::filesystem::path dir = prepare_output_folder(out_dir);
    write_file_atomically(dir / "summary.txt", output.summary);
    write_file_atomically(dir / json_name, output.json_text);
    check_figure_format(figure_format);
    for (const auto& [name, content] : output.files) {
      const bool figure = name.size() > 4 && name.compare(name.size() - 4, 4, ".svg") == 0;
      if (!figure || figure_format != "png") write_file_atomically(dir / name, content);
      if (figure && figure_format != "svg") {
        const std::string png = name.substr(0, name.size() - 4) + ".png";
        write_file_atomically(dir / png, render_png(content, name));
      }
    }
  }
  std::cout << (json ? output.json_text : output.summary) << std::flush;
  return kExitOk;
}

}  // namespace ambra::cli
