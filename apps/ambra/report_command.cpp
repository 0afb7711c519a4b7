// `ambra report`: runs every analysis of a machine (paper 000) or the limits of a bearing
// (paper 003) and writes the HTML design-review report with its figures and data.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/analysis/limits.hpp"
#include "ambra/analysis/machine_frequency.hpp"
#include "ambra/analysis/machine_poles.hpp"
#include "ambra/analysis/machine_stability.hpp"
#include "ambra/analysis/robustness.hpp"
#include "ambra/io/amb_machine_file.hpp"
#include "ambra/io/input_kind.hpp"
#include "ambra/io/levitation_bearing_file.hpp"
#include "ambra/io/overrides.hpp"
#include "ambra/io/review_report.hpp"
#include "ambra/io/rotor_geometry_file.hpp"
#include "ambra/simulation/gain_study.hpp"
#include "ambra/simulation/time_simulation.hpp"
#include "commands.hpp"
#include "machine_arguments.hpp"

namespace ambra::cli {

namespace {

struct ReportArguments {
  std::string file;
  std::vector<std::string> assignments;
  std::vector<double> speeds_rpm;
  int campbell_speeds = 51;
  bool robustness = true;
  bool hammer = true;
  std::optional<double> bandwidth_rad_s;
  std::optional<double> level;
  std::optional<int> relative_degree;
  std::string out_dir;
  std::string format = "svg";
  bool json = false;
};

std::string quoted(const std::string& word) {
  if (!word.empty() && word.find_first_of(" \t'\"\\$`;&|<>()*?[]{}") == std::string::npos) {
    return word;
  }
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// The command as the user could type it again, with every option that changes the result.
std::string reproduce_command(const ReportArguments& a, const std::string& out_dir) {
  std::string c = "ambra report " + quoted(a.file);
  for (const auto& s : a.assignments) c += " --set " + quoted(s);
  for (double rpm : a.speeds_rpm) c += " --speed " + number_text(rpm);
  if (a.campbell_speeds != 51) c += " --campbell-speeds " + std::to_string(a.campbell_speeds);
  if (!a.robustness) c += " --no-robustness";
  if (!a.hammer) c += " --no-hammer";
  if (a.bandwidth_rad_s) c += " --wc " + number_text(*a.bandwidth_rad_s);
  if (a.level) c += " --rho " + number_text(*a.level);
  if (a.relative_degree) c += " --k " + std::to_string(*a.relative_degree);
  if (a.format != "svg") c += " --format " + a.format;
  return c + " --out " + quoted(out_dir);
}

// report.html links its figures' SVG files: they are kept when PNGs are asked for.
std::string figure_format(const std::string& asked) { return asked == "png" ? "both" : asked; }

std::string default_out_dir(const std::string& file) {
  return std::filesystem::path(file).stem().string() + "-report";
}

std::string verdict_summary(const std::string& title, const std::vector<io::VerdictItem>& items,
                            const std::string& html) {
  std::string s = title + "\n\n";
  for (const auto& v : items) {
    const char* tag = v.level == io::VerdictItem::Level::kPass      ? "[pass]   "
                      : v.level == io::VerdictItem::Level::kWarning ? "[WARNING]"
                      : v.level == io::VerdictItem::Level::kFail    ? "[FAIL]   "
                                                                    : "[info]   ";
    s += std::string("  ") + tag + " " + v.question + "\n              " + v.answer + "\n";
  }
  return s + "\nReport: " + html + "\n";
}

CommandOutput finish(std::vector<io::ReportFile> files, const std::string& title,
                     const std::vector<io::VerdictItem>& verdict, const std::string& dir) {
  CommandOutput out;
  for (auto& f : files) {
    if (f.name == "report.json") {
      out.json_text = std::move(f.content);
    } else {
      out.files.emplace_back(std::move(f.name), std::move(f.content));
    }
  }
  out.summary =
      verdict_summary(title, verdict, (std::filesystem::path(dir) / "report.html").string());
  return out;
}

int run_machine_report(const ReportArguments& a, const std::string& dir) {
  MachineArguments margs;
  margs.file = a.file;
  margs.assignments = a.assignments;
  const LoadedMachine m = load_machine(margs);
  const models::AmbMachine& machine = m.file.machine;
  io::MachineReviewInputs in;
  in.machine = machine;
  in.speeds_rpm = a.speeds_rpm;
  if (in.speeds_rpm.empty()) in.speeds_rpm = {0.0, models::rad_s_to_rpm(machine.max_speed_rad_s)};
  std::vector<double> speeds;
  for (double rpm : in.speeds_rpm) speeds.push_back(speed_from_rpm_argument(rpm));
  analysis::GeneralizedNyquistOptions nyquist;
  nyquist.structured = true;
  nyquist.region_frequencies_hz = analysis::figure4_frequencies_hz();
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    const std::string at = " at " + number_text(in.speeds_rpm[k]) + " 1/min";
    std::cerr << "ambra report: poles" << at << "\n";
    in.stability.push_back(analysis::analyze_machine_stability(machine, speeds[k], {}));
    std::cerr << "ambra report: generalized Nyquist diagram" << at << "\n";
    in.nyquist.push_back(analysis::analyze_generalized_nyquist(machine, speeds[k], nyquist));
    std::cerr << "ambra report: characteristic loci" << at << "\n";
    in.loci.push_back(analysis::analyze_machine_loci(machine, speeds[k]));
    std::cerr << "ambra report: sensitivity" << at << "\n";
    in.sensitivity.push_back(analysis::analyze_machine_sensitivity(machine, speeds[k]));
  }
  std::cerr << "ambra report: Campbell sweep, " << a.campbell_speeds << " speeds\n";
  analysis::CampbellOptions campbell;
  campbell.speeds = a.campbell_speeds;
  in.campbell = analysis::sweep_campbell(machine, campbell);
  if (a.robustness) {
    for (std::size_t k = 0; k < speeds.size(); ++k) {
      std::cerr << "ambra report: robustness methods at " << number_text(in.speeds_rpm[k])
                << " 1/min (mu and the exact search take a while)\n";
      in.robustness.push_back(analysis::compare_robustness_methods(machine, speeds[k]));
    }
  }
  if (a.hammer && !simulation::first_bearing_without_magnetics(machine)) {
    std::cerr << "ambra report: hammer test, " << simulation::paper_gain_factors().size()
              << " gain factors at standstill\n";
    in.hammer = simulation::run_gain_study(machine, "hammer", simulation::hammer_test_options(0.0),
                                           simulation::paper_gain_factors());
  }
  if (m.file.rotor_geometry) {
    const io::RotorGeometryInput& g = *m.file.rotor_geometry;
    analysis::RotorAnalysisOptions options;
    if (!g.geometry.supports.empty() && machine.max_speed_rad_s > 0.0) {
      std::cerr << "ambra report: the rotor by geometry and its Campbell diagram on its supports\n";
      options.supported_campbell.emplace().speeds = a.campbell_speeds;
    } else {
      std::cerr << "ambra report: the rotor by geometry\n";
    }
    in.rotor = io::RotorReviewInputs{analysis::analyze_rotor(machine, g.geometry, g.finite_elements,
                                                             g.modes, g.reduction, options),
                                     g.geometry};
  }
  const io::ReportProvenance provenance{reproduce_command(a, dir), AMBRA_VERSION, m.file.source};
  return deliver(finish(io::render_machine_review(in, provenance), "ambra report: " + machine.name,
                        io::machine_verdict(in), dir),
                 dir, "report.json", a.json, figure_format(a.format));
}

int run_limits_report(const ReportArguments& a, const std::string& dir) {
  const std::vector<io::Override> overrides = io::parse_overrides(a.assignments);
  const io::LevitationBearingFile file = io::read_levitation_bearing_file(a.file, overrides);
  std::cerr << "ambra report: limits of " << file.name << "\n";
  const analysis::LimitsResult result =
      analyze_bearing_limits(file, a.bandwidth_rad_s, a.level, a.relative_degree);
  const io::ReportProvenance provenance{reproduce_command(a, dir), AMBRA_VERSION, file.source};
  return deliver(finish(io::render_limits_review(result, provenance),
                        "ambra report: " + result.name, io::limits_verdict(result), dir),
                 dir, "report.json", a.json, figure_format(a.format));
}

}  // namespace

std::function<int()> add_report_command(CLI::App& app) {
  auto a = std::make_shared<ReportArguments>();
  CLI::App* command = app.add_subcommand(
      "report",
      "Design-review report of a machine or bearing file as one self-contained HTML page with "
      "its figures (SVG, or PNG too) and data (CSV, JSON): the verdict first, then every "
      "analysis with its assumptions, then how to reproduce it.");
  command->add_option("FILE", a->file, "Machine file (paper 000) or bearing file (paper 003)")
      ->required();
  command
      ->add_option("--set", a->assignments, "Override a value of the file: path=value (repeatable)")
      ->type_name("PATH=VALUE");
  command
      ->add_option("--speed", a->speeds_rpm,
                   "Machines: speed [1/min] to analyse, repeatable (default: 0 and "
                   "machine.max_speed_rpm)")
      ->type_name("RPM")
      ->check(number_in(0.0, kMaxSpeedRpm, "1/min"));
  command
      ->add_option("--campbell-speeds", a->campbell_speeds,
                   "Machines: speeds of the Campbell sweep")
      ->capture_default_str()
      ->check(CLI::Range(2, kMaxCampbellSpeeds));
  command->add_flag("!--no-robustness", a->robustness,
                    "Machines: leave out the comparison of robustness methods (mu and the exact "
                    "search, the slow part)");
  command->add_flag("!--no-hammer", a->hammer,
                    "Machines: leave out the hammer test in the time domain (run when every "
                    "bearing has [bearings.magnetics])");
  command
      ->add_option("--wc", a->bandwidth_rad_s,
                   "Bearings: bandwidth wc of Constraint 1 [rad/s] (default: the file's)")
      ->check(number_above(0.0, 1e9, "rad/s"));
  command->add_option("--rho", a->level, "Bearings: roll-off level rho in (0, 1]")
      ->check(number_above(0.0, 1.0, ""));
  command->add_option("--k", a->relative_degree, "Bearings: relative degree k in [2, 8]")
      ->check(CLI::Range(2, 8));
  command
      ->add_option("--out", a->out_dir,
                   "Folder of report.html and its files (default: <file stem>-report)")
      ->type_name("DIR")
      ->check(non_empty_folder_name());
  add_figure_format_option(*command, a->format);
  command->add_flag("--json", a->json, "Print report.json instead of the verdict");
  return [a] {
    return run_reporting_input_errors([&] {
      const std::string dir = a->out_dir.empty() ? default_out_dir(a->file) : a->out_dir;
      if (io::detect_input_kind(a->file) == io::InputKind::kLevitationBearing) {
        if (!a->speeds_rpm.empty()) {
          throw UsageError("--speed: " + a->file +
                           " is a bearing file (paper 003); speeds "
                           "apply to rotor machines");
        }
        return run_limits_report(*a, dir);
      }
      if (a->bandwidth_rad_s || a->level || a->relative_degree) {
        throw UsageError("--wc/--rho/--k: " + a->file +
                         " is a rotor machine file (paper 000); "
                         "roll-off constraints apply to bearing files");
      }
      return run_machine_report(*a, dir);
    });
  };
}

}  // namespace ambra::cli
