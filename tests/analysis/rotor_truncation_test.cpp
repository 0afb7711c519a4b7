#include "ambra/analysis/rotor_truncation.hpp"

#include <gtest/gtest.h>

#include <string>

#include "ambra/io/amb_machine_file.hpp"
#include "support/example_files.hpp"

namespace ambra::analysis {
namespace {

struct BeamMachine {
  io::AmbMachineFile file;
  models::FiniteElementRotor rotor;
  models::FreeFreeModes modes;
};

BeamMachine beam_compressor(int bending) {
  const std::string path = ambra::testing::kExamplesDir + "beam-compressor.toml";
  const io::Override keep{"rotor.modes.bending", std::to_string(bending)};
  BeamMachine m{io::read_amb_machine_file(path, std::span<const io::Override>(&keep, 1)), {}, {}};
  m.rotor = models::build_finite_element_rotor(m.file.rotor_geometry->geometry);
  m.modes = models::free_free_modes(m.rotor).value();
  return m;
}

// Every mode kept: the reduced rotor is the full finite-element model in modal coordinates, so
// both machines have the same closed-loop poles and plant to rounding (1e-8: eigenvalues of
// two ~300-state closed loops whose entries span 1e-3 to 1e8, computed in different bases).
TEST(RotorTruncation, KeepingEveryModeIsExact) {
  const BeamMachine m = beam_compressor(72);
  const RotorTruncation t = check_rotor_truncation(m.file.machine, m.rotor, m.modes,
                                                   m.file.rotor_geometry->reduction, {});
  EXPECT_EQ(t.kept_modes, t.full_modes);
  ASSERT_EQ(t.speeds.size(), 2u);
  for (const RotorTruncationAtSpeed& s : t.speeds) {
    EXPECT_LT(s.pole_error, 1e-8) << s.speed_rpm;
    EXPECT_LT(s.response_error, 1e-8) << s.speed_rpm;
  }
}

// The example's truncation (two bending modes of 72) at standstill and top speed: the kept
// band's poles within a few percent of the full model's, the plant within its band; and more
// modes kept, smaller errors (the residual flexibility of the dropped modes shrinks).
TEST(RotorTruncation, TheErrorFallsAsModesAreAdded) {
  const BeamMachine two = beam_compressor(2), six = beam_compressor(6);
  const RotorTruncation t2 = check_rotor_truncation(two.file.machine, two.rotor, two.modes,
                                                    two.file.rotor_geometry->reduction, {});
  const RotorTruncation t6 = check_rotor_truncation(six.file.machine, six.rotor, six.modes,
                                                    six.file.rotor_geometry->reduction, {});
  EXPECT_EQ(t2.kept_modes, 4);
  EXPECT_EQ(t2.full_modes, 74);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GT(t2.speeds[i].pole_error, 0.0);
    EXPECT_LT(t2.speeds[i].pole_error, 0.05) << i;
    EXPECT_LT(t6.speeds[i].pole_error, t2.speeds[i].pole_error) << i;
    EXPECT_LT(t2.speeds[i].response_error, 0.5) << i;
  }
  EXPECT_GT(t6.band_hz, t2.band_hz);
}

// A mesh with more than 200 bending modes (a machine file's limit for `bending`): the check keeps
// them all (fuzz mutant 2741: `--set rotor.shaft[2].length_m=2` made 264 modes and an internal
// error).
TEST(RotorTruncation, AFineMeshKeepsEveryMode) {
  const std::string path = ambra::testing::kExamplesDir + "beam-compressor.toml";
  const io::Override longer{"rotor.shaft[2].length_m", "1.4"};  // > 200 bending modes
  const io::AmbMachineFile f =
      io::read_amb_machine_file(path, std::span<const io::Override>(&longer, 1));
  const models::FiniteElementRotor fe =
      models::build_finite_element_rotor(f.rotor_geometry->geometry);
  const models::FreeFreeModes modes = models::free_free_modes(fe).value();
  ASSERT_GT(modes.shapes.cols(), 202);
  RotorTruncationOptions options;
  options.speeds_rad_s = {0.0};
  const RotorTruncation t =
      check_rotor_truncation(f.machine, fe, modes, f.rotor_geometry->reduction, options);
  EXPECT_EQ(t.full_modes, modes.shapes.cols());
}

TEST(RotorTruncation, BadOptionsThrow) {
  RotorTruncationOptions o;
  o.frequency_points = 2;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.speeds_rad_s = {-1.0};
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::analysis
