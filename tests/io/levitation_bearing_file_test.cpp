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
      "bearing.m", 7, "must be > 0 [kg]");
  expect_error(bearing_text("N = 220\nA_g = 4.84e-5\nm = 0.1315\nG0 = 0\nR = 2.2\nI0 = 0.5\n"),
               "bearing.G0", 8, "must be > 0 [m]");
  expect_error(bearing_text(kValidBearing + "gamma = 1.5\n"), "bearing.gamma", 11, "(0, 1]");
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

}  // namespace
}  // namespace ambra::io
