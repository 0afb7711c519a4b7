// `ambra synthesize`: H-infinity controllers. For a bearing file (paper 003): the Table 3
// designs, PM/CM configuration minimizing ||S|| or ||T||, against the paper's bounds.
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/io/enum_names.hpp"
#include "ambra/io/input_kind.hpp"
#include "ambra/io/levitation_bearing_file.hpp"
#include "ambra/io/overrides.hpp"
#include "ambra/io/synthesis_report.hpp"
#include "ambra/synthesis/bearing_synthesis.hpp"
#include "ambra/synthesis/modal_tuning.hpp"
#include "commands.hpp"

namespace ambra::cli {

namespace {

struct SynthesizeArguments {
  std::string file;
  std::vector<std::string> assignments;
  std::string configuration = "both";
  std::string minimize = "both";
  std::optional<double> control_weight;
  std::optional<int> order;
  int evaluations = synthesis::ModalTuningOptions{}.max_evaluations;
  std::vector<double> speeds_rpm;
  std::optional<double> controller_gain_ratio;
  bool json = false;
  std::string out_dir;
  std::string format = "svg";
};

int run_bearing_synthesis(const SynthesizeArguments& args) {
  const std::vector<io::Override> overrides = io::parse_overrides(args.assignments);
  const io::LevitationBearingFile machine = io::read_levitation_bearing_file(args.file, overrides);
  std::vector<synthesis::BearingConfiguration> configurations;
  if (args.configuration != "PM")
    configurations.push_back(synthesis::BearingConfiguration::kSelfSensing);
  if (args.configuration != "CM")
    configurations.push_back(synthesis::BearingConfiguration::kPositionSensed);
  std::vector<synthesis::SynthesisTarget> targets;
  if (args.minimize != "T") targets.push_back(synthesis::SynthesisTarget::kSensitivity);
  if (args.minimize != "S") targets.push_back(synthesis::SynthesisTarget::kComplementary);

  std::vector<synthesis::BearingSynthesisResult> designs;
  for (const auto configuration : configurations) {
    for (const auto target : targets) {
      synthesis::BearingSynthesisOptions options;
      options.configuration = configuration;
      options.target = target;
      if (args.control_weight) options.control_weight = *args.control_weight;
      options.controller_order = args.order;
      std::cerr << "ambra synthesize: " << io::configuration_name(configuration)
                << " configuration, minimizing ||" << io::target_name(target) << "||\n";
      try {
        designs.push_back(synthesis::synthesize_bearing_controller(machine.bearing, options));
      } catch (const std::invalid_argument& error) {
        throw UsageError(std::string("--epsilon/--order: ") + error.what());
      }
    }
  }
  nlohmann::json json;
  if (designs.size() == 1) {
    json = io::to_json(designs[0]);
  } else {
    json["designs"] = nlohmann::json::array();
    for (const auto& d : designs) json["designs"].push_back(io::to_json(d));
  }
  json["name"] = machine.name;
  json["ambra_version"] = AMBRA_VERSION;
  json["source"] = machine.source;
  CommandOutput output{
      io::format_bearing_synthesis_summary(machine.name, designs), json.dump(2) + "\n", {}};
  for (io::ReportFile& f :
       io::render_bearing_synthesis_files(machine.name, machine.bearing, designs)) {
    output.files.emplace_back(std::move(f.name), std::move(f.content));
  }
  return deliver(output, args.out_dir, "synthesis.json", args.json, args.format);
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int run_machine_redesign(const SynthesizeArguments& args) {
  if (args.configuration != "both" || args.minimize != "both" || args.control_weight ||
      args.order) {
    throw UsageError(
        "--config, --minimize, --epsilon and --order are for bearing files (paper "
        "003); a machine file gets the modal redesign (--evaluations, --speed, "
        "--controller-gain-ratio)");
  }
  const std::vector<io::Override> overrides = io::parse_overrides(args.assignments);
  const io::AmbMachineFile file = io::read_amb_machine_file(args.file, overrides);
  synthesis::ModalTuningOptions options;
  if (args.evaluations < 1) throw UsageError("--evaluations must be >= 1");
  options.max_evaluations = args.evaluations;
  options.targets.speeds_rpm = args.speeds_rpm;
  if (options.targets.speeds_rpm.empty()) {
    options.targets.speeds_rpm = {0.0, models::rad_s_to_rpm(file.machine.max_speed_rad_s)};
  }
  // The option's check (number_above) has refused anything but a finite ratio > 0.
  if (args.controller_gain_ratio)
    options.targets.controller_gain_ratio = *args.controller_gain_ratio;
  options.progress = [](int evaluation, double best) {
    if (evaluation % 100 == 0) {
      std::cerr << "ambra synthesize: " << evaluation << " evaluations, best score " << best
                << "\n";
    }
  };
  std::cerr << "ambra synthesize: tuning the modal controller of " << file.machine.name << "\n";
  synthesis::ModalTuningResult result;
  try {
    result = synthesis::tune_modal_controller(file.machine, options);
  } catch (const std::invalid_argument& error) {
    throw UsageError(args.file + ": " + error.what());
  }
  const std::string sections =
      io::format_controller_section(result.redesign.controller, true, &options.targets.uncertainty);
  nlohmann::json json = io::to_json(result);
  json["name"] = file.machine.name;
  json["ambra_version"] = AMBRA_VERSION;
  json["source"] = file.source;
  CommandOutput output{io::format_modal_tuning_summary(file.machine.name, result, options.targets),
                       json.dump(2) + "\n",
                       {}};
  output.files.emplace_back("controller.toml", sections);
  std::string redesign = "# ambra synthesize: the modal redesign of " + file.source +
                         " (controller and uncertainty replaced;\n# `ambra nyquist` on this file "
                         "reproduces the redesign's numbers of summary.txt).\n";
  redesign += io::replace_controller_section(read_whole_file(file.source), sections);
  output.files.emplace_back("redesign.toml", redesign);
  return deliver(output, args.out_dir, "synthesis.json", args.json, args.format);
}

int run_synthesize(const SynthesizeArguments& args) {
  return run_reporting_input_errors([&] {
    if (io::detect_input_kind(args.file) == io::InputKind::kLevitationBearing) {
      if (!args.speeds_rpm.empty() || args.controller_gain_ratio) {
        throw UsageError("--speed and --controller-gain-ratio are for machine files");
      }
      return run_bearing_synthesis(args);
    }
    return run_machine_redesign(args);
  });
}

}  // namespace

std::function<int()> add_synthesize_command(CLI::App& app) {
  auto args = std::make_shared<SynthesizeArguments>();
  CLI::App* command = app.add_subcommand(
      "synthesize",
      "Controller synthesis. For a bearing file (paper 003): H-infinity controllers in PM and CM "
      "configuration minimizing ||S|| or ||T||, each compared with the paper's lower bounds "
      "(Table 3) and with the Theorem 3-6 bound its own roll-off implies. For a machine file "
      "(paper 000): a modal (translatory/rotary) controller with a pole-zero pair at the bending "
      "mode, tuned against the generalized Nyquist diagram's certified margins.");
  command
      ->add_option("FILE", args->file, "Bearing or machine file (TOML), e.g. examples/mbc500.toml")
      ->required();
  command
      ->add_option("--set", args->assignments,
                   "Override a value of the file: path=value (repeatable)")
      ->type_name("PATH=VALUE");
  command->add_option("--config", args->configuration, "PM, CM or both (default)")
      ->check(CLI::IsMember({"PM", "CM", "both"}));
  command->add_option("--minimize", args->minimize, "S, T or both (default)")
      ->check(CLI::IsMember({"S", "T", "both"}));
  command
      ->add_option(
          "--epsilon", args->control_weight,
          "Weight on the control, W2 = eps on the normalized plant (default " +
              (std::ostringstream() << synthesis::BearingSynthesisOptions{}.control_weight).str() +
              "): smaller comes closer to the bound with more bandwidth")
      ->type_name("EPS")
      ->check(number_above(0.0, 1.0, ""));
  command->add_option("--order", args->order,
                      "Reduce the controller to this many states (balanced truncation); every "
                      "number is then the reduced controller's");
  command
      ->add_option("--evaluations", args->evaluations,
                   "Machine files: objective evaluations of the modal tuning")
      ->capture_default_str()
      ->type_name("N");
  command
      ->add_option("--speed", args->speeds_rpm,
                   "Machine files: speeds [1/min] the redesign must hold at, repeatable "
                   "(default: 0 and machine.max_speed_rpm)")
      ->type_name("RPM")
      ->check(number_in(0.0, kMaxSpeedRpm, "1/min"));
  command
      ->add_option("--controller-gain-ratio", args->controller_gain_ratio,
                   "Machine files: the redesign's largest controller gain above the rigid-body "
                   "crossover (100-5000 Hz) may be at most this many times the original's "
                   "(noise and amplifier headroom; default: no limit, the peak is reported)")
      ->type_name("R")
      ->check(number_above(0.0, 1e6, ""));
  command->add_flag("--json", args->json, "Print one JSON document instead of the summary");
  command
      ->add_option("--out", args->out_dir,
                   "Also write summary.txt, synthesis.json, table3.csv, the controllers and loops "
                   "as system files and the |S|, |T| figures into DIR")
      ->type_name("DIR")
      ->check(non_empty_folder_name());
  add_figure_format_option(*command, args->format);
  return [args] { return run_synthesize(*args); };
}

}  // namespace ambra::cli
