#pragma once

// Test-only: the compressor of paper 000 (appendix A1–A4) as read from the bundled example, so
// that every test exercises the same transcription the CLI uses.

#include <string>

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::testing {

inline std::string lantto_compressor_path() {
  return std::string(AMBRA_SOURCE_DIR) + "/examples/lantto-compressor.toml";
}

inline models::AmbMachine lantto_compressor() {
  return io::read_amb_machine_file(lantto_compressor_path()).machine;
}

}  // namespace ambra::testing
