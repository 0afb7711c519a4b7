#include "ambra/io/simulation_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "ambra/io/amb_machine_file.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::io {
namespace {

using testing::lantto_compressor;

// Three short hammer runs (their limits: tests/simulation/gain_study_test.cpp): JSON, summary
// and files carry them.
TEST(SimulationReport, StudySerializesAndRenders) {
  const models::AmbMachine m = lantto_compressor();
  simulation::SimulationOptions options;
  options.duration_s = 0.05;
  options.output_rate_hz = 200000.0;  // 10 001 rows: the CSV must thin them to ≤ 5000
  options.pulses.push_back({0, 0, 0.05, 5e-4, 0.0});
  const simulation::GainStudy study =
      simulation::run_gain_study(m, "hammer", options, {0.5, 1.0, 3.0});
  const analysis::GainInterval file = analysis::exact_common_gain_interval(m, 0.0);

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
