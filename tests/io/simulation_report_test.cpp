#include "ambra/io/simulation_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "ambra/io/amb_machine_file.hpp"

namespace ambra::io {
namespace {

models::AmbMachine compressor() {
  return read_amb_machine_file(AMBRA_SOURCE_DIR "/examples/lantto-compressor.toml").machine;
}

// Three short hammer runs: the study's limits, JSON, summary and files hang together.
TEST(SimulationReport, StudyCompletesSerializesAndRenders) {
  const models::AmbMachine m = compressor();
  SimulationStudy study;
  study.scenario = "hammer";
  study.options.duration_s = 0.05;
  study.options.output_rate_hz = 200000.0;  // 10 001 rows: the CSV must thin them to ≤ 5000
  study.options.pulses.push_back({0, 0, 0.05, 5e-4, 0.0});
  study.gain_factors = {0.5, 1.0, 3.0};
  study.runs = simulation::simulate_gain_sweep(m, study.options, study.gain_factors);
  complete_study(m, study);
  EXPECT_EQ(study.runs[0].verdict, simulation::Verdict::kStable);
  EXPECT_EQ(study.runs[1].verdict, simulation::Verdict::kStable);
  EXPECT_NE(study.runs[2].verdict, simulation::Verdict::kStable);
  EXPECT_EQ(study.large_signal_limit, 1.0);
  // At standstill both ends of the run are the same speed: the exact k·I interval there.
  const analysis::GainInterval file = analysis::exact_common_gain_interval(m, 0.0);
  EXPECT_EQ(study.linear_limit_file.upper, file.upper);
  EXPECT_EQ(study.linear_limit_file.lower, file.lower);
  EXPECT_EQ(study.linear_limit_circuit.upper,
            analysis::exact_common_gain_interval(simulation::linearized_at_centre(m), 0.0).upper);

  const nlohmann::json j = to_json(study);
  ASSERT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["runs"][2]["gain_factor"], 3.0);
  EXPECT_EQ(j["runs"][0]["verdict"], "stable");
  EXPECT_EQ(j["pulses"][0]["bearing"], 1);
  EXPECT_EQ(j["linear_limit_file"]["upper"], file.upper);

  const std::string summary = format_simulation_summary(study);
  EXPECT_NE(summary.find("scenario hammer"), std::string::npos);
  EXPECT_NE(summary.find("large-signal limit: stable up to gain 1.00"), std::string::npos)
      << summary;

  const std::vector<ReportFile> files = render_simulation_files(study);
  ASSERT_EQ(files.size(), 3u + 3u);
  EXPECT_EQ(files[0].name, "simulate-displacement.svg");
  EXPECT_EQ(files[3].name, "trace-gain-0.50.csv");
  const auto lines = std::count(files[3].content.begin(), files[3].content.end(), '\n');
  // 10 001 rows thinned by the smallest stride that fits 5000, ⌈10001/5000⌉ = 3: the header and
  // ⌈10001/3⌉ = 3334 rows.
  EXPECT_EQ(study.runs[0].trace.time_s.size(), 10001u);
  EXPECT_EQ(lines, 1 + 3334);
}

}  // namespace
}  // namespace ambra::io
