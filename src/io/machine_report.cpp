#include "ambra/io/machine_report.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "ambra/io/svg_plot.hpp"
#include "io/text_format.hpp"

namespace ambra::io {

namespace {

using internal::fixed;
using internal::row;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::string pole_line(const analysis::ModalPole& p) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, "  %12.6g %+12.6g j   %10.5g Hz   zeta %9.5f   %-12s %s\n",
                p.root.value_rad_s.real(), p.root.value_rad_s.imag(),
                p.root.natural_frequency_hz, p.root.damping.value_or(0.0), p.mode_name.c_str(),
                analysis::whirl_name(p.whirl));
  return buffer;
}

std::string pole_table(const std::vector<analysis::ModalPole>& poles) {
  std::string s = "      Re [rad/s]   Im [rad/s]         f_n              damping     mode    whirl\n";
  for (const auto& p : poles) s += pole_line(p);
  return s;
}

}  // namespace

std::string format_stability_summary(const analysis::MachineStability& r) {
  std::ostringstream s;
  s << "Nominal stability: " << r.machine << " at " << fixed(r.speed_rpm, 5) << " 1/min\n\n";
  s << row("loop broken at", r.break_point);
  s << row("open-loop RHP poles", std::to_string(r.open_loop_rhp_poles));
  s << row("closed-loop RHP poles", std::to_string(r.closed_loop_rhp_poles) + "  (eigenvalues)");
  const auto& n = r.nyquist;
  if (n.status == analysis::NyquistStatus::kOk) {
    s << row("Nyquist: encirclements of -1", std::to_string(n.encirclements_ccw) +
                                                 " anticlockwise  => Z = P - N = " +
                                                 std::to_string(n.closed_loop_rhp_poles));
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
                                            analysis::whirl_name(r.least_damped.whirl) + ")");
  }
  s << "\nClosed-loop poles (Im >= 0)\n" << pole_table(r.closed_loop_poles);
  return s.str();
}

std::string format_campbell_summary(const analysis::CampbellResult& r) {
  std::ostringstream s;
  s << "Closed-loop poles over speed: " << r.machine << "\n\n";
  const auto& first = r.points.front();
  const auto& last = r.points.back();
  s << row("speeds", std::to_string(r.points.size()) + " from " + fixed(first.speed_rpm, 5) +
                         " to " + fixed(last.speed_rpm, 5) + " 1/min");
  s << row("stable over the range", r.stable_over_range ? "yes" : "NO");
  if (!r.stable_over_range) s << row("first unstable speed", fixed(r.first_unstable_speed_rpm, 5), "1/min");
  s << row("least damped pole", "zeta " + fixed(r.min_damping) + " at " +
                                    fixed(r.min_damping_frequency_hz) + " Hz, " +
                                    fixed(r.min_damping_speed_rpm, 5) + " 1/min (" +
                                    r.min_damping_mode + ")");
  s << "\nAt " << fixed(first.speed_rpm, 5) << " 1/min\n" << pole_table(first.poles);
  s << "\nAt " << fixed(last.speed_rpm, 5) << " 1/min\n" << pole_table(last.poles);
  return s.str();
}

std::vector<ReportFile> render_campbell_figures(const analysis::CampbellResult& r) {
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
          << p.mode_name << ',' << analysis::whirl_name(p.whirl) << ',' << p.whirl_ratio << '\n';
      std::string whirl = analysis::whirl_name(p.whirl);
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
  fo.title = "Campbell diagram (closed loop) - " + r.machine;
  fo.x_label = "speed [1/min]";
  fo.y_label = "natural frequency [Hz]";
  PlotOptions dopt;
  dopt.title = "Damping of the closed-loop poles - " + r.machine;
  dopt.x_label = "speed [1/min]";
  dopt.y_label = "damping ratio [-]";
  dopt.log_y = true;
  return {{"campbell.svg", render_line_plot(values(frequency), fo)},
          {"campbell_damping.svg", render_line_plot(values(damping), dopt)},
          {"campbell.csv", csv.str()}};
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
    csv << p.root.value_rad_s.real() << ',' << p.root.value_rad_s.imag() << ','
        << p.root.natural_frequency_hz << ',' << p.root.damping.value_or(0.0) << ','
        << p.mode_name << ',' << analysis::whirl_name(p.whirl) << '\n';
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
