#pragma once

// Benchmarks: the compressor of paper 000 from examples/, read once.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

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

// n log-spaced frequencies from 1 Hz to 2 kHz in rad/s (numpy.logspace(0, log10(2000), n)).
inline std::vector<double> log_spaced_rad_s(int n) {
  std::vector<double> w(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    w[static_cast<std::size_t>(i)] =
        2.0 * std::numbers::pi * std::pow(10.0, std::log10(2000.0) * i / (n - 1));
  }
  return w;
}

}  // namespace ambra::bench
