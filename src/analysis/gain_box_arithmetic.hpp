#pragma once

// The arithmetic of a gain box shared by the uncertain loop, the μ sweep, the worst-case search
// and the method comparison (private to the analysis layer).

#include <cmath>
#include <stdexcept>
#include <string>

#include "ambra/models/amb_machine.hpp"

namespace ambra::analysis::internal {

inline double centre_of(double lo, double hi) { return 0.5 * (lo + hi); }

/// Half-width relative to the centre: the factor is c(1 + w δ), |δ| ≤ 1.
inline double relative_weight(double lo, double hi) { return (hi - lo) / (hi + lo); }

/// Throws std::invalid_argument unless every range is finite with 0 < lower ≤ upper.
inline void check_box(const models::GainBox& box) {
  const bool ok = std::isfinite(box.bearing_lower) && std::isfinite(box.bearing_upper) &&
                  std::isfinite(box.sensor_lower) && std::isfinite(box.sensor_upper) &&
                  box.bearing_lower > 0.0 && box.bearing_lower <= box.bearing_upper &&
                  box.sensor_lower > 0.0 && box.sensor_lower <= box.sensor_upper;
  if (!ok) {
    throw std::invalid_argument(
        "gain box: every factor range must be finite with 0 < lower ≤ upper (bearing [" +
        std::to_string(box.bearing_lower) + ", " + std::to_string(box.bearing_upper) +
        "], sensor [" + std::to_string(box.sensor_lower) + ", " + std::to_string(box.sensor_upper) +
        "])");
  }
}

inline int bearing_channels(const models::AmbMachine& m) { return 2 * m.rotor.num_bearings(); }
inline int sensor_planes(const models::AmbMachine& m) { return m.rotor.num_sensors(); }

}  // namespace ambra::analysis::internal
