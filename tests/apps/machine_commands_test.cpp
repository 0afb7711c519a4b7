// `ambra poles | campbell | loci | sensitivity` as a user runs them: exit codes, the JSON names
// other tools rely on, the files of --out, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/example_files.hpp"
#include "support/run_cli.hpp"

namespace {

using ambra::testing::kCompressorFile;

using ambra::testing::run_cli;
namespace fs = std::filesystem;

TEST(CliMachine, PolesJsonCarriesStabilityAndPoles) {
  const auto run = run_cli({"poles", kCompressorFile, "--speed", "50000", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["open_loop_rhp_poles"].get<int>(), 4);
  EXPECT_TRUE(j["closed_loop_stable"].get<bool>());
  EXPECT_FALSE(j["closed_loop_poles"].empty());
  EXPECT_NEAR(j["speed_rpm"].get<double>(), 50000.0, 1e-9);
  EXPECT_TRUE(j["nyquist"]["consistent_with_poles"].get<bool>());
  EXPECT_EQ(j["least_damped_rotor_pole"]["mode"], "bending");
  EXPECT_EQ(j["least_damped_rotor_pole"]["whirl"], "forward");
}

TEST(CliMachine, SetChangesTheMachine) {
  // Half the current stiffness in both bearings is past the tilt's static limit (gain factor
  // 0.450 at standstill, docs/machine-model.md): the closed loop becomes unstable.
  const auto run = run_cli({"poles", kCompressorFile, "--json", "--set", "bearings[0].kc=88",
                            "--set", "bearings[1].kc=88"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_FALSE(j["closed_loop_stable"].get<bool>());
  EXPECT_TRUE(j["nyquist"]["consistent_with_poles"].get<bool>());
}

TEST(CliMachine, EveryCommandWritesItsFiles) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands{
      {"poles", {"summary.txt", "poles.json", "poles.svg", "poles.csv"}},
      {"campbell",
       {"summary.txt", "campbell.json", "campbell.svg", "campbell_damping.svg", "campbell.csv"}},
      {"loci",
       {"summary.txt", "loci.json", "loci.svg", "principal_gains.svg", "dominance.svg",
        "loci.csv"}},
      {"sensitivity",
       {"summary.txt", "sensitivity.json", "sensitivity.svg", "channel_sensitivity.svg",
        "sensitivity.csv"}}};
  for (const auto& [command, files] : commands) {
    const fs::path dir = ambra::testing::scratch_dir() / ("machine_" + command);
    std::vector<std::string> args{command, kCompressorFile, "--out", dir.string()};
    if (command == "campbell") {
      args.insert(args.end(), {"--speeds", "5"});
    }
    const auto run = run_cli(args);
    ASSERT_EQ(run.exit_code, 0) << command << ": " << run.err;
    EXPECT_FALSE(run.out.empty());
    for (const std::string& f : files) EXPECT_TRUE(fs::exists(dir / f)) << command << ": " << f;
    const std::string json = ambra::testing::read_text(dir / (command + ".json"));
    EXPECT_EQ(json.find("NaN"), std::string::npos) << command;
    EXPECT_TRUE(nlohmann::json::accept(json)) << command;
  }
}

TEST(CliMachine, SensitivityReportsIsoZonePerChannel) {
  const auto run = run_cli({"sensitivity", kCompressorFile, "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["plant_input"]["channels"].size(), 4u);
  for (const auto& c : j["plant_input"]["channels"]) {
    const double peak = c["peak"].get<double>();
    const std::string zone = c["iso14839_zone"];
    // A/B 3, B/C 4, C/D 5 on the peak.
    EXPECT_EQ(zone, std::string(1, peak < 3 ? 'A' : peak < 4 ? 'B' : peak < 5 ? 'C' : 'D'));
  }
}

TEST(CliMachine, NyquistJsonCarriesTheCertifiedAndExactIntervals) {
  const fs::path dir = ambra::testing::scratch_dir() / "machine_nyquist";
  const auto run = run_cli({"nyquist", kCompressorFile, "--speed", "0", "--speed", "50000",
                            "--points", "100", "--json", "--out", dir.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["speeds"].size(), 2u);
  for (const auto& s : j["speeds"]) {
    EXPECT_TRUE(s["nominal_stable"].get<bool>());
    const double lo = s["robust_gain"]["lower"], hi = s["robust_gain"]["upper"];
    EXPECT_LT(lo, 1.0);
    EXPECT_GT(hi, 1.0);
    // The certificate never claims more than the exact common-factor limits.
    EXPECT_GE(lo, s["exact_gain"]["lower"].get<double>());
    EXPECT_LE(hi, s["exact_gain"]["upper"].get<double>());
    EXPECT_EQ(s["sampled_unstable"].get<int>(), 0);
    EXPECT_FALSE(s["regions"].empty());
  }
  for (const char* f :
       {"nyquist.json", "summary.txt", "nyquist_0rpm.svg", "nyquist_bending_50000rpm.svg"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
}

// An eigenproblem on which Eigen's real Schur iteration gives up at its default number of sweeps
// (the compressor with G_scale = 2, its gyroscopic matrix 2000 times the paper's, at top speed;
// 1.9 and 2.1 converge): the poles come from the fallbacks, and the Nyquist criterion, computed
// without them, agrees.
TEST(CliMachine, EigenvaluesOfAHardCaseComeFromTheFallback) {
  const auto run =
      run_cli({"poles", kCompressorFile, "--set", "rotor.G_scale=2", "--speed", "50000", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_TRUE(j["nyquist"]["consistent_with_poles"].get<bool>());
  EXPECT_EQ(j["closed_loop_stability"],
            j["closed_loop_stable"].get<bool>() ? "stable" : "unstable");
}

TEST(CliMachine, BadInputExitsTwoWithOneLine) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"poles", kCompressorFile, "--set", "rotor.M=[[1.0, 2.0], [2.0, 1.0]]"},
           {"poles", kCompressorFile, "--speed", "-5"},
           {"poles", kCompressorFile, "--set", "bearings[0].L_dyn=0"},
           {"loci", kCompressorFile, "--fmin", "100", "--fmax", "10"},
           {"campbell", kCompressorFile, "--speeds", "1"},
           {"sensitivity", kCompressorFile, "--break", "middle"},
           {"nyquist", kCompressorFile, "--set", "uncertainty.bearing_gain=[1.5, 0.5]"},
           {"nyquist", kCompressorFile, "--speed", "-1"},
           {"poles", std::string(AMBRA_SOURCE_DIR) + "/examples/nonexistent.toml"}}) {
    const auto run = run_cli(args);
    EXPECT_EQ(run.exit_code, 2) << args.back();
    EXPECT_EQ(run.err.rfind("ambra: error: ", 0), 0u) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_TRUE(run.out.empty()) << args.back();
  }
}

}  // namespace
