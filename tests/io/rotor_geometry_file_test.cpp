#include "ambra/io/rotor_geometry_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/numerics/constants.hpp"
#include "io/expect_input_error.hpp"
#include "support/example_files.hpp"

namespace ambra::io {
namespace {

using testing::capture_input_error;
using testing::expect_contains;
using testing::expect_located;

const std::string kBeamFile = ambra::testing::kExamplesDir + "beam-compressor.toml";

std::string beam_text() {
  std::ifstream in(kBeamFile);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The 1-based line of the example that starts with `prefix`, its `occurrence`-th one.
int beam_line(const std::string& prefix, int occurrence = 1) {
  std::istringstream in(beam_text());
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.rfind(prefix, 0) == 0 && --occurrence == 0) return number;
  }
  ADD_FAILURE() << "no line starts with " << prefix;
  return -1;
}

// The example with the `occurrence`-th `from` replaced by `to`.
std::string beam_with(const std::string& from, const std::string& to, int occurrence = 1) {
  std::string text = beam_text();
  std::size_t at = text.find(from);
  while (at != std::string::npos && --occurrence > 0) at = text.find(from, at + 1);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

InputError error_in(const std::string& text) {
  return capture_input_error([&] { (void)parse_amb_machine_text(text, "beam-compressor.toml"); });
}

// The example as read: its sections, planes and reduction, and the rotor's mass against the sum
// by hand of the file's pieces (cylinders ρπd²L/4, the cone ρπL(D² + Dd + d²)/12, the added
// masses, the impeller). The finite-element model integrates every cylinder exactly and the
// cone by its stepped approximation, which misses ρπd'²Lh²/48 of it (d' its taper, h its
// elements' length: 15 mm, as sensor B's plane at 0.53 m splits the 60 mm cone into two
// 30 mm intervals of two elements each): 4.3e-4 kg, the rest to rounding.
TEST(IoRotorGeometryFile, ReadsTheBeamCompressor) {
  const AmbMachineFile f = read_amb_machine_file(kBeamFile);
  ASSERT_TRUE(f.rotor_geometry.has_value());
  const models::RotorGeometry& g = f.rotor_geometry->geometry;
  ASSERT_EQ(g.shaft.size(), 8u);
  EXPECT_EQ(g.materials.front().name, "steel");
  EXPECT_NEAR(g.materials.front().shear_modulus_pa, 211e9 / 2.6, 1e-6);
  EXPECT_EQ(g.shaft[6].outer_diameter_left_m, 0.06);
  EXPECT_EQ(g.shaft[6].outer_diameter_right_m, 0.045);
  EXPECT_EQ(g.bearing_positions_m, (std::vector<double>{0.085, 0.475}));
  EXPECT_EQ(g.sensor_positions_m, (std::vector<double>{0.03, 0.53}));
  EXPECT_NEAR(g.length_m(), 0.6, 1e-15);
  EXPECT_EQ(f.rotor_geometry->reduction.bending_modes, 2);
  const models::ModalRotor& r = f.machine.rotor;
  ASSERT_EQ(r.num_modes(), 4);
  EXPECT_EQ(r.mode_name(2), "bending 1");
  EXPECT_EQ(r.num_bearings(), 2);
  EXPECT_EQ(r.num_sensors(), 2);
  EXPECT_NEAR(r.damping(2, 2), 2.0 * 0.003 * std::sqrt(r.stiffness(2, 2)), 1e-9);

  const double pi = numerics::kPi, rho = 7810.0;
  const auto cylinder = [&](double l, double d) { return rho * pi * d * d * l / 4.0; };
  const double cone = rho * pi * 0.06 * (0.06 * 0.06 + 0.06 * 0.045 + 0.045 * 0.045) / 12.0;
  const double mass = cylinder(0.06, 0.06) + cylinder(0.05, 0.09) + cylinder(0.09, 0.09) +
                      cylinder(0.16, 0.1) + cylinder(0.09, 0.09) + cylinder(0.05, 0.09) + cone +
                      cylinder(0.04, 0.045) + 1.2 + 9.0 + 1.2 + 4.0;
  const double taper = 0.015 / 0.06, element = 0.015;
  const double stepped = mass - rho * pi * taper * taper * 0.06 * element * element / 48.0;
  const models::FiniteElementRotor fe = models::build_finite_element_rotor(g);
  EXPECT_NEAR(models::rotor_mass_properties(fe).mass_kg, stepped, 1e-12 * mass);
  // The translation mode is 1/√m at every plane (mass normalized, rigid).
  EXPECT_NEAR(std::abs(r.bearing_input(0, 0)), 1.0 / std::sqrt(stepped), 1e-12);
}

// A disk given by its dimensions: a hollow steel cylinder D = 0.2, d = 0.05, ℓ = 0.03 has
// m = ρπ(D² − d²)ℓ/4, I_p = m(D² + d²)/8, I_d = m(D² + d²)/16 + mℓ²/12.
TEST(IoRotorGeometryFile, DiskFromItsDimensions) {
  const AmbMachineFile f = parse_amb_machine_text(
      beam_with("mass_kg = 4.0\npolar_inertia_kg_m2 = 0.018\ndiametral_inertia_kg_m2 = 0.011",
                "outer_diameter_m = 0.2\ninner_diameter_m = 0.05\nlength_m = 0.03\n"
                "material = \"steel\""),
      "beam-compressor.toml");
  const models::RigidDisk& d = f.rotor_geometry->geometry.disks.at(0);
  const double m = 7810.0 * numerics::kPi * (0.04 - 0.0025) * 0.03 / 4.0;
  EXPECT_NEAR(d.mass_kg, m, 1e-12 * m);
  EXPECT_NEAR(d.polar_inertia_kg_m2, m * 0.0425 / 8.0, 1e-12 * m);
  EXPECT_NEAR(d.diametral_inertia_kg_m2, m * 0.0425 / 16.0 + m * 0.0009 / 12.0, 1e-12 * m);
}

// Each rule at its table and line.
TEST(IoRotorGeometryFile, BadGeometryIsReportedAtItsLine) {
  {  // a bore as large as the shaft
    const InputError e = error_in(beam_with("length_m = 0.06\nouter_diameter_m = 0.06\n",
                                            "length_m = 0.06\nouter_diameter_m = 0.06\n"
                                            "inner_diameter_m = 0.07\n"));
    expect_located(e, "beam-compressor.toml", beam_line("outer_diameter_m = 0.06") + 1,
                   "rotor.shaft[0].inner_diameter_m");
    expect_contains(e.what(), "smaller than the outer diameter");
  }
  {  // a material no [[materials]] table names
    const InputError e = error_in(beam_with("material = \"steel\"", "material = \"titanium\""));
    expect_located(e, "beam-compressor.toml", beam_line("material = \"steel\""),
                   "rotor.shaft[0].material");
    expect_contains(e.what(), "\"steel\"");
  }
  {  // a bearing beyond the rotor's end
    const InputError e = error_in(beam_with("position_m = 0.475", "position_m = 0.7"));
    expect_located(e, "beam-compressor.toml", beam_line("position_m = 0.475"),
                   "bearings[1].position_m");
    expect_contains(e.what(), "[0, 0.6]");
  }
  {  // G and nu both
    const InputError e = error_in(beam_with("nu = 0.3", "nu = 0.3\nG = 8e10"));
    expect_contains(e.what(), "one of them");
  }
  {  // a Poisson ratio at 0.5 (incompressible: no shear modulus)
    const InputError e = error_in(beam_with("nu = 0.3", "nu = 0.5"));
    expect_located(e, "beam-compressor.toml", beam_line("nu = 0.3"), "materials[0].nu");
  }
  {  // more bending modes than the mesh has: the 13 intervals between section ends, planes and
     // the disk split into 2+2+2+2+5+8+5+2+2+2+2+1+1 = 36 elements of at most 20 mm, 37
     // nodes, 74 degrees of freedom, two of them rigid
    const InputError e = error_in(beam_with("bending = 2", "bending = 200"));
    expect_located(e, "beam-compressor.toml", beam_line("bending = 2"), "rotor.modes.bending");
    expect_contains(e.what(), "the mesh has only 72 bending modes");
  }
  {  // a modal-form key beside model = "beam"
    const InputError e = error_in(beam_with("model = \"beam\"", "model = \"beam\"\nM = [[1.0]]"));
    expect_contains(e.what(), "rotor.M");
  }
  {  // the impeller's polar inertia above twice its diametral one
    const InputError e =
        error_in(beam_with("polar_inertia_kg_m2 = 0.018", "polar_inertia_kg_m2 = 0.03"));
    expect_located(e, "beam-compressor.toml", beam_line("polar_inertia_kg_m2 = 0.018"),
                   "rotor.disks[0].polar_inertia_kg_m2");
  }
  {  // a cone given with a cylinder's diameter too
    const InputError e = error_in(beam_with(
        "outer_diameter_left_m = 0.06", "outer_diameter_m = 0.06\nouter_diameter_left_m = 0.06"));
    expect_contains(e.what(), "not both");
  }
  {  // no sensor positions
    const InputError e = error_in(beam_with("positions_m = [0.03, 0.53]", ""));
    expect_contains(e.what(), "sensors.positions_m");
  }
  {  // a mesh of more than 1000 elements
    const InputError e =
        error_in(beam_with("max_element_length_m = 0.02", "max_element_length_m = 1e-5"));
    expect_located(e, "beam-compressor.toml", beam_line("max_element_length_m"),
                   "rotor.mesh.max_element_length_m");
  }
  {  // 1e300 kg of laminations
    const InputError e = error_in(beam_with("added_mass_kg = 9.0", "added_mass_kg = 1e300"));
    expect_located(e, "beam-compressor.toml", beam_line("added_mass_kg = 9.0"),
                   "rotor.shaft[3].added_mass_kg");
  }
}

// The supports, the stiffness diameter and the modal damping: each rule at its line.
TEST(IoRotorGeometryFile, BadSupportsStiffnessDiameterAndDampingAreReportedAtTheirLine) {
  {  // a support stiffness of 1e300 N/m
    const InputError e = error_in(beam_with("k_xx = 2e7", "k_xx = 1e300"));
    expect_located(e, "beam-compressor.toml", beam_line("k_xx = 2e7"), "rotor.supports[0].k_xx");
  }
  {  // a damping coefficient below the range's 1e-6 N*s/m (and not 0)
    const InputError e = error_in(beam_with("c_yy = 2000.0", "c_yy = 1e-12", 2));
    expect_located(e, "beam-compressor.toml", beam_line("c_yy = 2000.0", 2),
                   "rotor.supports[1].c_yy");
  }
  {  // a support beyond the rotor's end
    const InputError e = error_in(beam_with("position_m = 0.545", "position_m = 0.65"));
    expect_located(e, "beam-compressor.toml", beam_line("position_m = 0.545"),
                   "rotor.supports[1].position_m");
  }
  {  // a stiffness diameter on the cone
    const InputError e = error_in(beam_with("outer_diameter_left_m = 0.06",
                                            "outer_diameter_left_m = 0.06\n"
                                            "stiffness_diameter_m = 0.05"));
    expect_located(e, "beam-compressor.toml", beam_line("outer_diameter_left_m = 0.06") + 1,
                   "rotor.shaft[6].stiffness_diameter_m");
    expect_contains(e.what(), "cylindrical section only");
  }
  {  // a stiffness diameter inside the bore
    const InputError e =
        error_in(beam_with("length_m = 0.06\nouter_diameter_m = 0.06\n",
                           "length_m = 0.06\nouter_diameter_m = 0.06\ninner_diameter_m = 0.03\n"
                           "stiffness_diameter_m = 0.02\n"));
    expect_located(e, "beam-compressor.toml", beam_line("outer_diameter_m = 0.06") + 2,
                   "rotor.shaft[0].stiffness_diameter_m");
    expect_contains(e.what(), "must exceed the bore 0.03 m");
  }
  {  // a damping ratio above 1
    const InputError e = error_in(beam_with("damping_ratios = [0.003]", "damping_ratios = [1.5]"));
    expect_located(e, "beam-compressor.toml", beam_line("damping_ratios"),
                   "rotor.modes.damping_ratios[0]");
  }
  {  // three ratios for two kept bending modes
    const InputError e =
        error_in(beam_with("damping_ratios = [0.003]", "damping_ratios = [0.003, 0.004, 0.005]"));
    expect_located(e, "beam-compressor.toml", beam_line("damping_ratios"),
                   "rotor.modes.damping_ratios");
    expect_contains(e.what(), "3 ratios for 2 bending modes");
  }
  {  // a Poisson ratio at -1
    const InputError e = error_in(beam_with("nu = 0.3", "nu = -1.0"));
    expect_located(e, "beam-compressor.toml", beam_line("nu = 0.3"), "materials[0].nu");
  }
  {  // Rayleigh damping beside the modal ratios
    const InputError e = error_in(beam_with(
        "damping_ratios = [0.003]", "damping_ratios = [0.003]\nrayleigh_stiffness_s = 1e-6"));
    expect_located(e, "beam-compressor.toml", beam_line("damping_ratios") + 1,
                   "rotor.modes.rayleigh_stiffness_s");
    expect_contains(e.what(), "give one of them");
  }
  {  // a negative Rayleigh coefficient
    const InputError e =
        error_in(beam_with("damping_ratios = [0.003]", "rayleigh_mass_per_s = -2.0"));
    expect_located(e, "beam-compressor.toml", beam_line("damping_ratios"),
                   "rotor.modes.rayleigh_mass_per_s");
  }
}

// Rayleigh damping read from the file: D_kk = α + βω_k² on the kept bending modes.
TEST(IoRotorGeometryFile, RayleighDampingOfTheShaft) {
  const AmbMachineFile f =
      parse_amb_machine_text(beam_with("damping_ratios = [0.003]",
                                       "rayleigh_mass_per_s = 2.0\nrayleigh_stiffness_s = 4e-7"),
                             "beam-compressor.toml");
  const models::ModalRotor& r = f.machine.rotor;
  ASSERT_EQ(r.num_modes(), 4);
  for (int k = 2; k < 4; ++k) {
    const double w2 = r.stiffness(k, k);
    EXPECT_NEAR(r.damping(k, k), 2.0 + 4e-7 * w2, 1e-12 * (2.0 + 4e-7 * w2)) << k;
  }
  EXPECT_EQ(r.damping(0, 0), 0.0);
}

}  // namespace
}  // namespace ambra::io
