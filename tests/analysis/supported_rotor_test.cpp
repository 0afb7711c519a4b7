#include "ambra/analysis/supported_rotor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include "ambra/numerics/constants.hpp"

namespace ambra::analysis {
namespace {

using models::FiniteElementRotor;
using models::FreeFreeModes;
using models::ModalReductionOptions;
using models::PassiveSupport;
using models::RotorGeometry;
using numerics::kTwoPi;

// A stepped steel shaft of 0.6 m with an overhung disk, 15 mm elements (41 nodes, 164 degrees of
// freedom in both planes); supports at 0.1 and 0.5 m.
RotorGeometry stepped_rotor(const PassiveSupport& left, const PassiveSupport& right) {
  RotorGeometry g;
  g.materials = {{"steel", 211e9, 211e9 / 2.6, 7810.0}};
  for (const double d : {0.05, 0.07, 0.07, 0.05}) {
    models::ShaftSection s;
    s.length_m = 0.15;
    s.outer_diameter_left_m = s.outer_diameter_right_m = d;
    g.shaft.push_back(s);
  }
  g.disks = {{"impeller", 0.58, 3.0, 0.012, 0.007}};
  g.supports = {left, right};
  g.supports[0].position_m = 0.1;
  g.supports[1].position_m = 0.5;
  g.max_element_length_m = 0.015;
  return g;
}

PassiveSupport spring(double kxx, double kyy, double cxx, double cyy, double kxy = 0.0,
                      double kyx = 0.0) {
  PassiveSupport p;
  p.k_xx = kxx;
  p.k_yy = kyy;
  p.c_xx = cxx;
  p.c_yy = cyy;
  p.k_xy = kxy;
  p.k_yx = kyx;
  return p;
}

struct Built {
  FiniteElementRotor rotor;
  FreeFreeModes modes;
};

Built build(const RotorGeometry& g) {
  Built b;
  b.rotor = models::build_finite_element_rotor(g);
  b.modes = models::free_free_modes(b.rotor).value();
  return b;
}

// Shift-and-invert Arnoldi against the dense eigensolve of the same model
// (models::supported_rotor_poles, no shaft damping): every pole below the limit, one per
// conjugate pair, and nothing else. 1e-8 relative: Arnoldi's tolerance is 1e-10 on the Ritz
// values; the dense QR's error on the low poles of a state matrix whose norm is set by the
// highest element mode (~1e6 rad/s here) is about ε·‖A‖/|λ| ≈ 1e-10·κ.
void expect_agrees_with_dense(const RotorGeometry& g, double speed_rad_s, double max_hz) {
  const Built b = build(g);
  const SupportedRotorEigenproblem problem(b.rotor, b.modes, ModalReductionOptions{});
  ASSERT_TRUE(problem.stiffness_is_regular());
  double band = 0.0;
  SupportedRotorMethod method = SupportedRotorMethod::kDense;
  const std::vector<ModalPole> poles = problem.poles(speed_rad_s, max_hz, band, method);
  EXPECT_EQ(method, SupportedRotorMethod::kShiftInvert);
  const auto dense = models::supported_rotor_poles(b.rotor, speed_rad_s);
  ASSERT_TRUE(dense.has_value());
  std::vector<std::complex<double>> expected;
  for (const std::complex<double>& z : *dense) {
    if (z.imag() > 0.0 && std::abs(z) <= kTwoPi * max_hz) expected.push_back(z);
  }
  ASSERT_EQ(poles.size(), expected.size()) << speed_rad_s;
  std::vector<bool> used(expected.size(), false);
  for (const ModalPole& p : poles) {
    std::size_t best = 0;
    double distance = 1e300;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      const double d = std::abs(expected[i] - p.root.value_rad_s);
      if (!used[i] && d < distance) {
        distance = d;
        best = i;
      }
    }
    used[best] = true;
    EXPECT_LT(distance, 1e-8 * std::abs(expected[best])) << p.root.value_rad_s;
  }
  EXPECT_GT(band, 0.0);
  EXPECT_LT(band, 1e-6 * kTwoPi * max_hz);  // 1e-8 of a largest |λ| below 100× the limit
}

TEST(SupportedRotor, ShiftInvertAgreesWithDenseAtStandstillAndSpeed) {
  const RotorGeometry g = stepped_rotor(spring(2e7, 2e7, 300, 300), spring(2e7, 2e7, 300, 300));
  for (const double speed : {0.0, 50.0, 3000.0, 6000.0}) expect_agrees_with_dense(g, speed, 4000);
}

// Different stiffness in x and y (the planes decouple at standstill but differ) and a
// cross-coupled support (k_xy = −k_yx: circulatory, couples the planes at standstill).
TEST(SupportedRotor, ShiftInvertAgreesWithDenseOnAnisotropicAndCrossCoupledSupports) {
  expect_agrees_with_dense(stepped_rotor(spring(2e7, 1e7, 300, 100), spring(3e7, 0.5e7, 200, 300)),
                           0.0, 4000);
  expect_agrees_with_dense(stepped_rotor(spring(2e7, 1e7, 300, 100), spring(3e7, 0.5e7, 200, 300)),
                           2000.0, 4000);
  expect_agrees_with_dense(
      stepped_rotor(spring(2e7, 2e7, 300, 300), spring(2e7, 2e7, 300, 300, 1e6, -1e6)), 0.0, 4000);
}

// A support in one plane only leaves the other plane's rigid-body motions free: s = 0 is a
// pole, shift-and-invert about it does not apply, and the dense method lists every pole
// (4 × 2n), with the free plane's two rigid-body poles at 0 on the axis.
TEST(SupportedRotor, FreeRigidBodyMotionFallsBackToTheDenseMethod) {
  const Built b = build(stepped_rotor(spring(2e7, 0, 300, 0), spring(2e7, 0, 300, 0)));
  const SupportedRotorEigenproblem problem(b.rotor, b.modes, ModalReductionOptions{});
  EXPECT_FALSE(problem.stiffness_is_regular());
  double band = 0.0;
  SupportedRotorMethod method = SupportedRotorMethod::kShiftInvert;
  const std::vector<ModalPole> poles = problem.poles(0.0, 4000, band, method);
  EXPECT_EQ(method, SupportedRotorMethod::kDense);
  const int at_origin =
      static_cast<int>(std::count_if(poles.begin(), poles.end(), [&](const ModalPole& p) {
        return std::abs(p.root.value_rad_s) <= band;
      }));
  EXPECT_GE(at_origin, 2);
}

// The shaft's modal damping in physical coordinates: with supports so soft that they hardly
// load the shaft (k = 1e3 N/m; the rigid-body modes at ~10 rad/s, bending 1 at ~5000), the
// bending poles have the damping ratio the file gives (ζ = 0.01), to the supports' share of
// the mode's stiffness (< 1e-6, so 1e-4 relative is a wide bound); the labels are the
// free-free modes' names.
TEST(SupportedRotor, ShaftDampingRatioIsTheModalOne) {
  const Built b = build(stepped_rotor(spring(1e3, 1e3, 0, 0), spring(1e3, 1e3, 0, 0)));
  ModalReductionOptions reduction;
  reduction.damping_ratios = {0.01};
  const SupportedRotorEigenproblem problem(b.rotor, b.modes, reduction);
  double band = 0.0;
  SupportedRotorMethod method = SupportedRotorMethod::kDense;
  const std::vector<ModalPole> poles = problem.poles(0.0, 5000, band, method);
  EXPECT_EQ(method, SupportedRotorMethod::kShiftInvert);
  int bending = 0;
  for (const ModalPole& p : poles) {
    if (p.mode_name.rfind("bending", 0) != 0) continue;
    ++bending;
    ASSERT_TRUE(p.root.damping.has_value());
    EXPECT_NEAR(*p.root.damping, 0.01, 1e-6) << p.mode_name;
    EXPECT_NEAR(p.root.natural_frequency_rad_s, b.modes.frequencies_rad_s(p.mode),
                1e-4 * b.modes.frequencies_rad_s(p.mode))
        << p.mode_name;
    EXPECT_EQ(p.whirl, Whirl::kDegenerate);  // x and y copies at standstill
  }
  EXPECT_GE(bending, 4);  // two bending modes below 5 kHz, in x and y
}

// The gyroscopic split over speed: the first bending mode's forward whirl rises and its
// backward whirl falls from their common standstill value (Friswell et al. 2010, ch. 3:
// the disk's polar inertia stiffens forward and softens backward whirl).
TEST(SupportedRotor, CampbellSplitsForwardAndBackwardWhirl) {
  const Built b = build(stepped_rotor(spring(2e7, 2e7, 300, 300), spring(2e7, 2e7, 300, 300)));
  CampbellOptions options;
  options.speeds = 3;
  options.max_speed_rad_s = 5000.0;
  options.max_frequency_hz = 3000.0;
  const SupportedRotorEigenproblem problem(b.rotor, b.modes, ModalReductionOptions{});
  int dense = -1;
  const CampbellResult c = sweep_supported_rotor_campbell(problem, options, "test", &dense);
  EXPECT_EQ(dense, 0);
  ASSERT_EQ(c.points.size(), 3u);
  auto frequency = [&](std::size_t point, Whirl whirl) {
    for (const ModalPole& p : c.points[point].poles) {
      if (p.mode_name == "bending 1" && p.whirl == whirl) return p.root.natural_frequency_hz;
    }
    return -1.0;
  };
  const double standstill = frequency(0, Whirl::kDegenerate);
  ASSERT_GT(standstill, 0.0);
  EXPECT_GT(frequency(2, Whirl::kForward), standstill);
  EXPECT_GT(frequency(2, Whirl::kBackward), 0.0);
  EXPECT_LT(frequency(2, Whirl::kBackward), standstill);
  EXPECT_TRUE(c.stable_over_range);  // every listed mode is damped by the supports
}

TEST(SupportedRotor, CampbellNeedsSupportsAndATopSpeed) {
  RotorGeometry g = stepped_rotor(spring(2e7, 2e7, 300, 300), spring(2e7, 2e7, 300, 300));
  CampbellOptions options;
  options.max_speed_rad_s = 0.0;
  const Built b = build(g);
  const SupportedRotorEigenproblem supported(b.rotor, b.modes, ModalReductionOptions{});
  EXPECT_THROW(sweep_supported_rotor_campbell(supported, options, "x"), std::invalid_argument);
  g.supports.clear();
  const Built free = build(g);
  const SupportedRotorEigenproblem unsupported(free.rotor, free.modes, ModalReductionOptions{});
  options.max_speed_rad_s = 100.0;
  EXPECT_THROW(sweep_supported_rotor_campbell(unsupported, options, "x"), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::analysis
