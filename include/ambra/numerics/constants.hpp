#pragma once

// The constants every layer uses, in one place (a translation unit of the unity build holds
// several source files, so a file-local copy of each would collide).

#include <limits>
#include <numbers>

namespace ambra::numerics {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kHalfPi = std::numbers::pi / 2.0;
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Machine epsilon of double, 2⁻⁵².
inline constexpr double kEps = std::numeric_limits<double>::epsilon();
/// The smallest positive normal double.
inline constexpr double kTiny = std::numeric_limits<double>::min();

}  // namespace ambra::numerics
