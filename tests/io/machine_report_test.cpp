#include "ambra/io/machine_report.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <complex>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/analysis/machine_frequency.hpp"
#include "ambra/analysis/machine_poles.hpp"
#include "ambra/analysis/machine_stability.hpp"
#include "ambra/analysis/mimo_frequency.hpp"
#include "ambra/analysis/region_sweep.hpp"
#include "ambra/lti/frequency_grid.hpp"
#include "ambra/models/amb_loop.hpp"
#include "support/lantto_compressor.hpp"
#include "support/svg_reading.hpp"

namespace ambra::io {
namespace {

using testing::svg_elements;
using testing::svg_path_points;
using testing::svg_series;

// The loop-channel Bode diagram draws l_ii(jω) of L0; here L0 is evaluated again by the block
// path at the drawn frequencies and compared. Tolerance: 6 significant digits of pixel
// coordinates on a log axis of ~7 decades (relative 5e-5) and a phase axis of a few hundred
// degrees (≈ 0.01°).
TEST(IoMachineReport, LoopBodeShowsTheDiagonalOfTheOpenLoop) {
  const models::AmbMachine machine = testing::lantto_compressor();
  analysis::MachineFrequencyOptions options;
  options.base_points = 60;
  const analysis::MachineLoci loci = analysis::analyze_machine_loci(machine, 0.0, options);
  std::map<std::string, std::string> files;
  for (auto& f : render_loci_figures(loci)) files.emplace(f.name, f.content);
  const auto panels = svg_elements(files.at("loop_bode.svg"), "<svg x=\"0\"", "</svg>");
  ASSERT_EQ(panels.size(), 2u);
  const models::MachineLoop loop(machine, 0.0);
  for (int i = 0; i < loci.analysis.size; ++i) {
    const std::string name = "L_" + std::to_string(i + 1) + std::to_string(i + 1);
    const auto gain = svg_path_points(panels[0], svg_series(panels[0], name));
    const auto phase = svg_path_points(panels[1], svg_series(panels[1], name));
    ASSERT_GT(gain.size(), 60u);
    ASSERT_EQ(gain.size(), phase.size());
    // The drawn points are the valid grid points, in order; evaluated at the grid's own ω
    // (the frequency read back from pixels is only good to ~1e-5, too coarse at the bending
    // resonance).
    std::vector<double> omega;
    for (const auto& p : loci.analysis.points) {
      if (p.valid) omega.push_back(p.omega_rad_s);
    }
    ASSERT_EQ(omega.size(), gain.size());
    const auto l0 =
        analysis::evaluate_open_loop(loop, omega, models::LoopBreakPoint::kBearingInput);
    for (std::size_t k = 0; k < gain.size(); ++k) {
      ASSERT_EQ(l0[k].rows(), loci.analysis.size);
      const std::complex<double> l = l0[k](i, i);
      EXPECT_NEAR(gain[k].real() / (omega[k] / (2.0 * std::numbers::pi)), 1.0, 1e-4);
      EXPECT_NEAR(gain[k].imag() / std::abs(l), 1.0, 2e-4) << name << " at " << gain[k].real();
      // The drawn phase is unwrapped: equal to arg l up to whole turns.
      const double turns = (phase[k].imag() - std::arg(l) * 180.0 / std::numbers::pi) / 360.0;
      EXPECT_NEAR(turns, std::round(turns), 1e-4) << name << " at " << gain[k].real();
      if (k > 0) {
        EXPECT_LT(std::abs(phase[k].imag() - phase[k - 1].imag()), 180.0);
      }
    }
  }
  EXPECT_EQ(files.count("loop_bode.csv"), 1u);
}

// The principal gains drawn are the singular values of L0(jω), here from Eigen's SVD of the
// block evaluation at the grid's frequencies (top speed: gyroscopics make L0 non-normal).
TEST(IoMachineReport, PrincipalGainsAreTheSingularValuesOfTheOpenLoop) {
  const models::AmbMachine machine = testing::lantto_compressor();
  analysis::MachineFrequencyOptions options;
  options.base_points = 40;
  const analysis::MachineLoci loci =
      analysis::analyze_machine_loci(machine, 50000.0 * 2.0 * std::numbers::pi / 60.0, options);
  std::map<std::string, std::string> files;
  for (auto& f : render_loci_figures(loci)) files.emplace(f.name, f.content);
  const std::string& svg = files.at("principal_gains.svg");
  std::vector<double> omega;
  for (const auto& p : loci.analysis.points) {
    if (p.valid) omega.push_back(p.omega_rad_s);
  }
  const models::MachineLoop loop(machine, 50000.0 * 2.0 * std::numbers::pi / 60.0);
  const auto l0 = analysis::evaluate_open_loop(loop, omega, models::LoopBreakPoint::kBearingInput);
  for (int i = 0; i < loci.analysis.size; ++i) {
    const auto points = svg_path_points(svg, svg_series(svg, "sigma " + std::to_string(i + 1)));
    ASSERT_EQ(points.size(), omega.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(l0[k]);
      EXPECT_NEAR(points[k].imag() / svd.singularValues()(i), 1.0, 2e-4) << k;
    }
  }
}

// ---- JSON (moved from tests/analysis/machine_{stability,poles}_test.cpp, region_sweep_test.cpp
// and mimo_frequency_test.cpp) ----------------------------------------------------------------

TEST(IoMachineReport, StabilityJsonCarriesTheRequiredFields) {
  const analysis::MachineStability r =
      analysis::analyze_machine_stability(testing::lantto_compressor(), 0.0);
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["open_loop_rhp_poles"].get<int>(), 4);
  EXPECT_TRUE(j["closed_loop_stable"].get<bool>());
  EXPECT_FALSE(j["closed_loop_poles"].empty());
  EXPECT_TRUE(j["nyquist"]["consistent_with_poles"].get<bool>());
  EXPECT_EQ(j["break_point"], "bearing_input");
}

TEST(IoMachineReport, CampbellJsonHasEverySpeed) {
  analysis::CampbellOptions options;
  options.speeds = 11;
  const analysis::CampbellResult r =
      analysis::sweep_campbell(testing::lantto_compressor(), options);
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["points"].size(), 11u);
  EXPECT_TRUE(j["stable_over_range"].get<bool>());
}

TEST(IoMachineReport, RegionSweepJsonHasOneCutPerFrequencyAndNullWhereThereIsNone) {
  const std::vector<double> grid =
      lti::log_grid(2 * std::numbers::pi * 1.0, 2 * std::numbers::pi * 2000.0, 150);
  const analysis::RegionSweep s =
      analysis::sweep_fixed_angle_regions(testing::lantto_compressor(), 0.0, grid);
  const nlohmann::json j = to_json(s);
  ASSERT_EQ(j["real_axis"].size(), s.frequency_hz.size());
  for (std::size_t f = 0; f < s.frequency_hz.size(); ++f) {
    EXPECT_EQ(j["real_axis"][f].is_null(), !s.real_axis[f].meets);
    if (s.real_axis[f].meets) {
      EXPECT_DOUBLE_EQ(j["real_axis"][f]["lower"].get<double>(), s.real_axis[f].lower);
    }
  }
}

// The statuses of the certified intervals (made by hand): an end that is the search limit says
// so, and the phase search that stopped at its limit says so, beside the numbers.
TEST(IoMachineReport, NyquistJsonCarriesTheSearchStatuses) {
  analysis::GeneralizedNyquistResult r;
  r.machine = "test rotor";
  r.nominal_stable = true;
  r.nominal_certified = true;
  r.robust_gain = {analysis::GainInterval::Status::kNotReached, 0.4, 50.0, true, false, 120.0, 0.0};
  r.exact_gain = {analysis::GainInterval::Status::kFound, 0.3, 7.5, true, true, 0.0, 0.0};
  r.robust_phase_deg = 89.0;
  r.robust_phase_reached = false;
  const nlohmann::json j = to_json(r);
  EXPECT_EQ(j["robust_gain"]["status"], "not_reached");
  EXPECT_EQ(j["robust_gain"]["lower"].get<double>(), 0.4);
  EXPECT_EQ(j["robust_gain"]["upper"].get<double>(), 50.0);
  EXPECT_TRUE(j["robust_gain"]["lower_reached"].get<bool>());
  EXPECT_FALSE(j["robust_gain"]["upper_reached"].get<bool>());
  EXPECT_EQ(j["robust_gain"]["lower_frequency_hz"].get<double>(), 120.0);
  EXPECT_EQ(j["exact_gain"]["status"], "found");
  EXPECT_TRUE(j["exact_gain"]["upper_reached"].get<bool>());
  EXPECT_FALSE(j["exact_gain"].contains("lower_frequency_hz"));
  EXPECT_FALSE(j["robust_phase_reached"].get<bool>());
}

void expect_no_non_finite_numbers(const nlohmann::json& j, const std::string& where) {
  if (j.is_number_float()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << where;
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      expect_no_non_finite_numbers(j[i], where + "[" + std::to_string(i) + "]");
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      expect_no_non_finite_numbers(it.value(), where + "." + it.key());
  }
}

// Two loops with a coupling (tests/analysis/mimo_frequency_test.cpp builds the same sequence and
// checks its analysis): a pole on the axis at grid point 4, a centre on the origin at 6 (an
// unbounded ratio, written "inf") and a closed-loop pole at 9 (singular I + L).
TEST(IoMachineReport, FrequencyAnalysisJsonIsFiniteAndMarksUndefinedPoints) {
  using Complex = std::complex<double>;
  std::vector<double> grid;
  for (int k = 0; k < 12; ++k) grid.push_back(1.0 + 9.0 * k / 11.0);
  std::vector<Eigen::MatrixXcd> values;
  for (double w : grid) {
    const Complex s(0.0, w);
    Eigen::MatrixXcd l(2, 2);
    l << 2.0 / (s * (1.0 + 0.1 * s)), 0.3 / (1.0 + s), Complex(0.1, -0.2),
        5.0 / ((1.0 + s) * (1.0 + s));
    values.push_back(l);
  }
  values[4].resize(0, 0);
  values[6](0, 0) = 0.0;
  values[9] = -Eigen::MatrixXcd::Identity(2, 2);
  analysis::MimoFrequencyOptions options;
  options.band_scaling = Eigen::Vector2d(1.0, 2.0);
  const analysis::MimoFrequencyAnalysis a = analysis::analyze_mimo_frequency(grid, values, options);

  const nlohmann::json j = to_json(a);
  expect_no_non_finite_numbers(j, "$");
  EXPECT_EQ(j["size"], 2);
  EXPECT_EQ(j["complex_format"], "[re, im]");
  EXPECT_EQ(j["valid"][4], false);
  EXPECT_EQ(j["points"][4], nlohmann::json({{"omega_rad_s", grid[4]}, {"valid", false}}));
  EXPECT_TRUE(j["characteristic_loci"][0][4].is_null());
  const nlohmann::json& locus = j["characteristic_loci"][1][2];
  ASSERT_TRUE(locus.is_array());
  EXPECT_EQ(locus[0].get<double>(), a.loci.branches[1][2].real());
  EXPECT_EQ(locus[1].get<double>(), a.loci.branches[1][2].imag());
  EXPECT_EQ(j["points"][6]["gershgorin"]["row_ratio_origin"], "inf");
  EXPECT_EQ(j["points"][6]["dominance_scaling"]["rows_origin"]["status"], "unbounded");
  EXPECT_EQ(j["points"][6]["dominance_scaling"]["rows_origin"]["perron_root"], "inf");
  EXPECT_EQ(j["points"][9]["sensitivity"]["status"], "singular");
  EXPECT_FALSE(j["points"][9]["sensitivity"].contains("singular_values"));
  EXPECT_EQ(j["points"][0]["sensitivity"]["channel_sensitivity"][1][0].get<double>(),
            a.points[0].sensitivities.channel_sensitivity(1).real());
  EXPECT_TRUE(j["points"][0].contains("scaled_gershgorin"));
  EXPECT_EQ(j["peaks"]["sensitivity"]["status"], "unbounded");
  EXPECT_EQ(j["peaks"]["sensitivity"]["value"], "inf");
  EXPECT_EQ(j["peaks"]["sensitivity"]["omega_rad_s"].get<double>(), grid[9]);
  EXPECT_FALSE(to_json(analysis::analyze_mimo_frequency(grid, values))["points"][0].contains(
      "scaled_gershgorin"));
}

}  // namespace
}  // namespace ambra::io
