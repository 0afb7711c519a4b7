// `ambra simulate` as a user runs it: the hammer test's verdicts against the linear limit, the
// run-up's peaks, the files of --out, and the errors a user can make.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/example_files.hpp"
#include "support/run_cli.hpp"

namespace {

using ambra::testing::kCompressorFile;

using ambra::testing::run_cli;
namespace fs = std::filesystem;

// A hard blow (1 N·s) at standstill: stable well inside the linear interval, not stable above
// it; every run within the amplifier limits (the reference is clipped, so the coil current stays
// within 1 % of 10 A) and no contact with the 0.25 mm touchdown clearance.
TEST(CliSimulate, HammerVerdictsFollowTheLinearLimit) {
  const auto run = run_cli({"simulate", kCompressorFile, "--gain", "1", "--gain", "2.6", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["scenario"], "hammer");
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][0]["verdict"], "stable");
  EXPECT_NE(j["runs"][1]["verdict"], "stable");
  const double upper = j["linear_limit_circuit"]["upper"].get<double>();
  EXPECT_GT(upper, 1.0);
  EXPECT_LT(upper, 2.6);
  EXPECT_EQ(j["large_signal_limit"].get<double>(), 1.0);
  for (const auto& r : j["runs"]) {
    EXPECT_LE(r["peaks"]["coil_voltage_v"].get<double>(), 150.0);
    EXPECT_LE(r["peaks"]["coil_current_a"].get<double>(), 10.1);
    EXPECT_LT(r["peaks"]["bearing_radius_m"][0].get<double>(), 0.25e-3);
  }
  // Progress went to stderr, one line per tenth of the runs at most.
  EXPECT_NE(run.err.find("ambra simulate: hammer"), std::string::npos);
}

TEST(CliSimulate, RunupReportsUnbalanceAndPeaks) {
  const auto run = run_cli({"simulate", kCompressorFile, "--scenario", "runup", "--to-rpm", "12000",
                            "--ramp-s", "1", "--gain", "1", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["unbalance_kg_m"].size(), 2u);
  // ISO 1940 G2.5 at 50 000 1/min: e = 2.5e-3/5236 m, times ~20 kg at each plane ≈ 1e-5 kg·m.
  EXPECT_NEAR(j["unbalance_kg_m"][0].get<double>(), 20.73 * 2.5e-3 / 5235.99, 1e-7);
  EXPECT_NEAR(j["speed_rpm"]["end"].get<double>(), 12000.0, 1e-9);
  EXPECT_EQ(j["runs"][0]["verdict"], "stable");
  EXPECT_GT(j["runs"][0]["peaks"]["bearing_radius_m"][0].get<double>(), 0.0);
}

TEST(CliSimulate, OutWritesSummaryJsonFiguresAndTraces) {
  const fs::path dir = fs::path(AMBRA_TEST_OUTPUT_DIR) / "simulate-out";
  fs::remove_all(dir);
  const auto run =
      run_cli({"simulate", kCompressorFile, "--scenario", "step", "--out", dir.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* name : {"summary.txt", "simulate.json", "simulate-displacement.svg",
                           "simulate-orbit.svg", "simulate-current.svg", "trace-gain-1.00.csv"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  std::ifstream csv(dir / "trace-gain-1.00.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("time_s,speed_rpm,x1_m,x2_m,y1_m,y2_m", 0), 0u) << header;
  EXPECT_NE(run.out.find("step: 100 N at bearing 1"), std::string::npos) << run.out;
}

TEST(CliSimulate, BadArgumentsExitTwo) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"simulate", kCompressorFile, "--bearing", "3"},
        {"simulate", kCompressorFile, "--delay-us", "100"},
        {"simulate", kCompressorFile, "--scenario", "spin"},
        {"simulate", kCompressorFile, "--gain", "-1"},
        {"simulate", kCompressorFile, "--duration", "1e9"},
        {"simulate", kCompressorFile, "--step-force", "nan", "--scenario", "step"},
        {"simulate", std::string(AMBRA_SOURCE_DIR) + "/examples/mbc500.toml"}}) {
    const auto run = run_cli(args);
    EXPECT_EQ(run.exit_code, 2) << args[2] << ": " << run.err;
    EXPECT_NE(run.err.find("ambra: error:"), std::string::npos) << run.err;
  }
}

// A bad circuit given by --set is reported at its field.
TEST(CliSimulate, BadMagneticsFromSetExitTwoNamingTheField) {
  const auto run =
      run_cli({"simulate", kCompressorFile, "--set", "bearings[0].magnetics.turns_per_pole=-1"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("turns_per_pole"), std::string::npos) << run.err;
}

// A machine without magnetics: the nonlinear simulation says what to add; --linear runs eq. A1.
TEST(CliSimulate, MachineWithoutMagneticsNeedsThemOrLinear) {
  std::ifstream in(kCompressorFile);
  std::string line, text;
  bool skipping = false;
  while (std::getline(in, line)) {
    if (line.rfind("[", 0) == 0) skipping = line == "[bearings.magnetics]" || line == "[touchdown]";
    if (!skipping) text += line + "\n";
  }
  const fs::path file = fs::path(AMBRA_TEST_OUTPUT_DIR) / "compressor-without-magnetics.toml";
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
  const auto nonlinear = run_cli({"simulate", file.string(), "--gain", "1"});
  EXPECT_EQ(nonlinear.exit_code, 2);
  EXPECT_NE(nonlinear.err.find("[bearings.magnetics]"), std::string::npos) << nonlinear.err;
  const auto linear =
      run_cli({"simulate", file.string(), "--linear", "--gain", "1", "--duration", "0.05"});
  EXPECT_EQ(linear.exit_code, 0) << linear.err;
  EXPECT_NE(linear.out.find("linear (eq. A1)"), std::string::npos) << linear.out;
}

}  // namespace
