// `ambra synthesize` as a user runs it: the JSON of one Table 3 design, the files, and the
// round trip controller → system file → `ambra lti`, which must confirm the synthesized loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/example_files.hpp"
#include "support/run_cli.hpp"

namespace {

using ambra::testing::kCompressorFile;
using ambra::testing::kMbc500File;

using ambra::testing::read_text;
using ambra::testing::run_cli;
using ambra::testing::scratch_dir;
namespace fs = std::filesystem;

TEST(CliSynthesize, OneDesignJsonHasAchievedAndBound) {
  const auto run =
      run_cli({"synthesize", kMbc500File, "--config", "CM", "--minimize", "S", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["configuration"], "CM");
  EXPECT_EQ(j["minimize"], "S");
  const double achieved = j["achieved"].get<double>(), bound = j["bound"].get<double>();
  EXPECT_GE(achieved, bound);
  // Table 3: the paper's μ-synthesis came within 0.35 % of its bound; ambra must do as well.
  EXPECT_LT(
      (achieved - j["unconstrained_bound"].get<double>()) / j["unconstrained_bound"].get<double>(),
      (11.578 - 11.538) / 11.538);
  EXPECT_TRUE(j["bound_respected"].get<bool>());
  EXPECT_EQ(j["theorem"], "Theorem 5");
  EXPECT_TRUE(j["constraint"]["wc_rad_s"].is_number());
  EXPECT_EQ(j["synthesis"]["status"], "ok");
  EXPECT_EQ(j["controller"]["order"], 3);
  EXPECT_NE(run.err.find("CM configuration"), std::string::npos) << "progress on stderr";
}

TEST(CliSynthesize, ControllerFileRoundTripsThroughLti) {
  const fs::path out = scratch_dir() / "synthesize_out";
  fs::remove_all(out);
  const auto run = run_cli({"synthesize", kMbc500File, "--out", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* f : {"summary.txt", "synthesis.json", "table3.csv", "CM_S_controller.toml",
                        "CM_S_loop.toml", "CM_S_loop.svg", "PM_T_loop.toml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const nlohmann::json all = nlohmann::json::parse(read_text(out / "synthesis.json"));
  ASSERT_EQ(all["designs"].size(), 4u);
  for (const auto& d : all["designs"]) {
    const std::string id =
        d["configuration"].get<std::string>() + "_" + d["minimize"].get<std::string>();
    const auto lti = run_cli({"lti", (out / (id + "_loop.toml")).string(), "--json"});
    ASSERT_EQ(lti.exit_code, 0) << id << lti.err;
    const nlohmann::json l = nlohmann::json::parse(lti.out);
    const auto& margins = l["loop"];
    EXPECT_TRUE(margins["closed_loop_stable"].get<bool>()) << id;
    // `ambra lti` evaluates the written loop independently (Hamiltonian peak of 1/(1 + L));
    // 1e-6: both are H∞ norms to 1e-10 of the same loop, written to 17 digits.
    const double s_peak = d["loop"]["sensitivity_peak"].get<double>();
    EXPECT_NEAR(1.0 / margins["modulus_margin"].get<double>(), s_peak, 1e-6 * s_peak) << id;
  }
  // The controller file itself is a system `ambra lti` reads.
  EXPECT_EQ(run_cli({"lti", (out / "CM_S_controller.toml").string()}).exit_code, 0);
  EXPECT_NE(read_text(out / "summary.txt").find("Every achieved norm >= its bound: yes"),
            std::string::npos);
}

// The machine path: a short modal tuning, then `ambra nyquist` on the written redesign.toml must
// give the numbers synthesis.json claims for it (1e-6 relative: the file stores 10 digits).
TEST(CliSynthesize, MachineRedesignIsConfirmedByNyquist) {
  const fs::path out = scratch_dir() / "redesign_out";
  fs::remove_all(out);
  const auto run =
      run_cli({"synthesize", kCompressorFile, "--evaluations", "15", "--out", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("tuning the modal controller"), std::string::npos);
  const nlohmann::json claims = nlohmann::json::parse(read_text(out / "synthesis.json"));
  const std::string redesign = (out / "redesign.toml").string();
  const auto full = run_cli({"nyquist", redesign, "--speed", "0", "--speed", "50000", "--json"});
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const auto band = run_cli({"nyquist", redesign, "--speed", "0", "--speed", "50000", "--json",
                             "--fmin", "700", "--fmax", "1200", "--structured"});
  ASSERT_EQ(band.exit_code, 0) << band.err;
  const nlohmann::json f = nlohmann::json::parse(full.out), b = nlohmann::json::parse(band.out);
  ASSERT_EQ(claims["redesign"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& c = claims["redesign"][i];
    const auto& n = f["speeds"][i];
    const auto near = [](double a, double e) {
      return std::abs(a - e) <= 1e-6 * std::max(1.0, std::abs(e));
    };
    EXPECT_TRUE(near(n["robust_gain"]["lower"].get<double>(), c["gain_lower"].get<double>())) << i;
    EXPECT_TRUE(near(n["robust_gain"]["upper"].get<double>(), c["gain_upper"].get<double>())) << i;
    EXPECT_TRUE(near(n["performance"][0]["penetration"].get<double>(),
                     c["performance_penetration"].get<double>()))
        << i;
    EXPECT_TRUE(near(b["speeds"][i]["robust_phase_deg"].get<double>(),
                     c["bending_phase_deg"].get<double>()))
        << i;
  }
  EXPECT_NE(read_text(out / "controller.toml").find("structure = \"modal\""), std::string::npos);
  // The controller peak is in the summary beside the margins.
  EXPECT_NE(read_text(out / "summary.txt").find("controller peak [A/m]"), std::string::npos);
  // Bearing-only options are refused for a machine file.
  EXPECT_EQ(run_cli({"synthesize", kCompressorFile, "--config", "CM"}).exit_code, 2);
}

TEST(CliSynthesize, BadArgumentsExitTwoWithOneLine) {
  const auto config = run_cli({"synthesize", kMbc500File, "--config", "XY"});
  EXPECT_EQ(config.exit_code, 2);
  const auto eps = run_cli({"synthesize", kMbc500File, "--epsilon", "-1"});
  EXPECT_EQ(eps.exit_code, 2);
  EXPECT_NE(eps.err.find("--epsilon: '-1' is outside (0, 1]"), std::string::npos) << eps.err;
  const auto ratio = run_cli({"synthesize", kCompressorFile, "--controller-gain-ratio", "0"});
  EXPECT_EQ(ratio.exit_code, 2);
  EXPECT_NE(ratio.err.find("--controller-gain-ratio: '0' is outside (0, 1e+06]"), std::string::npos)
      << ratio.err;
  const auto ratio_on_bearing =
      run_cli({"synthesize", kMbc500File, "--controller-gain-ratio", "2"});
  EXPECT_EQ(ratio_on_bearing.exit_code, 2);
  EXPECT_NE(ratio_on_bearing.err.find("are for machine files"), std::string::npos)
      << ratio_on_bearing.err;
  const auto missing = run_cli({"synthesize", "no-such-file.toml"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
}

}  // namespace
