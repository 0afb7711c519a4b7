#pragma once

// Internal: the checks the bearing parameter structs' validate() share, with one message format
// ("NAME = VALUE: must be ..."). Names are const char* so that a passing check allocates nothing.

#include <cmath>
#include <stdexcept>
#include <string>

namespace ambra::models::detail {

inline void require_finite(double v, const char* name) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(std::string(name) + " = " + std::to_string(v) + ": must be finite");
  }
}

inline void require_positive(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw std::invalid_argument(std::string(name) + " = " + std::to_string(v) +
                                ": must be finite and > 0");
  }
}

}  // namespace ambra::models::detail
