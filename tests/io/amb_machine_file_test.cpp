#include "ambra/io/amb_machine_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "ambra/io/enum_names.hpp"
#include "ambra/io/input_error.hpp"
#include "ambra/models/magnetic_bearing.hpp"
#include "io/expect_input_error.hpp"
#include "support/compressor_magnetics.hpp"
#include "support/example_files.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::io {
namespace {

using ambra::testing::kCompressorFile;

using testing::capture_input_error;
using testing::expect_contains;
using testing::expect_located;

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The 1-based line of the example that starts with `prefix`, the `occurrence`-th such line: the
// tests locate messages without counting the lines of a file that gains sections.
int example_line(const std::string& prefix, int occurrence = 1) {
  std::istringstream in(read_text_file(kCompressorFile));
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.rfind(prefix, 0) == 0 && --occurrence == 0) return number;
  }
  ADD_FAILURE() << "no line starts with " << prefix;
  return -1;
}

// The example with the first occurrence of `from` replaced by `to`.
std::string example_with(const std::string& from, const std::string& to) {
  std::string text = read_text_file(kCompressorFile);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

InputError error_in_text(const std::string& text) {
  return capture_input_error([&] { (void)parse_amb_machine_text(text, "lantto-compressor.toml"); });
}

InputError error_with(const std::vector<std::string>& assignments) {
  return capture_input_error(
      [&] { (void)read_amb_machine_file(kCompressorFile, parse_overrides(assignments)); });
}

TEST(IoAmbMachineFile, ReadsTheAppendixOfPaper000) {
  const AmbMachineFile f = read_amb_machine_file(kCompressorFile);
  const models::AmbMachine& m = f.machine;
  EXPECT_EQ(m.rotor.num_modes(), 3);
  EXPECT_EQ(m.rotor.num_bearings(), 2);
  EXPECT_EQ(m.rotor.num_sensors(), 2);
  EXPECT_DOUBLE_EQ(m.rotor.mass(0, 0), 40.7);  // A3
  EXPECT_DOUBLE_EQ(m.rotor.stiffness(2, 2), 37.5e6);
  EXPECT_DOUBLE_EQ(m.rotor.gyroscopic(1, 1), 55.0 * 1e-3);  // printed as 55 · 10⁻³
  EXPECT_DOUBLE_EQ(m.rotor.gyroscopic(1, 2), 0.86 * 1e-3);
  EXPECT_DOUBLE_EQ(m.rotor.bearing_input(2, 1), 0.17);
  EXPECT_DOUBLE_EQ(m.rotor.sensor_output(1, 1), -0.31);
  EXPECT_EQ(m.rotor.mode_name(2), "bending");
  ASSERT_EQ(m.bearings.size(), 2u);
  EXPECT_DOUBLE_EQ(m.bearings[1].current_stiffness_n_per_a, 220.0);  // A1 text
  EXPECT_DOUBLE_EQ(m.bearings[0].negative_stiffness_n_per_m, 1.3e6);
  EXPECT_DOUBLE_EQ(m.bearings[0].dynamic_inductance_h, 0.042);
  EXPECT_DOUBLE_EQ(m.bearings[0].current_feedback_v_per_a, 75.0);
  EXPECT_DOUBLE_EQ(m.controller.coupling(0, 1), 0.36);  // A4
  ASSERT_EQ(m.controller.blocks.size(), 2u);
  const auto& pid = std::get<models::PidBlock>(m.controller.blocks[0].kind);
  EXPECT_DOUBLE_EQ(pid.proportional_gain, 18300.0);
  EXPECT_DOUBLE_EQ(pid.integral_time_s, 0.15);
  EXPECT_DOUBLE_EQ(pid.derivative_gain, 40.0);
  EXPECT_DOUBLE_EQ(pid.derivative_filter_time_s, 0.0002);
  const auto& lowpass = std::get<models::LowPass2Block>(m.controller.blocks[1].kind);
  EXPECT_DOUBLE_EQ(2.0 * lowpass.damping_ratio * lowpass.natural_frequency_rad_s, 1050.0);
  // 50 000 1/min = 5235.99 rad/s inside.
  EXPECT_NEAR(m.max_speed_rad_s, 50000.0 * 3.14159265358979 / 30.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.nominal_speed_rad_s, 0.0);
}

TEST(IoAmbMachineFile, NonSymmetricMassIsRejectedAtItsLine) {
  const InputError e =
      error_with({"rotor.M=[[40.7, 1.0, 0.0], [0.0, 1.22, 0.0], [0.0, 0.0, 0.99]]"});
  expect_located(e, "lantto-compressor.toml", 16, "rotor.M");
  expect_contains(e.what(), "symmetric");
}

TEST(IoAmbMachineFile, IndefiniteMassIsRejected) {
  const InputError e =
      error_with({"rotor.M=[[40.7, 0.0, 0.0], [0.0, -1.22, 0.0], [0.0, 0.0, 0.99]]"});
  expect_located(e, "lantto-compressor.toml", 16, "rotor.M");
  expect_contains(e.what(), "positive definite");
}

TEST(IoAmbMachineFile, BearingMatrixOfTheWrongShape) {
  const InputError e = error_with({"rotor.Bb=[[1.0, 1.0], [0.26, -0.27]]"});
  expect_located(e, "lantto-compressor.toml", 34, "rotor.Bb");
  expect_contains(e.what(), "3 rows");
}

TEST(IoAmbMachineFile, NonPositiveCurrentStiffness) {
  const InputError e = error_with({"bearings[1].kc=-220.0"});
  expect_located(e, "lantto-compressor.toml", example_line("kc = ", 2), "bearings[1].kc");
}

TEST(IoAmbMachineFile, SensorGainsOfTheWrongCount) {
  const InputError e = error_with({"sensors.gains=[1.0, 1.0]"});
  expect_located(e, "lantto-compressor.toml", example_line("gains = "), "sensors.gains");
  expect_contains(e.what(), "4 gains");
}

TEST(IoAmbMachineFile, CouplingOfTheWrongShape) {
  const InputError e = error_with({"controller.coupling=[[1.0, 0.36, 0.0], [0.36, 1.0, 0.0]]"});
  expect_located(e, "lantto-compressor.toml", example_line("coupling = "), "controller.coupling");
  expect_contains(e.what(), "2x2");
}

TEST(IoAmbMachineFile, DerivativeWithoutFilterIsImproper) {
  const InputError e = error_with({"controller.blocks[0].Tf=0.0"});
  expect_located(e, "lantto-compressor.toml", example_line("Tf = "), "controller.blocks[0].Tf");
  expect_contains(e.what(), "improper");
}

TEST(IoAmbMachineFile, UnknownBlockTypeListsTheChoices) {
  const InputError e = error_with({"controller.blocks[1].type=lowpass"});
  expect_located(e, "lantto-compressor.toml", example_line("type = ", 2),
                 "controller.blocks[1].type");
  expect_contains(e.what(), "lowpass2");
}

TEST(IoAmbMachineFile, ModeNamesMustMatchTheModes) {
  const InputError e = error_with({"rotor.modes=[\"translation\", \"tilt\"]"});
  expect_located(e, "lantto-compressor.toml", 14, "rotor.modes");
}

TEST(IoAmbMachineFile, SpeedAboveTheTopSpeed) {
  const InputError e = error_with({"machine.speed_rpm=60000.0"});
  expect_contains(e.what(), "max_speed_rpm");
}

// A phase error of K_B's diagonal and real cross-coupling together are refused at the file's
// field instead of one of them being dropped (the compressor has cross-coupling 0.15); either
// alone is read.
TEST(IoAmbMachineFile, PhaseAndCrossCouplingTogetherAreRefused) {
  const InputError e = error_with({"uncertainty.bearing_phase_deg=5.0"});
  expect_contains(e.what(), "lantto-compressor.toml");
  expect_contains(e.what(), "uncertainty.bearing_phase_deg");
  expect_contains(e.what(), "bearing_cross_coupling");
  const std::vector<std::string> both = {"uncertainty.bearing_phase_deg=5.0",
                                         "uncertainty.bearing_cross_coupling=0.0"};
  const models::AmbMachine phase_only =
      read_amb_machine_file(kCompressorFile, parse_overrides(both)).machine;
  EXPECT_NEAR(phase_only.uncertainty.phase_rad, 5.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(phase_only.uncertainty.cross_coupling, 0.0);
}

TEST(IoAmbMachineFile, BlockChannelsAndOtherBlockKinds) {
  const std::string text = R"(
[machine]
name = "one mass"
max_speed_rpm = 0.0
[rotor]
M = [[1.0]]
Bb = [[1.0]]
Cs = [[1.0]]
[[bearings]]
kc = 1.0
kp = 0.0
L_dyn = 1.0
kI = 1.0
[controller]
coupling = [[1.0]]
[[controller.blocks]]
type = "leadlag"
gain = 2.0
zero_rad_s = 10.0
pole_rad_s = 100.0
[[controller.blocks]]
type = "notch"
omega_rad_s = 50.0
zeta_zero = 0.01
zeta_pole = 0.5
[[controller.blocks]]
type = "tf"
num = [1.0]
den = [0.01, 1.0]
[[controller.blocks]]
type = "ss"
A = [[-3.0]]
B = [[1.0]]
C = [[3.0]]
D = [[0.0]]
channels = [1]
)";
  const AmbMachineFile f = parse_amb_machine_text(text, "one.toml");
  ASSERT_EQ(f.machine.controller.blocks.size(), 4u);
  EXPECT_EQ(f.machine.controller.blocks[3].channels, std::vector<int>{0});
  EXPECT_STREQ(block_kind_name(f.machine.controller.blocks[2].kind), "tf");

  const InputError e = capture_input_error([&] {
    (void)parse_amb_machine_text(
        text + "[[controller.blocks]]\ntype = \"tf\"\nnum = [1.0, 0.0]\nden = [1.0]\n", "one.toml");
  });
  expect_contains(e.what(), "proper");
  const InputError c = capture_input_error([&] {
    (void)parse_amb_machine_text(
        text + "[[controller.blocks]]\ntype = \"tf\"\nnum = [1.0]\nden = [1.0]\nchannels = [2]\n",
        "one.toml");
  });
  expect_contains(c.what(), "channels");
}

// structure = "modal": the matrices come from the rigid-body modes (zero rows of K), the
// channels are named after those modes, and the blocks address the modal channels.
TEST(IoAmbMachineFile, ModalStructureAndPoleZeroPair) {
  std::string text = read_text_file(kCompressorFile);
  const std::size_t at = text.find("coupling = [[1.0, 0.36],");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find("\n", text.find("[0.36, 1.0]]", at)) - at, "structure = \"modal\"");
  text += R"(
[[controller.blocks]]
type = "polezero"
zero_rad_s = 6300.0
zeta_zero = 0.05
pole_rad_s = 5600.0
zeta_pole = 0.2
channels = [2]
)";
  const AmbMachineFile f = parse_amb_machine_text(text, "modal.toml");
  const models::CrossCoupledController& c = f.machine.controller;
  EXPECT_EQ(c.channel_names, (std::vector<std::string>{"translation", "tilt"}));
  const models::ModalStructure expected =
      models::modal_structure(f.machine.rotor, models::rigid_body_modes(f.machine.rotor));
  EXPECT_EQ(c.sensor_transform, expected.sensor_transform);
  EXPECT_EQ(c.coupling, expected.coupling);
  EXPECT_STREQ(block_kind_name(c.blocks.back().kind), "polezero");
  EXPECT_EQ(c.blocks.back().channels, std::vector<int>{1});
  // Unit DC gain, and the pair's ratio (ω_p/ω_z)² at high frequency.
  const lti::RationalFunction pz = models::block_transfer_function(c.blocks.back().kind);
  EXPECT_NEAR(std::abs(pz.evaluate({0.0, 0.0})), 1.0, 1e-15);
  EXPECT_NEAR(std::abs(pz.evaluate({0.0, 1e9})), (5600.0 / 6300.0) * (5600.0 / 6300.0), 1e-9);

  const InputError both = capture_input_error([&] {
    (void)parse_amb_machine_text(
        std::string(text).replace(text.find("structure = \"modal\""), 20,
                                  "structure = \"modal\"\ncoupling = [[1.0, 0.0], [0.0, 1.0]]"),
        "modal.toml");
  });
  expect_contains(both.what(), "coupling");
  expect_contains(both.what(), "computed from rotor.Bb");
  const InputError channel = capture_input_error([&] {
    (void)parse_amb_machine_text(text +
                                     "[[controller.blocks]]\ntype = \"lowpass2\"\n"
                                     "omega_rad_s = 1.0\nzeta = 1.0\nchannels = [3]\n",
                                 "modal.toml");
  });
  expect_contains(channel.what(), "controller-channel numbers 1..2");
  // An explicit sensor transform must be n_c×n_s (here 2 sensor planes): one of 2×3 is refused
  // at its field, for its shape (not as an unknown key).
  std::string wrong = read_text_file(kCompressorFile);
  wrong.replace(wrong.find("[controller]"), 12,
                "[controller]\nsensor_transform = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]");
  const InputError shape =
      capture_input_error([&] { (void)parse_amb_machine_text(wrong, "wrong.toml"); });
  expect_contains(shape.what(), "controller.sensor_transform");
  expect_contains(shape.what(), "3");
}

TEST(IoAmbMachineFile, EveryNumberHasAPhysicalRange) {
  // Values no machine has, each refused at its field with the range it must lie in.
  const struct {
    const char* assignment;
    const char* field;
    const char* range;
  } cases[] = {
      {"bearings[0].kc=1e300", "bearings[0].kc", "must be in [0.001, 1e+07] [N/A]"},
      {"bearings[1].kI=1e-300", "bearings[1].kI", "must be in [1e-06, 1e+06] [V/A]"},
      {"bearings[0].kp=5e-324", "bearings[0].kp", "must be 0 or in [0.001, 1e+12] [N/m]"},
      {"bearings[0].L_dyn=1e308", "bearings[0].L_dyn", "[1e-09, 1000] [H]"},
      {"controller.blocks[0].kp=1e308", "controller.blocks[0].kp",
       "must be 0 or have a magnitude in [1e-06, 1e+09] [A/m]"},
      {"controller.blocks[0].Ti=1e-300", "controller.blocks[0].Ti",
       "must be 0 or in [1e-12, 1e+06] [s]"},
      {"controller.blocks[0].kd=-1e300", "controller.blocks[0].kd", "[1e-12, 1e+06]"},
      {"controller.blocks[1].omega_rad_s=1e300", "controller.blocks[1].omega_rad_s",
       "[0.001, 1e+09] [rad/s]"},
      {"controller.blocks[1].zeta=5e-324", "controller.blocks[1].zeta", "[1e-06, 1000]"},
      {"controller.coupling[0][1]=1e300", "controller.coupling[0][1]", "[1e-09, 1e+09]"},
      {"rotor.M[0][0]=1e300", "rotor.M[0][0]", "[1e-12, 1e+09] [modal kg]"},
      {"rotor.K[2][2]=1e300", "rotor.K[2][2]", "[1e-12, 1e+15] [N/m]"},
      {"rotor.Bb[0][0]=1e-300", "rotor.Bb[0][0]", "[1e-09, 1e+09]"},
      {"rotor.G_scale=1e-300", "rotor.G_scale", "[1e-12, 1e+12]"},
      {"machine.max_speed_rpm=1e300", "machine.max_speed_rpm", "[0, 1e+07] [1/min]"},
      {"sensors.gains[0]=1e300", "sensors.gains[0]", "[1e-06, 1e+06]"},
      {"bearings[0].magnetics.nominal_gap_m=5e-324", "bearings[0].magnetics.nominal_gap_m",
       "[1e-06, 1] [m]"},
      {"bearings[0].magnetics.pole_face_area_m2=1e308", "bearings[0].magnetics.pole_face_area_m2",
       "[1e-10, 10] [m^2]"},
      {"touchdown.contact_stiffness_n_per_m=1e300", "touchdown.contact_stiffness_n_per_m",
       "[1, 1e+13] [N/m]"},
      {"uncertainty.performance_radius=1e-300", "uncertainty.performance_radius", "[1e-06, 1000]"},
      {"uncertainty.bearing_gain=[1e-300, 1.5]", "uncertainty.bearing_gain[0]", "[1e-06, 1e+06]"},
  };
  for (const auto& c : cases) {
    const InputError e = error_with({c.assignment});
    EXPECT_EQ(e.field(), c.field) << c.assignment << ": " << e.what();
    expect_contains(e.what(), c.range);
  }
}

TEST(IoAmbMachineFile, TransferFunctionCoefficientsHaveAWindow) {
  const std::string block =
      "\n[[controller.blocks]]\ntype = \"tf\"\nnum = [1.0]\nden = [1e-320, 1.0]\n";
  const InputError subnormal =
      error_in_text(example_with("[uncertainty]", block + "\n[uncertainty]"));
  EXPECT_EQ(subnormal.field(), "controller.blocks[2].den[0]") << subnormal.what();
  expect_contains(subnormal.what(), "must be 0 or have a magnitude in [1e-150, 1e+150]");
  const std::string ss =
      "\n[[controller.blocks]]\ntype = \"ss\"\nA = [[-1.0]]\nB = [[1e300]]\nC = [[1.0]]\n"
      "D = [[0.0]]\n";
  const InputError huge = error_in_text(example_with("[uncertainty]", ss + "\n[uncertainty]"));
  EXPECT_EQ(huge.field(), "controller.blocks[2].B[0][0]") << huge.what();
}

TEST(IoAmbMachineFile, BearingAndSensorMatricesNeedFullRank) {
  const InputError bb = error_with({"rotor.Bb=[[0, 0], [0, 0], [0, 0]]"});
  expect_located(bb, "lantto-compressor.toml", example_line("Bb = "), "rotor.Bb");
  expect_contains(bb.what(), "has rank 0 < required 2");
  const InputError cs = error_with({"rotor.Cs=[[0, 0, 0], [0, 0, 0]]"});
  expect_located(cs, "lantto-compressor.toml", example_line("Cs = "), "rotor.Cs");
  expect_contains(cs.what(), "has rank 0 < required 2");
  // Two sensor planes that see the same combination of modes cannot be told apart.
  const InputError same = error_with({"rotor.Cs=[[1.0, 0.3, 0.25], [1.0, 0.3, 0.25]]"});
  expect_contains(same.what(), "rotor.Cs");
  expect_contains(same.what(), "has rank 1 < required 2");
}

TEST(IoAmbMachineFile, ModalControllerNeedsIndependentRigidBodyColumns) {
  // The rigid-body columns (translation, tilt) of Cs are dependent, the whole Cs is not: the
  // modal controller's T_S = inverse of those columns does not exist.
  std::string text = read_text_file(kCompressorFile);
  const std::size_t at = text.find("coupling = [[1.0, 0.36],");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find("\n", text.find("[0.36, 1.0]]", at)) - at, "structure = \"modal\"");
  const std::size_t cs = text.find("Cs = [[1.0, 0.30, 0.25],");
  ASSERT_NE(cs, std::string::npos);
  text.replace(text.find("[1.0, -0.31, 0.27]]", cs), 19, "[1.0, 0.30, 0.27]]");
  const InputError e = error_in_text(text);
  EXPECT_EQ(e.field(), "rotor.Cs") << e.what();
  expect_contains(e.what(), "rigid-body columns have rank 1 < required 2");
}

// [bearings.magnetics] of both bearings is the axis derived from the appendix's dimensions in
// docs/large-signal.md: the geometry bit for bit (the file writes the derived numbers in
// shortest round-trip form), the iron law fitted through the same two points to 1e-12.
void expect_compressor_axis(const models::RadialBearingAxisParameters& p) {
  const models::RadialBearingAxisParameters want =
      ambra::testing::compressor_bearing_axis_from_dimensions();
  EXPECT_EQ(p.mu0, want.mu0);
  EXPECT_EQ(p.turns_per_pole, want.turns_per_pole);
  EXPECT_EQ(p.poles_per_magnet, want.poles_per_magnet);
  EXPECT_EQ(p.pole_angle_rad, want.pole_angle_rad);
  EXPECT_EQ(p.pole_face_area_m2, want.pole_face_area_m2);
  EXPECT_EQ(p.nominal_gap_m, want.nominal_gap_m);
  ASSERT_EQ(p.iron_path.size(), want.iron_path.size());
  for (std::size_t k = 0; k < want.iron_path.size(); ++k) {
    EXPECT_EQ(p.iron_path[k].length_m, want.iron_path[k].length_m) << k;
    EXPECT_EQ(p.iron_path[k].cross_section_m2, want.iron_path[k].cross_section_m2) << k;
  }
  EXPECT_NEAR(p.iron.saturation_polarization_t / want.iron.saturation_polarization_t, 1.0, 1e-12);
  EXPECT_NEAR(p.iron.knee_field_a_per_m / want.iron.knee_field_a_per_m, 1.0, 1e-12);
  EXPECT_EQ(p.bias_current_a, want.bias_current_a);
  EXPECT_EQ(p.max_current_a, want.max_current_a);
  EXPECT_EQ(p.max_voltage_v, want.max_voltage_v);
  EXPECT_EQ(p.coil_resistance_ohm, want.coil_resistance_ohm);
}

TEST(IoAmbMachineFile, CompressorMagneticsAreTheDerivedAxis) {
  for (const std::string& path :
       {kCompressorFile,
        std::string(AMBRA_SOURCE_DIR) + "/examples/lantto-compressor-redesign.toml"}) {
    SCOPED_TRACE(path);
    const models::AmbMachine m = read_amb_machine_file(path).machine;
    ASSERT_EQ(m.bearings.size(), 2u);
    for (const models::RadialBearing& b : m.bearings) {
      ASSERT_TRUE(b.magnetics.has_value()) << b.name;
      expect_compressor_axis(*b.magnetics);
    }
    ASSERT_TRUE(m.touchdown.has_value());
    EXPECT_EQ(m.touchdown->clearance_m, 0.25e-3);
    EXPECT_EQ(m.touchdown->contact_stiffness_n_per_m, 2e7);
    EXPECT_EQ(m.touchdown->contact_damping_n_s_per_m, 2000.0);
  }
}

// The other iron form, the defaults, and a machine without either table.
TEST(IoAmbMachineFile, MagneticsDefaultsAndTheDirectIronLaw) {
  const auto replace_first = [](std::string& text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  std::string text = read_text_file(kCompressorFile);
  replace_first(text, "poles_per_magnet = 2 ", "# ");
  replace_first(text, "coil_resistance_ohm = 0.0", "mu0 = 1.2566e-6");
  replace_first(text,
                "iron = { fit = [[2500.0, 1.5331415926535898], [10000.0, 1.7425663706143593]] }",
                "iron = { saturation_polarization_t = 1.8, knee_field_a_per_m = 450.0 }");
  replace_first(text, "contact_damping_n_s_per_m = 2000.0", "");
  const models::AmbMachine m = parse_amb_machine_text(text, "defaults.toml").machine;
  const models::RadialBearingAxisParameters& p = *m.bearings[0].magnetics;
  EXPECT_EQ(p.poles_per_magnet, 2);
  EXPECT_EQ(p.coil_resistance_ohm, 0.0);
  EXPECT_EQ(p.mu0, 1.2566e-6);
  EXPECT_EQ(p.iron.saturation_polarization_t, 1.8);
  EXPECT_EQ(p.iron.knee_field_a_per_m, 450.0);
  EXPECT_EQ(m.touchdown->contact_damping_n_s_per_m, 0.0);
  // Bearing B keeps the default mu0.
  EXPECT_EQ(m.bearings[1].magnetics->mu0, 4e-7 * 3.14159265358979323846);

  // Without [bearings.magnetics] and [touchdown] the bearings are linear only.
  std::string linear = read_text_file(kCompressorFile);
  const std::size_t a = linear.find("[bearings.magnetics]");
  linear.erase(a, linear.find("[[bearings]]", a) - a);
  const std::size_t b = linear.find("[bearings.magnetics]");
  linear.erase(b, linear.find("[sensors]", b) - b);
  const models::AmbMachine plain = parse_amb_machine_text(linear, "linear.toml").machine;
  EXPECT_FALSE(plain.bearings[0].magnetics.has_value());
  EXPECT_FALSE(plain.bearings[1].magnetics.has_value());
  EXPECT_FALSE(plain.touchdown.has_value());
}

TEST(IoAmbMachineFile, MagneticsNeedTheirKeys) {
  const InputError e = error_in_text(example_with("turns_per_pole = 100", ""));
  expect_located(e, "lantto-compressor.toml", example_line("[bearings.magnetics]"),
                 "bearings[0].magnetics.turns_per_pole");
  expect_contains(e.what(), "missing");

  const InputError iron = error_in_text(
      example_with("iron = { fit = [[2500.0, 1.5331415926535898], [10000.0, 1.7425663706143593]] }",
                   "iron = { }"));
  expect_located(iron, "lantto-compressor.toml", example_line("iron = "),
                 "bearings[0].magnetics.iron");
  expect_contains(iron.what(), "saturation_polarization_t");
}

TEST(IoAmbMachineFile, OddPolesPerMagnetAreRefused) {
  const InputError e = error_with({"bearings[1].magnetics.poles_per_magnet=3"});
  expect_located(e, "lantto-compressor.toml", example_line("poles_per_magnet = ", 2),
                 "bearings[1].magnetics.poles_per_magnet");
  expect_contains(e.what(), "even");
}

TEST(IoAmbMachineFile, IronIsEitherFittedOrGiven) {
  const InputError e = error_in_text(
      example_with("iron = { fit = ", "iron = { saturation_polarization_t = 1.8, fit = "));
  expect_located(e, "lantto-compressor.toml", example_line("iron = "),
                 "bearings[0].magnetics.iron.fit");
  expect_contains(e.what(), "not both");
  // Two points that do not saturate: J1/H1 < J2/H2.
  const InputError fit =
      error_with({"bearings[0].magnetics.iron.fit=[[2500.0, 1.0], [10000.0, 5.0]]"});
  expect_located(fit, "lantto-compressor.toml", example_line("iron = "),
                 "bearings[0].magnetics.iron.fit");
  expect_contains(fit.what(), "saturating");
}

TEST(IoAmbMachineFile, IronPathNeedsASegment) {
  const InputError e = error_with({"bearings[0].magnetics.iron_path=[]"});
  expect_located(e, "lantto-compressor.toml", example_line("iron_path = "),
                 "bearings[0].magnetics.iron_path");
  expect_contains(e.what(), "at least one segment");
  const InputError length = error_with({"bearings[1].magnetics.iron_path[2].length_m=0"});
  expect_located(length, "lantto-compressor.toml", example_line("  { length_m = 0.0354", 2),
                 "bearings[1].magnetics.iron_path[2].length_m");
}

// A rule of validate() (i_max > i0) reaches the file as the field of the machine file.
TEST(IoAmbMachineFile, MagneticsValidationNamesTheFileField) {
  const InputError e = error_with({"bearings[1].magnetics.max_current_a=1.5"});
  expect_located(e, "lantto-compressor.toml", example_line("max_current_a = ", 2),
                 "bearings[1].magnetics.max_current_a");
  expect_contains(e.what(), "bias_current_a");
  const InputError angle = error_with({"bearings[0].magnetics.pole_angle_deg=90"});
  expect_located(angle, "lantto-compressor.toml", example_line("pole_angle_deg = "),
                 "bearings[0].magnetics.pole_angle_deg");
}

TEST(IoAmbMachineFile, TouchdownClearanceBelowTheMagneticGap) {
  for (const char* clearance : {"0.5e-3", "0.6e-3"}) {
    const InputError e = error_with({std::string("touchdown.clearance_m=") + clearance});
    expect_located(e, "lantto-compressor.toml", example_line("clearance_m = "),
                   "touchdown.clearance_m");
    expect_contains(e.what(), "nominal_gap_m");
    expect_contains(e.what(), "touch down");
  }
  // The smallest gap of all bearings counts: bearing B's, here.
  const InputError b = error_with({"bearings[1].magnetics.nominal_gap_m=0.2e-3"});
  expect_located(b, "lantto-compressor.toml", example_line("clearance_m = "),
                 "touchdown.clearance_m");
  expect_contains(b.what(), "bearings[1].magnetics.nominal_gap_m");
}

TEST(IoAmbMachineFile, TouchdownDampingIsNotNegative) {
  const InputError e = error_with({"touchdown.contact_damping_n_s_per_m=-1"});
  expect_located(e, "lantto-compressor.toml", example_line("contact_damping_n_s_per_m = "),
                 "touchdown.contact_damping_n_s_per_m");
  const InputError k = error_with({"touchdown.contact_stiffness_n_per_m=0"});
  expect_located(k, "lantto-compressor.toml", example_line("contact_stiffness_n_per_m = "),
                 "touchdown.contact_stiffness_n_per_m");
}

TEST(IoAmbMachineFile, UnknownMagneticsAndTouchdownKeys) {
  const InputError e = error_in_text(
      example_with("turns_per_pole = 100", "turns_per_pole = 100\nturn_per_pole = 1"));
  expect_located(e, "lantto-compressor.toml", example_line("turns_per_pole = ") + 1,
                 "bearings[0].magnetics.turn_per_pole");
  expect_contains(e.what(), "unknown key");
  expect_contains(e.what(), "did you mean 'turns_per_pole'");
  const InputError segment = error_in_text(
      example_with("{ length_m = 0.075, cross_section_m2 = 7.5e-4 }",
                   "{ length_m = 0.075, cross_section_m2 = 7.5e-4, width_m = 0.015 }"));
  expect_located(segment, "lantto-compressor.toml", example_line("  { length_m = 0.075"),
                 "bearings[0].magnetics.iron_path[0].width_m");
  const InputError touchdown =
      error_in_text(example_with("clearance_m = 0.25e-3", "clearance_m = 0.25e-3\nfriction = 0.1"));
  expect_located(touchdown, "lantto-compressor.toml", example_line("clearance_m = ") + 1,
                 "touchdown.friction");
}

// validate_machine() on a machine built in code: validate()'s field becomes the machine-file
// field under bearings[j].magnetics (the angle in degrees), and the touchdown rules hold.
TEST(IoAmbMachineFile, ValidateMachineNamesMagneticsAndTouchdownFields) {
  const models::AmbMachine good = read_amb_machine_file(kCompressorFile).machine;
  EXPECT_NO_THROW(models::validate_machine(good));
  const auto field_of = [](const models::AmbMachine& m) {
    try {
      models::validate_machine(m);
    } catch (const models::MachineFieldError& e) {
      return e.field();
    }
    return std::string("(none)");
  };
  models::AmbMachine m = good;
  m.bearings[1].magnetics->iron_path[0].length_m = 0.0;
  EXPECT_EQ(field_of(m), "bearings[1].magnetics.iron_path[0].length_m");
  m = good;
  m.bearings[0].magnetics->pole_angle_rad = 2.0;
  EXPECT_EQ(field_of(m), "bearings[0].magnetics.pole_angle_deg");
  m = good;
  m.bearings[0].magnetics->coil_resistance_ohm = -1.0;
  EXPECT_EQ(field_of(m), "bearings[0].magnetics.coil_resistance_ohm");
  m = good;
  m.bearings[0].magnetics->poles_per_magnet = 3;
  EXPECT_EQ(field_of(m), "bearings[0].magnetics.poles_per_magnet");
  m = good;
  m.bearings[0].magnetics->iron.knee_field_a_per_m = std::nan("");
  EXPECT_EQ(field_of(m), "bearings[0].magnetics.iron.knee_field_a_per_m");
  m = good;
  m.bearings[0].magnetics->iron_path.clear();
  EXPECT_EQ(field_of(m), "bearings[0].magnetics.iron_path");
  m = good;
  m.touchdown->contact_damping_n_s_per_m = -1.0;
  EXPECT_EQ(field_of(m), "touchdown.contact_damping_n_s_per_m");
  m = good;
  m.touchdown->clearance_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(field_of(m), "touchdown.clearance_m");
  m = good;
  m.touchdown->clearance_m = 0.5e-3;
  EXPECT_EQ(field_of(m), "touchdown.clearance_m");
  // Without magnetics there is no gap to stay below; without a touchdown table nothing to check.
  m.bearings[0].magnetics.reset();
  m.bearings[1].magnetics.reset();
  EXPECT_EQ(field_of(m), "(none)");
  m = good;
  m.touchdown.reset();
  EXPECT_EQ(field_of(m), "(none)");
}

}  // namespace
}  // namespace ambra::io
