#pragma once

// Test-only: the radial bearing axis of paper 000's compressor (appendix: 8 poles NSNS, 100 turns
// per pole, i0 = 2 A, g0 = 0.5 mm, 10 A, 150 V) derived from the appendix's printed dimensions
// as docs/large-signal.md does, with pole width, iron path and steel; nothing is fitted to the
// paper's k_C, k_p, L_dyn or load capacity. The bundled compressor files carry these numbers;
// tests/io/amb_machine_file_test.cpp checks that they do, every other test reads the files.

#include <numbers>

#include "ambra/models/magnetic_bearing.hpp"

namespace ambra::testing {

inline models::RadialBearingAxisParameters compressor_bearing_axis_from_dimensions() {
  // Printed dimensions of paper 000's appendix; derivations in docs/large-signal.md.
  constexpr double packet_length = 50e-3;
  constexpr double rotor_radius = 74e-3 / 2.0;
  constexpr double shaft_radius = 53e-3 / 2.0;
  constexpr double gap = 0.5e-3;
  constexpr double bore_radius = rotor_radius + gap;
  constexpr double slot_radius = 150e-3 / 2.0;
  constexpr double outer_radius = 180e-3 / 2.0;
  constexpr double poles = 8.0;
  constexpr double pole_pitch_angle = 2.0 * std::numbers::pi / poles;
  constexpr double stator_yoke_thickness = outer_radius - slot_radius;
  constexpr double rotor_yoke_thickness = rotor_radius - shaft_radius;
  // A pole as wide as the stator yoke is thick: the yoke of a horseshoe carries the whole pole
  // flux, so a thinner yoke would be the bottleneck and a thicker one wasted (it also equals half
  // the pole pitch at the bore, 14.7 mm, to 2 %).
  constexpr double pole_width = stator_yoke_thickness;

  models::RadialBearingAxisParameters p;
  p.turns_per_pole = 100.0;
  p.poles_per_magnet = 2;
  p.pole_angle_rad = 0.5 * pole_pitch_angle;
  p.pole_face_area_m2 = pole_width * packet_length;
  p.nominal_gap_m = gap;
  // Mean flux lines: both pole shanks; the stator yoke arc between the two pole centres at its
  // mean radius plus the radial halves of the yoke; the same in the rotor yoke.
  const double stator_yoke_mean_radius = 0.5 * (slot_radius + outer_radius);
  const double rotor_yoke_mean_radius = 0.5 * (rotor_radius + shaft_radius);
  p.iron_path = {
      {2.0 * (slot_radius - bore_radius), pole_width * packet_length},
      {pole_pitch_angle * stator_yoke_mean_radius + stator_yoke_thickness,
       stator_yoke_thickness * packet_length},
      {pole_pitch_angle * rotor_yoke_mean_radius + rotor_yoke_thickness,
       rotor_yoke_thickness * packet_length},
  };
  // Non-oriented electrical steel M400-50A, EN 10106 minimum polarizations at 2500 and
  // 10000 A/m (1.53 and 1.73 T); the paper names no grade.
  p.iron =
      models::fit_frohlich_kennelly(p.mu0, 2500.0, 1.53 + p.mu0 * 2500.0, 10000.0, 1.73 + p.mu0 * 10000.0);
  p.bias_current_a = 2.0;
  p.max_current_a = 10.0;
  p.max_voltage_v = 150.0;
  return p;
}

}  // namespace ambra::testing
