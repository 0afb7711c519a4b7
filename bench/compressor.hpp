#pragma once

// Benchmarks: the compressor of paper 000 from examples/, read once.

#include <string>

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::bench {

inline const models::AmbMachine& compressor() {
  static const models::AmbMachine m =
      io::read_amb_machine_file(std::string(AMBRA_SOURCE_DIR) + "/examples/lantto-compressor.toml")
          .machine;
  return m;
}

// The two speeds of the papers' comparisons: standstill and the top speed, 50 000 1/min.
inline const double kSpeeds[] = {0.0, models::rpm_to_rad_s(50000.0)};

}  // namespace ambra::bench
