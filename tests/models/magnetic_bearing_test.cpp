#include "ambra/models/magnetic_bearing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/lantto_compressor.hpp"

namespace ambra::models {
namespace {

// The compressor axis with iron so permeable that its reluctance vanishes next to the gaps:
// μ_r,initial ≈ 1e3 T / (μ0 · 1e-6 A/m) ≈ 8e14, and J_s = 1e3 T is never approached, so the
// iron takes a fraction ~1e-12 of the MMF at the flux densities used below.
RadialBearingAxisParameters ideal_iron_axis() {
  RadialBearingAxisParameters p = testing::lantto_compressor_bearing_axis();
  p.iron.saturation_polarization_t = 1e3;
  p.iron.knee_field_a_per_m = 1e-6;
  return p;
}

// Closed forms of the unsaturated circuit (docs/large-signal.md): with N = 2 N_p the turns of a
// horseshoe and k = μ0 N² A_g cos α / 4,
//   f = k [(i0+i_c)²/(g0 − x cos α)² − (i0−i_c)²/(g0 + x cos α)²],
//   k_C = 4 k i0 / g0²,  k_p = 4 k i0² cos α / g0³,  L(g) = μ0 N² A_g / (2g).
double ideal_k(const RadialBearingAxisParameters& p) {
  const double n = 2.0 * p.turns_per_pole;
  return p.mu0 * n * n * p.pole_face_area_m2 * std::cos(p.pole_angle_rad) / 4.0;
}

double ideal_force(const RadialBearingAxisParameters& p, double ic, double x) {
  const double i0 = p.bias_current_a, g0 = p.nominal_gap_m, c = std::cos(p.pole_angle_rad);
  return ideal_k(p) * ((i0 + ic) * (i0 + ic) / ((g0 - x * c) * (g0 - x * c)) -
                       (i0 - ic) * (i0 - ic) / ((g0 + x * c) * (g0 + x * c)));
}

double central_difference(const std::function<double(double)>& f, double at, double step) {
  return (f(at + step) - f(at - step)) / (2.0 * step);
}

TEST(MagneticBearing, FrohlichKennellyLawRoundTripsAndFitsItsPoints) {
  const RadialBearingAxisParameters p = testing::lantto_compressor_bearing_axis();
  // The fit passes through its two points exactly up to rounding of a few operations: 1e-12.
  EXPECT_NEAR(flux_density_from_field(p.iron, p.mu0, 2500.0) - p.mu0 * 2500.0, 1.53, 1e-12);
  EXPECT_NEAR(flux_density_from_field(p.iron, p.mu0, 10000.0) - p.mu0 * 10000.0, 1.73, 1e-12);
  // Between them the two-parameter law gives 1.658 T where the standard's curve has 1.63 T at
  // 5000 A/m: the Frohlich–Kennelly knee is ~0.03 T too round, a known limit of the law
  // (docs/large-signal.md). 0.03 T states that limit.
  EXPECT_NEAR(flux_density_from_field(p.iron, p.mu0, 5000.0) - p.mu0 * 5000.0, 1.63, 0.03);
  for (double h : {-1e9, -3e4, -100.0, 0.0, 1e-3, 1.0, 433.0, 2500.0, 1e5, 1e9}) {
    const double b = flux_density_from_field(p.iron, p.mu0, h);
    // The inverse is the cancellation-free root of a quadratic: relative 1e-13, absolute 1e-12
    // A/m at H = 0.
    EXPECT_NEAR(field_from_flux_density(p.iron, p.mu0, b), h, 1e-13 * std::abs(h) + 1e-12);
    // dB/dH against a central difference with step 1e-4·|H|: truncation ~(1e-4)² relative,
    // rounding ~1e-12; 1e-6 bounds both. At H = 0 the law's |H| makes B'' jump, so a central
    // difference across zero is only first-order accurate: there the closed value is checked.
    if (h == 0.0) {
      EXPECT_DOUBLE_EQ(differential_permeability(p.iron, p.mu0, h),
                       p.mu0 + p.iron.saturation_polarization_t / p.iron.knee_field_a_per_m);
      continue;
    }
    const double step = 1e-4 * std::abs(h);
    const double fd = central_difference(
        [&](double hh) { return flux_density_from_field(p.iron, p.mu0, hh); }, h, step);
    EXPECT_NEAR(differential_permeability(p.iron, p.mu0, h) / fd, 1.0, 1e-6) << "H = " << h;
  }
  // Absurd flux densities must not overflow the quadratic.
  EXPECT_TRUE(std::isfinite(field_from_flux_density(p.iron, p.mu0, 1e300)));
}

TEST(MagneticBearing, UnsaturatedCircuitMatchesClosedForms) {
  const RadialBearingAxisParameters p = ideal_iron_axis();
  const double g0 = p.nominal_gap_m, i0 = p.bias_current_a, c = std::cos(p.pole_angle_rad);
  const double k = ideal_k(p);
  const double n = 2.0 * p.turns_per_pole;
  // The ideal-iron model differs from the closed forms by the iron's MMF share (~1e-12) and
  // rounding: 1e-9 relative leaves three orders of margin.
  constexpr double rel = 1e-9;
  for (double ic : {-1.5, -0.3, 0.0, 0.7, 1.9}) {
    for (double x : {-0.2e-3, -0.05e-3, 0.0, 0.1e-3, 0.3e-3}) {
      const double expected = ideal_force(p, ic, x);
      EXPECT_NEAR(axis_force(p, ic, x), expected, rel * ideal_force(p, 2.0, 0.0))
          << "i_c = " << ic << ", x = " << x;
    }
  }
  const AxisState centre = evaluate_axis(p, 0.0, 0.0);
  EXPECT_NEAR(centre.current_stiffness_n_per_a / (4.0 * k * i0 / (g0 * g0)), 1.0, rel);
  EXPECT_NEAR(centre.position_stiffness_n_per_m / (4.0 * k * i0 * i0 * c / (g0 * g0 * g0)), 1.0,
              rel);
  for (double g : {0.45e-3, 0.5e-3, 0.55e-3}) {
    const MagnetState m = evaluate_magnet(p, 3.0, g);
    const double inductance = p.mu0 * n * n * p.pole_face_area_m2 / (2.0 * g);
    EXPECT_NEAR(m.inductance_h / inductance, 1.0, rel);
    EXPECT_NEAR(m.flux_linkage_wb / (inductance * 3.0), 1.0, rel);
    // B = μ0 N_p i / g: one pole's share of the horseshoe's MMF across its own gap.
    EXPECT_NEAR(m.flux.gap_flux_density_t / (p.mu0 * p.turns_per_pole * 3.0 / g), 1.0, rel);
  }
}

TEST(MagneticBearing, LinearizationMatchesCentralDifferences) {
  const RadialBearingAxisParameters p = testing::lantto_compressor_bearing_axis();
  // Steps: 1e-4 A and 1e-8 m. Truncation error ~ f'''h²/6 relative to f' is ~1e-8 (the force
  // varies on scales of amperes and of the 0.5 mm gap); rounding ~ 1e-16 f / h ~ 1e-9 relative.
  // 1e-6 relative bounds both with margin, and is far below any modelling error it could mask.
  constexpr double di = 1e-4, dx = 1e-8, rel = 1e-6;
  // Points away from the clip at |i_c| = i0 (where ∂²f/∂i_c² jumps), unsaturated to deep in
  // saturation, centred and displaced.
  for (const auto& [ic, x] : std::vector<std::pair<double, double>>{{0.0, 0.0},
                                                                    {0.8, 0.05e-3},
                                                                    {-1.3, -0.1e-3},
                                                                    {3.5, 0.0},
                                                                    {-6.0, 0.12e-3},
                                                                    {7.9, -0.2e-3}}) {
    const AxisState a = evaluate_axis(p, ic, x);
    const double kc = central_difference([&](double v) { return axis_force(p, v, x); }, ic, di);
    const double kp = central_difference([&](double v) { return axis_force(p, ic, v); }, x, dx);
    EXPECT_NEAR(a.current_stiffness_n_per_a / kc, 1.0, rel) << "i_c = " << ic << ", x = " << x;
    EXPECT_NEAR(a.position_stiffness_n_per_m / kp, 1.0, rel) << "i_c = " << ic << ", x = " << x;
  }
  for (const auto& [i, g] : std::vector<std::pair<double, double>>{
           {0.5, 0.5e-3}, {2.0, 0.45e-3}, {6.0, 0.5e-3}, {10.0, 0.55e-3}, {40.0, 0.3e-3}}) {
    const MagnetState m = evaluate_magnet(p, i, g);
    const auto psi_i = [&](double v) { return evaluate_magnet(p, v, g).flux_linkage_wb; };
    const auto psi_g = [&](double v) { return evaluate_magnet(p, i, v).flux_linkage_wb; };
    EXPECT_NEAR(m.inductance_h / central_difference(psi_i, i, di), 1.0, rel) << i << ", " << g;
    EXPECT_NEAR(m.dflux_linkage_dgap / central_difference(psi_g, g, dx), 1.0, rel)
        << i << ", " << g;
    const auto force_g = [&](double v) { return evaluate_magnet(p, i, v).force_n; };
    EXPECT_NEAR(m.dforce_dgap / central_difference(force_g, g, dx), 1.0, rel) << i << ", " << g;
  }
}

TEST(MagneticBearing, SymmetryOfTheOpposingPair) {
  const RadialBearingAxisParameters p = testing::lantto_compressor_bearing_axis();
  // Swapping the magnets evaluates the very same floating-point operations, so these are exact.
  EXPECT_EQ(axis_force(p, 0.0, 0.0), 0.0);
  for (double ic : {0.4, 1.7, 2.0, 5.5, 8.0}) {
    for (double x : {0.0, 0.03e-3, 0.25e-3}) {
      const AxisState a = evaluate_axis(p, ic, x);
      const AxisState b = evaluate_axis(p, -ic, -x);
      EXPECT_EQ(b.force_n, -a.force_n);
      EXPECT_EQ(b.current_stiffness_n_per_a, a.current_stiffness_n_per_a);
      EXPECT_EQ(b.position_stiffness_n_per_m, a.position_stiffness_n_per_m);
      EXPECT_EQ(b.control_inductance_h, a.control_inductance_h);
      EXPECT_EQ(axis_force(p, -ic, 0.0), -axis_force(p, ic, 0.0));
      EXPECT_EQ(axis_force(p, 0.0, -x), -axis_force(p, 0.0, x));
    }
  }
}

TEST(MagneticBearing, SaturationFlattensForceAndBoundsFluxDensity) {
  const RadialBearingAxisParameters p = testing::lantto_compressor_bearing_axis();
  const RadialBearingAxisParameters ideal = ideal_iron_axis();
  const double g = p.nominal_gap_m;
  // Force per current squared is constant in the ideal circuit and must fall as the iron
  // saturates; ∂F/∂i at the amplifier limit is a small fraction of the ideal 2 k i / g²
  // (the margin 0.2 is loose: the model gives ~0.02, the point is the flattening).
  double previous = std::numeric_limits<double>::infinity();
  for (double i = 0.5; i <= 10.0; i += 0.5) {
    const double ratio = evaluate_magnet(p, i, g).force_n / (i * i);
    EXPECT_LT(ratio, previous) << "i = " << i;
    previous = ratio;
  }
  EXPECT_LT(evaluate_magnet(p, 10.0, g).dforce_dcurrent,
            0.2 * evaluate_magnet(ideal, 10.0, g).dforce_dcurrent);
  for (double i : {0.1, 1.0, 10.0, 100.0, 1e4}) {
    const MagnetFlux f = solve_magnet_flux(p, i, g);
    const double mmf = 2.0 * p.turns_per_pole * i;
    // Σ l_k H_k ≤ N i bounds each H_k by N i / l_k, and B(H) by J_s + μ0 H.
    for (const IronSegment& s : p.iron_path) {
      EXPECT_LE(f.flux_wb / s.cross_section_m2,
                p.iron.saturation_polarization_t + p.mu0 * mmf / s.length_m);
    }
    // The gap never carries more than the air-only circuit would.
    EXPECT_LE(f.gap_flux_density_t, p.mu0 * p.turns_per_pole * i / g);
  }
  // At the amplifier limit the rotor yoke (the smallest section) sits just above J_s: between
  // J_s − 0.1 T and J_s + 0.1 T, i.e. in the flat part of the curve.
  const MagnetFlux at_limit = solve_magnet_flux(p, p.max_current_a, g);
  EXPECT_NEAR(at_limit.peak_iron_flux_density_t, p.iron.saturation_polarization_t, 0.1);
}

TEST(MagneticBearing, CurrentStiffnessFallsWithLoad) {
  const RadialBearingAxisParameters p = testing::lantto_compressor_bearing_axis();
  const double unloaded = evaluate_axis(p, 0.0, 0.0).current_stiffness_n_per_a;
  // While both coils carry current (i_c < i0) the loaded magnet saturates more with each newton:
  // k_C decreases strictly there. Beyond the clip k_C is one magnet's ∂F/∂i and may first rise
  // a little (F ∝ i²) before saturation wins, so only the trend is asserted.
  double previous = unloaded;
  for (double load = 50.0; load <= 350.0; load += 50.0) {
    const StaticOperatingPoint op = find_static_operating_point(p, load);
    ASSERT_EQ(op.status, OperatingPointStatus::kFound);
    ASSERT_LT(op.control_current_a, p.bias_current_a);
    EXPECT_LT(op.state.current_stiffness_n_per_a, previous) << load;
    previous = op.state.current_stiffness_n_per_a;
  }
  // Near the load capacity the bearing has lost most of its current gain: below a quarter.
  EXPECT_LT(find_static_operating_point(p, 800.0).state.current_stiffness_n_per_a, 0.25 * unloaded);
  // The loaded coil's inductance falls with its saturation too (paper 000 section 2).
  EXPECT_LT(find_static_operating_point(p, 800.0).state.magnet1.inductance_h,
            0.25 * evaluate_axis(p, 0.0, 0.0).magnet1.inductance_h);
}

TEST(MagneticBearing, CircuitSolveConvergesOverAWideGrid) {
  const RadialBearingAxisParameters p = testing::lantto_compressor_bearing_axis();
  const double gap_reluctance_per_m = 2.0 / (p.mu0 * p.pole_face_area_m2);
  for (double i : {-1e8, -1e4, -100.0, -10.0, -1.0, -1e-9, 0.0, 1e-300, 1e-9, 0.01, 2.0, 10.0, 37.0,
                   1e3, 1e6, 1e12}) {
    for (double g : {1e-9, 1e-6, 1e-4, 0.45e-3, 0.5e-3, 0.55e-3, 5e-3, 0.1, 10.0}) {
      const MagnetFlux f = solve_magnet_flux(p, i, g);
      ASSERT_EQ(f.status, SolveStatus::kConverged) << "i = " << i << ", g = " << g;
      ASSERT_TRUE(std::isfinite(f.flux_wb) && std::isfinite(f.dflux_dcurrent) &&
                  std::isfinite(f.dflux_dgap));
      EXPECT_LE(f.iterations, 100);
      EXPECT_GE(f.flux_wb * i, 0.0);
      // Residual of the circuit equation relative to the MMF: the solve stops at a few ulps of
      // Φ, and the residual's terms are each ≤ the MMF, so 1e-12 relative is a loose bound.
      double iron = 0.0;
      for (const IronSegment& s : p.iron_path) {
        iron += s.length_m * field_from_flux_density(p.iron, p.mu0, f.flux_wb / s.cross_section_m2);
      }
      const double mmf = 2.0 * p.turns_per_pole * i;
      EXPECT_NEAR(gap_reluctance_per_m * g * f.flux_wb + iron, mmf, 1e-12 * std::abs(mmf))
          << "i = " << i << ", g = " << g;
    }
  }
  // The axis over the amplifier's range and beyond, up to nearly closed gaps.
  for (double ic = -30.0; ic <= 30.0; ic += 0.75) {
    for (double x : {-0.5e-3, -0.25e-3, 0.0, 0.4e-3, 0.54e-3}) {
      const AxisState a = evaluate_axis(p, ic, x);
      EXPECT_EQ(a.status, SolveStatus::kConverged);
      EXPECT_TRUE(std::isfinite(a.force_n) && std::isfinite(a.current_stiffness_n_per_a) &&
                  std::isfinite(a.position_stiffness_n_per_m) &&
                  std::isfinite(a.control_inductance_h));
    }
  }
  EXPECT_THROW(solve_magnet_flux(p, std::nan(""), 0.5e-3), std::invalid_argument);
  EXPECT_THROW(solve_magnet_flux(p, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(evaluate_axis(p, 0.0, p.nominal_gap_m / std::cos(p.pole_angle_rad)),
               std::invalid_argument);
}

TEST(MagneticBearing, StaticOperatingPointCarriesTheLoad) {
  const RadialBearingAxisParameters p = testing::lantto_compressor_bearing_axis();
  const double capacity = load_capacity(p);
  for (double load : {-700.0, -100.0, 0.0, 1.0, 250.0, 600.0, 0.99 * capacity}) {
    for (double x : {0.0, 0.1e-3}) {
      const StaticOperatingPoint op = find_static_operating_point(p, load, x);
      ASSERT_EQ(op.status, OperatingPointStatus::kFound) << load;
      // The solve stops at 1e-12 of the capacity; 1e-9 N·(capacity/1 N) keeps a margin.
      EXPECT_NEAR(op.state.force_n, load, 1e-9 * capacity) << load << ", " << x;
      EXPECT_NEAR(axis_force(p, op.control_current_a, x), load, 1e-9 * capacity);
    }
  }
  const StaticOperatingPoint over = find_static_operating_point(p, 1.01 * capacity);
  EXPECT_EQ(over.status, OperatingPointStatus::kExceedsCurrentLimit);
  EXPECT_EQ(over.control_current_a, p.max_current_a - p.bias_current_a);
  // The unsaturated circuit carries a centred load at the closed form i_c = F g0² / (4 k i0).
  const RadialBearingAxisParameters ideal = ideal_iron_axis();
  const StaticOperatingPoint lin = find_static_operating_point(ideal, 300.0);
  const double g0 = ideal.nominal_gap_m;
  EXPECT_NEAR(lin.control_current_a, 300.0 * g0 * g0 / (4.0 * ideal_k(ideal) * 2.0), 1e-9);
}

TEST(MagneticBearing, CompressorNumbersBesidePaper000) {
  // The compressor's geometry derived from the appendix (docs/large-signal.md), against the
  // paper's FEM values: k_C = 220 N/A, L_dyn = 42 mH, 850 N static capacity.
  const RadialBearingAxisParameters p = testing::lantto_compressor_bearing_axis();
  EXPECT_NO_THROW(p.validate());
  EXPECT_NEAR(p.pole_angle_rad, std::numbers::pi / 8.0, 1e-15);  // 8 poles: ±22.5°
  const AxisState nominal = evaluate_axis(p, 0.0, 0.0);
  // k_C and the load capacity within 5 % of the paper: the circuit neglects fringing, leakage
  // and the stacking factor, which FEM includes, and the paper's 220 N/A is the mean of its
  // extremes, not the centred value; 5 % is the agreement that says the derived geometry is
  // the paper's machine (ambra: +3 %, +3.4 %).
  EXPECT_NEAR(nominal.current_stiffness_n_per_a / 220.0, 1.0, 0.05);
  EXPECT_NEAR(load_capacity(p) / 850.0, 1.0, 0.05);
  // L_dyn counts only the flux that crosses the gap; FEM adds slot and pole-tip leakage, so
  // ambra's value must lie below 42 mH, and not by more than the leakage share such bearings
  // have (~30 %).
  EXPECT_LT(nominal.control_inductance_h, 42e-3);
  EXPECT_GT(nominal.control_inductance_h, 0.7 * 42e-3);
  // Centred, the negative stiffness of a circuit whose iron is nearly linear at bias follows
  // the closed-form ratio k_p/k_C = i0 cos α / g_eff with g_eff = g0 + the iron's share of the
  // reluctance, so it lies below i0 cos α/g0 (infinitely permeable iron) but within 10 %.
  const double ideal_ratio = p.bias_current_a * std::cos(p.pole_angle_rad) / p.nominal_gap_m;
  const double ratio = nominal.position_stiffness_n_per_m / nominal.current_stiffness_n_per_a;
  EXPECT_LT(ratio, ideal_ratio);
  EXPECT_GT(ratio, 0.9 * ideal_ratio);

  const std::vector<double> gaps = {0.45e-3, 0.5e-3, 0.55e-3};
  std::vector<double> loads;
  for (double f = 0.0; f <= 700.0; f += 50.0) loads.push_back(f);
  const std::vector<SpreadPoint> sweep = sweep_gap_and_load(p, gaps, loads);
  ASSERT_EQ(sweep.size(), gaps.size() * loads.size());
  const ParameterSpread s = summarize_spread(sweep);
  EXPECT_EQ(s.points_used, static_cast<int>(sweep.size()));
  // Up to 700 N the spread fits the machine file's k_C ∈ [0.5, 1.5] × nominal.
  EXPECT_GT(s.current_stiffness_min, 0.5 * s.current_stiffness_nominal);
  EXPECT_LT(s.current_stiffness_max, 1.5 * s.current_stiffness_nominal);
  // k_C is largest at the smallest gap, unloaded.
  EXPECT_EQ(s.current_stiffness_max, sweep.front().operating_point.state.current_stiffness_n_per_a);
}

TEST(MagneticBearing, ValidateNamesTheBadField) {
  const auto message_of = [](const RadialBearingAxisParameters& p) -> std::string {
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  const auto contains = [](const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
  };
  const RadialBearingAxisParameters good = testing::lantto_compressor_bearing_axis();
  EXPECT_EQ(message_of(good), "");
  struct Case {
    std::function<void(RadialBearingAxisParameters&)> spoil;
    std::string field, expectation;
  };
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases = {
      {[](auto& p) { p.mu0 = 0.0; }, "mu0", "finite and > 0"},
      {[](auto& p) { p.turns_per_pole = nan; }, "turns_per_pole", "finite and > 0"},
      {[](auto& p) { p.poles_per_magnet = 3; }, "poles_per_magnet", "even and >= 2"},
      {[](auto& p) { p.poles_per_magnet = 0; }, "poles_per_magnet", "even and >= 2"},
      {[](auto& p) { p.pole_angle_rad = 2.0; }, "pole_angle_rad", "[0, pi/2)"},
      {[](auto& p) { p.pole_face_area_m2 = -1.0; }, "pole_face_area_m2", "finite and > 0"},
      {[](auto& p) { p.nominal_gap_m = std::numeric_limits<double>::infinity(); }, "nominal_gap_m",
       "finite and > 0"},
      {[](auto& p) { p.iron_path.clear(); }, "iron_path", "at least one segment"},
      {[](auto& p) { p.iron_path[2].length_m = 0.0; }, "iron_path[2].length_m", "finite and > 0"},
      {[](auto& p) { p.iron_path[1].cross_section_m2 = nan; }, "iron_path[1].cross_section_m2",
       "finite and > 0"},
      {[](auto& p) { p.iron.saturation_polarization_t = 0.0; }, "iron.saturation_polarization_t",
       "finite and > 0"},
      {[](auto& p) { p.iron.knee_field_a_per_m = -5.0; }, "iron.knee_field_a_per_m",
       "finite and > 0"},
      {[](auto& p) { p.bias_current_a = 0.0; }, "bias_current_a", "finite and > 0"},
      {[](auto& p) { p.max_current_a = 1.5; }, "max_current_a", "> bias_current_a"},
      {[](auto& p) { p.max_voltage_v = nan; }, "max_voltage_v", "finite and > 0"},
  };
  for (const Case& c : cases) {
    RadialBearingAxisParameters p = good;
    c.spoil(p);
    const std::string message = message_of(p);
    EXPECT_TRUE(contains(message, c.field)) << message;
    EXPECT_TRUE(contains(message, c.expectation)) << message;
  }
  EXPECT_THROW(fit_frohlich_kennelly(good.mu0, 1000.0, 1.7, 500.0, 1.8), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::models
