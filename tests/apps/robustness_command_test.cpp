// `ambra robustness` as a user runs it: the JSON names of issue 6, the files of --out, bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/example_files.hpp"
#include "support/run_cli.hpp"

namespace {

using ambra::testing::kCompressorFile;

using ambra::testing::run_cli;
namespace fs = std::filesystem;

TEST(CliRobustness, JsonCarriesEveryMethodWithItsTime) {
  // A coarse grid (40 base points) keeps the test short; the numbers are checked at the default
  // grid in tests/analysis/robustness_test.cpp.
  const fs::path out = fs::path(::testing::TempDir()) / "ambra-robustness-cli";
  fs::remove_all(out);
  const auto run = run_cli({"robustness", kCompressorFile, "--speed", "0", "--points", "40",
                            "--json", "--out", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_NEAR(j["speed_rpm"].get<double>(), 0.0, 1e-12);
  for (const char* name : {"gershgorin", "regions", "structured_regions", "mu_complex", "mu_mixed",
                           "worst_case_search"}) {
    ASSERT_TRUE(j["methods"].contains(name)) << name;
    const double lower = j["methods"][name]["lower"].get<double>();
    const double upper = j["methods"][name]["upper"].get<double>();
    EXPECT_GT(lower, 0.0) << name;
    EXPECT_LE(lower, 1.0) << name;
    EXPECT_GE(upper, 1.0) << name;
    EXPECT_GE(j["methods"][name]["seconds"].get<double>(), 0.0) << name;
  }
  EXPECT_TRUE(fs::exists(out / "robustness.json"));
  EXPECT_TRUE(fs::exists(out / "summary.txt"));
  EXPECT_NE(run.err.find("ambra robustness: 0 1/min"), std::string::npos);  // progress on stderr
}

TEST(CliRobustness, BadSpeedAndOptionsAreUsageErrors) {
  auto run = run_cli({"robustness", kCompressorFile, "--speed", "-5"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--speed"), std::string::npos) << run.err;
  run = run_cli({"robustness", kCompressorFile, "--real-scaling-ratio", "0"});
  EXPECT_EQ(run.exit_code, 2);
  run = run_cli({"robustness", kCompressorFile, "--points", "5"});
  EXPECT_EQ(run.exit_code, 2);
  run = run_cli({"robustness", "no-such-file.toml"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no-such-file.toml"), std::string::npos) << run.err;
}

}  // namespace
