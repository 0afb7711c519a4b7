#include "ambra/io/magnetics_report.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "ambra/io/amb_machine_file.hpp"
#include "support/lantto_compressor.hpp"
#include "support/svg_reading.hpp"

namespace ambra::io {
namespace {

using testing::lantto_compressor;

std::set<std::string> keys_of(const nlohmann::json& j) {
  std::set<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.insert(key);
  return keys;
}

std::string printed(const char* pattern, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, v);
  return buffer;
}

// The layout of docs/output-formats.md ("magnetics"), and values that are the result's fields
// (JSON keeps a double exactly, so they compare equal).
TEST(MagneticsReport, JsonCarriesTheResult) {
  const analysis::BearingMagneticsResult r =
      analysis::analyze_bearing_magnetics(lantto_compressor());
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(keys_of(j),
            (std::set<std::string>{"name", "gap_factors", "max_load_fraction_of_capacity",
                                   "uncertainty_bearing_gain", "bearings"}));
  EXPECT_EQ(j["name"], r.machine_name);
  EXPECT_EQ(j["gap_factors"].get<std::vector<double>>(), r.options.gap_factors);
  EXPECT_EQ(j["max_load_fraction_of_capacity"].get<double>(), r.options.max_load_fraction);
  EXPECT_EQ(j["uncertainty_bearing_gain"][0].get<double>(), r.uncertainty_gain_lower);
  EXPECT_EQ(j["uncertainty_bearing_gain"][1].get<double>(), r.uncertainty_gain_upper);
  ASSERT_EQ(j["bearings"].size(), r.bearings.size());
  for (std::size_t k = 0; k < r.bearings.size(); ++k) {
    const analysis::BearingMagnetics& b = r.bearings[k];
    const nlohmann::json& jb = j["bearings"][k];
    EXPECT_EQ(keys_of(jb),
              (std::set<std::string>{"index", "name", "magnetics", "centred", "machine_file",
                                     "load_capacity_n", "sweep", "spread"}));
    EXPECT_EQ(jb["index"].get<int>(), b.index);
    EXPECT_EQ(jb["name"], b.name);
    const models::RadialBearingAxisParameters& p = *b.bearing.magnetics;
    EXPECT_EQ(keys_of(jb["magnetics"]),
              (std::set<std::string>{"mu0", "turns_per_pole", "poles_per_magnet", "pole_angle_deg",
                                     "pole_face_area_m2", "nominal_gap_m", "bias_current_a",
                                     "max_current_a", "max_voltage_v", "coil_resistance_ohm",
                                     "iron", "iron_path"}));
    EXPECT_EQ(jb["magnetics"]["nominal_gap_m"].get<double>(), p.nominal_gap_m);
    EXPECT_EQ(jb["magnetics"]["poles_per_magnet"].get<int>(), p.poles_per_magnet);
    EXPECT_EQ(jb["magnetics"]["iron"]["saturation_polarization_t"].get<double>(),
              p.iron.saturation_polarization_t);
    ASSERT_EQ(jb["magnetics"]["iron_path"].size(), p.iron_path.size());
    EXPECT_EQ(jb["magnetics"]["iron_path"][0]["length_m"].get<double>(), p.iron_path[0].length_m);
    // Degrees: the conversion rounds once or twice, 1e-12 deg is far below a printed digit.
    EXPECT_NEAR(jb["magnetics"]["pole_angle_deg"].get<double>(),
                p.pole_angle_rad * 180.0 / 3.14159265358979323846, 1e-12);
    EXPECT_EQ(keys_of(jb["centred"]),
              (std::set<std::string>{"current_stiffness_n_per_a", "position_stiffness_n_per_m",
                                     "control_inductance_h", "gap_flux_density_t",
                                     "peak_iron_flux_density_t", "current_slew_a_per_s"}));
    EXPECT_EQ(jb["centred"]["current_stiffness_n_per_a"].get<double>(),
              b.centred.current_stiffness_n_per_a);
    EXPECT_EQ(jb["centred"]["gap_flux_density_t"].get<double>(),
              b.centred.magnet1.flux.gap_flux_density_t);
    EXPECT_EQ(jb["centred"]["current_slew_a_per_s"].get<double>(),
              p.max_voltage_v / b.centred.control_inductance_h);
    EXPECT_EQ(keys_of(jb["machine_file"]), (std::set<std::string>{"kc", "kp", "L_dyn"}));
    EXPECT_EQ(jb["machine_file"]["kc"].get<double>(), b.bearing.current_stiffness_n_per_a);
    EXPECT_EQ(jb["machine_file"]["kp"].get<double>(), b.bearing.negative_stiffness_n_per_m);
    EXPECT_EQ(jb["machine_file"]["L_dyn"].get<double>(), b.bearing.dynamic_inductance_h);
    EXPECT_EQ(jb["load_capacity_n"].get<double>(), b.load_capacity_n);
    EXPECT_EQ(keys_of(jb["sweep"]), (std::set<std::string>{"gaps_m", "loads_n", "points"}));
    EXPECT_EQ(jb["sweep"]["gaps_m"].get<std::vector<double>>(), b.gaps_m);
    EXPECT_EQ(jb["sweep"]["loads_n"].get<std::vector<double>>(), b.loads_n);
    ASSERT_EQ(jb["sweep"]["points"].size(), b.sweep.size());
    const nlohmann::json& last = jb["sweep"]["points"].back();
    EXPECT_EQ(keys_of(last),
              (std::set<std::string>{"gap_m", "load_n", "status", "control_current_a",
                                     "current_stiffness_n_per_a", "position_stiffness_n_per_m",
                                     "control_inductance_h"}));
    EXPECT_EQ(last["gap_m"].get<double>(), b.sweep.back().gap_m);
    EXPECT_EQ(last["status"], "found");
    EXPECT_EQ(last["control_current_a"].get<double>(),
              b.sweep.back().operating_point.control_current_a);
    EXPECT_EQ(last["current_stiffness_n_per_a"].get<double>(),
              b.sweep.back().operating_point.state.current_stiffness_n_per_a);
    const nlohmann::json& s = jb["spread"];
    EXPECT_EQ(
        keys_of(s),
        (std::set<std::string>{
            "current_stiffness_min", "current_stiffness_max", "current_stiffness_nominal",
            "position_stiffness_min", "position_stiffness_max",
            "position_stiffness_at_min_current_stiffness", "inductance_min_h", "inductance_max_h",
            "points_used", "current_stiffness_factors", "covered_by_uncertainty"}));
    EXPECT_EQ(s["current_stiffness_min"].get<double>(), b.spread.current_stiffness_min);
    EXPECT_EQ(s["position_stiffness_at_min_current_stiffness"].get<double>(),
              b.spread.position_stiffness_at_min_current_stiffness);
    EXPECT_EQ(s["points_used"].get<int>(), b.spread.points_used);
    ASSERT_EQ(s["current_stiffness_factors"].size(), 2u);
    EXPECT_EQ(s["current_stiffness_factors"][0].get<double>(), b.current_stiffness_factor_lower);
    EXPECT_EQ(s["current_stiffness_factors"][1].get<double>(), b.current_stiffness_factor_upper);
    EXPECT_EQ(s["covered_by_uncertainty"].get<bool>(), b.covered_by_uncertainty);
  }
}

TEST(MagneticsReport, SummaryHasTheKeyLines) {
  models::AmbMachine m = lantto_compressor();
  const analysis::BearingMagneticsResult r = analysis::analyze_bearing_magnetics(m);
  const std::string s = format_magnetics_summary(r);
  const auto has = [&](const std::string& part) {
    EXPECT_NE(s.find(part), std::string::npos) << part << "\n" << s;
  };
  has("ambra magnetics: " + r.machine_name + "\n");
  for (const analysis::BearingMagnetics& b : r.bearings) {
    const models::RadialBearingAxisParameters& p = *b.bearing.magnetics;
    has("\nbearing " + b.name + ": " + printed("%.0f", p.turns_per_pole) + " turns/pole");
    has("    k_C   [N/A]           " + printed("%10.1f", b.centred.current_stiffness_n_per_a) +
        "   " + printed("%10.1f", b.bearing.current_stiffness_n_per_a) + "\n");
    has("  load capacity (i1 = i_max, i2 = 0, centred): " + printed("%.0f", b.load_capacity_n) +
        " N\n");
    has("  sweep (paper 000 Figure 1): gaps " + printed("%.4g", b.gaps_m[0] * 1e3) + ", " +
        printed("%.4g", b.gaps_m[1] * 1e3) + ", " + printed("%.4g", b.gaps_m[2] * 1e3) +
        " mm x 9 loads 0.." + printed("%.0f", b.loads_n.back()) + " N (0.8 x capacity)");
    has(std::to_string(b.spread.points_used) + " of " + std::to_string(b.sweep.size()) +
        " points within the current limit\n");
    has("    k_C spread [" + printed("%.2f", b.current_stiffness_factor_lower) + ", " +
        printed("%.2f", b.current_stiffness_factor_upper) + "] x nominal");
  }
  ASSERT_TRUE(r.bearings.front().covered_by_uncertainty);
  has("covers it\n");
  // An interval that misses the lower factor by 0.01 is reported as such.
  m.uncertainty.gains.bearing_lower = r.bearings.front().current_stiffness_factor_lower + 0.01;
  const std::string narrow = format_magnetics_summary(analysis::analyze_bearing_magnetics(m));
  EXPECT_NE(narrow.find("does NOT cover it\n"), std::string::npos) << narrow;
}

TEST(MagneticsReport, FigureHasTheTwoPanels) {
  const analysis::BearingMagneticsResult r =
      analysis::analyze_bearing_magnetics(lantto_compressor());
  const std::vector<ReportFile> files = render_magnetics_figures(r);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].name, "magnetics.svg");
  const std::string& svg = files[0].content;
  EXPECT_EQ(ambra::testing::occurrences(svg, "class=\"ambra-plot\""), 2);
  // render_stacked_plots nests each panel's plot at its offset: <svg x="0" y="..." ...>.
  const std::vector<std::string> plots =
      ambra::testing::svg_elements(svg, "<svg x=\"0\"", "</svg>");
  ASSERT_EQ(plots.size(), 2u);
  EXPECT_EQ(ambra::testing::svg_attribute(plots[0], "data-y-label"), "k_C [N/A]");
  EXPECT_EQ(ambra::testing::svg_attribute(plots[1], "data-y-label"), "k_p [10^6 N/m]");
  EXPECT_EQ(ambra::testing::svg_attribute(plots[0], "data-x-label"), "static load [N]");
  // The compressor's two bearings are one design: one curve per gap, named by the gap alone,
  // with every load of the sweep (all within the current limit).
  const analysis::BearingMagnetics& a = r.bearings.front();
  for (const double gap : a.gaps_m) {
    const std::string label = "g = " + printed("%.3g", gap * 1e3) + " mm";
    for (const std::string& plot : plots) {
      const std::string series = ambra::testing::svg_series(plot, label);
      EXPECT_EQ(ambra::testing::svg_number(series, "data-points"),
                static_cast<double>(a.loads_n.size()))
          << label;
    }
  }
  EXPECT_EQ(ambra::testing::occurrences(svg, "<g class=\"series\""),
            static_cast<int>(2 * a.gaps_m.size()));
  EXPECT_NE(svg.find("bearing " + r.bearings[0].name + ", " + r.bearings[1].name),
            std::string::npos);

  // Two designs: each bearing's curves, prefixed by its name.
  models::AmbMachine m = lantto_compressor();
  m.bearings[1].magnetics->nominal_gap_m *= 1.2;
  const analysis::BearingMagneticsResult two = analysis::analyze_bearing_magnetics(m);
  const std::string svg2 = render_magnetics_figures(two).front().content;
  EXPECT_EQ(ambra::testing::occurrences(svg2, "<g class=\"series\""),
            static_cast<int>(2 * 2 * a.gaps_m.size()));
  for (const analysis::BearingMagnetics& b : two.bearings) {
    const std::string label = b.name + ": g = " + printed("%.3g", b.gaps_m.front() * 1e3) + " mm";
    EXPECT_NO_THROW(ambra::testing::svg_series(svg2, label)) << label;
  }
}

}  // namespace
}  // namespace ambra::io
