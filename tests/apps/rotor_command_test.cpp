// `ambra rotor` as a user runs it, and the rotor by geometry through the machine commands: the
// same machine written in modal form by `ambra rotor --write-modal` gives the same analyses.
#include <gtest/gtest.h>

#include <algorithm>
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
  for (const char* f : {"1e-6", "0", "nan", "2e7"}) {  // [1e-3, 1e7] Hz, as the analysis takes
    const auto frequency = run_cli({"rotor", kBeamFile, "--speed", "100", "--max-frequency", f});
    EXPECT_EQ(frequency.exit_code, 2) << f << frequency.err;
    EXPECT_NE(frequency.err.find("--max-frequency"), std::string::npos) << frequency.err;
  }
  // The supported rotor's other options: a top speed in (0, 1e7] 1/min, at least 2 speeds, a
  // speed in [0, 1e7] 1/min; each refused with the option named.
  const std::vector<std::vector<std::string>> bad = {{"--campbell", "--max-speed", "0"},
                                                     {"--campbell", "--max-speed", "-100"},
                                                     {"--campbell", "--max-speed", "nan"},
                                                     {"--campbell", "--max-speed", "1e8"},
                                                     {"--campbell", "--speeds", "1"},
                                                     {"--speed", "-5"},
                                                     {"--speed", "inf"}};
  for (const std::vector<std::string>& options : bad) {
    std::vector<std::string> args{"rotor", kBeamFile};
    args.insert(args.end(), options.begin(), options.end());
    const auto run = run_cli(args);
    EXPECT_EQ(run.exit_code, 2) << options[1] << " " << options.back();
    const std::string named = options.size() == 3 ? options[1] : options[0];
    EXPECT_NE(run.err.find(named), std::string::npos) << run.err;
  }
  const auto with_break = run_cli({"rotor", kBeamFile, "--break", "sensor-output"});
  EXPECT_EQ(with_break.exit_code, 2);  // the rotor's analyses have no loop break to choose
}

// The mode shapes: scaled to a largest |w| of 1; the translation is w = 1 everywhere, the tilt
// is w ∝ z − z_cg, so its zero lies at the centre of gravity the JSON reports (linear
// interpolation between the two nodes around it is exact for a straight line: 1e-12 m).
// The figure marks the non-collocated mode with its warning.
TEST(CliRotor, ModeShapesAndTheirFigure) {
  const std::filesystem::path out = ambra::testing::scratch_dir() / "rotor-modes";
  const auto run = run_cli({"rotor", kBeamFile, "--json", "--out", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  const auto& shapes = j["mode_shapes"];
  ASSERT_EQ(shapes.size(), 5u);  // translation, tilt, 2 kept bending modes, 1 beyond
  EXPECT_FALSE(shapes[4]["kept"].get<bool>());
  const std::vector<double> z = j["node_positions_m"].get<std::vector<double>>();
  for (const auto& m : shapes) {
    const std::vector<double> w = m["deflection"].get<std::vector<double>>();
    ASSERT_EQ(w.size(), z.size());
    double largest = 0.0;
    for (const double v : w) largest = std::max(largest, std::abs(v));
    EXPECT_DOUBLE_EQ(largest, 1.0) << m["mode"];
  }
  for (const double v : shapes[0]["deflection"].get<std::vector<double>>()) {
    EXPECT_NEAR(v, 1.0, 1e-12);
  }
  const std::vector<double> tilt = shapes[1]["deflection"].get<std::vector<double>>();
  double zero = -1.0;
  for (std::size_t i = 0; i + 1 < tilt.size(); ++i) {
    if (tilt[i] * tilt[i + 1] <= 0.0) {
      zero = z[i] + (z[i + 1] - z[i]) * tilt[i] / (tilt[i] - tilt[i + 1]);
    }
  }
  EXPECT_NEAR(zero, j["center_of_gravity_m"].get<double>(), 1e-12);
  const std::string svg = read_file((out / "rotor_modes.svg").string());
  EXPECT_NE(svg.find("warning: a node between sensor 2 and bearing 2"), std::string::npos);
  EXPECT_NE(svg.find("touchdown A"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(out / "rotor_modes.csv"));
}

// The Campbell diagram on the touchdown bearings and the poles at one speed: the speed's poles
// are the sweep's at the same speed (one eigenproblem, two routes through the command), the
// standstill poles come in x–y pairs (degenerate), and the figures are written.
TEST(CliRotor, CampbellOnThePassiveSupports) {
  const std::filesystem::path out = ambra::testing::scratch_dir() / "rotor-campbell";
  const auto run = run_cli({"rotor", kBeamFile, "--campbell", "--speeds", "3", "--speed", "25000",
                            "--max-frequency", "3000", "--json", "--out", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  const auto& points = j["supported_campbell"]["points"];
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(j["supported_dense_points"].get<int>(), 0);
  for (const auto& p : points[0]["poles"]) EXPECT_EQ(p["whirl"], "degenerate") << p;
  const auto& middle = points[1]["poles"];
  const auto& one = j["supported_poles"]["points"][0]["poles"];
  ASSERT_EQ(one.size(), middle.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i]["real_rad_s"], middle[i]["real_rad_s"]) << i;
    EXPECT_EQ(one[i]["imag_rad_s"], middle[i]["imag_rad_s"]) << i;
    EXPECT_LE(one[i]["natural_frequency_hz"].get<double>(), 3000.0);
  }
  for (const char* f : {"rotor_campbell.svg", "rotor_campbell_damping.svg", "rotor_campbell.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
}

// A file without [[rotor.supports]]: --campbell and --speed are refused with the reason.
TEST(CliRotor, SupportedAnalysesNeedSupports) {
  std::string text = read_file(kBeamFile);
  for (std::size_t at; (at = text.find("[[rotor.supports]]")) != std::string::npos;) {
    text.erase(at, text.find("\n\n", at) - at);
  }
  const std::filesystem::path path = ambra::testing::scratch_dir() / "no-supports.toml";
  std::ofstream(path) << text;
  ASSERT_EQ(run_cli({"rotor", path.string()}).exit_code, 0);
  for (const char* option : {"--campbell", "--speed"}) {
    std::vector<std::string> args{"rotor", path.string(), option};
    if (std::string(option) == "--speed") args.push_back("1000");
    const auto run = run_cli(args);
    EXPECT_EQ(run.exit_code, 2) << option;
    EXPECT_NE(run.err.find("[[rotor.supports]]"), std::string::npos) << run.err;
  }
}

TEST(CliRotor, AModalRotorFileIsRefused) {
  const auto run = run_cli({"rotor", ambra::testing::kCompressorFile});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("model = \"beam\""), std::string::npos) << run.err;
}

}  // namespace
