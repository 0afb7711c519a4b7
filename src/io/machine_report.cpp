#include "ambra/io/machine_report.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "ambra/io/enum_names.hpp"
#include "ambra/io/json_format.hpp"
#include "ambra/io/svg_plot.hpp"
#include "ambra/numerics/constants.hpp"
#include "plot_styles.hpp"
#include "text_format.hpp"

namespace ambra::io {

namespace {

using internal::circle_series;
using internal::complex_plane_plot;
using internal::fixed;
using internal::log_frequency_plot;
using internal::row;

// An end of a gain interval; one that is still stable at the search limit says so ("not
// reached": the interval goes on beyond it).
std::string gain_end(double value, bool reached) {
  return reached ? fixed(value) : fixed(value) + " (search limit, not reached)";
}
using numerics::kTwoPi;

std::string pole_line(const analysis::ModalPole& p) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, "  %12.6g %+12.6g j   %10.5g Hz   zeta %9.5f   %-12s %s\n",
                p.root.value_rad_s.real(), p.root.value_rad_s.imag(), p.root.natural_frequency_hz,
                p.root.damping.value_or(0.0), p.mode_name.c_str(), whirl_name(p.whirl));
  return buffer;
}

std::string pole_hover(const analysis::ModalPole& p) {
  return fixed(p.root.natural_frequency_hz) + " Hz, zeta " + fixed(p.root.damping.value_or(0.0)) +
         ", " + p.mode_name + " " + whirl_name(p.whirl);
}

}  // namespace

std::string format_pole_table(const std::vector<analysis::ModalPole>& poles) {
  std::string s =
      "      Re [rad/s]   Im [rad/s]         f_n              damping     mode    whirl\n";
  for (const auto& p : poles) s += pole_line(p);
  return s;
}

std::string format_stability_summary(const analysis::MachineStability& r) {
  std::ostringstream s;
  s << "Nominal stability: " << r.machine << " at " << fixed(r.speed_rpm, 5) << " 1/min\n\n";
  s << row("loop broken at", r.break_point);
  s << row("open-loop RHP poles", std::to_string(r.open_loop_rhp_poles));
  s << row("closed-loop RHP poles", std::to_string(r.closed_loop_rhp_poles) + "  (eigenvalues)");
  const auto& n = r.nyquist;
  if (n.status == analysis::NyquistStatus::kOk) {
    s << row("Nyquist: encirclements of -1",
             std::to_string(n.encirclements_ccw) +
                 " anticlockwise  => Z = P - N = " + std::to_string(n.closed_loop_rhp_poles));
  } else {
    s << row("Nyquist", "not resolved (status " + std::to_string(static_cast<int>(n.status)) + ")");
  }
  s << row("closed loop", std::string(r.closed_loop_stable ? "STABLE" : "UNSTABLE") +
                              (r.nyquist_consistent ? "  (eigenvalues and Nyquist agree)"
                                                    : "  (eigenvalues and Nyquist DISAGREE)"));
  if (r.least_damped.mode >= 0) {
    s << row("least damped rotor pole", fixed(r.least_damped.root.natural_frequency_hz) +
                                            " Hz, zeta " + fixed(*r.least_damped.root.damping) +
                                            " (" + r.least_damped.mode_name + ", " +
                                            whirl_name(r.least_damped.whirl) + ")");
  }
  s << "\nClosed-loop poles (Im >= 0)\n" << format_pole_table(r.closed_loop_poles);
  return s.str();
}

std::string format_campbell_summary(const analysis::CampbellResult& r,
                                    const std::string& poles_of) {
  std::ostringstream s;
  s << poles_of << " over speed: " << r.machine << "\n\n";
  const auto& first = r.points.front();
  const auto& last = r.points.back();
  s << row("speeds", std::to_string(r.points.size()) + " from " + fixed(first.speed_rpm, 5) +
                         " to " + fixed(last.speed_rpm, 5) + " 1/min");
  s << row("stable over the range", r.stable_over_range ? "yes" : "NO");
  if (!r.stable_over_range)
    s << row("first unstable speed", fixed(r.first_unstable_speed_rpm, 5), "1/min");
  s << row("least damped pole",
           "zeta " + fixed(r.min_damping) + " at " + fixed(r.min_damping_frequency_hz) + " Hz, " +
               fixed(r.min_damping_speed_rpm, 5) + " 1/min (" + r.min_damping_mode + ")");
  s << "\nAt " << fixed(first.speed_rpm, 5) << " 1/min\n" << format_pole_table(first.poles);
  s << "\nAt " << fixed(last.speed_rpm, 5) << " 1/min\n" << format_pole_table(last.poles);
  return s.str();
}

std::vector<ReportFile> render_campbell_figures(const analysis::CampbellResult& r,
                                                const std::string& loop, const std::string& stem) {
  // One series per (mode, whirl) and rank within it, so that lines join the same branch from
  // speed to speed; the degenerate pairs of standstill start both the forward and backward
  // branch of their mode.
  std::map<std::string, PlotSeries> frequency, damping;
  std::ostringstream csv;
  csv << "speed_rpm,real_rad_s,imag_rad_s,frequency_hz,damping,mode,whirl,whirl_ratio\n";
  for (const auto& point : r.points) {
    std::map<std::string, int> rank;
    for (const auto& p : point.poles) {
      csv << point.speed_rpm << ',' << p.root.value_rad_s.real() << ',' << p.root.value_rad_s.imag()
          << ',' << p.root.natural_frequency_hz << ',' << p.root.damping.value_or(0.0) << ','
          << p.mode_name << ',' << whirl_name(p.whirl) << ',' << p.whirl_ratio << '\n';
      std::string whirl = whirl_name(p.whirl);
      if (p.whirl == analysis::Whirl::kDegenerate) {
        whirl = rank[p.mode_name + "/degenerate"]++ % 2 == 0 ? "backward" : "forward";
      }
      const std::string group = p.mode_name + " " + whirl;
      const std::string key = group + " #" + std::to_string(rank[group]++);
      for (auto* target : {&frequency, &damping}) {
        PlotSeries& series = (*target)[key];
        series.label = rank[group] > 1 ? key : group;
        series.x.push_back(point.speed_rpm);
      }
      frequency[key].y.push_back(p.root.natural_frequency_hz);
      damping[key].y.push_back(p.root.damping.value_or(0.0));
      for (auto* target : {&frequency, &damping}) {
        (*target)[key].point_labels.push_back(fixed(point.speed_rpm, 5) +
                                              " 1/min: " + pole_hover(p));
      }
    }
  }
  auto values = [](std::map<std::string, PlotSeries>& m) {
    std::vector<PlotSeries> out;
    for (auto& [key, series] : m) {
      series.markers = true;
      out.push_back(std::move(series));
    }
    return out;
  };
  PlotOptions fo;
  fo.title = "Campbell diagram (" + loop + ") - " + r.machine;
  fo.x_label = "speed [1/min]";
  fo.y_label = "natural frequency [Hz]";
  PlotOptions dopt;
  dopt.title = "Damping of the poles (" + loop + ") - " + r.machine;
  dopt.x_label = "speed [1/min]";
  dopt.y_label = "damping ratio [-]";
  dopt.log_y = true;
  return {{stem + ".svg", render_line_plot(values(frequency), fo)},
          {stem + "_damping.svg", render_line_plot(values(damping), dopt)},
          {stem + ".csv", csv.str()}};
}

std::vector<ReportFile> render_stability_figures(const analysis::MachineStability& r) {
  std::map<std::string, PlotSeries> by_mode;
  std::ostringstream csv;
  csv << "real_rad_s,imag_rad_s,frequency_hz,damping,mode,whirl\n";
  for (const auto& p : r.closed_loop_poles) {
    PlotSeries& s = by_mode[p.mode_name];
    s.label = p.mode_name;
    s.x.push_back(p.root.value_rad_s.real() / kTwoPi);
    s.y.push_back(p.root.value_rad_s.imag() / kTwoPi);
    s.markers = true;
    s.line = false;
    s.point_labels.push_back(pole_hover(p));
    csv << p.root.value_rad_s.real() << ',' << p.root.value_rad_s.imag() << ','
        << p.root.natural_frequency_hz << ',' << p.root.damping.value_or(0.0) << ',' << p.mode_name
        << ',' << whirl_name(p.whirl) << '\n';
  }
  std::vector<PlotSeries> series;
  for (auto& [name, s] : by_mode) series.push_back(std::move(s));
  PlotOptions o;
  o.title = "Closed-loop poles at " + fixed(r.speed_rpm, 5) + " 1/min - " + r.machine;
  o.x_label = "Re s / 2pi [Hz]";
  o.y_label = "Im s / 2pi [Hz]";
  return {{"poles.svg", render_line_plot(series, o)}, {"poles.csv", csv.str()}};
}

}  // namespace ambra::io

namespace ambra::io {

namespace {

std::string crossing_line(const analysis::LocusCrossing& c, const char* what) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, "    locus %d at %9.4g Hz  (%+.4f %+.4fj)   %s %.4g\n",
                c.branch + 1, c.frequency_hz, c.value.real(), c.value.imag(), what, c.margin);
  return buffer;
}

std::string peak_text(const analysis::GridPeak& p) {
  if (p.status == analysis::GridPeak::Status::kUnbounded)
    return "unbounded (closed-loop pole on the axis)";
  return fixed(p.value) + " at " + fixed(p.omega_rad_s / kTwoPi) + " Hz";
}

}  // namespace

std::string format_loci_summary(const analysis::MachineLoci& r) {
  std::ostringstream s;
  s << "Characteristic loci: " << r.machine << " at " << fixed(r.speed_rpm, 5)
    << " 1/min, loop broken at " << r.break_point << "\n\n";
  const auto& omega = r.analysis.loci.omega_rad_s;
  s << row("frequency grid", std::to_string(omega.size()) + " points, " +
                                 fixed(omega.front() / kTwoPi) + " .. " +
                                 fixed(omega.back() / kTwoPi) + " Hz (pole-aware)");
  s << "  gain crossovers (|lambda| = 1)\n";
  for (const auto& c : r.gain_crossovers) {
    s << crossing_line(c, c.margin >= 0 ? "phase margin (lag) [deg]" : "phase margin (lead) [deg]");
  }
  s << "  phase crossovers (lambda on the negative real axis)\n";
  for (const auto& c : r.phase_crossovers) s << crossing_line(c, "gain margin");
  s << row("smallest |phase margin|", fixed(r.min_phase_margin_deg), "deg");
  s << row("gain margin, increase", std::isfinite(r.min_gain_margin_upper)
                                        ? fixed(r.min_gain_margin_upper)
                                        : std::string("none"));
  s << row("gain margin, decrease",
           r.max_gain_margin_lower > 0 ? fixed(r.max_gain_margin_lower) : std::string("none"));
  s << row("Henrici departure at crossover",
           fixed(r.max_henrici_near_crossover) + "  (0 = normal)");
  s << row("Gershgorin rows exclude -1", fixed(100.0 * r.gershgorin_excludes_fraction, 3) +
                                             " % of the grid; with Mees' scaling " +
                                             fixed(100.0 * r.mees_excludes_fraction, 3) + " %");
  s << "  (the loci margins are for one common gain on all channels; independent channel gains\n"
       "   need the eigenvalue regions and gain sets of paper 000)\n";
  return s.str();
}

std::vector<ReportFile> render_loci_figures(const analysis::MachineLoci& r) {
  const auto& loci = r.analysis.loci;
  std::vector<PlotSeries> branches;
  std::ostringstream csv;
  csv << "frequency_hz";
  for (std::size_t b = 0; b < loci.branches.size(); ++b) csv << ",re_" << b + 1 << ",im_" << b + 1;
  csv << ",sigma_max,sigma_min,henrici,gershgorin_row_ratio,mees_row_ratio\n";
  for (std::size_t b = 0; b < loci.branches.size(); ++b) {
    PlotSeries s;
    s.label = "locus " + std::to_string(b + 1);
    for (std::size_t k = 0; k < loci.omega_rad_s.size(); ++k) {
      const bool ok = loci.valid[k];
      s.x.push_back(ok ? loci.branches[b][k].real() : std::nan(""));
      s.y.push_back(ok ? loci.branches[b][k].imag() : std::nan(""));
    }
    branches.push_back(std::move(s));
  }
  branches.push_back(circle_series("unit circle", 0.0, 1.0));
  branches.push_back({"-1", {-1.0}, {0.0}, true, false});
  const PlotOptions lo = complex_plane_plot(
      "Characteristic loci at " + fixed(r.speed_rpm, 5) + " 1/min - " + r.machine, -4.0, 2.0, -3.0,
      3.0);

  std::vector<PlotSeries> gains, dominance;
  const int n = r.analysis.size;
  for (int i = 0; i < n; ++i) gains.push_back({"sigma " + std::to_string(i + 1), {}, {}, false});
  // Bode diagram of the loop channels l_ii (the Gershgorin centres), phase unwrapped per channel.
  std::vector<PlotSeries> channel_gain, channel_phase;
  std::vector<double> last_phase(static_cast<std::size_t>(n), std::nan(""));
  std::ostringstream bode_csv;
  bode_csv << "frequency_hz";
  for (int i = 0; i < n; ++i) {
    const std::string name = "L_" + std::to_string(i + 1) + std::to_string(i + 1);
    channel_gain.push_back({name, {}, {}, false});
    channel_phase.push_back({name, {}, {}, false});
    bode_csv << ",abs_" << name << ",phase_deg_" << name;
  }
  bode_csv << '\n';
  PlotSeries henrici{"Henrici departure", {}, {}, false};
  PlotSeries gershgorin{"Gershgorin row ratio to -1", {}, {}, false};
  PlotSeries mees{"with Mees' scaling", {}, {}, false};
  for (std::size_t k = 0; k < r.analysis.points.size(); ++k) {
    const auto& p = r.analysis.points[k];
    const double hz = p.omega_rad_s / kTwoPi;
    csv << hz;
    for (std::size_t b = 0; b < loci.branches.size(); ++b) {
      if (p.valid) {
        csv << ',' << loci.branches[b][k].real() << ',' << loci.branches[b][k].imag();
      } else {
        csv << ",,";
      }
    }
    if (!p.valid) {
      csv << ",,,,,\n";
      continue;
    }
    bode_csv << hz;
    for (int i = 0; i < n; ++i) {
      gains[i].x.push_back(hz);
      gains[i].y.push_back(p.principal.gains(i));
      const std::complex<double> l = p.bands.centre(i);
      const auto c = static_cast<std::size_t>(i);
      last_phase[c] = internal::unwrapped_degrees(l, last_phase[c]);
      channel_gain[c].x.push_back(hz);
      channel_gain[c].y.push_back(std::abs(l));
      channel_phase[c].x.push_back(hz);
      channel_phase[c].y.push_back(last_phase[c]);
      bode_csv << ',' << std::abs(l) << ',' << last_phase[c];
    }
    bode_csv << '\n';
    henrici.x.push_back(hz);
    henrici.y.push_back(p.normality.henrici_departure);
    gershgorin.x.push_back(hz);
    gershgorin.y.push_back(p.bands.row_ratio_critical);
    mees.x.push_back(hz);
    mees.y.push_back(p.rows_critical.achieved_ratio);
    csv << ',' << p.principal.gains(0) << ',' << p.principal.gains(n - 1) << ','
        << p.normality.henrici_departure << ',' << p.bands.row_ratio_critical << ','
        << p.rows_critical.achieved_ratio << '\n';
  }
  dominance = {gershgorin, mees, henrici};
  const PlotOptions go = log_frequency_plot("Principal gains of L0 - " + r.machine,
                                            "singular value [-]", {{1.0, "1"}});
  const PlotOptions d = log_frequency_plot("Diagonal dominance and normality of L0 - " + r.machine,
                                           "ratio [-]", {{1.0, "bands exclude -1 below"}});
  return {
      {"loci.svg", render_line_plot(branches, lo)},
      {"loop_bode.svg", internal::render_bode(std::move(channel_gain), std::move(channel_phase),
                                              "Bode diagram of the loop channels l_ii at " +
                                                  fixed(r.speed_rpm, 5) + " 1/min - " + r.machine,
                                              "|l_ii| [-]", "Phase of l_ii - " + r.machine,
                                              "arg l_ii [deg]", {{1.0, "1"}})},
      {"loop_bode.csv", bode_csv.str()},
      {"principal_gains.svg", render_line_plot(gains, go)},
      {"dominance.svg", render_line_plot(dominance, d)},
      {"loci.csv", csv.str()}};
}

std::string format_sensitivity_summary(const analysis::MachineSensitivity& r) {
  std::ostringstream s;
  s << "Sensitivity: " << r.machine << " at " << fixed(r.speed_rpm, 5) << " 1/min\n\n";
  s << row("grid", std::to_string(r.frequency_hz.size()) + " points, " +
                       fixed(r.frequency_hz.front()) + " .. " + fixed(r.frequency_hz.back()) +
                       " Hz (pole-aware)");
  s << row("plant input  max sigma(S)", peak_text(r.input.sensitivity_peak));
  s << row("plant input  max sigma(T)", peak_text(r.input.complementary_peak));
  s << row("plant output max sigma(S)", peak_text(r.output.sensitivity_peak));
  s << row("plant output max sigma(T)", peak_text(r.output.complementary_peak));
  s << "\n  |S_ii| with the other loops closed (injection at the controller output, ISO 14839-3)\n";
  for (const auto& c : r.input_channels) {
    s << row("  " + c.channel, fixed(c.peak) + " at " + fixed(c.frequency_hz) + " Hz, zone " +
                                   std::string(1, c.zone));
  }
  s << "  |S_ii| at the sensor outputs\n";
  for (const auto& c : r.output_channels) {
    s << row("  " + c.channel, fixed(c.peak) + " at " + fixed(c.frequency_hz) + " Hz, zone " +
                                   std::string(1, c.zone));
  }
  s << row("ISO 14839-3 zone, worst", std::string(1, r.worst_zone));
  return s.str();
}

std::vector<ReportFile> render_sensitivity_figures(const analysis::MachineSensitivity& r) {
  PlotSeries s_in{"max sigma(S) input", {}, {}, false}, t_in{"max sigma(T) input", {}, {}, false};
  PlotSeries s_out{"max sigma(S) output", {}, {}, false},
      t_out{"max sigma(T) output", {}, {}, false};
  std::vector<PlotSeries> channels;
  for (const auto& c : r.input_channels) channels.push_back({"|S| " + c.channel, {}, {}, false});
  std::ostringstream csv;
  csv << "frequency_hz,sigma_S_input,sigma_T_input,sigma_S_output,sigma_T_output";
  for (const auto& c : r.input_channels) csv << ",abs_S_" << c.channel;
  csv << '\n';
  for (std::size_t k = 0; k < r.frequency_hz.size(); ++k) {
    const auto& pi = r.input.points[k];
    const auto& po = r.output.points[k];
    if (!pi.valid || !po.valid ||
        pi.sensitivities.status != analysis::LoopSensitivities::Status::kOk ||
        po.sensitivities.status != analysis::LoopSensitivities::Status::kOk) {
      continue;
    }
    const double hz = r.frequency_hz[k];
    for (PlotSeries* p : {&s_in, &t_in, &s_out, &t_out}) p->x.push_back(hz);
    s_in.y.push_back(pi.sensitivities.max_sensitivity);
    t_in.y.push_back(pi.sensitivities.max_complementary);
    s_out.y.push_back(po.sensitivities.max_sensitivity);
    t_out.y.push_back(po.sensitivities.max_complementary);
    csv << hz << ',' << pi.sensitivities.max_sensitivity << ','
        << pi.sensitivities.max_complementary << ',' << po.sensitivities.max_sensitivity << ','
        << po.sensitivities.max_complementary;
    for (std::size_t i = 0; i < channels.size(); ++i) {
      const double v = std::abs(pi.sensitivities.channel_sensitivity(static_cast<Eigen::Index>(i)));
      channels[i].x.push_back(hz);
      channels[i].y.push_back(v);
      csv << ',' << v;
    }
    csv << '\n';
  }
  PlotOptions o = log_frequency_plot("Sensitivity and complementary sensitivity at " +
                                         fixed(r.speed_rpm, 5) + " 1/min - " + r.machine,
                                     "largest singular value [-]");
  o.bands = internal::iso14839_zone_bands();
  PlotOptions c = log_frequency_plot("Channel sensitivity |S_ii| (other loops closed) at " +
                                         fixed(r.speed_rpm, 5) + " 1/min - " + r.machine,
                                     "|S_ii| [-]");
  c.bands = internal::iso14839_zone_bands();
  return {{"sensitivity.svg", render_line_plot({s_in, t_in, s_out, t_out}, o)},
          {"channel_sensitivity.svg", render_line_plot(channels, c)},
          {"sensitivity.csv", csv.str()}};
}

}  // namespace ambra::io

namespace ambra::io {

std::string format_generalized_nyquist_summary(
    const std::vector<analysis::GeneralizedNyquistResult>& results,
    const models::GainUncertainty& u) {
  std::ostringstream s;
  const auto& first = results.front();
  s << "Generalized Nyquist diagram (eigenvalue regions x gain sets, paper 000): " << first.machine
    << "\n\n";
  s << row("gain set of K_B", first.gain_set);
  s << row("sensor sensitivity K_S", "[" + fixed(u.gains.sensor_lower) + ", " +
                                         fixed(u.gains.sensor_upper) +
                                         "], x and y of a plane equal (4 corners)");
  s << row("structured regions", first.structured
                                     ? fixed(u.structured_min_hz) + " .. " +
                                           fixed(u.structured_max_hz) + " Hz, D = diag(1, d, 1, d)"
                                     : std::string("no (--structured)"));
  for (const auto& r : results) {
    s << "\nAt " << fixed(r.speed_rpm, 5) << " 1/min\n";
    s << row("nominal closed loop", r.nominal_stable ? "stable" : "UNSTABLE (margins meaningless)");
    if (!r.nominal_certified) {
      s << row("certified gain interval", "none: -1 is inside the nominal regions");
    } else {
      const analysis::GainInterval& g = r.robust_gain;
      s << row("certified gain interval",
               "[" + gain_end(g.lower, g.lower_reached) + ", " +
                   gain_end(g.upper, g.upper_reached) + "]  (limited at " +
                   (g.lower_reached ? fixed(g.lower_frequency_hz) : std::string("-")) + " and " +
                   (g.upper_reached ? fixed(g.upper_frequency_hz) : std::string("-")) + " Hz)");
    }
    const analysis::GainInterval& e = r.exact_gain;
    s << row("exact, common factor k*I",
             e.status == analysis::GainInterval::Status::kNominalNotStable
                 ? std::string("none: k = 1 is not stable")
                 : "[" + gain_end(e.lower, e.lower_reached) + ", " +
                       gain_end(e.upper, e.upper_reached) + "]  (eigenvalues)");
    s << row(
        "design [" + fixed(u.gains.bearing_lower, 3) + ", " + fixed(u.gains.bearing_upper, 3) + "]",
        r.design_covered ? "covered" : "NOT covered by the certificate");
    s << row("certified phase, unit gains",
             "+-" + fixed(r.robust_phase_deg) + " deg" +
                 (r.robust_phase_reached ? "" : " (search limit, not reached)"));
    s << row("sampled K_B in certified box", std::to_string(r.sampled_gain_matrices) + ", " +
                                                 std::to_string(r.sampled_unstable) + " unstable");
    for (const auto& p : r.performance) {
      s << row("circle r=" + fixed(u.performance_radius, 2) + ", loop x" + fixed(p.scale, 3),
               (p.depth > 0 ? "penetrates by " : "clear by ") + fixed(std::abs(p.depth)) + " at " +
                   fixed(p.frequency_hz) + " Hz");
    }
  }
  return s.str();
}

std::vector<ReportFile> render_generalized_nyquist_figures(
    const std::vector<analysis::GeneralizedNyquistResult>& results,
    const models::GainUncertainty& u) {
  std::vector<ReportFile> files;
  for (const auto& r : results) {
    std::vector<PlotSeries> low, bending;
    std::vector<PlotAnnotation> labels;
    for (const auto& region : r.regions) {
      PlotSeries s;
      for (const auto& z : region.vertices) {
        s.x.push_back(z.real());
        s.y.push_back(z.imag());
      }
      if (!s.x.empty()) {  // close the outline
        s.x.push_back(s.x.front());
        s.y.push_back(s.y.front());
      }
      const double hz = region.frequency_hz;
      const bool hundred = std::fmod(hz, 100.0) == 0.0;
      if (hz >= 800.0) {  // the 800 Hz region belongs to both views
        PlotSeries b = s;
        b.color = region.structured ? "#D55E00" : "#0072B2";
        bending.push_back(std::move(b));
      }
      if (hz <= 800.0) {
        s.color = hundred ? "#000000" : "#0072B2";
        s.fill = hundred;
        if (hundred && !s.x.empty()) {  // the paper labels the whole hundreds
          const auto top = std::max_element(s.y.begin(), s.y.end()) - s.y.begin();
          labels.push_back({s.x[static_cast<std::size_t>(top)], s.y[static_cast<std::size_t>(top)],
                            fixed(hz, 3) + " Hz"});
        }
        low.push_back(std::move(s));
      }
    }
    PlotSeries circle = circle_series("performance circle", -1.0, u.performance_radius);
    circle.color = "#009E73";
    PlotSeries critical{"-1", {-1.0}, {0.0}, true, false};
    critical.color = "#CC0000";
    const std::string rpm = fixed(r.speed_rpm, 5);
    if (!low.empty()) low.front().label = "regions (hundreds filled)";
    if (!bending.empty()) {
      bending.front().label = r.structured ? "regions (structured orange)" : "regions";
    }
    for (auto* list : {&low, &bending}) {
      list->push_back(circle);
      list->push_back(critical);
    }
    PlotOptions o = complex_plane_plot(
        "Generalized Nyquist diagram, 5-800 Hz, " + rpm + " 1/min - " + r.machine, -3.0, 1.0, -2.5,
        1.0);
    o.annotations = labels;
    const PlotOptions b = complex_plane_plot("Bending view, 800-1100 Hz in 1 Hz steps, " + rpm +
                                                 " 1/min" + (r.structured ? " (structured)" : ""),
                                             -2.0, 1.0, -1.5, 1.5);
    const std::string tag = std::to_string(static_cast<long>(std::lround(r.speed_rpm)));
    if (low.size() > 2) files.push_back({"nyquist_" + tag + "rpm.svg", render_line_plot(low, o)});
    if (bending.size() > 2) {
      files.push_back({"nyquist_bending_" + tag + "rpm.svg", render_line_plot(bending, b)});
    }
  }
  return files;
}

}  // namespace ambra::io

namespace ambra::io {

namespace {

using cd = std::complex<double>;

nlohmann::json complex_vector_json(const Eigen::VectorXcd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(json_complex(v(i)));
  return out;
}

nlohmann::json bands_json(const analysis::GershgorinBands& b) {
  return {{"centre", complex_vector_json(b.centre)},
          {"row_radius", json_numbers(b.row_radius)},
          {"column_radius", json_numbers(b.column_radius)},
          {"row_ratio_origin", json_number(b.row_ratio_origin)},
          {"column_ratio_origin", json_number(b.column_ratio_origin)},
          {"row_ratio_critical", json_number(b.row_ratio_critical)},
          {"column_ratio_critical", json_number(b.column_ratio_critical)}};
}

nlohmann::json scaling_json(const analysis::DominanceScaling& s) {
  return {{"status", scaling_status_name(s.status)},
          {"perron_root", json_number(s.perron_root)},
          {"achieved_ratio", json_number(s.achieved_ratio)},
          {"d", json_numbers(s.d)}};
}

nlohmann::json sensitivities_json(const analysis::LoopSensitivities& s) {
  if (s.status == analysis::LoopSensitivities::Status::kSingular) {
    return {{"status", sensitivity_status_name(s.status)},
            {"min_return_difference", json_number(s.min_return_difference)}};
  }
  return {{"status", sensitivity_status_name(s.status)},
          {"min_return_difference", json_number(s.min_return_difference)},
          {"singular_values", json_numbers(s.sensitivity_singular_values)},
          {"complementary_singular_values", json_numbers(s.complementary_singular_values)},
          {"max_sensitivity", json_number(s.max_sensitivity)},
          {"max_complementary", json_number(s.max_complementary)},
          {"channel_sensitivity", complex_vector_json(s.channel_sensitivity)}};
}

nlohmann::json grid_peak_json(const analysis::GridPeak& p) {
  return {{"status", peak_status_name(p.status)},
          {"value", json_number(p.value)},
          {"omega_rad_s", json_number(p.omega_rad_s)}};
}

nlohmann::json channel_peaks_json(const std::vector<analysis::ChannelSensitivityPeak>& peaks) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : peaks) {
    out.push_back({{"channel", p.channel},
                   {"peak", json_number(p.peak)},
                   {"frequency_hz", json_number(p.frequency_hz)},
                   {"iso14839_zone", std::string(1, p.zone)}});
  }
  return out;
}

nlohmann::json crossings_json(const std::vector<analysis::LocusCrossing>& crossings,
                              const char* margin) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : crossings) {
    out.push_back({{"branch", c.branch},
                   {"frequency_hz", json_number(c.frequency_hz)},
                   {"re", json_number(c.value.real())},
                   {"im", json_number(c.value.imag())},
                   {margin, json_number(c.margin)}});
  }
  return out;
}

}  // namespace

nlohmann::json to_json(const analysis::ModalPole& pole) {
  nlohmann::json j = roots_json({pole.root}).front();
  j["mode"] = pole.mode_name;
  j["whirl"] = whirl_name(pole.whirl);
  j["whirl_ratio"] = json_number(pole.whirl_ratio);
  return j;
}

nlohmann::json to_json(const analysis::CampbellResult& r) {
  nlohmann::json points = nlohmann::json::array();
  for (const analysis::CampbellPoint& p : r.points) {
    nlohmann::json poles = nlohmann::json::array();
    for (const analysis::ModalPole& pole : p.poles) poles.push_back(to_json(pole));
    points.push_back({{"speed_rpm", json_number(p.speed_rpm)},
                      {"speed_rad_s", json_number(p.speed_rad_s)},
                      {"stable", p.stable},
                      {"stability", stability_verdict_name(p.stability)},
                      {"poles", poles}});
  }
  return {{"machine", r.machine},
          {"stable_over_range", r.stable_over_range},
          {"first_unstable_speed_rpm", r.first_unstable_speed_rpm < 0
                                           ? nlohmann::json(nullptr)
                                           : json_number(r.first_unstable_speed_rpm)},
          {"min_damping",
           {{"damping", json_number(r.min_damping)},
            {"speed_rpm", json_number(r.min_damping_speed_rpm)},
            {"frequency_hz", json_number(r.min_damping_frequency_hz)},
            {"mode", r.min_damping_mode}}},
          {"points", points}};
}

nlohmann::json to_json(const analysis::MachineStability& r) {
  nlohmann::json closed = nlohmann::json::array();
  for (const analysis::ModalPole& p : r.closed_loop_poles) closed.push_back(to_json(p));
  return {{"machine", r.machine},
          {"speed_rpm", json_number(r.speed_rpm)},
          {"speed_rad_s", json_number(r.speed_rad_s)},
          {"break_point", r.break_point},
          {"open_loop_rhp_poles", r.open_loop_rhp_poles},
          {"closed_loop_rhp_poles", r.closed_loop_rhp_poles},
          {"closed_loop_stable", r.closed_loop_stable},
          {"closed_loop_stability", stability_verdict_name(r.closed_loop_stability)},
          {"least_damped_rotor_pole",
           r.least_damped.mode >= 0 ? to_json(r.least_damped) : nlohmann::json(nullptr)},
          {"closed_loop_poles", closed},
          {"open_loop_poles", roots_json(r.open_loop_poles)},
          {"nyquist",
           {{"status", nyquist_status_name(r.nyquist.status)},
            {"encirclements_ccw", r.nyquist.encirclements_ccw},
            {"winding_number_ccw", json_number(r.nyquist.winding_number_ccw)},
            {"open_loop_rhp_poles", r.nyquist.open_loop_rhp_poles},
            {"open_loop_axis_poles", r.nyquist.open_loop_axis_poles},
            {"closed_loop_rhp_poles", r.nyquist.closed_loop_rhp_poles},
            {"evaluations", r.nyquist.evaluations},
            {"consistent_with_poles", r.nyquist_consistent}}}};
}

nlohmann::json to_json(const analysis::MimoFrequencyAnalysis& a) {
  nlohmann::json out;
  out["size"] = a.size;
  out["complex_format"] = "[re, im]";
  out["omega_rad_s"] = json_numbers(a.loci.omega_rad_s);
  nlohmann::json valid = nlohmann::json::array();
  for (const bool v : a.loci.valid) valid.push_back(v);
  out["valid"] = std::move(valid);
  nlohmann::json loci = nlohmann::json::array();
  for (const auto& branch : a.loci.branches) {
    nlohmann::json b = nlohmann::json::array();
    for (std::size_t k = 0; k < branch.size(); ++k) {
      b.push_back(a.loci.valid[k] ? json_complex(branch[k]) : nlohmann::json(nullptr));
    }
    loci.push_back(std::move(b));
  }
  out["characteristic_loci"] = std::move(loci);
  nlohmann::json points = nlohmann::json::array();
  for (const analysis::MimoFrequencyPoint& p : a.points) {
    nlohmann::json j = {{"omega_rad_s", json_number(p.omega_rad_s)}, {"valid", p.valid}};
    if (p.valid) {
      j["gershgorin"] = bands_json(p.bands);
      if (p.scaled_bands) j["scaled_gershgorin"] = bands_json(*p.scaled_bands);
      j["dominance_scaling"] = {{"rows_origin", scaling_json(p.rows_origin)},
                                {"columns_origin", scaling_json(p.columns_origin)},
                                {"rows_critical", scaling_json(p.rows_critical)},
                                {"columns_critical", scaling_json(p.columns_critical)}};
      j["principal_gains"] = json_numbers(p.principal.gains);
      j["principal_phases_rad"] = json_numbers(p.principal.phases_rad);
      j["normality"] = {{"henrici_departure", json_number(p.normality.henrici_departure)},
                        {"commutator", json_number(p.normality.commutator)}};
      j["sensitivity"] = sensitivities_json(p.sensitivities);
    }
    points.push_back(std::move(j));
  }
  out["points"] = std::move(points);
  nlohmann::json channels = nlohmann::json::array();
  for (const analysis::GridPeak& p : a.channel_sensitivity_peaks) {
    channels.push_back(grid_peak_json(p));
  }
  out["peaks"] = {{"sensitivity", grid_peak_json(a.sensitivity_peak)},
                  {"complementary", grid_peak_json(a.complementary_peak)},
                  {"channel_sensitivity", std::move(channels)}};
  return out;
}

nlohmann::json to_json(const analysis::MachineLoci& r) {
  return {{"machine", r.machine},
          {"speed_rpm", json_number(r.speed_rpm)},
          {"break_point", r.break_point},
          {"gain_crossovers", crossings_json(r.gain_crossovers, "phase_margin_deg")},
          {"phase_crossovers", crossings_json(r.phase_crossovers, "gain_margin")},
          {"min_phase_margin_deg", json_number(r.min_phase_margin_deg)},
          {"gain_margin_upper", json_number(r.min_gain_margin_upper)},
          {"gain_margin_lower", json_number(r.max_gain_margin_lower)},
          {"max_henrici_near_crossover", json_number(r.max_henrici_near_crossover)},
          {"gershgorin_rows_exclude_fraction", json_number(r.gershgorin_excludes_fraction)},
          {"mees_rows_exclude_fraction", json_number(r.mees_excludes_fraction)},
          {"frequency_analysis", to_json(r.analysis)}};
}

nlohmann::json to_json(const analysis::MachineSensitivity& r) {
  auto peak = [](const analysis::GridPeak& p) {
    return nlohmann::json{{"value", json_number(p.status == analysis::GridPeak::Status::kUnbounded
                                                    ? std::numeric_limits<double>::infinity()
                                                    : p.value)},
                          {"frequency_hz", json_number(p.omega_rad_s / kTwoPi)}};
  };
  return {{"machine", r.machine},
          {"speed_rpm", json_number(r.speed_rpm)},
          {"iso14839_worst_zone", std::string(1, r.worst_zone)},
          {"plant_input",
           {{"max_sensitivity", peak(r.input.sensitivity_peak)},
            {"max_complementary", peak(r.input.complementary_peak)},
            {"channels", channel_peaks_json(r.input_channels)},
            {"frequency_analysis", to_json(r.input)}}},
          {"plant_output",
           {{"max_sensitivity", peak(r.output.sensitivity_peak)},
            {"max_complementary", peak(r.output.complementary_peak)},
            {"channels", channel_peaks_json(r.output_channels)},
            {"frequency_analysis", to_json(r.output)}}}};
}

namespace {

// An interval of gain factors with its search status: an end that is not reached is the search
// limit, and the true interval extends beyond it.
nlohmann::json gain_interval_json(const analysis::GainInterval& g) {
  return {{"status", gain_interval_status_name(g.status)},
          {"lower", json_number(g.lower)},
          {"upper", json_number(g.upper)},
          {"lower_reached", g.lower_reached},
          {"upper_reached", g.upper_reached}};
}

}  // namespace

nlohmann::json to_json(const analysis::GeneralizedNyquistResult& r) {
  nlohmann::json perf = nlohmann::json::array();
  for (const auto& p : r.performance) {
    perf.push_back({{"scale", json_number(p.scale)},
                    {"penetration", json_number(p.depth)},
                    {"frequency_hz", json_number(p.frequency_hz)}});
  }
  nlohmann::json regions = nlohmann::json::array();
  for (const analysis::RegionPolygon& p : r.regions) {
    nlohmann::json vertices = nlohmann::json::array();
    for (const cd& z : p.vertices) vertices.push_back(json_complex(z));
    regions.push_back({{"frequency_hz", json_number(p.frequency_hz)},
                       {"structured", p.structured},
                       {"vertices", vertices}});
  }
  nlohmann::json robust_gain = gain_interval_json(r.robust_gain);
  robust_gain["lower_frequency_hz"] = json_number(r.robust_gain.lower_frequency_hz);
  robust_gain["upper_frequency_hz"] = json_number(r.robust_gain.upper_frequency_hz);
  return {{"machine", r.machine},
          {"speed_rpm", json_number(r.speed_rpm)},
          {"nominal_stable", r.nominal_stable},
          {"nominal_certified", r.nominal_certified},
          {"structured", r.structured},
          {"gain_set", r.gain_set},
          {"robust_gain", robust_gain},
          {"exact_gain", gain_interval_json(r.exact_gain)},
          {"robust_phase_deg", json_number(r.robust_phase_deg)},
          {"robust_phase_reached", r.robust_phase_reached},
          {"design_covered", r.design_covered},
          {"sampled_gain_matrices", r.sampled_gain_matrices},
          {"sampled_unstable", r.sampled_unstable},
          {"performance", perf},
          {"regions", regions}};
}

nlohmann::json to_json(const analysis::RegionSweep& s) {
  nlohmann::json cuts = nlohmann::json::array();
  for (const analysis::RealAxisCut& c : s.real_axis) {
    cuts.push_back(
        c.meets ? nlohmann::json{{"lower", json_number(c.lower)}, {"upper", json_number(c.upper)}}
                : nlohmann::json(nullptr));
  }
  return {{"speed_rpm", json_number(s.speed_rpm)},
          {"angles", s.angles},
          {"isotropic", s.isotropic},
          {"frequency_hz", json_numbers(s.frequency_hz)},
          {"real_axis", cuts}};
}

}  // namespace ambra::io
