// `ambra rotor` as a user runs it, and the rotor by geometry through the machine commands: the
// same machine written in modal form by `ambra rotor --write-modal` gives the same analyses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/example_files.hpp"
#include "support/run_cli.hpp"

namespace {

using ambra::testing::run_cli;

const std::string kBeamFile = ambra::testing::kExamplesDir + "beam-compressor.toml";

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The JSON is self-consistent: K of the modal rotor holds the squared free-free frequencies, the
// truncation band is the last kept one, and each reported non-collocated mode has opposite
// signs in Cs (the sensor's row) and Bb (the bearing's column).
TEST(CliRotor, JsonOfTheBeamCompressor) {
  const auto run = run_cli({"rotor", kBeamFile, "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  const auto& f = j["free_free_bending_frequencies_hz"];
  ASSERT_EQ(f.size(), 10u);
  const auto& rotor = j["modal_rotor"];
  for (int k = 0; k < 2; ++k) {
    const double w = 2.0 * std::numbers::pi * f[k].get<double>();
    EXPECT_NEAR(rotor["K"][2 + k][2 + k].get<double>(), w * w, 1e-12 * w * w);
  }
  EXPECT_NEAR(j["truncation"]["band_hz"].get<double>(), f[1].get<double>(), 1e-9);
  EXPECT_EQ(j["truncation"]["kept_modes"].get<int>(), 4);
  ASSERT_FALSE(j["non_collocated_modes"].empty());
  for (const auto& m : j["non_collocated_modes"]) {
    const int mode = m["mode"] == "bending 1" ? 2 : 3;
    const double cs = rotor["Cs"][m["sensor"].get<int>()][mode].get<double>();
    const double bb = rotor["Bb"][mode][m["bearing"].get<int>()].get<double>();
    EXPECT_LT(cs * bb, 0.0);
  }
  EXPECT_EQ(j["truncation"]["speeds"].size(), 2u);
}

// The geometry machine and the same machine in today's modal form, as `--write-modal` writes it
// (its [rotor] the reduced matrices, every other table as in the file), give the same
// closed-loop poles at top speed: the modal form is all the machine analyses see. The matrices
// are written with 17 significant digits, so both runs solve the same eigenproblem to the last
// bit of each entry; 1e-9 relative leaves room for the eigensolver's ordering of equal work.
TEST(CliRotor, WriteModalGivesTheSameAnalyses) {
  const std::string path = ambra::testing::scratch_dir() / "modal-form.toml";
  const auto rotor_run = run_cli({"rotor", kBeamFile, "--write-modal", path});
  ASSERT_EQ(rotor_run.exit_code, 0) << rotor_run.err;
  const std::string modal = read_file(path);
  EXPECT_EQ(modal.find("materials"), std::string::npos);
  EXPECT_EQ(modal.find("position"), std::string::npos);
  const auto from_geometry = run_cli({"poles", kBeamFile, "--speed", "50000", "--json"});
  const auto from_modal = run_cli({"poles", path, "--speed", "50000", "--json"});
  ASSERT_EQ(from_geometry.exit_code, 0) << from_geometry.err;
  ASSERT_EQ(from_modal.exit_code, 0) << from_modal.err << modal;
  const auto a = nlohmann::json::parse(from_geometry.out)["closed_loop_poles"];
  const auto b = nlohmann::json::parse(from_modal.out)["closed_loop_poles"];
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double re = a[i]["real_rad_s"].get<double>(), im = a[i]["imag_rad_s"].get<double>();
    const double scale = std::hypot(re, im);
    EXPECT_NEAR(b[i]["real_rad_s"].get<double>(), re, 1e-9 * scale) << i;
    EXPECT_NEAR(b[i]["imag_rad_s"].get<double>(), im, 1e-9 * scale) << i;
    EXPECT_EQ(a[i]["mode"], b[i]["mode"]) << i;
  }
}

// Bad options: one line, exit 2, nothing written.
TEST(CliRotor, BadOptionsAreRefused) {
  const auto modes = run_cli({"rotor", kBeamFile, "--modes", "0"});
  EXPECT_EQ(modes.exit_code, 2);
  const std::filesystem::path folder = ambra::testing::scratch_dir() / "a-folder.toml";
  std::filesystem::create_directories(folder);
  const auto into_folder = run_cli({"rotor", kBeamFile, "--write-modal", folder.string()});
  EXPECT_EQ(into_folder.exit_code, 2);
  EXPECT_NE(into_folder.err.find("not a regular file"), std::string::npos) << into_folder.err;
  EXPECT_TRUE(std::filesystem::is_directory(folder));
  const auto with_break = run_cli({"rotor", kBeamFile, "--break", "sensor-output"});
  EXPECT_EQ(with_break.exit_code, 2);  // the rotor's analyses have no loop break to choose
}

TEST(CliRotor, AModalRotorFileIsRefused) {
  const auto run = run_cli({"rotor", ambra::testing::kCompressorFile});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("model = \"beam\""), std::string::npos) << run.err;
}

}  // namespace
