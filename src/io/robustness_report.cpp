#include "ambra/io/robustness_report.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>

namespace ambra::io {

namespace {

std::string number(double x, int precision) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out.precision(precision);
  out << x;
  return out.str();
}

}  // namespace

std::string format_robustness_summary(const std::vector<analysis::RobustnessComparison>& results) {
  std::ostringstream out;
  for (const analysis::RobustnessComparison& r : results) {
    out << r.machine << " at " << number(r.speed_rpm, 6) << " 1/min: robustness by method\n";
    out << "  interval: independent current-stiffness factors k_i (sensors nominal); margin: "
           "factor on the file's set K_B in ["
        << number(r.full_set.bearing_lower, 4) << ", " << number(r.full_set.bearing_upper, 4)
        << "], K_S in [" << number(r.full_set.sensor_lower, 4) << ", "
        << number(r.full_set.sensor_upper, 4) << "] about its centre\n";
    out << "  method               lower     upper     margin    seconds\n";
    for (const analysis::MethodComparison& m : r.methods) {
      std::string name = m.name;
      name.resize(20, ' ');
      std::string cols[4] = {number(m.lower, 5), number(m.upper, 5), number(m.margin, 5),
                             number(m.seconds, 3)};
      out << "  " << name;
      for (std::string& c : cols) {
        c.resize(10, ' ');
        out << c;
      }
      out << (m.certified ? "" : "(search, not a guarantee)") << "\n";
    }
    const analysis::MuSweep& s = r.mu_mixed_full;
    out << "  mixed mu of the full set: peak " << number(s.peak_upper, 5) << " at "
        << number(s.peak_upper_frequency_hz, 5) << " Hz (margin " << number(s.margin, 5)
        << "); lower bound " << number(s.peak_lower, 5) << " at "
        << number(s.peak_lower_frequency_hz, 5) << " Hz";
    if (s.destabilizing.size() != 0) {
      out << ", its parameters put back give the closed-loop pole "
          << number(s.destabilizing_pole.real(), 4) << " + "
          << number(s.destabilizing_pole.imag() / (2.0 * std::numbers::pi), 6) << "·2πj 1/s";
    }
    out << "\n";
    out << "  exact worst member of the full set: largest closed-loop real part "
        << number(r.exact_full.abscissa, 5) << " 1/s\n\n";
  }
  return out.str();
}

}  // namespace ambra::io
