#include "ambra/io/rotor_report.hpp"

#include <sstream>

#include "ambra/io/json_format.hpp"
#include "text_format.hpp"

namespace ambra::io {

using internal::fixed;

nlohmann::json to_json(const analysis::RotorAnalysis& r, const models::ModalRotor& rotor) {
  nlohmann::json non_collocated = nlohmann::json::array();
  for (const analysis::NonCollocatedMode& m : r.non_collocated) {
    non_collocated.push_back({{"mode", m.mode_name},
                              {"sensor", m.sensor},
                              {"bearing", m.bearing},
                              {"sensor_deflection", json_number(m.sensor_deflection)},
                              {"bearing_deflection", json_number(m.bearing_deflection)},
                              {"frequency_hz", json_number(m.frequency_hz)}});
  }
  nlohmann::json speeds = nlohmann::json::array();
  for (const analysis::RotorTruncationAtSpeed& s : r.truncation.speeds) {
    speeds.push_back({{"speed_rpm", json_number(s.speed_rpm)},
                      {"pole_error", json_number(s.pole_error)},
                      {"worst_pole", json_complex(s.worst_pole)},
                      {"response_error", json_number(s.response_error)},
                      {"response_error_frequency_hz", json_number(s.response_error_frequency_hz)}});
  }
  return {{"mass_kg", json_number(r.mass.mass_kg)},
          {"center_of_gravity_m", json_number(r.mass.center_of_gravity_m)},
          {"diametral_inertia_kg_m2", json_number(r.mass.diametral_inertia_kg_m2)},
          {"polar_inertia_kg_m2", json_number(r.mass.polar_inertia_kg_m2)},
          {"length_m", json_number(r.mass.length_m)},
          {"elements", r.elements},
          {"node_positions_m", json_numbers(r.node_positions_m)},
          {"free_free_bending_frequencies_hz", json_numbers(r.bending_frequencies_hz)},
          {"kept_bending_modes", r.kept_bending_modes},
          {"non_collocated_modes", non_collocated},
          {"modal_rotor",
           {{"modes", rotor.mode_names},
            {"M", json_matrix(rotor.mass)},
            {"D", json_matrix(rotor.damping)},
            {"K", json_matrix(rotor.stiffness)},
            {"G", json_matrix(rotor.gyroscopic)},
            {"Bb", json_matrix(rotor.bearing_input)},
            {"Cs", json_matrix(rotor.sensor_output)}}},
          {"truncation",
           {{"kept_modes", r.truncation.kept_modes},
            {"full_modes", r.truncation.full_modes},
            {"band_hz", json_number(r.truncation.band_hz)},
            {"speeds", speeds}}}};
}

std::string format_rotor_summary(const analysis::RotorAnalysis& r, const std::string& name) {
  std::ostringstream s;
  s << "Rotor by geometry: " << name << "\n\n";
  s << "  mass                            " << fixed(r.mass.mass_kg) << " kg\n";
  s << "  length                          " << fixed(r.mass.length_m) << " m\n";
  s << "  centre of gravity               " << fixed(r.mass.center_of_gravity_m) << " m\n";
  s << "  polar inertia                   " << fixed(r.mass.polar_inertia_kg_m2) << " kg m^2\n";
  s << "  transverse inertia (about CG)   " << fixed(r.mass.diametral_inertia_kg_m2) << " kg m^2\n";
  s << "  mesh                            " << r.elements << " Timoshenko elements, "
    << r.node_positions_m.size() << " nodes\n";
  s << "\nFree-free bending frequencies [Hz] (kept: the first " << r.kept_bending_modes << ")\n ";
  for (const double f : r.bending_frequencies_hz) s << " " << fixed(f);
  s << "\n";
  if (!r.non_collocated.empty()) {
    s << "\nWarning: kept modes seen by a sensor in antiphase with its bearing (a node between "
         "them; non-collocated control)\n";
    for (const analysis::NonCollocatedMode& m : r.non_collocated) {
      s << "  " << m.mode_name << " (" << fixed(m.frequency_hz) << " Hz): sensor " << m.sensor + 1
        << " " << fixed(m.sensor_deflection) << ", bearing " << m.bearing + 1 << " "
        << fixed(m.bearing_deflection) << "\n";
    }
  }
  s << "\nTruncation (" << r.truncation.kept_modes << " of " << r.truncation.full_modes
    << " modes; band up to " << fixed(r.truncation.band_hz) << " Hz)\n";
  for (const analysis::RotorTruncationAtSpeed& t : r.truncation.speeds) {
    s << "  at " << fixed(t.speed_rpm, 5) << " 1/min: closed-loop poles within "
      << fixed(100.0 * t.pole_error) << " %, plant within " << fixed(100.0 * t.response_error)
      << " % (worst at " << fixed(t.response_error_frequency_hz) << " Hz)\n";
  }
  return s.str();
}

}  // namespace ambra::io
