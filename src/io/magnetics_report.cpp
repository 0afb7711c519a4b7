#include "ambra/io/magnetics_report.hpp"

#include <cstdio>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "ambra/io/enum_names.hpp"
#include "ambra/io/svg_plot.hpp"

namespace ambra::io {

namespace {

std::string format(const char* pattern, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, a);
  return buffer;
}

double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

// Two bearings of the same design give the same sweep, point by point; their curves are drawn
// once.
bool same_sweep(const analysis::BearingMagnetics& a, const analysis::BearingMagnetics& b) {
  if (a.sweep.size() != b.sweep.size()) return false;
  for (std::size_t k = 0; k < a.sweep.size(); ++k) {
    const models::StaticOperatingPoint& p = a.sweep[k].operating_point;
    const models::StaticOperatingPoint& q = b.sweep[k].operating_point;
    if (a.sweep[k].gap_m != b.sweep[k].gap_m || p.load_n != q.load_n ||
        p.state.current_stiffness_n_per_a != q.state.current_stiffness_n_per_a ||
        p.state.position_stiffness_n_per_m != q.state.position_stiffness_n_per_m) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::string format_magnetics_summary(const analysis::BearingMagneticsResult& result) {
  std::string s = "ambra magnetics: " + result.machine_name + "\n";
  s += "Nonlinear magnetic circuit of each bearing axis (docs/large-signal.md); x and y alike.\n";
  for (const analysis::BearingMagnetics& r : result.bearings) {
    const models::RadialBearingAxisParameters& p = *r.bearing.magnetics;
    s += "\nbearing " + r.name + ": " + format("%.0f", p.turns_per_pole) + " turns/pole, " +
         std::to_string(p.poles_per_magnet) + " poles/magnet at " +
         format("%.4g", degrees(p.pole_angle_rad)) + " deg, A_g " +
         format("%.4g", p.pole_face_area_m2 * 1e4) + " cm^2, g0 " +
         format("%.4g", p.nominal_gap_m * 1e3) + " mm, i0 " + format("%.4g", p.bias_current_a) +
         " A, i_max " + format("%.4g", p.max_current_a) + " A, U_max " +
         format("%.4g", p.max_voltage_v) + " V\n";
    s += "  centred (i_c = 0, x = 0)   circuit      machine file\n";
    s += "    k_C   [N/A]           " + format("%10.1f", r.centred.current_stiffness_n_per_a) +
         "   " + format("%10.1f", r.bearing.current_stiffness_n_per_a) + "\n";
    s += "    k_p   [N/m]           " + format("%10.4g", r.centred.position_stiffness_n_per_m) +
         "   " + format("%10.4g", r.bearing.negative_stiffness_n_per_m) + "\n";
    s += "    L_dyn [mH]            " + format("%10.1f", r.centred.control_inductance_h * 1e3) +
         "   " + format("%10.1f", r.bearing.dynamic_inductance_h * 1e3) + "\n";
    s += "    gap flux density " + format("%.3f", r.centred.magnet1.flux.gap_flux_density_t) +
         " T, peak in the iron " + format("%.3f", r.centred.magnet1.flux.peak_iron_flux_density_t) +
         " T; current slew U_max/L_dyn " +
         format("%.0f", p.max_voltage_v / r.centred.control_inductance_h) + " A/s\n";
    s += "  load capacity (i1 = i_max, i2 = 0, centred): " + format("%.0f", r.load_capacity_n) +
         " N\n";
    const models::ParameterSpread& sp = r.spread;
    std::string gaps;
    for (const double g : r.gaps_m) gaps += (gaps.empty() ? "" : ", ") + format("%.4g", g * 1e3);
    s += "  sweep (paper 000 Figure 1): gaps " + gaps + " mm x " +
         std::to_string(r.loads_n.size()) + " loads 0.." + format("%.0f", r.loads_n.back()) +
         " N (" + format("%.3g", result.options.max_load_fraction) +
         " x capacity), rotor centred; " + std::to_string(sp.points_used) + " of " +
         std::to_string(r.sweep.size()) + " points within the current limit\n";
    s += "    k_C   " + format("%.1f", sp.current_stiffness_min) + " .. " +
         format("%.1f", sp.current_stiffness_max) +
         " N/A, nominal (min + max)/2 = " + format("%.1f", sp.current_stiffness_nominal) + " N/A\n";
    s += "    k_p   " + format("%.3g", sp.position_stiffness_min) + " .. " +
         format("%.3g", sp.position_stiffness_max) + " N/m, " +
         format("%.3g", sp.position_stiffness_at_min_current_stiffness) +
         " N/m at the smallest k_C\n";
    s += "    L_dyn " + format("%.1f", sp.inductance_min_h * 1e3) + " .. " +
         format("%.1f", sp.inductance_max_h * 1e3) + " mH\n";
    s += "    k_C spread [" + format("%.2f", r.current_stiffness_factor_lower) + ", " +
         format("%.2f", r.current_stiffness_factor_upper) +
         "] x nominal; the file's uncertainty bearing_gain [" +
         format("%.2f", result.uncertainty_gain_lower) + ", " +
         format("%.2f", result.uncertainty_gain_upper) + "] " +
         (r.covered_by_uncertainty ? "covers it" : "does NOT cover it") + "\n";
  }
  return s;
}

nlohmann::json to_json(const analysis::BearingMagneticsResult& result) {
  nlohmann::json j;
  j["name"] = result.machine_name;
  j["gap_factors"] = result.options.gap_factors;
  j["max_load_fraction_of_capacity"] = result.options.max_load_fraction;
  j["uncertainty_bearing_gain"] = {result.uncertainty_gain_lower, result.uncertainty_gain_upper};
  j["bearings"] = nlohmann::json::array();
  for (const analysis::BearingMagnetics& r : result.bearings) {
    const models::RadialBearingAxisParameters& p = *r.bearing.magnetics;
    nlohmann::json b;
    b["index"] = r.index;
    b["name"] = r.name;
    nlohmann::json segments = nlohmann::json::array();
    for (const models::IronSegment& s : p.iron_path) {
      segments.push_back({{"length_m", s.length_m}, {"cross_section_m2", s.cross_section_m2}});
    }
    b["magnetics"] = {{"mu0", p.mu0},
                      {"turns_per_pole", p.turns_per_pole},
                      {"poles_per_magnet", p.poles_per_magnet},
                      {"pole_angle_deg", degrees(p.pole_angle_rad)},
                      {"pole_face_area_m2", p.pole_face_area_m2},
                      {"nominal_gap_m", p.nominal_gap_m},
                      {"bias_current_a", p.bias_current_a},
                      {"max_current_a", p.max_current_a},
                      {"max_voltage_v", p.max_voltage_v},
                      {"coil_resistance_ohm", p.coil_resistance_ohm},
                      {"iron",
                       {{"saturation_polarization_t", p.iron.saturation_polarization_t},
                        {"knee_field_a_per_m", p.iron.knee_field_a_per_m}}},
                      {"iron_path", segments}};
    b["centred"] = {{"current_stiffness_n_per_a", r.centred.current_stiffness_n_per_a},
                    {"position_stiffness_n_per_m", r.centred.position_stiffness_n_per_m},
                    {"control_inductance_h", r.centred.control_inductance_h},
                    {"gap_flux_density_t", r.centred.magnet1.flux.gap_flux_density_t},
                    {"peak_iron_flux_density_t", r.centred.magnet1.flux.peak_iron_flux_density_t},
                    {"current_slew_a_per_s", p.max_voltage_v / r.centred.control_inductance_h}};
    b["machine_file"] = {{"kc", r.bearing.current_stiffness_n_per_a},
                         {"kp", r.bearing.negative_stiffness_n_per_m},
                         {"L_dyn", r.bearing.dynamic_inductance_h}};
    b["load_capacity_n"] = r.load_capacity_n;
    nlohmann::json points = nlohmann::json::array();
    for (const models::SpreadPoint& pt : r.sweep) {
      const models::AxisState& a = pt.operating_point.state;
      points.push_back({{"gap_m", pt.gap_m},
                        {"load_n", pt.operating_point.load_n},
                        {"status", operating_point_status_name(pt.operating_point.status)},
                        {"control_current_a", pt.operating_point.control_current_a},
                        {"current_stiffness_n_per_a", a.current_stiffness_n_per_a},
                        {"position_stiffness_n_per_m", a.position_stiffness_n_per_m},
                        {"control_inductance_h", a.control_inductance_h}});
    }
    const models::ParameterSpread& sp = r.spread;
    b["sweep"] = {{"gaps_m", r.gaps_m}, {"loads_n", r.loads_n}, {"points", points}};
    b["spread"] = {{"current_stiffness_min", sp.current_stiffness_min},
                   {"current_stiffness_max", sp.current_stiffness_max},
                   {"current_stiffness_nominal", sp.current_stiffness_nominal},
                   {"position_stiffness_min", sp.position_stiffness_min},
                   {"position_stiffness_max", sp.position_stiffness_max},
                   {"position_stiffness_at_min_current_stiffness",
                    sp.position_stiffness_at_min_current_stiffness},
                   {"inductance_min_h", sp.inductance_min_h},
                   {"inductance_max_h", sp.inductance_max_h},
                   {"points_used", sp.points_used},
                   {"current_stiffness_factors",
                    {r.current_stiffness_factor_lower, r.current_stiffness_factor_upper}},
                   {"covered_by_uncertainty", r.covered_by_uncertainty}};
    j["bearings"].push_back(std::move(b));
  }
  return j;
}

std::vector<ReportFile> render_magnetics_figures(const analysis::BearingMagneticsResult& result) {
  std::vector<std::pair<std::string, const analysis::BearingMagnetics*>> groups;
  for (const analysis::BearingMagnetics& r : result.bearings) {
    bool same = false;
    for (auto& [label, first] : groups) {
      if (same_sweep(*first, r)) {
        label += ", " + r.name;
        same = true;
        break;
      }
    }
    if (!same) groups.emplace_back(r.name, &r);
  }
  PlotPanel kc, kp;
  for (const auto& [label, r] : groups) {
    for (const double gap : r->gaps_m) {
      PlotSeries c, p;
      c.label = p.label = (groups.size() > 1 ? label + ": " : std::string()) +
                          "g = " + format("%.3g", gap * 1e3) + " mm";
      c.markers = p.markers = true;
      for (const models::SpreadPoint& pt : r->sweep) {
        if (pt.gap_m != gap || pt.operating_point.status != models::OperatingPointStatus::kFound) {
          continue;
        }
        c.x.push_back(pt.operating_point.load_n);
        p.x.push_back(pt.operating_point.load_n);
        c.y.push_back(pt.operating_point.state.current_stiffness_n_per_a);
        // In 10⁶ N/m: ticks such as 1.2e6 would print as "1e+06".
        p.y.push_back(pt.operating_point.state.position_stiffness_n_per_m * 1e-6);
      }
      kc.series.push_back(std::move(c));
      kp.series.push_back(std::move(p));
    }
  }
  std::string bearings;
  for (const auto& [label, r] : groups) bearings += (bearings.empty() ? "" : "; ") + label;
  kc.options.title = "Current stiffness vs static load (bearing " + bearings + ")";
  kc.options.x_label = "static load [N]";
  kc.options.y_label = "k_C [N/A]";
  kc.options.id = "magnetics-kc";
  kp.options.title = "Negative position stiffness vs static load";
  kp.options.x_label = "static load [N]";
  kp.options.y_label = "k_p [10^6 N/m]";
  kp.options.id = "magnetics-kp";
  return {{"magnetics.svg", render_stacked_plots({kc, kp})}};
}

}  // namespace ambra::io
