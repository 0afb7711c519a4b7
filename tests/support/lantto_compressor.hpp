#pragma once

// Test-only: the compressor of paper 000 (appendix A1–A4) as read from the bundled example, so
// that every test exercises the same transcription the CLI uses.

#include <string>

#include "ambra/numerics/check.hpp"

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/models/amb_machine.hpp"
#include "ambra/models/magnetic_bearing.hpp"

namespace ambra::testing {

inline std::string lantto_compressor_path() {
  return std::string(AMBRA_SOURCE_DIR) + "/examples/lantto-compressor.toml";
}

inline models::AmbMachine lantto_compressor() {
  return io::read_amb_machine_file(lantto_compressor_path()).machine;
}

/// The magnetic circuit of the compressor's bearing A as the bundled file gives it ([bearings.
/// magnetics]; both bearings carry the same, derived from the appendix in docs/large-signal.md).
inline models::RadialBearingAxisParameters lantto_compressor_bearing_axis() {
  static const models::RadialBearingAxisParameters axis = [] {
    const models::AmbMachine machine = lantto_compressor();
    AMBRA_DEMAND(!machine.bearings.empty() && machine.bearings.front().magnetics.has_value());
    return *machine.bearings.front().magnetics;
  }();
  return axis;
}

}  // namespace ambra::testing
