// `ambra magnetics` as a user runs it: the compressor's numbers (docs/large-signal.md), the files
// of --out, and a machine file without [bearings.magnetics].
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/run_cli.hpp"

namespace {

using ambra::testing::run_cli;
namespace fs = std::filesystem;

const std::string kExample = std::string(AMBRA_SOURCE_DIR) + "/examples/lantto-compressor.toml";

// The numbers of docs/large-signal.md ("Results beside paper 000"), which quotes them to the
// digits below: k_C 226.5 N/A, k_p 7.67e5 N/m, L_dyn 33.4 mH centred at 0.5 mm, capacity 879 N;
// tolerances are half a unit of the last digit quoted there.
TEST(CliMagnetics, CompressorCentredValuesAndCapacity) {
  const auto run = run_cli({"magnetics", kExample, "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["bearings"].size(), 2u);
  for (const auto& b : j["bearings"]) {
    EXPECT_NEAR(b["centred"]["current_stiffness_n_per_a"].get<double>(), 226.5, 0.05);
    EXPECT_NEAR(b["centred"]["position_stiffness_n_per_m"].get<double>(), 7.67e5, 0.005e5);
    EXPECT_NEAR(b["centred"]["control_inductance_h"].get<double>(), 33.4e-3, 0.05e-3);
    EXPECT_NEAR(b["load_capacity_n"].get<double>(), 879.0, 0.5);
    // The machine file's linear values beside them.
    EXPECT_EQ(b["machine_file"]["kc"].get<double>(), 220.0);
    EXPECT_EQ(b["machine_file"]["kp"].get<double>(), 1.3e6);
    EXPECT_EQ(b["machine_file"]["L_dyn"].get<double>(), 0.042);
    // Figure 1's sweep: 3 gaps × 9 loads from 0 to 0.8 × capacity, all within the current limit.
    EXPECT_EQ(b["sweep"]["points"].size(), 27u);
    EXPECT_NEAR(b["sweep"]["gaps_m"][0].get<double>(), 0.45e-3, 1e-15);
    EXPECT_NEAR(b["sweep"]["gaps_m"][2].get<double>(), 0.55e-3, 1e-15);
    EXPECT_NEAR(b["sweep"]["loads_n"].back().get<double>(),
                0.8 * b["load_capacity_n"].get<double>(), 1e-9);
    const auto& s = b["spread"];
    EXPECT_EQ(s["points_used"].get<int>(), 27);
    // Unloaded at 0.45 mm: 269.7 N/A (docs/large-signal.md); the minimum at the most loaded
    // point, 703 N, lies just below the 116.7 N/A the docs give for loads up to 700 N.
    EXPECT_NEAR(s["current_stiffness_max"].get<double>(), 269.7, 0.05);
    EXPECT_GT(s["current_stiffness_min"].get<double>(), 110.0);
    EXPECT_LT(s["current_stiffness_min"].get<double>(), 116.7);
    EXPECT_NEAR(
        s["current_stiffness_nominal"].get<double>(),
        0.5 * (s["current_stiffness_min"].get<double>() + s["current_stiffness_max"].get<double>()),
        1e-12);
    EXPECT_NEAR(s["position_stiffness_max"].get<double>(), 1.36e6, 0.005e6);
    // [0.60, 1.40] × nominal, inside the file's bearing_gain [0.5, 1.5].
    EXPECT_NEAR(s["current_stiffness_factors"][0].get<double>(), 0.60, 0.005);
    EXPECT_NEAR(s["current_stiffness_factors"][1].get<double>(), 1.40, 0.005);
    EXPECT_TRUE(s["covered_by_uncertainty"].get<bool>());
  }
  EXPECT_EQ(j["uncertainty_bearing_gain"][0].get<double>(), 0.5);
}

TEST(CliMagnetics, SummaryNamesTheNumbers) {
  const auto run = run_cli({"magnetics", kExample});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("bearing A"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("bearing B"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("226.5"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("879 N"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("covers it"), std::string::npos) << run.out;
}

TEST(CliMagnetics, OutWritesSummaryJsonAndFigure) {
  const fs::path dir = ambra::testing::scratch_dir() / "magnetics_out";
  fs::remove_all(dir);
  const auto run = run_cli({"magnetics", kExample, "--out", dir.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* f : {"summary.txt", "magnetics.json", "magnetics.svg"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  EXPECT_EQ(ambra::testing::read_text(dir / "summary.txt"), run.out);
  const std::string json = ambra::testing::read_text(dir / "magnetics.json");
  EXPECT_TRUE(nlohmann::json::accept(json));
  EXPECT_EQ(json.find("NaN"), std::string::npos);
  // k_C and k_p against the load, one curve per gap (the two bearings are the same design and
  // share their curves).
  const std::string svg = ambra::testing::read_text(dir / "magnetics.svg");
  EXPECT_NE(svg.find("k_C [N/A]"), std::string::npos);
  EXPECT_NE(svg.find("k_p [10^6 N/m]"), std::string::npos);
  for (const char* gap : {"g = 0.45 mm", "g = 0.5 mm", "g = 0.55 mm"}) {
    EXPECT_NE(svg.find(std::string("data-label=\"") + gap + "\""), std::string::npos) << gap;
  }
}

TEST(CliMagnetics, MachineWithoutMagneticsExitsTwo) {
  // The compressor file with both [bearings.magnetics] tables (and [touchdown]) cut out.
  std::string text = ambra::testing::read_text(kExample);
  const std::size_t a = text.find("[bearings.magnetics]");
  ASSERT_NE(a, std::string::npos);
  text.erase(a, text.find("[[bearings]]", a) - a);
  const std::size_t b = text.find("[bearings.magnetics]");
  ASSERT_NE(b, std::string::npos);
  text.erase(b, text.find("[sensors]", b) - b);
  const fs::path file = ambra::testing::scratch_dir() / "linear-only.toml";
  {
    std::ofstream out(file);
    out << text;
  }
  const auto run = run_cli({"magnetics", file.string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(run.out.empty());
  EXPECT_EQ(run.err.rfind("ambra: error: ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find("linear-only.toml"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("[bearings.magnetics]"), std::string::npos) << run.err;
  // One line.
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
  // The linear commands still read it.
  EXPECT_EQ(run_cli({"poles", file.string()}).exit_code, 0);
}

TEST(CliMagnetics, BadMagneticsExitTwoNamingTheField) {
  const auto run =
      run_cli({"magnetics", kExample, "--set", "bearings[1].magnetics.max_current_a=1"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("bearings[1].magnetics.max_current_a"), std::string::npos) << run.err;
}

}  // namespace
