#include "ambra/analysis/bearing_magnetics.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/io/amb_machine_file.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::analysis {
namespace {

using testing::lantto_compressor;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

models::RadialBearingAxisParameters at_gap(models::RadialBearingAxisParameters p, double gap) {
  p.nominal_gap_m = gap;
  return p;
}

TEST(BearingMagnetics, SweepHasOnePointPerGapAndLoad) {
  const models::AmbMachine m = lantto_compressor();
  const BearingMagneticsResult r = analyze_bearing_magnetics(m);
  EXPECT_EQ(r.machine_name, m.name);
  EXPECT_EQ(r.uncertainty_gain_lower, m.uncertainty.gains.bearing_lower);
  EXPECT_EQ(r.uncertainty_gain_upper, m.uncertainty.gains.bearing_upper);
  EXPECT_EQ(r.options.gap_factors, (std::vector<double>{0.9, 1.0, 1.1}));
  EXPECT_EQ(r.options.max_load_fraction, 0.8);
  EXPECT_EQ(r.options.load_steps, 9);
  // Both of the compressor's bearings carry a circuit.
  ASSERT_EQ(m.bearings.size(), 2u);
  ASSERT_EQ(r.bearings.size(), 2u);
  for (std::size_t j = 0; j < r.bearings.size(); ++j) {
    const BearingMagnetics& b = r.bearings[j];
    const models::RadialBearingAxisParameters& p = *m.bearings[j].magnetics;
    EXPECT_EQ(b.index, static_cast<int>(j));
    EXPECT_EQ(b.name, m.bearings[j].name);
    EXPECT_EQ(b.bearing.current_stiffness_n_per_a, m.bearings[j].current_stiffness_n_per_a);
    ASSERT_TRUE(b.bearing.magnetics.has_value());
    EXPECT_EQ(b.bearing.magnetics->nominal_gap_m, p.nominal_gap_m);
    // The capacity by its definition, magnet 1 alone at i_max (magnet 2's coil is clipped at
    // zero current and pulls nothing): i0 + (i_max − i0) may round one ulp off i_max, and the
    // force is quadratic in it, so 1e-14 relative.
    const double capacity = models::evaluate_magnet(p, p.max_current_a, p.nominal_gap_m).force_n;
    EXPECT_NEAR(b.load_capacity_n / capacity, 1.0, 1e-14);
    ASSERT_EQ(b.gaps_m.size(), 3u);
    for (std::size_t g = 0; g < 3; ++g) {
      EXPECT_EQ(b.gaps_m[g], r.options.gap_factors[g] * p.nominal_gap_m);
    }
    ASSERT_EQ(b.loads_n.size(), 9u);
    EXPECT_EQ(b.loads_n.front(), 0.0);
    // The last load is 0.8 × capacity × 8/8: one rounding of the product, 1 ulp.
    EXPECT_DOUBLE_EQ(b.loads_n.back(), 0.8 * b.load_capacity_n);
    for (std::size_t l = 1; l < b.loads_n.size(); ++l) {
      // Evenly spaced: each step is 0.1 × capacity up to a few ulps of the largest load.
      EXPECT_NEAR(b.loads_n[l] - b.loads_n[l - 1], 0.1 * b.load_capacity_n,
                  1e-12 * b.load_capacity_n);
    }
    // Gap-major: point g·9 + l is gap g at load l.
    ASSERT_EQ(b.sweep.size(), b.gaps_m.size() * b.loads_n.size());
    for (std::size_t g = 0; g < b.gaps_m.size(); ++g) {
      for (std::size_t l = 0; l < b.loads_n.size(); ++l) {
        const models::SpreadPoint& pt = b.sweep[g * b.loads_n.size() + l];
        EXPECT_EQ(pt.gap_m, b.gaps_m[g]);
        EXPECT_EQ(pt.operating_point.load_n, b.loads_n[l]);
      }
    }
    // Up to 0.8 × capacity every point is within the current limit.
    EXPECT_EQ(b.spread.points_used, static_cast<int>(b.sweep.size()));
  }

  BearingMagneticsOptions o;
  o.gap_factors = {0.95, 1.05};
  o.max_load_fraction = 0.5;
  o.load_steps = 4;
  const BearingMagneticsResult small = analyze_bearing_magnetics(m, o);
  EXPECT_EQ(small.options.gap_factors, o.gap_factors);
  for (const BearingMagnetics& b : small.bearings) {
    EXPECT_EQ(b.sweep.size(), 2u * 4u);
    EXPECT_DOUBLE_EQ(b.loads_n.back(), 0.5 * b.load_capacity_n);
  }
}

TEST(BearingMagnetics, CurrentStiffnessFactorsComeFromTheExtremePoints) {
  const models::AmbMachine m = lantto_compressor();
  const BearingMagneticsResult r = analyze_bearing_magnetics(m);
  for (std::size_t j = 0; j < r.bearings.size(); ++j) {
    const BearingMagnetics& b = r.bearings[j];
    const models::RadialBearingAxisParameters& p = *m.bearings[j].magnetics;
    const double smallest_gap = 0.9 * p.nominal_gap_m, largest_gap = 1.1 * p.nominal_gap_m;
    // k_C = ∂f/∂i_c is largest at the smallest gap unloaded (both coils at i0: the least
    // saturation, the least air) and smallest at the largest gap most loaded: there the unloaded
    // coil is clipped, so the loaded magnet alone carries the load with the same flux at every
    // gap, and ∂F/∂i = 2 c Φ · 2 N_p / R'(Φ) falls as the gap's share of R' grows.
    const double kc_max =
        models::evaluate_axis(at_gap(p, smallest_gap), 0.0, 0.0).current_stiffness_n_per_a;
    const double capacity = models::load_capacity(p);
    const double max_load = 0.8 * capacity;
    const models::StaticOperatingPoint loaded =
        models::find_static_operating_point(at_gap(p, largest_gap), max_load);
    ASSERT_EQ(loaded.status, models::OperatingPointStatus::kFound);
    // The operating point carries its load: the solve stops at 1e-12 of the larger of load and
    // f(i_max), which 1e-9 × capacity bounds with margin.
    EXPECT_NEAR(models::axis_force(at_gap(p, largest_gap), loaded.control_current_a, 0.0), max_load,
                1e-9 * capacity);
    const double kc_min = loaded.state.current_stiffness_n_per_a;
    ASSERT_LT(kc_min, kc_max);
    // These are the extremes: every point of the sweep lies between them. The same functions
    // at the same inputs give the same numbers, so only the load grid's rounding (a few ulps
    // of the largest load, changing k_C by less than 1e-12 relative) separates them.
    constexpr double rel = 1e-12;
    for (const models::SpreadPoint& pt : b.sweep) {
      const double kc = pt.operating_point.state.current_stiffness_n_per_a;
      EXPECT_LE(kc, kc_max * (1.0 + rel));
      EXPECT_GE(kc, kc_min * (1.0 - rel));
    }
    const double nominal = 0.5 * (kc_min + kc_max);
    EXPECT_NEAR(b.spread.current_stiffness_max / kc_max, 1.0, rel);
    EXPECT_NEAR(b.spread.current_stiffness_min / kc_min, 1.0, rel);
    EXPECT_NEAR(b.spread.current_stiffness_nominal / nominal, 1.0, rel);
    EXPECT_NEAR(b.current_stiffness_factor_lower, kc_min / nominal, 2.0 * rel);
    EXPECT_NEAR(b.current_stiffness_factor_upper, kc_max / nominal, 2.0 * rel);
    // The factors straddle 1 symmetrically, as k_C,nom is the midpoint.
    EXPECT_NEAR(b.current_stiffness_factor_lower + b.current_stiffness_factor_upper, 2.0,
                4.0 * rel);
    // The centred values are models::evaluate_axis at i_c = 0, x = 0.
    const models::AxisState centred = models::evaluate_axis(p, 0.0, 0.0);
    EXPECT_EQ(b.centred.current_stiffness_n_per_a, centred.current_stiffness_n_per_a);
    EXPECT_EQ(b.centred.position_stiffness_n_per_m, centred.position_stiffness_n_per_m);
    EXPECT_EQ(b.centred.control_inductance_h, centred.control_inductance_h);

    // Coverage against the file's [uncertainty] bearing_gain.
    const bool expected = m.uncertainty.gains.bearing_lower <= kc_min / nominal &&
                          m.uncertainty.gains.bearing_upper >= kc_max / nominal;
    EXPECT_EQ(b.covered_by_uncertainty, expected);
  }

  // A bearing_gain interval that misses either factor by 0.01 does not cover them, one 0.01 wider
  // on both sides does: 0.01 is far above the 1e-12 by which the factors may differ from the
  // ones computed here, and far below the factors' distance from 1.
  const BearingMagnetics& a = r.bearings.front();
  models::AmbMachine narrow = m;
  narrow.uncertainty.gains.bearing_lower = a.current_stiffness_factor_lower + 0.01;
  narrow.uncertainty.gains.bearing_upper = a.current_stiffness_factor_upper + 0.01;
  EXPECT_FALSE(analyze_bearing_magnetics(narrow).bearings.front().covered_by_uncertainty);
  narrow.uncertainty.gains.bearing_lower = a.current_stiffness_factor_lower - 0.01;
  narrow.uncertainty.gains.bearing_upper = a.current_stiffness_factor_upper - 0.01;
  EXPECT_FALSE(analyze_bearing_magnetics(narrow).bearings.front().covered_by_uncertainty);
  narrow.uncertainty.gains.bearing_upper = a.current_stiffness_factor_upper + 0.01;
  EXPECT_TRUE(analyze_bearing_magnetics(narrow).bearings.front().covered_by_uncertainty);
}

TEST(BearingMagnetics, ValidateNamesTheBadField) {
  EXPECT_EQ(message_of([] { BearingMagneticsOptions{}.validate(); }), "");
  struct Case {
    std::function<void(BearingMagneticsOptions&)> spoil;
    std::string field;
  };
  const std::vector<Case> cases = {
      {[](auto& o) { o.gap_factors.clear(); }, "gap_factors has 0 entries"},
      {[](auto& o) { o.gap_factors.assign(BearingMagneticsOptions::kMaxGapFactors + 1, 1.0); },
       "gap_factors has 101 entries"},
      {[](auto& o) {
         o.gap_factors = {0.9, 0.0};
       },
       "gap_factors[1] = 0:"},
      {[](auto& o) { o.gap_factors = {-0.5}; }, "gap_factors[0] = -0.5:"},
      {[](auto& o) {
         o.gap_factors = {std::numeric_limits<double>::quiet_NaN(), 1.0};
       },
       "gap_factors[0] = nan:"},
      {[](auto& o) {
         o.gap_factors = {1.0, std::numeric_limits<double>::infinity()};
       },
       "gap_factors[1] = inf:"},
      {[](auto& o) {
         o.gap_factors = {1.0, 0.9};
       },
       "gap_factors[1] = 0.9:"},
      {[](auto& o) {
         o.gap_factors = {0.9, 1.1, 1.1};
       },
       "gap_factors[2] = 1.1:"},
      {[](auto& o) { o.max_load_fraction = 0.0; }, "max_load_fraction = 0:"},
      {[](auto& o) { o.max_load_fraction = 1.5; }, "max_load_fraction = 1.5:"},
      {[](auto& o) { o.max_load_fraction = std::numeric_limits<double>::quiet_NaN(); },
       "max_load_fraction = nan:"},
      {[](auto& o) { o.load_steps = 1; }, "load_steps = 1:"},
      {[](auto& o) { o.load_steps = BearingMagneticsOptions::kMaxLoadSteps + 1; },
       "load_steps = 1001:"},
  };
  for (const Case& c : cases) {
    BearingMagneticsOptions o;
    c.spoil(o);
    const std::string message = message_of([&] { o.validate(); });
    EXPECT_NE(message.find(c.field), std::string::npos) << c.field << " -> " << message;
  }
  // The limits themselves are accepted.
  BearingMagneticsOptions edge;
  edge.gap_factors.clear();
  for (std::size_t k = 0; k < BearingMagneticsOptions::kMaxGapFactors; ++k) {
    edge.gap_factors.push_back(0.5 + 0.01 * static_cast<double>(k));
  }
  edge.max_load_fraction = 1.0;
  edge.load_steps = BearingMagneticsOptions::kMaxLoadSteps;
  EXPECT_EQ(message_of([&] { edge.validate(); }), "");
  edge.load_steps = 2;
  EXPECT_EQ(message_of([&] { edge.validate(); }), "");
  // The analysis validates at its entry, before any work.
  BearingMagneticsOptions bad;
  bad.load_steps = 0;
  const models::AmbMachine m = lantto_compressor();
  EXPECT_NE(message_of([&] { analyze_bearing_magnetics(m, bad); }).find("load_steps = 0"),
            std::string::npos);
}

TEST(BearingMagnetics, MachineWithoutMagneticsIsRefused) {
  models::AmbMachine m = lantto_compressor();
  // Only the second bearing with a circuit: it keeps its index in the machine.
  m.bearings[0].magnetics.reset();
  const BearingMagneticsResult r = analyze_bearing_magnetics(m);
  ASSERT_EQ(r.bearings.size(), 1u);
  EXPECT_EQ(r.bearings[0].index, 1);
  EXPECT_EQ(r.bearings[0].name, m.bearings[1].name);

  m.bearings[1].magnetics.reset();
  const std::string message = message_of([&] { analyze_bearing_magnetics(m); });
  EXPECT_EQ(message,
            "no bearing has a magnetic circuit; add a [bearings.magnetics] table after a "
            "[[bearings]] table (docs/machine-files.md)");
}

}  // namespace
}  // namespace ambra::analysis
