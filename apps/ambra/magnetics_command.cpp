// `ambra magnetics`: the nonlinear magnetic circuit of each bearing that has [bearings.magnetics]
// (docs/large-signal.md): its centred linearization beside the machine file's linear values, its
// load capacity, and paper 000's Figure 1 sweep over airgap and static load with the spread of
// k_C, k_p and L_dyn that the [uncertainty] bearing_gain must cover.
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/io/overrides.hpp"
#include "ambra/io/svg_plot.hpp"
#include "ambra/models/magnetic_bearing.hpp"
#include "commands.hpp"
#include "machine_arguments.hpp"

namespace ambra::cli {

namespace {

// Paper 000's Figure 1: the airgap at 0.9, 1 and 1.1 times nominal (0.45, 0.5, 0.55 mm for the
// compressor) and static loads up to where k_C has fallen to about half its centred value.
constexpr double kGapFactors[] = {0.9, 1.0, 1.1};
constexpr double kMaxLoadFraction = 0.8;  ///< of the load capacity at the nominal gap
constexpr int kLoadSteps = 9;             ///< 0, 0.1, ..., 0.8 × capacity

struct BearingMagnetics {
  int index = 0;
  std::string name;
  const models::RadialBearing* bearing = nullptr;
  models::AxisState centred;
  double capacity_n = 0.0;
  std::vector<double> gaps_m;
  std::vector<double> loads_n;
  std::vector<models::SpreadPoint> sweep;
  models::ParameterSpread spread;
};

BearingMagnetics analyze(const models::RadialBearing& b, int index) {
  const models::RadialBearingAxisParameters& p = *b.magnetics;
  BearingMagnetics r;
  r.index = index;
  r.name = b.name.empty() ? std::to_string(index + 1) : b.name;
  r.bearing = &b;
  r.centred = models::evaluate_axis(p, 0.0, 0.0);
  r.capacity_n = models::load_capacity(p);
  for (const double factor : kGapFactors) r.gaps_m.push_back(factor * p.nominal_gap_m);
  for (int k = 0; k < kLoadSteps; ++k) {
    r.loads_n.push_back(kMaxLoadFraction * r.capacity_n * static_cast<double>(k) /
                        static_cast<double>(kLoadSteps - 1));
  }
  r.sweep = models::sweep_gap_and_load(p, r.gaps_m, r.loads_n);
  r.spread = models::summarize_spread(r.sweep);
  return r;
}

std::string format(const char* pattern, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, a);
  return buffer;
}

std::string status_name(models::OperatingPointStatus s) {
  switch (s) {
    case models::OperatingPointStatus::kFound:
      return "found";
    case models::OperatingPointStatus::kExceedsCurrentLimit:
      return "exceeds_current_limit";
    case models::OperatingPointStatus::kIterationLimit:
      return "iteration_limit";
  }
  return "unknown";
}

std::string summary_of(const io::AmbMachineFile& file, const std::vector<BearingMagnetics>& all) {
  const models::GainUncertainty& u = file.machine.uncertainty;
  std::string s = "ambra magnetics: " + file.machine.name + "\n";
  s += "Nonlinear magnetic circuit of each bearing axis (docs/large-signal.md); x and y alike.\n";
  for (const BearingMagnetics& r : all) {
    const models::RadialBearingAxisParameters& p = *r.bearing->magnetics;
    s += "\nbearing " + r.name + ": " + format("%.0f", p.turns_per_pole) + " turns/pole, " +
         std::to_string(p.poles_per_magnet) + " poles/magnet at " +
         format("%.4g", p.pole_angle_rad * 180.0 / std::numbers::pi) + " deg, A_g " +
         format("%.4g", p.pole_face_area_m2 * 1e4) + " cm^2, g0 " +
         format("%.4g", p.nominal_gap_m * 1e3) + " mm, i0 " + format("%.4g", p.bias_current_a) +
         " A, i_max " + format("%.4g", p.max_current_a) + " A, U_max " +
         format("%.4g", p.max_voltage_v) + " V\n";
    s += "  centred (i_c = 0, x = 0)   circuit      machine file\n";
    s += "    k_C   [N/A]           " + format("%10.1f", r.centred.current_stiffness_n_per_a) +
         "   " + format("%10.1f", r.bearing->current_stiffness_n_per_a) + "\n";
    s += "    k_p   [N/m]           " + format("%10.4g", r.centred.position_stiffness_n_per_m) +
         "   " + format("%10.4g", r.bearing->negative_stiffness_n_per_m) + "\n";
    s += "    L_dyn [mH]            " + format("%10.1f", r.centred.control_inductance_h * 1e3) +
         "   " + format("%10.1f", r.bearing->dynamic_inductance_h * 1e3) + "\n";
    s += "    gap flux density " + format("%.3f", r.centred.magnet1.flux.gap_flux_density_t) +
         " T, peak in the iron " + format("%.3f", r.centred.magnet1.flux.peak_iron_flux_density_t) +
         " T; current slew U_max/L_dyn " +
         format("%.0f", p.max_voltage_v / r.centred.control_inductance_h) + " A/s\n";
    s += "  load capacity (i1 = i_max, i2 = 0, centred): " + format("%.0f", r.capacity_n) + " N\n";
    const models::ParameterSpread& sp = r.spread;
    s += "  sweep (paper 000 Figure 1): gaps " + format("%.4g", r.gaps_m.front() * 1e3) + ", " +
         format("%.4g", r.gaps_m[1] * 1e3) + ", " + format("%.4g", r.gaps_m.back() * 1e3) +
         " mm x " + std::to_string(kLoadSteps) + " loads 0.." + format("%.0f", r.loads_n.back()) +
         " N (" + format("%.1f", kMaxLoadFraction) + " x capacity), rotor centred; " +
         std::to_string(sp.points_used) + " of " + std::to_string(r.sweep.size()) +
         " points within the current limit\n";
    s += "    k_C   " + format("%.1f", sp.current_stiffness_min) + " .. " +
         format("%.1f", sp.current_stiffness_max) +
         " N/A, nominal (min + max)/2 = " + format("%.1f", sp.current_stiffness_nominal) + " N/A\n";
    s += "    k_p   " + format("%.3g", sp.position_stiffness_min) + " .. " +
         format("%.3g", sp.position_stiffness_max) + " N/m, " +
         format("%.3g", sp.position_stiffness_at_min_current_stiffness) +
         " N/m at the smallest k_C\n";
    s += "    L_dyn " + format("%.1f", sp.inductance_min_h * 1e3) + " .. " +
         format("%.1f", sp.inductance_max_h * 1e3) + " mH\n";
    const double lower = sp.current_stiffness_min / sp.current_stiffness_nominal;
    const double upper = sp.current_stiffness_max / sp.current_stiffness_nominal;
    const bool covered = u.gain_lower <= lower && u.gain_upper >= upper;
    s += "    k_C spread [" + format("%.2f", lower) + ", " + format("%.2f", upper) +
         "] x nominal; the file's uncertainty bearing_gain [" + format("%.2f", u.gain_lower) +
         ", " + format("%.2f", u.gain_upper) + "] " +
         (covered ? "covers it" : "does NOT cover it") + "\n";
  }
  return s;
}

nlohmann::json json_of(const io::AmbMachineFile& file, const std::vector<BearingMagnetics>& all) {
  const models::GainUncertainty& u = file.machine.uncertainty;
  nlohmann::json j;
  j["name"] = file.machine.name;
  j["gap_factors"] = std::vector<double>(std::begin(kGapFactors), std::end(kGapFactors));
  j["max_load_fraction_of_capacity"] = kMaxLoadFraction;
  j["uncertainty_bearing_gain"] = {u.gain_lower, u.gain_upper};
  j["bearings"] = nlohmann::json::array();
  for (const BearingMagnetics& r : all) {
    const models::RadialBearingAxisParameters& p = *r.bearing->magnetics;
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
                      {"pole_angle_deg", p.pole_angle_rad * 180.0 / std::numbers::pi},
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
    b["machine_file"] = {{"kc", r.bearing->current_stiffness_n_per_a},
                         {"kp", r.bearing->negative_stiffness_n_per_m},
                         {"L_dyn", r.bearing->dynamic_inductance_h}};
    b["load_capacity_n"] = r.capacity_n;
    nlohmann::json points = nlohmann::json::array();
    for (const models::SpreadPoint& pt : r.sweep) {
      const models::AxisState& a = pt.operating_point.state;
      points.push_back({{"gap_m", pt.gap_m},
                        {"load_n", pt.operating_point.load_n},
                        {"status", status_name(pt.operating_point.status)},
                        {"control_current_a", pt.operating_point.control_current_a},
                        {"current_stiffness_n_per_a", a.current_stiffness_n_per_a},
                        {"position_stiffness_n_per_m", a.position_stiffness_n_per_m},
                        {"control_inductance_h", a.control_inductance_h}});
    }
    const models::ParameterSpread& sp = r.spread;
    const double lower = sp.current_stiffness_min / sp.current_stiffness_nominal;
    const double upper = sp.current_stiffness_max / sp.current_stiffness_nominal;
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
                   {"current_stiffness_factors", {lower, upper}},
                   {"covered_by_uncertainty", u.gain_lower <= lower && u.gain_upper >= upper}};
    j["bearings"].push_back(std::move(b));
  }
  return j;
}

// k_C and k_p against the static load, one curve per bearing and gap; bearings with the same
// sweep (identical magnetics) share their curves.
std::string figure_of(const std::vector<BearingMagnetics>& all) {
  std::vector<std::pair<std::string, const BearingMagnetics*>> groups;
  for (const BearingMagnetics& r : all) {
    bool same = false;
    for (auto& [label, first] : groups) {
      bool equal = first->sweep.size() == r.sweep.size();
      for (std::size_t k = 0; equal && k < r.sweep.size(); ++k) {
        const auto& a = first->sweep[k].operating_point;
        const auto& b = r.sweep[k].operating_point;
        equal = first->sweep[k].gap_m == r.sweep[k].gap_m && a.load_n == b.load_n &&
                a.state.current_stiffness_n_per_a == b.state.current_stiffness_n_per_a &&
                a.state.position_stiffness_n_per_m == b.state.position_stiffness_n_per_m;
      }
      if (equal) {
        label += ", " + r.name;
        same = true;
        break;
      }
    }
    if (!same) groups.emplace_back(r.name, &r);
  }
  io::PlotPanel kc, kp;
  for (const auto& [label, r] : groups) {
    for (const double gap : r->gaps_m) {
      io::PlotSeries c, p;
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
  return io::render_stacked_plots({kc, kp});
}

struct MagneticsArguments {
  std::string file;
  std::vector<std::string> assignments;
  bool json = false;
  std::string out_dir;
  std::string format = "svg";
};

}  // namespace

std::function<int()> add_magnetics_command(CLI::App& app) {
  auto args = std::make_shared<MagneticsArguments>();
  CLI::App* command = app.add_subcommand(
      "magnetics",
      "The nonlinear magnetic circuit of each bearing with [bearings.magnetics]: centred k_C, "
      "k_p, L_dyn beside the file's linear values, load capacity, and paper 000's Figure 1 "
      "sweep over airgap and static load with the spread of k_C against [uncertainty].");
  command
      ->add_option("FILE", args->file, "Machine file (TOML), e.g. examples/lantto-compressor.toml")
      ->required();
  command
      ->add_option("--set", args->assignments,
                   "Override a value of the file: path=value, e.g. "
                   "--set bearings[0].magnetics.nominal_gap_m=0.45e-3 (repeatable)")
      ->type_name("PATH=VALUE");
  command->add_flag("--json", args->json, "Print one JSON document instead of the summary");
  command
      ->add_option("--out", args->out_dir,
                   "Also write summary.txt, magnetics.json and magnetics.svg into DIR")
      ->type_name("DIR");
  add_figure_format_option(*command, args->format);
  return [args] {
    return run_reporting_input_errors([&] {
      if (!io::is_amb_machine_file(args->file)) {
        throw UsageError(args->file +
                         ": not a rotor-bearing-controller machine file (it has no [rotor] "
                         "table); ambra magnetics reads the machines of docs/machine-files.md");
      }
      const io::AmbMachineFile file =
          io::read_amb_machine_file(args->file, io::parse_overrides(args->assignments));
      std::vector<BearingMagnetics> all;
      for (std::size_t j = 0; j < file.machine.bearings.size(); ++j) {
        if (file.machine.bearings[j].magnetics) {
          all.push_back(analyze(file.machine.bearings[j], static_cast<int>(j)));
        }
      }
      if (all.empty()) {
        throw UsageError(file.source +
                         ": no bearing has a magnetic circuit; add a [bearings.magnetics] table "
                         "after a [[bearings]] table (docs/machine-files.md)");
      }
      return deliver(make_output(summary_of(file, all), json_of(file, all), file.source,
                                 {{"magnetics.svg", figure_of(all)}}),
                     args->out_dir, "magnetics.json", args->json, args->format);
    });
  };
}

}  // namespace ambra::cli
