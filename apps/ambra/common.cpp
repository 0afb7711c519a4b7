// Output helpers shared by the subcommands.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <system_error>

#include "ambra/io/input_error.hpp"
#include "commands.hpp"
#include "png_export.hpp"

namespace ambra::cli {

std::string printable_line(const std::string& text) {
  std::string line;
  line.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n' || c == '\r' || c == '\t') {
      line += ' ';
    } else if (byte < 0x20 || byte == 0x7f) {
      // An escape sequence from a file or an argument must not reach the terminal.
      static constexpr char kHex[] = "0123456789abcdef";
      line += "\\x";
      line += kHex[byte >> 4];
      line += kHex[byte & 0xf];
    } else {
      line += c;
    }
  }
  return line;
}

void report_error(const std::string& message) {
  std::cerr << "ambra: error: " << printable_line(message) << '\n';
}

int report_inconclusive(const std::string& why) {
  std::cerr << "ambra: inconclusive: " << printable_line(why) << '\n';
  return kExitInconclusive;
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

namespace {

std::string short_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

CLI::Validator number_check(double lower, double upper, bool lower_included,
                            const std::string& unit) {
  const std::string range = (lower_included ? "[" : "(") + short_number(lower) + ", " +
                            short_number(upper) + "]" + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double x = 0.0;
        std::size_t used = 0;
        try {
          x = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != text.size() || used == 0) return "'" + text + "' is not a number";
        const bool above = lower_included ? x >= lower : x > lower;
        if (!std::isfinite(x) || !above || !(x <= upper)) {
          return "'" + text + "' is outside " + range;
        }
        return std::string();
      },
      "NUMBER in " + range);
}

}  // namespace

CLI::Validator number_in(double lower, double upper, const std::string& unit) {
  return number_check(lower, upper, true, unit);
}

CLI::Validator number_above(double lower, double upper, const std::string& unit) {
  return number_check(lower, upper, false, unit);
}

CLI::Validator non_empty_folder_name() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? "an empty folder name (give a folder, or leave --out out)" : "";
      },
      "DIR");
}

void add_figure_format_option(CLI::App& command, std::string& format) {
  command
      .add_option("--format", format,
                  "Figures written with --out: svg (default), png (for slides) or both")
      ->check(CLI::IsMember({"svg", "png", "both"}));
}

namespace {

// One file of a transaction: where it is staged, where it goes, and the previous file kept
// (a hard link) until the whole set is in place.
struct StagedFile {
  std::filesystem::path staged;
  std::filesystem::path target;
  std::filesystem::path previous;
  bool replaced_previous = false;
  bool moved = false;
};

void undo(std::vector<StagedFile>& files) {
  std::error_code ignored;
  for (StagedFile& f : files) {
    if (f.moved) std::filesystem::remove(f.target, ignored);
    if (f.replaced_previous) std::filesystem::rename(f.previous, f.target, ignored);
  }
}

}  // namespace

void write_output_folder(const std::string& dir,
                         const std::vector<std::pair<std::string, std::string>>& files) {
  namespace fs = std::filesystem;
  const fs::path folder(dir);
  std::error_code error;
  // Every refusal that can be foreseen comes before anything is written.
  if (fs::exists(folder, error) && !fs::is_directory(folder, error)) {
    throw UsageError("cannot write into " + dir + ": it exists and is not a folder");
  }
  for (const auto& [name, content] : files) {
    const fs::path target = folder / name;
    if (fs::exists(fs::symlink_status(target, error)) && !fs::is_regular_file(target, error)) {
      throw UsageError("cannot write " + target.string() +
                       ": it exists and is not a regular file (remove it or choose another --out)");
    }
  }
  const bool created = !fs::exists(folder, error);
  fs::create_directories(folder, error);
  if (error) throw UsageError("cannot create output folder " + dir + ": " + error.message());
  const fs::path staging = folder / (".ambra-staging-" + std::to_string(::getpid()));
  auto abandon = [&](const std::string& message) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    if (created) fs::remove_all(folder, ignored);
    throw UsageError(message);
  };
  fs::remove_all(staging, error);
  fs::create_directory(staging, error);
  if (error) abandon("cannot write into " + dir + ": " + error.message());
  fs::create_directory(staging / "previous", error);
  if (error) abandon("cannot write into " + dir + ": " + error.message());

  std::vector<StagedFile> staged;
  for (const auto& [name, content] : files) {
    StagedFile f{staging / name, folder / name, staging / "previous" / name};
    std::ofstream out(f.staged, std::ios::binary | std::ios::trunc);
    out << content;
    out.close();
    if (!out) abandon("cannot write " + f.target.string() + " (disk full or not writable?)");
    staged.push_back(std::move(f));
  }
  // Each rename replaces its file atomically; a failure part way puts the previous files back.
  for (StagedFile& f : staged) {
    if (fs::exists(f.target, error)) {
      fs::create_hard_link(f.target, f.previous, error);
      if (error) {
        error.clear();
        fs::copy_file(f.target, f.previous, error);
      }
      if (error) {
        undo(staged);
        abandon("cannot replace " + f.target.string() + ": " + error.message());
      }
      f.replaced_previous = true;
    }
    fs::rename(f.staged, f.target, error);
    if (error) {
      undo(staged);
      abandon("cannot write " + f.target.string() + ": " + error.message());
    }
    f.moved = true;
  }
  fs::remove_all(staging, error);
}

int deliver(const CommandOutput& output, const std::string& out_dir, const std::string& json_name,
            bool json, const std::string& figure_format) {
  if (!out_dir.empty()) {
    check_figure_format(figure_format);
    // Everything is rendered before anything is written, so that a figure that cannot be
    // rendered leaves the folder as it was.
    std::vector<std::pair<std::string, std::string>> files = {{"summary.txt", output.summary},
                                                              {json_name, output.json_text}};
    for (const auto& [name, content] : output.files) {
      const bool figure = name.size() > 4 && name.compare(name.size() - 4, 4, ".svg") == 0;
      if (!figure || figure_format != "png") files.emplace_back(name, content);
      if (figure && figure_format != "svg") {
        files.emplace_back(name.substr(0, name.size() - 4) + ".png", render_png(content, name));
      }
    }
    write_output_folder(out_dir, files);
  }
  std::cout << (json ? output.json_text : output.summary) << std::flush;
  return kExitOk;
}

}  // namespace ambra::cli
