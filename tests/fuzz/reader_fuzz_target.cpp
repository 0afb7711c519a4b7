// A libFuzzer target on ambra's file readers and the analyses behind them (issue 19), for long
// coverage-guided runs beside the suite's mutation fuzzer (tests/fuzz/cli_mutation_fuzzer.cpp):
// the first byte picks the reader (system file, machine file, bearing file), the rest is the
// file's text. Bad input must end as io::InputError or std::invalid_argument (the user-input
// channel); a verdict must agree with the poles it lists. Anything else — another exception, an
// abort, a sanitizer report — is a finding. Build and run: README, "Fuzzing".
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ambra/analysis/limits.hpp"
#include "ambra/analysis/lti_analysis.hpp"
#include "ambra/analysis/machine_stability.hpp"
#include "ambra/io/amb_machine_file.hpp"
#include "ambra/io/input_error.hpp"
#include "ambra/io/levitation_bearing_file.hpp"
#include "ambra/io/lti_file.hpp"

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::cerr << "ambra_reader_fuzz: " << what << '\n';
  std::abort();
}

void check_verdict(bool stable, const std::vector<ambra::analysis::Root>& poles, const char* name) {
  for (const ambra::analysis::Root& p : poles) {
    if (stable && !(p.value_rad_s.real() < 0.0)) {
      finding(std::string(name) + " is stable with a pole at Re " +
              std::to_string(p.value_rad_s.real()));
    }
  }
}

void analyse_system(std::string_view text) {
  const ambra::models::LtiModel model = ambra::io::parse_lti_text(text, "fuzz.toml");
  const ambra::analysis::LtiAnalysis result = ambra::analysis::analyze_lti(model);
  check_verdict(result.stable, result.poles, "the system");
  if (result.loop) {
    check_verdict(result.loop->margins.closed_loop_stable, result.loop->closed_loop_poles,
                  "the closed loop");
  }
}

void analyse_machine(std::string_view text) {
  const ambra::io::AmbMachineFile file = ambra::io::parse_amb_machine_text(text, "fuzz.toml");
  const ambra::analysis::MachineStability r =
      ambra::analysis::analyze_machine_stability(file.machine, file.machine.nominal_speed_rad_s);
  if (r.closed_loop_stable && r.closed_loop_rhp_poles != 0) {
    finding("machine: stable with right-half-plane poles");
  }
}

void analyse_bearing(std::string_view text) {
  const ambra::io::LevitationBearingFile file =
      ambra::io::parse_levitation_bearing_text(text, "fuzz.toml");
  // The box search and the surfaces are the slow part; the limits themselves are what every
  // bearing file feeds.
  ambra::analysis::LimitsOptions options = file.limits;
  options.box_interior_samples = 0;
  options.surface_points = 2;
  options.sweep_points = 2;
  static_cast<void>(ambra::analysis::analyze_limits(file.name, file.bearing, options));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0:
        analyse_system(text);
        break;
      case 1:
        analyse_machine(text);
        break;
      default:
        analyse_bearing(text);
        break;
    }
  } catch (const ambra::io::InputError&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& error) {
    finding(std::string("an exception that is not bad input: ") + error.what());
  }
  return 0;
}
