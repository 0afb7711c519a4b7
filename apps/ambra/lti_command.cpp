#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "ambra/analysis/lti_analysis.hpp"
#include "ambra/io/input_error.hpp"
#include "ambra/io/lti_file.hpp"
#include "ambra/io/lti_report.hpp"
#include "ambra/io/overrides.hpp"
#include "commands.hpp"

namespace ambra::cli {

namespace {

struct LtiArguments {
  std::string file;
  std::vector<std::string> assignments;
  bool json = false;
  std::string out_dir;
  std::string format = "svg";
};

int run_lti(const LtiArguments& args) {
  return run_reporting_input_errors([&] {
    const std::vector<io::Override> overrides = io::parse_overrides(args.assignments);
    const models::LtiModel model = io::read_lti_file(args.file, overrides);
    const analysis::LtiAnalysis result = analysis::analyze_lti(model);
    nlohmann::json json = io::to_json(result);
    json["ambra_version"] = AMBRA_VERSION;
    CommandOutput output{io::format_lti_summary(result), json.dump(2) + "\n", {}};
    if (!args.out_dir.empty()) {
      for (io::ReportFile& f : io::render_lti_figures(model, result)) {
        output.files.emplace_back(std::move(f.name), std::move(f.content));
      }
    }
    const int status = deliver(output, args.out_dir, "lti.json", args.json, args.format);
    if (result.loop && !result.loop->consistent) {
      return report_inconclusive(
          "the closed loop's eigenvalues and the roots of d + n disagree on its stability");
    }
    return status;
  });
}

}  // namespace

std::function<int()> add_lti_command(CLI::App& app) {
  auto args = std::make_shared<LtiArguments>();
  CLI::App* command = app.add_subcommand(
      "lti",
      "Analyze a linear time-invariant system file: poles (natural frequency, damping), "
      "transmission zeros, stability, DC gain, H-infinity norm, and for SISO systems the "
      "stability margins of the system taken as loop transfer function L (closed loop "
      "1/(1+L)).");
  command->add_option("FILE", args->file, "System file (TOML)")->required();
  command
      ->add_option("--set", args->assignments,
                   "Override a value of the file before it is checked: path.to.key=value, "
                   "e.g. --set state_space.a[1][0]=-4 (repeatable)")
      ->allow_extra_args(false)
      ->type_name("PATH=VALUE");
  command->add_flag("--json", args->json,
                    "Print one JSON document with every number instead of the summary");
  command
      ->add_option("--out", args->out_dir,
                   "Also write summary.txt, lti.json, the Bode, pole-zero and (SISO) Nyquist "
                   "diagrams and bode.csv into DIR (created if missing)")
      ->type_name("DIR")
      ->check(non_empty_folder_name());
  add_figure_format_option(*command, args->format);
  return [args] { return run_lti(*args); };
}

}  // namespace ambra::cli
