#include "ambra/io/levitation_bearing_file.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "ambra/io/input_error.hpp"
#include "support/example_files.hpp"

namespace ambra::io {
namespace {

using ambra::testing::kMbc500File;

std::string bearing_text(const std::string& bearing_lines, const std::string& extra = "") {
  return "[machine]\nname = \"t\"\n\n[bearing]\n" + bearing_lines + extra;
}

const std::string kValidBearing =
    "N = 220\nA_g = 4.84e-5\nm = 0.1315\nG0 = 4.0e-4\nR = 2.2\nI0 = 0.5\n";

// Expects an InputError whose message names the source, the line and the field.
void expect_error(const std::string& text, const std::string& field, int line,
                  const std::string& fragment) {
  try {
    parse_levitation_bearing_text(text, "bearing.toml");
    FAIL() << "no error for " << field;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bearing.toml:" + std::to_string(line)), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(IoLevitationBearingFile, ReadsTheBundledMbc500) {
  const LevitationBearingFile f = read_levitation_bearing_file(kMbc500File);
  EXPECT_EQ(f.name, "MBC500");
  EXPECT_DOUBLE_EQ(f.bearing.turns, 220.0);
  EXPECT_DOUBLE_EQ(f.bearing.nominal_gap_m, 4.0e-4);
  EXPECT_DOUBLE_EQ(f.bearing.mu0, 4e-7 * std::numbers::pi);
  EXPECT_EQ(f.limits.box.size(), 6u);
  EXPECT_EQ(f.limits.surface_degrees, (std::vector<int>{2, 3, 4}));
}

TEST(IoLevitationBearingFile, OverridesReplaceValues) {
  const std::vector<Override> set{{"bearing.R", "3.3"}, {"bearing.gamma", "0.6"}};
  const LevitationBearingFile f = read_levitation_bearing_file(kMbc500File, set);
  EXPECT_DOUBLE_EQ(f.bearing.resistance_ohm, 3.3);
  EXPECT_DOUBLE_EQ(f.bearing.derating, 0.6);
}

TEST(IoLevitationBearingFile, BadValuesNameFileLineAndField) {
  expect_error(
      bearing_text("N = 220\nA_g = 4.84e-5\nm = -0.1315\nG0 = 4.0e-4\nR = 2.2\nI0 = 0.5\n"),
      "bearing.m", 7, "must be in [1e-06, 1e+06] [kg]");
  expect_error(bearing_text("N = 220\nA_g = 4.84e-5\nm = 0.1315\nG0 = 0\nR = 2.2\nI0 = 0.5\n"),
               "bearing.G0", 8, "must be in [1e-06, 1] [m]");
  expect_error(bearing_text(kValidBearing + "gamma = 1.5\n"), "bearing.gamma", 11, "[0.001, 1]");
  expect_error(bearing_text("N = 220\nA_g = 4.84e-5\nm = 0.1315\nR = 2.2\nI0 = 0.5\n"),
               "bearing.G0", 4, "");
  expect_error(bearing_text(kValidBearing + "Rr = 2\n"), "bearing.Rr", 11, "");
  expect_error(bearing_text(kValidBearing, "\n[limits.box]\nR = [3.3, 1.1]\n"), "limits.box.R", 13,
               "inverted");
  expect_error(bearing_text(kValidBearing, "\n[limits.surfaces]\nrho = [0.5, 1.5]\n"),
               "limits.surfaces.rho", 13, "");
  expect_error(bearing_text(kValidBearing, "\n[limits.surfaces]\nk = [1.5]\n"), "limits.surfaces.k",
               13, "integers");
}

// Values no bearing has, each refused at its field with its range (issue 19's reproducers).
TEST(IoLevitationBearingFile, EveryParameterHasAPhysicalRange) {
  const struct {
    const char* path;
    const char* value;
    const char* field;
    const char* range;
  } cases[] = {
      {"bearing.mu0", "1e10", "bearing.mu0", "must be in [1e-07, 1e-05] [H/m]"},
      {"bearing.G0", "1e300", "bearing.G0", "must be in [1e-06, 1] [m]"},
      {"bearing.I0", "1e-300", "bearing.I0", "must be in [1e-06, 10000] [A]"},
      {"bearing.R", "1e-300", "bearing.R", "must be in [1e-06, 1e+06] [ohm]"},
      {"bearing.m", "1e308", "bearing.m", "must be in [1e-06, 1e+06] [kg]"},
      {"bearing.A_g", "1e308", "bearing.A_g", "must be in [1e-10, 10] [m^2]"},
      {"bearing.N", "2000000", "bearing.N", "must be in [1, 1e+06]"},
      {"limits.box.R", "[5e-324, 3.3]", "limits.box.R[0]", "must be in [1e-06, 1e+06] [ohm]"},
      {"limits.box.N2Ag", "[1.0, 1e300]", "limits.box.N2Ag[1]", "[1e-10, 1e+13]"},
      {"limits.box.gamma", "[1e-300, 1.0]", "limits.box.gamma[0]", "[0.001, 1]"},
      {"limits.surfaces.wc_rad_s", "[1e-300, 2.0]", "limits.surfaces.wc_rad_s[0]",
       "[0.001, 1e+09] [rad/s]"},
      {"limits.surfaces.rho", "[1e-300]", "limits.surfaces.rho[0]", "[1e-06, 1]"},
      {"limits.sweep_fraction", "0.999999", "limits.sweep_fraction", "[1e-06, 0.99]"},
  };
  for (const auto& c : cases) {
    try {
      (void)read_levitation_bearing_file(kMbc500File, std::vector<Override>{{c.path, c.value}});
      ADD_FAILURE() << c.path << " = " << c.value << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_TRUE(e.file().ends_with("mbc500.toml")) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.range), std::string::npos) << e.what();
    }
  }
}

TEST(IoLevitationBearingFile, ControlCharactersInTheNameAreRefused) {
  const std::string text =
      "[machine]\nname = \"MBC\\u001b]0;owned\\u0007\"\n\n[bearing]\n" + kValidBearing;
  expect_error(text, "machine.name", 2, "control characters (U+001B");
}

}  // namespace
}  // namespace ambra::io
