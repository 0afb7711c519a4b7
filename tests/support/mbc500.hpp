#pragma once

// Test-only: the MBC500 bearing of paper 003, Table 2 (SI units), as the tests' common input.

#include "ambra/models/levitation_bearing.hpp"

namespace ambra::testing {

inline models::LevitationBearingParameters mbc500() {
  models::LevitationBearingParameters p;
  p.turns = 220;
  p.gap_area_m2 = 4.84e-5;
  p.mass_kg = 0.1315;
  p.nominal_gap_m = 4.0e-4;
  p.resistance_ohm = 2.2;
  p.bias_current_a = 0.5;
  return p;
}

}  // namespace ambra::testing
