#include "ambra/io/amb_machine_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ambra/io/input_error.hpp"
#include "io/expect_input_error.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::io {
namespace {

using testing::capture_input_error;
using testing::expect_contains;
using testing::expect_located;

const std::string kExample = ambra::testing::lantto_compressor_path();

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

InputError error_with(const std::vector<std::string>& assignments) {
  return capture_input_error(
      [&] { (void)read_amb_machine_file(kExample, parse_overrides(assignments)); });
}

TEST(IoAmbMachineFile, ReadsTheAppendixOfPaper000) {
  const AmbMachineFile f = read_amb_machine_file(kExample);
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
  expect_located(e, "lantto-compressor.toml", 53, "bearings[1].kc");
}

TEST(IoAmbMachineFile, SensorGainsOfTheWrongCount) {
  const InputError e = error_with({"sensors.gains=[1.0, 1.0]"});
  expect_located(e, "lantto-compressor.toml", 60, "sensors.gains");
  expect_contains(e.what(), "4 gains");
}

TEST(IoAmbMachineFile, CouplingOfTheWrongShape) {
  const InputError e = error_with({"controller.coupling=[[1.0, 0.36, 0.0], [0.36, 1.0, 0.0]]"});
  expect_located(e, "lantto-compressor.toml", 64, "controller.coupling");
  expect_contains(e.what(), "2x2");
}

TEST(IoAmbMachineFile, DerivativeWithoutFilterIsImproper) {
  const InputError e = error_with({"controller.blocks[0].Tf=0.0"});
  expect_located(e, "lantto-compressor.toml", 73, "controller.blocks[0].Tf");
  expect_contains(e.what(), "improper");
}

TEST(IoAmbMachineFile, UnknownBlockTypeListsTheChoices) {
  const InputError e = error_with({"controller.blocks[1].type=lowpass"});
  expect_located(e, "lantto-compressor.toml", 76, "controller.blocks[1].type");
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
  EXPECT_EQ(models::block_kind_name(f.machine.controller.blocks[2].kind), "tf");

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
  std::string text = read_text_file(kExample);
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
  EXPECT_EQ(models::block_kind_name(c.blocks.back().kind), "polezero");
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
  std::string wrong = read_text_file(kExample);
  wrong.replace(wrong.find("[controller]"), 12,
                "[controller]\nsensor_transform = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]");
  const InputError shape =
      capture_input_error([&] { (void)parse_amb_machine_text(wrong, "wrong.toml"); });
  expect_contains(shape.what(), "controller.sensor_transform");
  expect_contains(shape.what(), "3");
}

}  // namespace
}  // namespace ambra::io
