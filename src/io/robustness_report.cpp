#include "ambra/io/robustness_report.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>

#include "ambra/io/json_format.hpp"
#include "ambra/io/svg_plot.hpp"
#include "plot_styles.hpp"
#include "text_format.hpp"

namespace ambra::io {

namespace {

std::string number(double x, int precision) {
  if (!std::isfinite(x)) return internal::non_finite_text(x);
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

HtmlTable robustness_methods_table(const std::vector<analysis::RobustnessComparison>& results) {
  using internal::fixed;
  HtmlTable t{"Robustness methods compared",
              {"speed [1/min]", "method", "K_B lower", "K_B upper", "margin of the set", "time [s]",
               "certified"},
              {},
              "robustness_methods.csv"};
  for (const auto& r : results) {
    for (const auto& m : r.methods) {
      // lower = upper = 1: not even the nominal loop passed the method's test.
      const bool none = m.lower == 1.0 && m.upper == 1.0;
      t.rows.push_back({fixed(r.speed_rpm, 5), m.name, none ? "none" : fixed(m.lower, 5),
                        none ? "none" : fixed(m.upper, 5), fixed(m.margin, 5), fixed(m.seconds, 3),
                        m.certified ? "yes" : "no"});
    }
  }
  return t;
}

std::vector<ReportFile> render_mu_figure(const analysis::RobustnessComparison& r) {
  using internal::fixed;
  const std::string tag = std::to_string(std::lround(r.speed_rpm));
  PlotSeries upper{"mixed mu, upper bound", {}, {}, false};
  PlotSeries lower{"fixed-frequency lower bound", {}, {}, true, false};
  PlotSeries crossing{"lower bound at the real crossing",
                      {r.mu_mixed_full.peak_lower_frequency_hz},
                      {r.mu_mixed_full.peak_lower},
                      true,
                      false};
  crossing.color = "#CC0000";
  std::string csv = "frequency_hz,mu_upper,mu_lower\n";
  for (const auto& p : r.mu_mixed_full.points) {
    upper.x.push_back(p.frequency_hz);
    upper.y.push_back(p.upper);
    if (p.lower > 0.0) {
      lower.x.push_back(p.frequency_hz);
      lower.y.push_back(p.lower);
    }
    csv += fixed(p.frequency_hz, 10) + "," + fixed(p.upper, 10) + "," + fixed(p.lower, 10) + "\n";
  }
  PlotOptions o = internal::log_frequency_plot(
      "Mixed mu of the file's set at " + fixed(r.speed_rpm, 5) + " 1/min - " + r.machine, "mu [-]",
      {{1.0, "robust stability limit"}});
  o.log_y = false;
  o.y_min = 0.0;
  o.y_max = 1.1 * std::max(1.0, r.mu_mixed_full.peak_upper);
  return {{tag + "rpm_mu.svg", render_line_plot({upper, lower, crossing}, o)},
          {tag + "rpm_mu.csv", csv}};
}

std::vector<ReportFile> render_robustness_figures(
    const std::vector<analysis::RobustnessComparison>& results) {
  const HtmlTable table = robustness_methods_table(results);
  std::vector<ReportFile> files{{table.file, table_to_csv(table)}};
  for (const auto& r : results) {
    for (auto& f : render_mu_figure(r)) files.push_back(std::move(f));
  }
  return files;
}

}  // namespace ambra::io

namespace ambra::io {

nlohmann::json to_json(const analysis::MuSweep& s) {
  nlohmann::json points = nlohmann::json::array();
  for (const analysis::MuFrequencyPoint& p : s.points) {
    points.push_back({{"frequency_hz", json_number(p.frequency_hz)},
                      {"lower", json_number(p.lower)},
                      {"upper", json_number(p.upper)}});
  }
  nlohmann::json j = {{"mixed", s.mixed},
                      {"centre_stable", s.centre_stable},
                      {"peak_upper", json_number(s.peak_upper)},
                      {"peak_upper_frequency_hz", json_number(s.peak_upper_frequency_hz)},
                      {"peak_lower", json_number(s.peak_lower)},
                      {"peak_lower_frequency_hz", json_number(s.peak_lower_frequency_hz)},
                      {"margin", json_number(s.margin)},
                      {"lmi_solves", s.lmi_solves},
                      {"solve_limited_bounds", s.solve_limited_bounds},
                      {"points", points}};
  if (s.destabilizing.size() != 0) {
    j["destabilizing_parameters"] = json_numbers(s.destabilizing);
    j["destabilizing_pole"] = json_complex(s.destabilizing_pole);
  }
  return j;
}

nlohmann::json to_json(const analysis::RobustnessComparison& r) {
  nlohmann::json methods = nlohmann::json::object();
  for (const analysis::MethodComparison& m : r.methods) {
    methods[m.name] = {{"description", m.description},      {"lower", json_number(m.lower)},
                       {"upper", json_number(m.upper)},     {"margin", json_number(m.margin)},
                       {"seconds", json_number(m.seconds)}, {"certified", m.certified}};
  }
  nlohmann::json sweep = to_json(r.mu_mixed_full);
  sweep.erase("points");
  return {{"machine", r.machine},
          {"speed_rpm", json_number(r.speed_rpm)},
          {"full_set",
           {{"bearing_lower", json_number(r.full_set.bearing_lower)},
            {"bearing_upper", json_number(r.full_set.bearing_upper)},
            {"sensor_lower", json_number(r.full_set.sensor_lower)},
            {"sensor_upper", json_number(r.full_set.sensor_upper)}}},
          {"methods", methods},
          {"mu_mixed_full_set", sweep},
          {"mu_lower_bound_margin", json_number(r.mu_lower_margin)},
          {"exact_full_set_worst_abscissa", json_number(r.exact_full.abscissa)}};
}

}  // namespace ambra::io
