// Runs the ambra program as a user would and checks exit codes, output and numbers against hand
// computations.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using Complex = std::complex<double>;
using ambra::testing::CliRun;
using ambra::testing::read_text;
using ambra::testing::run_cli;
using ambra::testing::scratch_dir;

std::string data(const std::string& name) {
  return std::string(AMBRA_SOURCE_DIR) + "/tests/data/" + name;
}
std::string example(const std::string& name) {
  return std::string(AMBRA_SOURCE_DIR) + "/examples/lti/" + name;
}

nlohmann::json run_json(std::vector<std::string> args) {
  args.push_back("--json");
  const CliRun run = run_cli(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  // parse() refuses trailing text, so this also checks that stdout holds exactly one document.
  return nlohmann::json::parse(run.out);
}

Complex pole(const nlohmann::json& j) {
  return {j["real_rad_s"].get<double>(), j["imag_rad_s"].get<double>()};
}

void expect_one_error_line(const CliRun& run) {
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");
  EXPECT_TRUE(run.err.starts_with("ambra: error: ")) << run.err;
  ASSERT_FALSE(run.err.empty());
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
}

/// "ambra X.Y.Z\n" with X, Y, Z decimal numbers. (By hand: std::regex trips GCC 12's
/// -Wmaybe-uninitialized under the sanitizer build.)
bool is_version_line(const std::string& text) {
  const std::string prefix = "ambra ";
  if (!text.starts_with(prefix) || !text.ends_with("\n")) return false;
  const std::string version = text.substr(prefix.size(), text.size() - prefix.size() - 1);
  int dots = 0;
  bool digit_before = false;
  for (const char c : version) {
    if (c == '.') {
      if (!digit_before) return false;
      ++dots;
      digit_before = false;
    } else if (c >= '0' && c <= '9') {
      digit_before = true;
    } else {
      return false;
    }
  }
  return dots == 2 && digit_before;
}

TEST(Cli, VersionPrintsNameAndVersion) {
  const CliRun run = run_cli({"--version"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_TRUE(is_version_line(run.out)) << run.out;
  // The JSON names the same version.
  const auto j = run_json({"lti", data("tf_first_order.toml")});
  EXPECT_EQ("ambra " + j["ambra_version"].get<std::string>() + "\n", run.out);
}

TEST(Cli, HelpListsCommandsAndOptions) {
  CliRun run = run_cli({"--help"});
  EXPECT_EQ(run.exit_code, 0);
  for (const char* part : {"Usage", "lti", "--version", "Exit status"}) {
    EXPECT_NE(run.out.find(part), std::string::npos) << part;
  }
  run = run_cli({"lti", "--help"});
  EXPECT_EQ(run.exit_code, 0);
  for (const char* part : {"FILE", "--set", "--json", "--out"}) {
    EXPECT_NE(run.out.find(part), std::string::npos) << part;
  }
}

TEST(Cli, BadArgumentsExitTwo) {
  expect_one_error_line(run_cli({}));
  expect_one_error_line(run_cli({"lti"}));
  expect_one_error_line(run_cli({"lti", data("ss_oscillator.toml"), "--no-such-option"}));
  expect_one_error_line(run_cli({"lti", data("ss_oscillator.toml"), "--set", "no-equals-sign"}));
  expect_one_error_line(run_cli({"lti", "/nonexistent/ambra/system.toml"}));
  const CliRun unknown = run_cli({"frobnicate"});
  expect_one_error_line(unknown);
  EXPECT_NE(unknown.err.find("unknown command 'frobnicate'"), std::string::npos) << unknown.err;
}

TEST(Cli, SetMayComeBeforeTheFile) {
  // Each --set takes exactly one value, so it cannot swallow the positional FILE.
  const auto j = run_json({"lti", "--set", "state_space.a[1][0]=-9", data("ss_oscillator.toml")});
  EXPECT_NEAR(j["dc_gain"]["value"][0][0].get<double>(), 4.0 / 9.0, 1e-13);
}

TEST(Cli, JsonHasTheOscillatorsClosedForms) {
  // G(s) = 4/(s² + 0.4 s + 4): poles -0.2 ± j√3.96, DC gain 1, peak 1/(2ζ√(1-ζ²)) with ζ = 0.1.
  const auto j = run_json({"lti", data("ss_oscillator.toml")});
  EXPECT_EQ(j["system"]["name"], "oscillator");
  EXPECT_EQ(j["order"], 2);
  EXPECT_EQ(j["stable"], true);
  ASSERT_EQ(j["poles"].size(), 2U);
  // Eigenvalues of a 2×2 to rounding (see LtiAnalysis tests): 1e-12.
  EXPECT_NEAR(std::abs(pole(j["poles"][1]) - Complex(-0.2, std::sqrt(3.96))), 0.0, 1e-12);
  EXPECT_NEAR(j["poles"][1]["natural_frequency_rad_s"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(j["poles"][1]["natural_frequency_hz"].get<double>(), 1.0 / std::numbers::pi, 1e-12);
  EXPECT_NEAR(j["poles"][1]["damping"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(j["dc_gain"]["value"][0][0].get<double>(), 1.0, 1e-13);
  // Level-set tolerance 1e-10 relative (default HinfNormOptions).
  EXPECT_NEAR(j["hinf_norm"]["value"].get<double>(), 1.0 / (0.2 * std::sqrt(0.99)), 1e-8);
  EXPECT_EQ(j["inputs"], nlohmann::json::array({"force"}));
}

TEST(Cli, SetOverridesChangeTheAnswerAsPredicted) {
  // a21 = -9: s² + 0.4 s + 9, so poles -0.2 ± j√8.96 and G(0) = 4/9.
  auto j = run_json({"lti", data("ss_oscillator.toml"), "--set", "state_space.a[1][0]=-9"});
  EXPECT_NEAR(std::abs(pole(j["poles"][1]) - Complex(-0.2, std::sqrt(8.96))), 0.0, 1e-12);
  EXPECT_NEAR(j["dc_gain"]["value"][0][0].get<double>(), 4.0 / 9.0, 1e-13);
  EXPECT_EQ(j["system"]["overrides"], nlohmann::json::array({"state_space.a[1][0]=-9"}));
  // 2/(s + 3) → 3.5/(s + 5): pole -5, G(0) = 0.7. The integer array [2] accepts floats.
  j = run_json({"lti", data("tf_first_order.toml"), "--set", "transfer_function.denominator=[1, 5]",
                "--set", "transfer_function.numerator=[3.5]"});
  ASSERT_EQ(j["poles"].size(), 1U);
  EXPECT_NEAR(j["poles"][0]["real_rad_s"].get<double>(), -5.0, 1e-12);
  EXPECT_NEAR(j["dc_gain"]["value"][0][0].get<double>(), 0.7, 1e-13);
}

TEST(Cli, SetOnAMimoChannelMovesTheTransmissionZeros) {
  // With G12 = (2s + 1)/(s + 3), det G ∝ (s + 3) - (2s + 1)(s + 1) = -2(s² + s - 1): zeros
  // (-1 ± √5)/2. Generalized eigenvalues of a 5×5 pencil: 1e-8 covers the QZ rounding.
  const auto j = run_json({"lti", example("rosenbrock_2x2.toml"), "--set",
                           "transfer_function.channel[1].numerator=[2.0, 1.0]"});
  ASSERT_EQ(j["transmission_zeros"].size(), 2U);
  EXPECT_NEAR(j["transmission_zeros"][0]["real_rad_s"].get<double>(), (-1 - std::sqrt(5.0)) / 2,
              1e-8);
  EXPECT_NEAR(j["transmission_zeros"][1]["real_rad_s"].get<double>(), (-1 + std::sqrt(5.0)) / 2,
              1e-8);
}

TEST(Cli, RosenbrockExample) {
  const auto j = run_json({"lti", example("rosenbrock_2x2.toml")});
  EXPECT_EQ(j["order"], 3);
  ASSERT_EQ(j["transmission_zeros"].size(), 1U);
  EXPECT_NEAR(j["transmission_zeros"][0]["real_rad_s"].get<double>(), 1.0, 1e-8);
  EXPECT_NEAR(j["dc_gain"]["value"][0][1].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(j["loop"]["status"], "not_siso");
}

// Parameters of the MBC500 examples (see the comments in examples/lti/mbc500_pd_loop.toml).
constexpr double kKx = 87456.0;            // 1/s²
constexpr double kCoupling = 1250.0;       // I0/G0 [A/m]
constexpr double kRoverL = 2.2 / 3.68e-3;  // 1/s
constexpr double kBoverL = kKx / kCoupling / 3.68e-3;
constexpr double kGain = 4200.0, kLead = 4e-3, kLag = 2e-4;

TEST(Cli, MbcPlantExampleHasThePapersUnstablePole) {
  const auto j = run_json({"lti", example("mbc500_position_plant.toml")});
  EXPECT_EQ(j["stable"], false);
  EXPECT_EQ(j["hinf_norm"]["status"], "unstable");
  EXPECT_EQ(j["hinf_norm"]["value"], "inf");
  const auto& poles = j["poles"];
  ASSERT_EQ(poles.size(), 3U);
  const double p0 = poles[2]["real_rad_s"].get<double>();
  // Paper 003: p0 = 248.55 rad/s, printed to 5 significant figures (±0.005).
  EXPECT_NEAR(p0, 248.55, 0.01);
  // p0 is a root of s³ + (R/L) s² - (R/L) kx; the file's 12-digit coefficients allow 1e-9.
  const double residual = p0 * p0 * p0 + kRoverL * p0 * p0 - kRoverL * kKx;
  EXPECT_LT(std::abs(residual), 1e-9 * kRoverL * kKx);
  // G(0) = -(kI/L)/((R/L) kx) = -1/(R·I0/G0) = -1/2750 m/V.
  EXPECT_NEAR(j["dc_gain"]["value"][0][0].get<double>(), -1.0 / 2750.0, 1e-9 / 2750.0);
}

TEST(Cli, MbcLoopExampleIsClosedLoopStable) {
  const auto j = run_json({"lti", example("mbc500_pd_loop.toml")});
  EXPECT_EQ(j["stable"], false);  // the loop contains the unstable plant
  ASSERT_EQ(j["loop"]["status"], "ok");
  EXPECT_EQ(j["loop"]["closed_loop_stable"], true);
  // L(0) = P(0) C(0) = -K/(R·I0/G0).
  EXPECT_NEAR(j["dc_gain"]["value"][0][0].get<double>(), -kGain / (2.2 * kCoupling), 1e-9);
  // Closed loop: (s³ + (R/L)s² - (R/L)kx)(τs + 1) + (kI/L) K (Td s + 1) = 0, coefficients below
  // in descending powers. Each reported pole must be a root to within 1e-8 of the evaluation
  // scale Σ|q_k||λ|^k (the file's 12-digit entries perturb the coefficients by ~1e-12).
  const double a0 = -kRoverL * kKx;
  const std::vector<double> q = {kLag, 1 + kRoverL * kLag, kRoverL,
                                 a0 * kLag + kBoverL * kGain * kLead, a0 + kBoverL * kGain};
  const auto& poles = j["loop"]["closed_loop_poles"];
  ASSERT_EQ(poles.size(), 4U);
  for (const auto& p : poles) {
    const Complex s = pole(p);
    EXPECT_LT(s.real(), 0.0);
    Complex value = 0.0;
    double scale = 0.0;
    for (const double c : q) {
      value = value * s + c;
      scale = scale * std::abs(s) + std::abs(c);
    }
    EXPECT_LT(std::abs(value), 1e-8 * scale) << s;
  }
  // Two gain margins: the DC crossing at 1/|L(0)| (the loop needs at least that much gain)
  // and an upper one at high frequency.
  ASSERT_EQ(j["loop"]["gain_margins"].size(), 2U);
  EXPECT_NEAR(j["loop"]["gain_margins"][0]["gain"].get<double>(), 2.2 * kCoupling / kGain, 1e-9);
}

TEST(Cli, BadFileGivesOneLocatedLine) {
  const std::string file = data("bad_dimension_mismatch.toml");
  const CliRun run = run_cli({"lti", file});
  expect_one_error_line(run);
  EXPECT_EQ(run.err, "ambra: error: " + file +
                         ":7: state_space.b = [[0], [4], [1]]: must have 2 rows (as many as a "
                         "has), but has 3\n");
}

TEST(Cli, BadOverrideGivesOneLocatedLine) {
  const CliRun run =
      run_cli({"lti", data("ss_oscillator.toml"), "--set", "state_space.aa=[[1.0]]"});
  expect_one_error_line(run);
  EXPECT_NE(run.err.find("ss_oscillator.toml:7: state_space.aa = [[1.0]] (--set): no such key"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("did you mean 'state_space.a'?"), std::string::npos) << run.err;
}

TEST(Cli, SummaryIsReadable) {
  const CliRun run = run_cli({"lti", data("ss_oscillator.toml")});
  EXPECT_EQ(run.exit_code, 0);
  for (const char* part : {"oscillator", "real [rad/s]", "fn [Hz]", "damping [-]", "-0.2",
                           "1.98997", "Loop margins", "phase [deg]"}) {
    EXPECT_NE(run.out.find(part), std::string::npos) << part << "\n" << run.out;
  }
}

TEST(Cli, OutWritesSummaryAndJson) {
  const fs::path dir = scratch_dir() / "results" / "nested";
  fs::remove_all(dir);
  const CliRun run = run_cli({"lti", data("ss_oscillator.toml"), "--out", dir.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_text(dir / "summary.txt"), run.out);
  const auto from_file = nlohmann::json::parse(read_text(dir / "lti.json"));
  EXPECT_EQ(from_file, run_json({"lti", data("ss_oscillator.toml")}));
  // Nothing but the results and the figures: no temporary files left behind.
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"bode.csv", "bode.svg", "lti.json", "nyquist.svg",
                                             "pole_zero.svg", "summary.txt"}));
}

TEST(Cli, UnwritableOutIsABadInput) {
  const fs::path blocker = scratch_dir() / "a_file";
  std::ofstream(blocker) << "not a folder";
  const CliRun run =
      run_cli({"lti", data("ss_oscillator.toml"), "--out", (blocker / "sub").string()});
  expect_one_error_line(run);
}

// A run that fails part way leaves the folder as it was (issue 19): bode.svg exists as a folder,
// so the whole set is refused before anything is written, and the files of an earlier run stay.
TEST(Cli, FailedOutputLeavesTheFolderAsItWas) {
  const fs::path dir = scratch_dir() / "blocked";
  fs::remove_all(dir);
  fs::create_directories(dir / "bode.svg");
  std::ofstream(dir / "summary.txt") << "an earlier run";
  const CliRun run = run_cli({"lti", data("ss_oscillator.toml"), "--out", dir.string()});
  expect_one_error_line(run);
  EXPECT_NE(run.err.find("bode.svg"), std::string::npos) << run.err;
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"bode.svg", "summary.txt"}));
  EXPECT_EQ(read_text(dir / "summary.txt"), "an earlier run");
  // A run refused for its input creates no folder.
  const fs::path fresh = scratch_dir() / "never_created";
  fs::remove_all(fresh);
  const CliRun bad = run_cli({"lti", data("ss_oscillator.toml"), "--format", "png", "--set",
                              "system.nothing=1", "--out", fresh.string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(fs::exists(fresh));
}

// An escape sequence in an argument or a file never reaches the terminal raw.
TEST(Cli, ControlCharactersInMessagesAreEscaped) {
  const CliRun run =
      run_cli({"lti", data("ss_oscillator.toml"), "--set", "sys\x1b[31mtem.name=\"x\a\""});
  expect_one_error_line(run);
  EXPECT_EQ(std::count_if(run.err.begin(), run.err.end(),
                          [](char c) { return static_cast<unsigned char>(c) < 0x20 && c != '\n'; }),
            0)
      << run.err;
  EXPECT_NE(run.err.find("\\x1b[31m"), std::string::npos) << run.err;
}

// Option values outside what machines have or what ambra computes in seconds are refused with
// the option named and its range in short form.
TEST(Cli, OptionValuesOutsideTheirRangeAreRefused) {
  const std::string machine = std::string(AMBRA_SOURCE_DIR) + "/examples/lantto-compressor.toml";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"campbell", machine, "--max-speed", "0"}, "--max-speed: '0' is outside (0, 1e+07] 1/min"},
      {{"campbell", machine, "--speeds", "100000"}, "--speeds"},
      {{"poles", machine, "--speed", "1e308"}, "--speed: '1e308' is outside [0, 1e+07] 1/min"},
      {{"loci", machine, "--fmax", "1e308"}, "--fmax"},
      {{"loci", machine, "--points", "1000000"}, "--points"},
      {{"simulate", machine, "--gain", "nan"}, "--gain: 'nan' is outside (0, 100]"},
      {{"simulate", machine, "--speed", "1e300"}, "--speed"},
      {{"robustness", machine, "--real-scaling-ratio", "nan"}, "--real-scaling-ratio"},
      {{"poles", machine, "--out", ""}, "--out"},
      {{"lti", data("ss_oscillator.toml"), "--out", ""}, "an empty folder name"}};
  for (const auto& [args, expected] : cases) {
    const CliRun run = run_cli(args);
    expect_one_error_line(run);
    EXPECT_NE(run.err.find(expected), std::string::npos) << run.err;
    EXPECT_LT(run.err.size(), 200u) << run.err;
  }
}

// A pole that is exactly at 0 (with a[0][1] = 0 the first row of A, and of the closed loop's
// A - B C since b[0] = 0, is zero) is returned by the eigensolver as ±1e-16: the verdict is
// "marginal", neither stable nor a finite H-infinity norm, whatever side rounding puts it on.
TEST(Cli, APoleOnTheAxisIsMarginalNotStable) {
  const nlohmann::json j =
      run_json({"lti", example("mbc500_pd_loop.toml"), "--set", "state_space.a[0][1]=0"});
  EXPECT_EQ(j["stability"], "marginal");
  EXPECT_FALSE(j["stable"].get<bool>());
  EXPECT_EQ(j["hinf_norm"]["status"], "unstable");
  EXPECT_EQ(j["loop"]["closed_loop_stability"], "marginal");
  EXPECT_FALSE(j["loop"]["closed_loop_stable"].get<bool>());
  EXPECT_TRUE(j["loop"]["consistent_with_poles"].get<bool>());
  // Unchanged, the example is stable by a wide margin (slowest pole -255 rad/s).
  const nlohmann::json nominal = run_json({"lti", example("mbc500_pd_loop.toml")});
  EXPECT_EQ(nominal["stability"], "unstable");
  EXPECT_EQ(nominal["loop"]["closed_loop_stability"], "stable");
}

// Entries spanning twenty decades (x' = 1e20·v) need more QZ sweeps than Eigen's default: the
// zeros still come out, and the controller's zero -1/T_d = -250 rad/s, which no plant change
// moves, is among them (to 1e-6: the reduction's rank decisions at this scaling cost digits).
TEST(Cli, BadlyScaledLoopStillGetsItsZeros) {
  const nlohmann::json j =
      run_json({"lti", example("mbc500_pd_loop.toml"), "--set", "state_space.a[0][1]=1e20"});
  ASSERT_EQ(j["transmission_zeros"].size(), 1u);
  EXPECT_NEAR(pole(j["transmission_zeros"][0]).real(), -250.0, 250.0 * 1e-6);
  EXPECT_EQ(pole(j["transmission_zeros"][0]).imag(), 0.0);
}

}  // namespace
