// `ambra limits` as a user runs it: exit codes, the JSON names other tools rely on, the figures.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/example_files.hpp"
#include "support/run_cli.hpp"

namespace {

using ambra::testing::kMbc500File;

using ambra::testing::run_cli;
namespace fs = std::filesystem;

TEST(CliLimits, JsonCarriesTheNamedNumbers) {
  const auto run =
      run_cli({"limits", kMbc500File, "--json", "--wc", "1000", "--rho", "0.5", "--k", "2"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  // Section 6: p0 = 248.55, z0 = 295.73 rad/s; the model gives 248.53, 295.71 (docs/limits.md):
  // 3e-4 relative. Table 2: L = 3.68 mH to its 3 printed digits.
  EXPECT_NEAR(j["plant"]["p0"].get<double>() / 248.55, 1.0, 3e-4);
  EXPECT_NEAR(j["plant"]["z0"].get<double>() / 295.73, 1.0, 3e-4);
  EXPECT_NEAR(j["plant"]["L"].get<double>(), 3.68e-3, 0.005e-3);
  EXPECT_NEAR(j["plant"]["kI"].get<double>(), 70.0, 0.05);
  EXPECT_NEAR(j["plant"]["kx"].get<double>(), 8.74e4, 0.005e4);
  EXPECT_NEAR(j["B_CM"].get<double>() / 11.538, 1.0, 3e-4);
  EXPECT_GT(j["box"]["worst"]["B_CM"].get<double>(), j["box"]["best"]["B_CM"].get<double>());
  EXPECT_TRUE(j["box"]["best"]["parameters"]["R"].is_number());
  for (const char* key : {"S_PM", "T_PM", "S_CM", "T_CM"}) {
    EXPECT_TRUE(j["theorems"][key].is_number()) << key;
  }
  // Theorems 5 and 6 can only raise the self-sensing bound.
  EXPECT_GE(j["theorems"]["S_CM"].get<double>(), j["B_CM"].get<double>());
}

TEST(CliLimits, SetChangesTheAnswerAsTheModelPredicts) {
  // R enters only through R/L: doubling R must raise B_CM (ε = z0/(R/L) halves).
  const auto base = run_cli({"limits", kMbc500File, "--json"});
  const auto more_r = run_cli({"limits", kMbc500File, "--json", "--set", "bearing.R=4.4"});
  ASSERT_EQ(base.exit_code, 0);
  ASSERT_EQ(more_r.exit_code, 0);
  EXPECT_GT(nlohmann::json::parse(more_r.out)["B_CM"].get<double>(),
            nlohmann::json::parse(base.out)["B_CM"].get<double>());
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(more_r.out)["bearing"]["R"].get<double>(), 4.4);
}

TEST(CliLimits, OutWritesTheFigures) {
  const fs::path dir = ambra::testing::scratch_dir() / "limits_out";
  const auto run = run_cli({"limits", kMbc500File, "--out", dir.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* f : {"summary.txt", "limits.json", "figure3_S_PM.svg", "figure6_T_CM.svg",
                        "figure7_parameters.svg", "figure8_gamma.svg", "sweeps.csv"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  EXPECT_NE(ambra::testing::read_text(dir / "figure8_gamma.svg").find("<svg"), std::string::npos);
  EXPECT_NE(run.out.find("B_CM"), std::string::npos);
}

TEST(CliLimits, BadInputExitsTwoWithOneLine) {
  const std::string bad_box =
      std::string(AMBRA_SOURCE_DIR) + "/tests/data/bearing_inverted_box.toml";
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"limits", kMbc500File, "--set", "bearing.m=-1"},
           {"limits", kMbc500File, "--set", "bearing.G0=0"},
           {"limits", kMbc500File, "--wc", "0"},
           {"limits", kMbc500File, "--wc", "1000", "--rho", "1.5"},
           {"limits", kMbc500File, "--wc", "1000", "--k", "1"},
           {"limits", bad_box}}) {
    const auto run = run_cli(args);
    EXPECT_EQ(run.exit_code, 2) << args.back();
    EXPECT_EQ(run.err.rfind("ambra: error: ", 0), 0u) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_TRUE(run.out.empty());
  }
}

}  // namespace
