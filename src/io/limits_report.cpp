#include "ambra/io/limits_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "ambra/io/json_format.hpp"
#include "ambra/io/svg_plot.hpp"
#include "plot_styles.hpp"
#include "text_format.hpp"

namespace ambra::io {

namespace {

using analysis::LimitsResult;

using internal::fixed;
using internal::row;

std::string bound_row(const std::string& label, const analysis::BoundMeaning& m) {
  std::string line = "  " + label;
  if (line.size() < 28) line.resize(28, ' ');
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "%10s   %10s    %c\n", fixed(m.bound).c_str(),
                fixed(m.margin).c_str(), m.best_zone);
  return line + buffer;
}

std::string parameters_line(const models::LevitationBearingParameters& b) {
  std::ostringstream s;
  s << "R = " << fixed(b.resistance_ohm) << " ohm, I0 = " << fixed(b.bias_current_a)
    << " A, G0 = " << fixed(b.nominal_gap_m * 1e3) << " mm, m = " << fixed(b.mass_kg)
    << " kg, N2Ag = " << fixed(b.turns * b.turns * b.gap_area_m2)
    << " m^2, gamma = " << fixed(b.derating);
  return s.str();
}

}  // namespace

std::string format_limits_summary(const LimitsResult& r) {
  std::ostringstream s;
  s << "Achievable robustness limits: " << r.name << " (paper 003)\n\n";
  s << "Plant (linearized at the bias point)\n";
  s << row("L", fixed(r.plant.inductance_h * 1e3), "mH");
  s << row("k_I", fixed(r.plant.current_gain), "m/(A s^2)");
  s << row("k_x", fixed(r.plant.position_gain), "1/s^2");
  s << row("R/L", fixed(r.plant.electrical_pole_rad_s), "rad/s");
  s << row("unstable pole p0", fixed(r.plant.p0_rad_s) + " rad/s  (" +
                                   fixed(r.plant.p0_rad_s / (2.0 * std::numbers::pi)) + " Hz)");
  s << row("self-sensing zero z0", fixed(r.plant.z0_rad_s) + " rad/s  (" +
                                       fixed(r.plant.z0_rad_s / (2.0 * std::numbers::pi)) + " Hz)");
  s << row("Bode integral pi*p0", fixed(r.unconstrained.bode_integral), "rad/s");
  s << "\nLower bounds for any stabilizing LTI controller (Table 3)\n";
  s << "  bound                        lower      1/bound    best ISO zone\n";
  s << bound_row("||S|| position-sensed", r.unconstrained.sensitivity_pm);
  s << bound_row("||T|| position-sensed", r.unconstrained.complementary_pm);
  s << bound_row("||S|| self-sensing", r.unconstrained.sensitivity_cm);
  s << bound_row("||T|| self-sensing", r.unconstrained.complementary_cm);
  s << "  (1/||S||: closest approach of the Nyquist curve to -1; 1/||T||: the smallest output\n"
       "   multiplicative perturbation that can destabilize, Remark 2)\n";
  if (r.theorems) {
    const auto& t = *r.theorems;
    s << "\nWith roll-off |T(jw)| <= rho (wc/w)^k beyond wc = "
      << fixed(t.constraint.bandwidth_rad_s) << " rad/s, rho = " << fixed(t.constraint.level)
      << ", k = " << t.constraint.relative_degree << " (Theorems 3-6)\n";
    s << "  bound                        lower      1/bound    best ISO zone\n";
    if (t.sensitivity_pm) {
      s << bound_row("||S|| PM (Theorem 3)", *t.sensitivity_pm);
    } else {
      s << "  ||S|| PM (Theorem 3)        needs k >= 2\n";
    }
    s << bound_row("||T|| PM (Theorem 4)", t.complementary_pm);
    s << bound_row("||S|| CM (Theorem 5)", t.sensitivity_cm);
    s << bound_row("||T|| CM (Theorem 6)", t.complementary_cm);
  }
  s << "\nDerating gamma = 0.6 raises B_CM by " << fixed(100.0 * r.derating_0_6_increase, 3)
    << " %\n";
  s << "\nTolerance box (" << r.box.vertices_checked << " vertices, " << r.box.interior_samples
    << " interior points; extremes at vertices: " << (r.box.vertices_are_extreme ? "yes" : "NO")
    << ")\n";
  s << row("best B_CM", fixed(r.box.best.b_cm)) << "    at " << parameters_line(r.box.best.bearing)
    << "\n";
  s << row("worst B_CM", fixed(r.box.worst.b_cm)) << "    at "
    << parameters_line(r.box.worst.bearing) << "\n";
  s << "\n" << r.verdict << "\n";
  return s.str();
}

std::vector<ReportFile> render_limits_figures(const LimitsResult& r) {
  std::vector<ReportFile> files;
  const struct {
    const char* bound;
    const char* file;
    const char* title;
  } figures[] = {{"S_PM", "figure3_S_PM.svg", "Fig. 3: bound on ||S|| position-sensed (Theorem 3)"},
                 {"T_PM", "figure4_T_PM.svg", "Fig. 4: bound on ||T|| position-sensed (Theorem 4)"},
                 {"S_CM", "figure5_S_CM.svg", "Fig. 5: bound on ||S|| self-sensing (Theorem 5)"},
                 {"T_CM", "figure6_T_CM.svg", "Fig. 6: bound on ||T|| self-sensing (Theorem 6)"}};
  std::ostringstream surfaces_csv;
  surfaces_csv << "bound,rho,k,wc_rad_s,value\n";
  for (const auto& f : figures) {
    std::vector<PlotSeries> series;
    for (const auto& c : r.surfaces) {
      if (c.bound != f.bound) continue;
      // Colour by rho, dashes by k: nine curves stay apart without a ninth colour.
      PlotSeries curve{"rho=" + fixed(c.level, 2) + " k=" + std::to_string(c.relative_degree),
                       c.bandwidth_rad_s, c.value, false};
      curve.color = c.level <= 0.1 ? "#0072B2" : c.level <= 0.5 ? "#D55E00" : "#009E73";
      curve.dash_array = c.relative_degree <= 2 ? "" : c.relative_degree == 3 ? "8,4" : "2,3";
      series.push_back(std::move(curve));
      for (std::size_t i = 0; i < c.value.size(); ++i) {
        surfaces_csv << c.bound << ',' << c.level << ',' << c.relative_degree << ','
                     << c.bandwidth_rad_s[i] << ',' << fixed(c.value[i], 10) << '\n';
      }
    }
    if (series.empty()) continue;
    PlotOptions o;
    o.title = std::string(f.title) + " - " + r.name;
    o.x_label = "bandwidth wc [rad/s]";
    o.y_label = "lower bound [-]";
    o.log_x = true;
    o.log_y = true;
    o.bands = internal::iso14839_zone_bands();
    // A bandwidth far below p0 makes every bound exp(pi p0 / wc ...) overflow to +inf: that is
    // the answer (no controller reaches it), so the figure says so instead of failing.
    const bool any_finite = std::any_of(series.begin(), series.end(), [](const PlotSeries& c) {
      return std::any_of(c.y.begin(), c.y.end(),
                         [](double v) { return std::isfinite(v) && v > 0.0; });
    });
    if (!any_finite && !series.front().x.empty()) {
      const auto [lo, hi] = std::minmax_element(series.front().x.begin(), series.front().x.end());
      o.x_min = *lo;
      o.x_max = *hi > *lo ? *hi : 10.0 * *lo;
      o.y_min = 1.0;
      o.y_max = 1e3;
      o.annotations.push_back({std::sqrt(*o.x_min * *o.x_max), 30.0,
                               "every bound is +inf for wc in [" + fixed(*lo, 3) + ", " +
                                   fixed(*hi, 3) +
                                   "] rad/s: no controller reaches so low a "
                                   "bandwidth (surfaces.csv holds the values)"});
    }
    files.push_back({f.file, render_line_plot(series, o)});
  }
  files.push_back({"surfaces.csv", surfaces_csv.str()});

  std::ostringstream sweeps_csv;
  sweeps_csv << "parameter,unit,value,relative_to_nominal,B_CM\n";
  std::vector<PlotSeries> parameter_series;
  for (const auto& sweep : r.sweeps) {
    const double nominal = analysis::parameter_value(r.bearing, sweep.parameter);
    PlotSeries s{analysis::parameter_name(sweep.parameter), {}, sweep.b_cm, false};
    for (std::size_t i = 0; i < sweep.values.size(); ++i) {
      s.x.push_back(sweep.values[i] / nominal);
      sweeps_csv << analysis::parameter_name(sweep.parameter) << ','
                 << analysis::parameter_unit(sweep.parameter) << ',' << sweep.values[i] << ','
                 << sweep.values[i] / nominal << ',' << fixed(sweep.b_cm[i], 10) << '\n';
    }
    parameter_series.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < r.derating_sweep.values.size(); ++i) {
    sweeps_csv << "gamma,-," << r.derating_sweep.values[i] << ',' << r.derating_sweep.values[i]
               << ',' << fixed(r.derating_sweep.b_cm[i], 10) << '\n';
  }
  PlotOptions o7;
  o7.title = "Fig. 7: B_CM for one parameter varied at a time - " + r.name;
  o7.x_label = "parameter / nominal value [-]";
  o7.y_label = "B_CM [-]";
  o7.log_y = true;
  o7.bands = internal::iso14839_zone_bands();
  files.push_back({"figure7_parameters.svg", render_line_plot(parameter_series, o7)});
  PlotOptions o8;
  o8.title = "Fig. 8: B_CM against the derating factor - " + r.name;
  o8.x_label = "derating factor gamma [-]";
  o8.y_label = "B_CM [-]";
  o8.bands = internal::iso14839_zone_bands();
  files.push_back(
      {"figure8_gamma.svg",
       render_line_plot({{"B_CM", r.derating_sweep.values, r.derating_sweep.b_cm, true}}, o8)});
  files.push_back({"sweeps.csv", sweeps_csv.str()});
  return files;
}

}  // namespace ambra::io

namespace ambra::io {

namespace {

nlohmann::json bound_json(const analysis::BoundMeaning& m) {
  return {{"bound", json_number(m.bound)},
          {"margin", json_number(m.margin)},
          {"best_iso_zone", std::string(1, m.best_zone)}};
}

nlohmann::json bearing_json(const models::LevitationBearingParameters& b) {
  return {{"mu0", json_number(b.mu0)},
          {"N", json_number(b.turns)},
          {"A_g", json_number(b.gap_area_m2)},
          {"N2Ag", json_number(b.turns * b.turns * b.gap_area_m2)},
          {"m", json_number(b.mass_kg)},
          {"G0", json_number(b.nominal_gap_m)},
          {"R", json_number(b.resistance_ohm)},
          {"I0", json_number(b.bias_current_a)},
          {"gamma", json_number(b.derating)}};
}

nlohmann::json case_json(const analysis::BoxCase& c) {
  return {{"B_CM", json_number(c.b_cm)},
          {"p0", json_number(c.p0_rad_s)},
          {"z0", json_number(c.z0_rad_s)},
          {"parameters", bearing_json(c.bearing)}};
}

}  // namespace

nlohmann::json to_json(const LimitsResult& r) {
  nlohmann::json j;
  j["name"] = r.name;
  j["bearing"] = bearing_json(r.bearing);
  j["plant"] = {{"L", json_number(r.plant.inductance_h)},
                {"kI", json_number(r.plant.current_gain)},
                {"kx", json_number(r.plant.position_gain)},
                {"R_over_L", json_number(r.plant.electrical_pole_rad_s)},
                {"p0", json_number(r.plant.p0_rad_s)},
                {"z0", json_number(r.plant.z0_rad_s)},
                {"units",
                 {{"L", "H"},
                  {"kI", "m/(A s^2)"},
                  {"kx", "1/s^2"},
                  {"p0", "rad/s"},
                  {"z0", "rad/s"},
                  {"R_over_L", "rad/s"}}}};
  j["B_CM"] = json_number(r.unconstrained.b_cm);
  j["bode_integral"] = json_number(r.unconstrained.bode_integral);
  j["unconstrained"] = {{"S_PM", bound_json(r.unconstrained.sensitivity_pm)},
                        {"T_PM", bound_json(r.unconstrained.complementary_pm)},
                        {"S_CM", bound_json(r.unconstrained.sensitivity_cm)},
                        {"T_CM", bound_json(r.unconstrained.complementary_cm)}};
  if (r.theorems) {
    const auto& t = *r.theorems;
    j["theorems"] = {
        {"wc", json_number(t.constraint.bandwidth_rad_s)},
        {"rho", json_number(t.constraint.level)},
        {"k", t.constraint.relative_degree},
        {"S_PM", t.sensitivity_pm ? json_number(t.sensitivity_pm->bound) : nlohmann::json()},
        {"T_PM", json_number(t.complementary_pm.bound)},
        {"S_CM", json_number(t.sensitivity_cm.bound)},
        {"T_CM", json_number(t.complementary_cm.bound)},
        {"raw",
         {{"theorem3", json_optional(t.theorem3_raw)},
          {"theorem4", json_number(t.theorem4_raw)},
          {"theorem5", json_number(t.theorem5_raw)},
          {"theorem6", json_number(t.theorem6_raw)}}},
        {"best_iso_zone",
         {{"S_PM", t.sensitivity_pm ? std::string(1, t.sensitivity_pm->best_zone) : ""},
          {"S_CM", std::string(1, t.sensitivity_cm.best_zone)}}}};
  }
  nlohmann::json sweeps = nlohmann::json::array();
  for (const auto* s :
       {&r.sweeps[0], &r.sweeps[1], &r.sweeps[2], &r.sweeps[3], &r.sweeps[4], &r.derating_sweep}) {
    sweeps.push_back({{"parameter", analysis::parameter_name(s->parameter)},
                      {"unit", analysis::parameter_unit(s->parameter)},
                      {"values", json_numbers(s->values)},
                      {"B_CM", json_numbers(s->b_cm)}});
  }
  j["sweeps"] = sweeps;
  j["derating_0_6_increase"] = json_number(r.derating_0_6_increase);
  nlohmann::json intervals = nlohmann::json::object();
  for (const auto& iv : r.box.intervals) {
    intervals[analysis::parameter_name(iv.parameter)] =
        nlohmann::json::array({json_number(iv.lower), json_number(iv.upper)});
  }
  j["box"] = {{"intervals", intervals},
              {"best", case_json(r.box.best)},
              {"worst", case_json(r.box.worst)},
              {"vertices_checked", r.box.vertices_checked},
              {"interior_samples", r.box.interior_samples},
              {"vertices_are_extreme", r.box.vertices_are_extreme},
              {"method",
               "all vertices, plus interior Halton samples; B_CM depends on the parameters only "
               "through eps = sqrt(gamma) I0 (mu0 N^2 A_g)^(3/2) / (2 R sqrt(m) G0^(5/2)), "
               "monotone in each, so the extremes lie at vertices (docs/limits.md)"}};
  nlohmann::json surfaces = nlohmann::json::array();
  for (const auto& c : r.surfaces) {
    surfaces.push_back({{"bound", c.bound},
                        {"rho", json_number(c.level)},
                        {"k", c.relative_degree},
                        {"wc", json_numbers(c.bandwidth_rad_s)},
                        {"value", json_numbers(c.value)}});
  }
  j["surfaces"] = surfaces;
  j["verdict"] = r.verdict;
  return j;
}

}  // namespace ambra::io
