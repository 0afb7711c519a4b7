#include "ambra/io/simulation_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "ambra/io/enum_names.hpp"
#include "ambra/io/json_format.hpp"
#include "ambra/io/svg_plot.hpp"
#include "ambra/models/amb_loop.hpp"
#include "text_format.hpp"

namespace ambra::io {

using internal::decimals;

namespace {

// Up to five runs worth drawing: the first, nominal (1), the last stable, the first not stable,
// and the last.
std::vector<std::size_t> representative_runs(const simulation::GainStudy& s) {
  std::set<std::size_t> chosen;
  if (s.runs.empty()) return {};
  chosen.insert(0);
  chosen.insert(s.runs.size() - 1);
  for (std::size_t k = 0; k < s.runs.size(); ++k) {
    if (std::abs(s.gain_factors[k] - 1.0) < 1e-9) chosen.insert(k);
    if (s.runs[k].verdict != simulation::Verdict::kStable) {
      chosen.insert(k);
      if (k > 0) chosen.insert(k - 1);
      break;
    }
  }
  return {chosen.begin(), chosen.end()};
}

}  // namespace

nlohmann::json to_json(const simulation::GainStudy& s) {
  const simulation::SimulationOptions& o = s.options;
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t k = 0; k < s.runs.size(); ++k) {
    const simulation::SimulationResult& r = s.runs[k];
    const simulation::SimulationPeaks& p = r.peaks;
    nlohmann::json peaks = {
        {"bearing_radius_m", json_numbers(p.bearing_radius_m)},
        {"coil_current_a", json_number(p.coil_current_a)},
        {"control_current_a", json_number(p.control_current_a)},
        {"coil_voltage_v", json_number(p.coil_voltage_v)},
        {"contact_force_n", json_number(p.contact_force_n)},
        {"current_limited_fraction", json_number(p.current_limited_fraction)},
        {"voltage_saturated_fraction", json_number(p.voltage_saturated_fraction)},
        {"contact_events", p.contact_events},
        {"first_contact_s", json_optional(p.first_contact_s)}};
    runs.push_back({{"gain_factor", json_number(s.gain_factors[k])},
                    {"verdict", verdict_name(r.verdict)},
                    {"integration", integration_status_name(r.status)},
                    {"final_time_s", json_number(r.final_time_s)},
                    {"late_amplitude_m", json_number(r.late_amplitude_m)},
                    {"previous_amplitude_m", json_number(r.previous_amplitude_m)},
                    {"accepted_steps", r.accepted_steps},
                    {"rejected_steps", r.rejected_steps},
                    {"peaks", peaks}});
  }
  nlohmann::json controller = {{"timing", timing_name(o.timing)}};
  if (o.timing == simulation::ControllerTiming::kSampled) {
    controller["sample_rate_hz"] = json_number(o.sample_rate_hz);
    controller["delay_s"] = json_number(o.delay_s);
  }
  nlohmann::json pulses = nlohmann::json::array();
  for (const simulation::ForcePulse& p : o.pulses) {
    pulses.push_back({{"bearing", p.bearing + 1},
                      {"direction", p.direction == 0 ? "x" : "y"},
                      {"impulse_n_s", json_number(p.impulse_n_s)},
                      {"duration_s", json_number(p.duration_s)},
                      {"start_s", json_number(p.start_s)}});
  }
  nlohmann::json steps = nlohmann::json::array();
  for (const simulation::ForceStep& p : o.steps) {
    steps.push_back({{"bearing", p.bearing + 1},
                     {"direction", p.direction == 0 ? "x" : "y"},
                     {"force_n", json_number(p.force_n)},
                     {"start_s", json_number(p.start_s)}});
  }
  return {{"scenario", s.scenario},
          {"duration_s", json_number(o.duration_s)},
          {"actuator", actuator_name(o.actuator)},
          {"controller", controller},
          {"speed_rpm",
           {{"start", json_number(models::rad_s_to_rpm(o.speed.start_rad_s))},
            {"end", json_number(models::rad_s_to_rpm(o.speed.speed_rad_s(o.duration_s)))},
            {"ramp_start_s", json_number(o.speed.ramp_start_s)},
            {"ramp_end_s", json_number(o.speed.ramp_end_s)}}},
          {"pulses", pulses},
          {"steps", steps},
          {"unbalance_kg_m", json_numbers(o.unbalance.unbalance_kg_m)},
          {"gravity_m_s2", json_number(o.gravity_m_s2)},
          {"sensor_noise_m", json_number(o.sensor_noise_m)},
          {"runs", runs},
          {"large_signal_limit", json_number(s.large_signal_limit)},
          {"linear_limit_circuit",
           {{"lower", json_number(s.linear_limit_circuit.lower)},
            {"upper", json_number(s.linear_limit_circuit.upper)}}},
          {"linear_limit_file",
           {{"lower", json_number(s.linear_limit_file.lower)},
            {"upper", json_number(s.linear_limit_file.upper)}}}};
}

std::string format_simulation_summary(const simulation::GainStudy& s) {
  std::ostringstream out;
  const simulation::SimulationOptions& o = s.options;
  out << "Time-domain simulation, scenario " << s.scenario << ": " << decimals(o.duration_s, 3)
      << " s at " << decimals(models::rad_s_to_rpm(o.speed.start_rad_s), 0);
  if (o.speed.ramp_end_s > o.speed.ramp_start_s) {
    out << " -> " << decimals(models::rad_s_to_rpm(o.speed.end_rad_s), 0) << " 1/min (ramp "
        << decimals(o.speed.ramp_start_s, 2) << "-" << decimals(o.speed.ramp_end_s, 2) << " s)";
  } else {
    out << " 1/min";
  }
  out << "\n  actuator "
      << (o.actuator == simulation::ActuatorModel::kNonlinear ? "nonlinear magnetic circuit"
                                                              : "linear (eq. A1)")
      << ", controller "
      << (o.timing == simulation::ControllerTiming::kSampled
              ? "sampled at " + decimals(o.sample_rate_hz, 0) + " Hz, delay " +
                    decimals(o.delay_s * 1e6, 1) + " us"
              : std::string("continuous"))
      << ", gravity " << decimals(o.gravity_m_s2, 2) << " m/s^2";
  if (o.sensor_noise_m > 0.0)
    out << ", sensor noise " << decimals(o.sensor_noise_m * 1e6, 2) << " um";
  out << "\n";
  for (const simulation::ForcePulse& p : o.pulses) {
    out << "  hammer: " << p.impulse_n_s << " N*s half-sine of " << decimals(p.duration_s * 1e3, 2)
        << " ms at bearing " << p.bearing + 1 << " in " << (p.direction == 0 ? "x" : "y") << "\n";
  }
  for (const simulation::ForceStep& p : o.steps) {
    out << "  step: " << p.force_n << " N at bearing " << p.bearing + 1 << " in "
        << (p.direction == 0 ? "x" : "y") << " from " << p.start_s << " s\n";
  }
  if (!o.unbalance.unbalance_kg_m.empty()) {
    out << "  unbalance [g*mm]:";
    for (double u : o.unbalance.unbalance_kg_m) out << " " << decimals(u * 1e6, 3);
    out << "\n";
  }
  out << "\n  gain  verdict      peak r [um] per bearing   coil [A]  volt [V]  at I_max  at V_max  "
         "contacts\n";
  for (std::size_t k = 0; k < s.runs.size(); ++k) {
    const simulation::SimulationResult& r = s.runs[k];
    std::string radii;
    for (double v : r.peaks.bearing_radius_m) radii += decimals(v * 1e6, 1) + " ";
    char line[256];
    std::snprintf(
        line, sizeof line, "  %4.2f  %-11s  %-24s  %8s  %8s  %7s%%  %7s%%  %d%s\n",
        s.gain_factors[k], verdict_name(r.verdict), radii.c_str(),
        decimals(r.peaks.coil_current_a, 2).c_str(), decimals(r.peaks.coil_voltage_v, 1).c_str(),
        decimals(100.0 * r.peaks.current_limited_fraction, 2).c_str(),
        decimals(100.0 * r.peaks.voltage_saturated_fraction, 2).c_str(), r.peaks.contact_events,
        r.status == simulation::IntegrationStatus::kCompleted
            ? ""
            : ("  (" + std::string(integration_status_name(r.status)) + ")").c_str());
    out << line;
  }
  const auto interval = [](const analysis::GainInterval& g) {
    return "[" + decimals(g.lower, 3) + ", " + decimals(g.upper, 3) + "]";
  };
  out << "\n  large-signal limit: stable up to gain " << decimals(s.large_signal_limit, 2)
      << " (of the gains run)\n  linear stability: gains " << interval(s.linear_limit_circuit)
      << " (circuit's linearization), " << interval(s.linear_limit_file)
      << " (the file's k_C, k_p, L_dyn)\n";
  return out.str();
}

std::vector<ReportFile> render_simulation_files(const simulation::GainStudy& s) {
  std::vector<ReportFile> files;
  if (s.runs.empty()) return files;
  const bool runup = s.scenario == "runup";
  std::vector<PlotSeries> displacement, orbit, current;
  for (std::size_t k : representative_runs(s)) {
    const simulation::SimulationTrace& tr = s.runs[k].trace;
    const std::string label =
        "gain " + decimals(s.gain_factors[k], 2) + " (" + verdict_name(s.runs[k].verdict) + ")";
    const Eigen::Index nb = tr.bearing_displacement_m.cols() / 2;
    PlotSeries d{label, {}, {}}, o{label, {}, {}}, c{label, {}, {}};
    const auto rows = static_cast<Eigen::Index>(tr.time_s.size());
    const Eigen::Index stride = std::max<Eigen::Index>(1, rows / 4000);
    for (Eigen::Index r = 0; r < rows; r += stride) {
      const double t = tr.time_s[static_cast<std::size_t>(r)];
      d.x.push_back(runup ? models::rad_s_to_rpm(tr.speed_rad_s[static_cast<std::size_t>(r)]) : t);
      d.y.push_back(tr.bearing_displacement_m(r, 0) * 1e6);
      o.x.push_back(tr.bearing_displacement_m(r, 0) * 1e6);
      o.y.push_back(tr.bearing_displacement_m(r, nb) * 1e6);
      c.x.push_back(d.x.back());
      c.y.push_back(tr.coil_current_a.row(r).cwiseAbs().maxCoeff());
    }
    displacement.push_back(std::move(d));
    orbit.push_back(std::move(o));
    current.push_back(std::move(c));
  }
  const std::string x_label = runup ? "speed [1/min]" : "time [s]";
  PlotOptions po;
  po.title = s.scenario + ": bearing 1, x displacement";
  po.x_label = x_label;
  po.y_label = "x [um]";
  files.push_back({"simulate-displacement.svg", render_line_plot(displacement, po)});
  PlotOptions oo;
  oo.title = s.scenario + ": orbit at bearing 1";
  oo.x_label = "x [um]";
  oo.y_label = "y [um]";
  oo.equal_aspect = true;
  files.push_back({"simulate-orbit.svg", render_line_plot(orbit, oo)});
  PlotOptions co;
  co.title = s.scenario + ": largest coil current";
  co.x_label = x_label;
  co.y_label = "current [A]";
  files.push_back({"simulate-current.svg", render_line_plot(current, co)});

  for (std::size_t k = 0; k < s.runs.size(); ++k) {
    const simulation::SimulationTrace& tr = s.runs[k].trace;
    std::ostringstream csv;
    csv.precision(9);
    const Eigen::Index nb = tr.bearing_displacement_m.cols() / 2;
    csv << "time_s,speed_rpm";
    for (const char* axis : {"x", "y"}) {
      for (Eigen::Index b = 0; b < nb; ++b) csv << "," << axis << b + 1 << "_m";
    }
    for (const char* axis : {"x", "y"}) {
      for (Eigen::Index b = 0; b < nb; ++b) csv << ",ic_" << axis << b + 1 << "_a";
    }
    for (Eigen::Index j = 0; j < tr.coil_current_a.cols(); ++j) csv << ",coil" << j + 1 << "_a";
    for (Eigen::Index b = 0; b < nb; ++b) csv << ",contact" << b + 1 << "_n";
    csv << "\n";
    const auto rows = static_cast<Eigen::Index>(tr.time_s.size());
    const Eigen::Index stride = std::max<Eigen::Index>(1, (rows + 4999) / 5000);
    for (Eigen::Index r = 0; r < rows; r += stride) {
      csv << tr.time_s[static_cast<std::size_t>(r)] << ","
          << models::rad_s_to_rpm(tr.speed_rad_s[static_cast<std::size_t>(r)]);
      for (Eigen::Index j = 0; j < tr.bearing_displacement_m.cols(); ++j)
        csv << "," << tr.bearing_displacement_m(r, j);
      for (Eigen::Index j = 0; j < tr.control_current_a.cols(); ++j)
        csv << "," << tr.control_current_a(r, j);
      for (Eigen::Index j = 0; j < tr.coil_current_a.cols(); ++j)
        csv << "," << tr.coil_current_a(r, j);
      for (Eigen::Index j = 0; j < tr.contact_force_n.cols(); ++j)
        csv << "," << tr.contact_force_n(r, j);
      csv << "\n";
    }
    files.push_back({"trace-gain-" + decimals(s.gain_factors[k], 2) + ".csv", csv.str()});
  }
  return files;
}

}  // namespace ambra::io
