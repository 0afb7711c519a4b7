#include "ambra/io/rotor_report.hpp"

#include <algorithm>
#include <sstream>
#include <string>

#include "ambra/io/json_format.hpp"
#include "ambra/io/machine_report.hpp"
#include "ambra/io/svg_plot.hpp"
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
  nlohmann::json shapes = nlohmann::json::array();
  for (const analysis::RotorModeShape& m : r.mode_shapes) {
    shapes.push_back({{"mode", m.name},
                      {"frequency_hz", json_number(m.frequency_hz)},
                      {"kept", m.kept},
                      {"deflection", json_numbers(m.deflection)}});
  }
  nlohmann::json out = {
      {"mass_kg", json_number(r.mass.mass_kg)},
      {"center_of_gravity_m", json_number(r.mass.center_of_gravity_m)},
      {"diametral_inertia_kg_m2", json_number(r.mass.diametral_inertia_kg_m2)},
      {"polar_inertia_kg_m2", json_number(r.mass.polar_inertia_kg_m2)},
      {"length_m", json_number(r.mass.length_m)},
      {"elements", r.elements},
      {"node_positions_m", json_numbers(r.node_positions_m)},
      {"free_free_bending_frequencies_hz", json_numbers(r.bending_frequencies_hz)},
      {"kept_bending_modes", r.kept_bending_modes},
      {"mode_shapes", shapes},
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
  if (r.supported_poles) out["supported_poles"] = to_json(*r.supported_poles);
  if (r.supported_campbell) out["supported_campbell"] = to_json(*r.supported_campbell);
  if (r.supported_poles || r.supported_campbell) {
    out["supported_dense_points"] = r.dense_supported_points;
  }
  return out;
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
  if (r.supported_poles) {
    const analysis::CampbellPoint& p = r.supported_poles->points.front();
    s << "\nThe full finite-element rotor on its passive supports at " << fixed(p.speed_rpm, 5)
      << " 1/min: " << (p.stable ? "every pole damped" : "NOT stable")
      << " (the poles up to --max-frequency; higher ones are not computed)\n"
      << format_pole_table(p.poles);
  }
  if (r.supported_campbell) {
    s << "\n"
      << format_campbell_summary(*r.supported_campbell, "Poles of the rotor on its supports");
  }
  if (r.dense_supported_points > 0) {
    s << "\n(" << r.dense_supported_points
      << " speed(s) by the dense eigensolve: the supports leave a rigid-body motion free, or the "
         "Arnoldi iteration did not converge)\n";
  }
  return s.str();
}

namespace {

// A vertical line across the plot at z, for a bearing, sensor or support plane.
PlotSeries plane_line(const std::string& label, double z, double height, const std::string& color,
                      const std::string& dash) {
  PlotSeries p;
  p.label = label;
  p.x = {z, z};
  p.y = {-height, height};
  p.color = color;
  p.dash_array = dash;
  return p;
}

constexpr const char* kBearingColor = "#c0392b";
constexpr const char* kSensorColor = "#2471a3";
constexpr const char* kSupportColor = "#7d6608";

void add_planes(std::vector<PlotSeries>& series, const models::RotorGeometry& g,
                const models::AmbMachine& machine, double height, bool labelled) {
  for (std::size_t j = 0; j < g.bearing_positions_m.size(); ++j) {
    const std::string name = j < machine.bearings.size() && !machine.bearings[j].name.empty()
                                 ? machine.bearings[j].name
                                 : std::to_string(j + 1);
    series.push_back(plane_line(labelled ? "bearing " + name : "", g.bearing_positions_m[j], height,
                                kBearingColor, ""));
  }
  for (std::size_t i = 0; i < g.sensor_positions_m.size(); ++i) {
    series.push_back(plane_line(labelled ? "sensor " + std::to_string(i + 1) : "",
                                g.sensor_positions_m[i], height, kSensorColor, "5,3"));
  }
  for (const models::PassiveSupport& p : g.supports) {
    series.push_back(plane_line(labelled ? "support " + p.name : "", p.position_m, height,
                                kSupportColor, "2,3"));
  }
}

}  // namespace

std::vector<ReportFile> render_rotor_figures(const analysis::RotorAnalysis& r,
                                             const models::RotorGeometry& g,
                                             const models::AmbMachine& machine) {
  std::vector<PlotPanel> panels;
  // The outline: the outer contour of the shaft sections, mirrored about the axis [mm].
  PlotPanel outline;
  PlotSeries contour;
  contour.label = "shaft (outer contour)";
  contour.fill = true;
  contour.color = "#95a5a6";
  double z = 0.0, radius = 0.0;
  std::vector<double> upper_z, upper_r;
  for (const models::ShaftSection& s : g.shaft) {
    upper_z.insert(upper_z.end(), {z, z + s.length_m});
    upper_r.insert(upper_r.end(),
                   {500.0 * s.outer_diameter_left_m, 500.0 * s.outer_diameter_right_m});
    radius = std::max({radius, 500.0 * s.outer_diameter_left_m, 500.0 * s.outer_diameter_right_m});
    z += s.length_m;
  }
  contour.x = upper_z;
  contour.y = upper_r;
  for (std::size_t k = upper_z.size(); k-- > 0;) {
    contour.x.push_back(upper_z[k]);
    contour.y.push_back(-upper_r[k]);
  }
  outline.series.push_back(contour);
  for (const models::RigidDisk& d : g.disks) {
    PlotSeries disk = plane_line("disk " + d.name, d.position_m, 1.6 * radius, "#34495e", "");
    disk.markers = true;
    outline.series.push_back(disk);
  }
  add_planes(outline.series, g, machine, 1.3 * radius, true);
  outline.options.title = "Rotor by geometry - " + machine.name;
  outline.options.x_label = "axial position z [m]";
  outline.options.y_label = "radius [mm]";
  outline.options.height_px = 260;
  panels.push_back(std::move(outline));

  std::ostringstream csv;
  csv << "z_m";
  for (const analysis::RotorModeShape& m : r.mode_shapes) csv << ',' << m.name;
  csv << '\n';
  for (std::size_t i = 0; i < r.node_positions_m.size(); ++i) {
    csv << r.node_positions_m[i];
    for (const analysis::RotorModeShape& m : r.mode_shapes) csv << ',' << m.deflection[i];
    csv << '\n';
  }

  for (std::size_t k = 0; k < r.mode_shapes.size(); ++k) {
    const analysis::RotorModeShape& m = r.mode_shapes[k];
    PlotPanel panel;
    PlotSeries shape;
    shape.label = m.name;
    shape.x = r.node_positions_m;
    shape.y = m.deflection;
    shape.color = "#1e8449";
    panel.series.push_back(shape);
    add_planes(panel.series, g, machine, 1.15, false);
    panel.options.title = m.name + ", " + fixed(m.frequency_hz) + " Hz free-free" +
                          (m.kept ? "" : " (not kept: beyond the modal rotor)");
    panel.options.x_label = "axial position z [m]";
    panel.options.y_label = "deflection w [-]";
    panel.options.y_min = -1.2;
    panel.options.y_max = 1.2;
    panel.options.height_px = 220;
    // Bottom left, where the planes' labels are not.
    double row = -1.0;
    for (const analysis::NonCollocatedMode& n : r.non_collocated) {
      if (n.mode != static_cast<int>(k)) continue;
      panel.options.annotations.push_back(
          {0.02 * r.mass.length_m, row,
           "warning: a node between sensor " + std::to_string(n.sensor + 1) + " and bearing " +
               std::to_string(n.bearing + 1) + " (non-collocated)"});
      row += 0.2;
    }
    panels.push_back(std::move(panel));
  }
  std::vector<ReportFile> files{{"rotor_modes.svg", render_stacked_plots(panels)},
                                {"rotor_modes.csv", csv.str()}};
  if (r.supported_campbell) {
    for (ReportFile& f : render_campbell_figures(*r.supported_campbell, "rotor on its supports",
                                                 "rotor_campbell")) {
      files.push_back(std::move(f));
    }
  }
  return files;
}

}  // namespace ambra::io
