#include "ambra/io/machine_report.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "ambra/analysis/machine_frequency.hpp"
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

}  // namespace
}  // namespace ambra::io
