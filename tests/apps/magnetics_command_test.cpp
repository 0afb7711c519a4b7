// `ambra magnetics` as a user runs it: the compressor's centred values and load capacity
// against the circuit's closed forms and the iron's share of its reluctance, the files of --out,
// and a machine file without [bearings.magnetics].
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/models/magnetic_bearing.hpp"
#include "support/example_files.hpp"
#include "support/run_cli.hpp"

namespace {

using ambra::testing::kCompressorFile;

using ambra::models::RadialBearingAxisParameters;
using ambra::testing::run_cli;
namespace fs = std::filesystem;

// One horseshoe's circuit at coil current i and gap g (docs/large-signal.md),
//   2 N_p i = Φ R_gap + Σ_k l_k H(Φ/A_k),   R_gap = 2g/(μ0 A_g),
// solved here by plain bisection on [0, Φ_air] from the B–H law alone, not by the program's
// safeguarded Newton; the iron's reluctance at that flux as a secant (its share of the MMF) and
// as a slope (its share of the differential reluctance R' = dMMF/dΦ).
struct IronShare {
  double air_fraction = 0.0;           ///< s = R_gap / (R_gap + R_iron,secant) = Φ / Φ_air
  double differential_fraction = 0.0;  ///< d = R_gap / R'
};

IronShare iron_share(const RadialBearingAxisParameters& p, double current_a, double gap_m) {
  const double gap_reluctance = 2.0 * gap_m / (p.mu0 * p.pole_face_area_m2);
  const double mmf = 2.0 * p.turns_per_pole * current_a;
  const auto iron_mmf = [&](double flux) {
    double sum = 0.0;
    for (const auto& s : p.iron_path) {
      sum += s.length_m *
             ambra::models::field_from_flux_density(p.iron, p.mu0, flux / s.cross_section_m2);
    }
    return sum;
  };
  double lo = 0.0, hi = mmf / gap_reluctance;
  for (int it = 0; it < 2000; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;  // the bracket is two adjacent doubles
    if (gap_reluctance * mid + iron_mmf(mid) > mmf) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  const double flux = 0.5 * (lo + hi);
  double differential = gap_reluctance;
  for (const auto& s : p.iron_path) {
    const double h =
        ambra::models::field_from_flux_density(p.iron, p.mu0, flux / s.cross_section_m2);
    differential += s.length_m / (s.cross_section_m2 *
                                  ambra::models::differential_permeability(p.iron, p.mu0, h));
  }
  return {gap_reluctance / (gap_reluctance + iron_mmf(flux) / flux), gap_reluctance / differential};
}

// With the flux of the circuit above, the program's quantities are exact functions of the two
// fractions (implicit differentiation of the circuit, F = P cos α Φ²/(2 μ0 A_g), ψ = P N_p Φ):
//   k_C = k_C,ideal · s d,   k_p = k_p,ideal · s² d,   L = L_ideal · d,   F = F_ideal · s²,
// where the ideal values are the unsaturated closed forms. Both solves find Φ to a few ulps and
// the root is well conditioned (∂ log Φ/∂ log MMF = (R_gap + R_sec)/R' ≈ 1); what is left is
// the rounding of a few dozen operations, ~1e-14. 1e-10 relative leaves four orders of margin
// and is eight below the iron's share it tests (several % at bias, most of the MMF at i_max).
constexpr double kRel = 1e-10;

TEST(CliMagnetics, CentredValuesAndCapacityFollowTheCircuit) {
  const auto run = run_cli({"magnetics", kCompressorFile, "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  const ambra::models::AmbMachine machine =
      ambra::io::read_amb_machine_file(kCompressorFile).machine;
  ASSERT_EQ(machine.bearings.size(), 2u);
  ASSERT_EQ(j["bearings"].size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& b = j["bearings"][k];
    const RadialBearingAxisParameters& p = *machine.bearings[k].magnetics;
    // The closed forms are those of a horseshoe (P = 2), with N = 2 N_p its turns.
    ASSERT_EQ(p.poles_per_magnet, 2);
    const double n = 2.0 * p.turns_per_pole, c = std::cos(p.pole_angle_rad);
    const double g0 = p.nominal_gap_m, i0 = p.bias_current_a, i_max = p.max_current_a;
    const double kk = p.mu0 * n * n * p.pole_face_area_m2 * c / 4.0;
    const double kc_ideal = 4.0 * kk * i0 / (g0 * g0);
    const double kp_ideal = 4.0 * kk * i0 * i0 * c / (g0 * g0 * g0);
    const double l_ideal = p.mu0 * n * n * p.pole_face_area_m2 / (2.0 * g0);
    // i1 = i_max, i2 = 0: magnet 2 pulls nothing.
    const double capacity_ideal = kk * i_max * i_max / (g0 * g0);

    const double kc = b["centred"]["current_stiffness_n_per_a"].get<double>();
    const double kp = b["centred"]["position_stiffness_n_per_m"].get<double>();
    const double l = b["centred"]["control_inductance_h"].get<double>();
    const double capacity = b["load_capacity_n"].get<double>();
    // Iron only adds reluctance: the closed forms bound the circuit from above.
    EXPECT_LT(kc, kc_ideal);
    EXPECT_LT(kp, kp_ideal);
    EXPECT_LT(l, l_ideal);
    EXPECT_LT(capacity, capacity_ideal);

    // Centred both magnets carry i0 across g0; the iron's share explains the difference.
    const IronShare bias = iron_share(p, i0, g0);
    ASSERT_LT(bias.air_fraction, 0.99);  // the iron's share is material, not rounding
    EXPECT_NEAR(kc / (kc_ideal * bias.air_fraction * bias.differential_fraction), 1.0, kRel);
    EXPECT_NEAR(
        kp / (kp_ideal * bias.air_fraction * bias.air_fraction * bias.differential_fraction), 1.0,
        kRel);
    EXPECT_NEAR(l / (l_ideal * bias.differential_fraction), 1.0, kRel);
    EXPECT_NEAR(b["centred"]["gap_flux_density_t"].get<double>() /
                    (p.mu0 * p.turns_per_pole * i0 / g0 * bias.air_fraction),
                1.0, kRel);
    const IronShare full = iron_share(p, i_max, g0);
    EXPECT_NEAR(capacity / (capacity_ideal * full.air_fraction * full.air_fraction), 1.0, kRel);

    // The machine file's linear values beside them, as the file gives them.
    EXPECT_EQ(b["machine_file"]["kc"].get<double>(), machine.bearings[k].current_stiffness_n_per_a);
    EXPECT_EQ(b["machine_file"]["kp"].get<double>(),
              machine.bearings[k].negative_stiffness_n_per_m);
    EXPECT_EQ(b["machine_file"]["L_dyn"].get<double>(), machine.bearings[k].dynamic_inductance_h);

    // Figure 1's sweep: 3 gaps × 9 loads from 0 to 0.8 × capacity, all within the current limit.
    EXPECT_EQ(b["sweep"]["points"].size(), 27u);
    // A product of two doubles: 1 ulp.
    EXPECT_DOUBLE_EQ(b["sweep"]["gaps_m"][0].get<double>(), 0.9 * g0);
    EXPECT_DOUBLE_EQ(b["sweep"]["gaps_m"][2].get<double>(), 1.1 * g0);
    EXPECT_DOUBLE_EQ(b["sweep"]["loads_n"].back().get<double>(), 0.8 * capacity);
    const auto& s = b["spread"];
    EXPECT_EQ(s["points_used"].get<int>(), 27);
    // The largest k_C is the unloaded one at the smallest gap, both coils at i0 across 0.9 g0:
    // the closed form there times the iron's share at that gap.
    const double g_small = 0.9 * g0;
    const IronShare small = iron_share(p, i0, g_small);
    EXPECT_NEAR(s["current_stiffness_max"].get<double>() /
                    (4.0 * kk * i0 / (g_small * g_small) * small.air_fraction *
                     small.differential_fraction),
                1.0, kRel);
    const double kc_min = s["current_stiffness_min"].get<double>();
    const double kc_max = s["current_stiffness_max"].get<double>();
    const double nominal = s["current_stiffness_nominal"].get<double>();
    // Paper 000's nominal is the midpoint, and the factors are relative to it: a few roundings.
    EXPECT_NEAR(nominal / (0.5 * (kc_min + kc_max)), 1.0, 1e-15);
    EXPECT_NEAR(s["current_stiffness_factors"][0].get<double>(), kc_min / nominal, 1e-15);
    EXPECT_NEAR(s["current_stiffness_factors"][1].get<double>(), kc_max / nominal, 1e-15);
    EXPECT_EQ(s["covered_by_uncertainty"].get<bool>(),
              machine.uncertainty.gains.bearing_lower <= kc_min / nominal &&
                  machine.uncertainty.gains.bearing_upper >= kc_max / nominal);
  }
  EXPECT_EQ(j["uncertainty_bearing_gain"][0].get<double>(),
            machine.uncertainty.gains.bearing_lower);
  EXPECT_EQ(j["uncertainty_bearing_gain"][1].get<double>(),
            machine.uncertainty.gains.bearing_upper);
}

TEST(CliMagnetics, SummaryNamesTheNumbers) {
  const auto run = run_cli({"magnetics", kCompressorFile});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json_run = run_cli({"magnetics", kCompressorFile, "--json"});
  ASSERT_EQ(json_run.exit_code, 0) << json_run.err;
  const nlohmann::json j = nlohmann::json::parse(json_run.out);
  EXPECT_NE(run.out.find("bearing A"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("bearing B"), std::string::npos) << run.out;
  // The summary prints the numbers of the JSON document.
  const auto printed = [](const char* pattern, double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, pattern, v);
    return std::string(buffer);
  };
  const auto& b = j["bearings"][0];
  EXPECT_NE(run.out.find(printed("%.1f", b["centred"]["current_stiffness_n_per_a"].get<double>())),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find(printed("%.0f", b["load_capacity_n"].get<double>()) + " N\n"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find(b["spread"]["covered_by_uncertainty"].get<bool>() ? "covers it"
                                                                           : "does NOT cover it"),
            std::string::npos)
      << run.out;
}

TEST(CliMagnetics, OutWritesSummaryJsonAndFigure) {
  const fs::path dir = ambra::testing::scratch_dir() / "magnetics_out";
  fs::remove_all(dir);
  const auto run = run_cli({"magnetics", kCompressorFile, "--out", dir.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* f : {"summary.txt", "magnetics.json", "magnetics.svg"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  EXPECT_EQ(ambra::testing::read_text(dir / "summary.txt"), run.out);
  const std::string json = ambra::testing::read_text(dir / "magnetics.json");
  EXPECT_TRUE(nlohmann::json::accept(json));
  EXPECT_EQ(json.find("NaN"), std::string::npos);
  // k_C and k_p against the load, one curve per gap (the two bearings are the same design and
  // share their curves).
  const std::string svg = ambra::testing::read_text(dir / "magnetics.svg");
  EXPECT_NE(svg.find("k_C [N/A]"), std::string::npos);
  EXPECT_NE(svg.find("k_p [10^6 N/m]"), std::string::npos);
  for (const char* gap : {"g = 0.45 mm", "g = 0.5 mm", "g = 0.55 mm"}) {
    EXPECT_NE(svg.find(std::string("data-label=\"") + gap + "\""), std::string::npos) << gap;
  }
}
TEST(CliMagnetics, MachineWithoutMagneticsExitsTwo) {
  // The compressor file with both [bearings.magnetics] tables (and [touchdown]) cut out.
  std::string text = ambra::testing::read_text(kCompressorFile);
  const std::size_t a = text.find("[bearings.magnetics]");
  ASSERT_NE(a, std::string::npos);
  text.erase(a, text.find("[[bearings]]", a) - a);
  const std::size_t b = text.find("[bearings.magnetics]");
  ASSERT_NE(b, std::string::npos);
  text.erase(b, text.find("[sensors]", b) - b);
  const fs::path file = ambra::testing::scratch_dir() / "linear-only.toml";
  {
    std::ofstream out(file);
    out << text;
  }
  const auto run = run_cli({"magnetics", file.string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(run.out.empty());
  EXPECT_EQ(run.err.rfind("ambra: error: ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find("linear-only.toml"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("[bearings.magnetics]"), std::string::npos) << run.err;
  // One line.
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
  // The linear commands still read it.
  EXPECT_EQ(run_cli({"poles", file.string()}).exit_code, 0);
}

TEST(CliMagnetics, BadMagneticsExitTwoNamingTheField) {
  const auto run =
      run_cli({"magnetics", kCompressorFile, "--set", "bearings[1].magnetics.max_current_a=1"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("bearings[1].magnetics.max_current_a"), std::string::npos) << run.err;
}

}  // namespace
