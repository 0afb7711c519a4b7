#include "ambra/io/synthesis_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <variant>

#include "ambra/io/enum_names.hpp"
#include "ambra/io/html_report.hpp"
#include "ambra/io/json_format.hpp"
#include "ambra/io/lti_file.hpp"
#include "ambra/io/svg_plot.hpp"
#include "ambra/lti/balancing.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/constants.hpp"
#include "plot_styles.hpp"
#include "text_format.hpp"

namespace ambra::io {

namespace {

using internal::fixed;
using synthesis::BearingConfiguration;
using synthesis::BearingSynthesisResult;
using synthesis::SynthesisTarget;

using numerics::kTwoPi;

std::string design_id(const BearingSynthesisResult& r) {
  std::string id = configuration_name(r.options.configuration);
  id += '_';
  id += target_name(r.options.target);
  return id;
}

double bound_of(const BearingSynthesisResult& r) {
  return std::max(r.unconstrained_bound, r.constrained_bound.value_or(0.0));
}

std::string pad(std::string text, std::size_t width) {
  if (text.size() < width) text.resize(width, ' ');
  return text;
}

std::string percent_gap(double achieved, double bound) {
  return fixed(100.0 * (achieved - bound) / bound, 3);
}

lti::StateSpace plant_of(const models::LevitationBearingParameters& b, BearingConfiguration c) {
  return c == BearingConfiguration::kPositionSensed ? models::position_sensed_plant(b)
                                                    : models::self_sensing_plant(b);
}

}  // namespace

PaperTable3Entry paper_table3(BearingConfiguration c, SynthesisTarget t) {
  const bool s = t == SynthesisTarget::kSensitivity;
  if (c == BearingConfiguration::kSelfSensing) return {11.538, s ? 11.578 : 11.564};
  return {1.0, s ? 1.0235 : 1.0349};
}

std::string format_bearing_synthesis_summary(const std::string& name,
                                             const std::vector<BearingSynthesisResult>& designs) {
  std::ostringstream s;
  s << "H-infinity synthesis: " << name << " (paper 003, Table 3)\n";
  if (!designs.empty()) {
    s << "  p0 = " << fixed(designs[0].pole_zero.p0_rad_s)
      << " rad/s, z0 = " << fixed(designs[0].pole_zero.z0_rad_s)
      << " rad/s; weights [S; eps K S] or [T; eps K S], plant normalized to |P(j p0)| = 1\n";
  }
  s << "\n  design        achieved   bound   gap %  |  paper achieved  bound   gap %  |  gamma"
       "      eps     order\n";
  bool all_respected = true;
  for (const BearingSynthesisResult& r : designs) {
    const PaperTable3Entry paper = paper_table3(r.options.configuration, r.options.target);
    std::string label = configuration_name(r.options.configuration);
    label += std::string(" min ||") + target_name(r.options.target) + "||";
    s << "  " << pad(label, 14);
    if (r.hinf.status != synthesis::HinfSynthesisResult::Status::kOk) {
      s << "no controller: " << synthesis_status_name(r.hinf.status) << "\n";
      all_respected = false;
      continue;
    }
    all_respected = all_respected && r.bound_respected;
    s << pad(fixed(r.achieved, 5), 11) << pad(fixed(r.unconstrained_bound, 5), 8)
      << pad(percent_gap(r.achieved, r.unconstrained_bound), 7) << "|  "
      << pad(fixed(paper.achieved, 5), 16) << pad(fixed(paper.bound, 5), 8)
      << pad(percent_gap(paper.achieved, paper.bound), 7) << "|  "
      << pad(fixed(r.hinf.gamma, 5), 11) << pad(fixed(r.options.control_weight, 2), 8)
      << r.controller.num_states() << "\n";
  }
  s << "  (bound: eqs. 11-14, no high-frequency constraint; ambra's B_CM comes from the model's\n"
       "   p0 and z0, docs/limits.md)\n";
  s << "\nConstraint 1 as each controller meets it: |T(jw)| <= rho (wc/w)^k for w >= wc\n";
  s << "  design        k   wc [rad/s]    rho        T bandwidth [rad/s]  theorem     bound\n";
  for (const BearingSynthesisResult& r : designs) {
    if (r.hinf.status != synthesis::HinfSynthesisResult::Status::kOk) continue;
    std::string label = configuration_name(r.options.configuration);
    label += std::string(" min ||") + target_name(r.options.target) + "||";
    s << "  " << pad(label, 14);
    if (!r.measured) {
      s << "no wc with rho <= 1 among the candidates\n";
      continue;
    }
    const auto& c = r.measured->constraint;
    s << pad(std::to_string(c.relative_degree), 4) << pad(fixed(c.bandwidth_rad_s), 14)
      << pad(fixed(c.level), 11) << pad(fixed(r.measured->t_bandwidth_rad_s), 21)
      << pad(r.theorem, 12) << fixed(bound_of(r), 5) << "\n";
  }
  s << "\nEvery achieved norm >= its bound: " << (all_respected ? "yes" : "NO (a bug: report it)")
    << "\n";
  return s.str();
}

std::vector<ReportFile> render_bearing_synthesis_files(
    const std::string& name, const models::LevitationBearingParameters& bearing,
    const std::vector<BearingSynthesisResult>& designs) {
  std::vector<ReportFile> files;
  HtmlTable table;
  table.header = {
      "configuration", "minimize", "achieved",       "bound", "gap_percent", "paper_achieved",
      "paper_bound",   "gamma",    "control_weight", "order", "k",           "wc_rad_s",
      "rho",           "theorem",  "theorem_bound"};
  for (const BearingSynthesisResult& r : designs) {
    if (r.hinf.status != synthesis::HinfSynthesisResult::Status::kOk) continue;
    const PaperTable3Entry paper = paper_table3(r.options.configuration, r.options.target);
    const bool measured = r.measured.has_value();
    table.rows.push_back(
        {configuration_name(r.options.configuration), target_name(r.options.target),
         fixed(r.achieved, 8), fixed(r.unconstrained_bound, 8),
         percent_gap(r.achieved, r.unconstrained_bound), fixed(paper.achieved, 5),
         fixed(paper.bound, 5), fixed(r.hinf.gamma, 8), fixed(r.options.control_weight, 3),
         std::to_string(r.controller.num_states()),
         measured ? std::to_string(r.measured->constraint.relative_degree) : "",
         measured ? fixed(r.measured->constraint.bandwidth_rad_s, 6) : "",
         measured ? fixed(r.measured->constraint.level, 6) : "", r.theorem,
         r.constrained_bound ? fixed(*r.constrained_bound, 8) : ""});

    const std::string id = design_id(r);
    const std::string what = std::string(configuration_name(r.options.configuration)) +
                             " configuration, minimizing ||" + target_name(r.options.target) + "||";
    const lti::StateSpace plant = plant_of(bearing, r.options.configuration);
    const std::string header =
        "ambra synthesize: " + name + ", " + what + " (paper 003, Table 3).\n" + "Achieved " +
        fixed(r.achieved, 6) + " against the bound " + fixed(bound_of(r), 6) +
        "; gamma = " + fixed(r.hinf.gamma, 6) + ", eps = " + fixed(r.options.control_weight, 3) +
        ".\nNegative feedback V_c = -C(s) * measurement; SI units.";
    // The series realization of L = P C spans fifteen decades (controller gains of 1e13 next to
    // the coil's 1/L): balanced, every analysis of `ambra lti` evaluates it accurately.
    files.push_back(
        {id + "_controller.toml",
         format_lti_file(lti::balance_states_with_io(r.controller), name + "-" + id + "-controller",
                         "H-infinity controller, " + what, header)});
    files.push_back(
        {id + "_loop.toml",
         format_lti_file(
             lti::balance_states_with_io(lti::rename(lti::series(r.controller, plant), {"e"}, {})),
             name + "-" + id + "-loop", "Loop L = P C of the synthesized design, " + what,
             header + "\nThe loop L = P C: `ambra lti` closes it as "
                      "u = r - y and reports its margins.")});

    // |S| and |T| from p0/100 to 1000 times T's bandwidth, in Hz.
    const double top = std::max(1e3 * r.pole_zero.p0_rad_s,
                                1e3 * (r.measured ? r.measured->t_bandwidth_rad_s : 0.0));
    std::vector<double> omega;
    for (double w = r.pole_zero.p0_rad_s / 100.0; w <= top; w *= std::pow(10.0, 1.0 / 60.0)) {
      omega.push_back(w);
    }
    const lti::FrequencyResponse fp = lti::frequency_response(plant, omega);
    const lti::FrequencyResponse fc = lti::frequency_response(r.controller, omega);
    PlotSeries s{"|S|", {}, {}}, t{"|T|", {}, {}}, envelope{"Constraint 1: rho (wc/w)^k", {}, {}};
    envelope.dashed = true;
    for (std::size_t i = 0; i < omega.size(); ++i) {
      const double hz = omega[i] / kTwoPi;
      if (fp.values[i].size() == 0 || fc.values[i].size() == 0) continue;
      const std::complex<double> l = fp.values[i](0, 0) * fc.values[i](0, 0);
      s.x.push_back(hz);
      s.y.push_back(std::abs(1.0 / (1.0 + l)));
      t.x.push_back(hz);
      t.y.push_back(std::abs(l / (1.0 + l)));
      if (r.measured && omega[i] >= r.measured->constraint.bandwidth_rad_s) {
        const auto& c = r.measured->constraint;
        envelope.x.push_back(hz);
        envelope.y.push_back(c.level * std::pow(c.bandwidth_rad_s / omega[i], c.relative_degree));
      }
    }
    std::vector<PlotSeries> series{s, t};
    if (!envelope.x.empty()) series.push_back(envelope);
    PlotOptions o =
        internal::log_frequency_plot(name + ": " + what, "|S|, |T| [-]",
                                     {{bound_of(r), "bound " + fixed(bound_of(r), 5)},
                                      {r.hinf.gamma, "gamma " + fixed(r.hinf.gamma, 5)}});
    o.y_min = 1e-4;
    o.y_max = std::max(20.0, 1.5 * r.hinf.gamma);
    o.id = id;
    files.push_back({id + "_loop.svg", render_line_plot(series, o)});
  }
  files.insert(files.begin(), {"table3.csv", table_to_csv(table)});
  return files;
}

std::string format_controller_section(const models::CrossCoupledController& c, bool modal,
                                      const models::GainUncertainty* u) {
  std::ostringstream s;
  s << "[controller]\n";
  if (modal) {
    s << "structure = \"modal\"   # T_S and coupling from the rigid-body modes of rotor.Cs, "
         "rotor.Bb\n";
  } else {
    s << "coupling = " << internal::toml_matrix(c.coupling) << "\n";
    if (c.sensor_transform.size() != 0) {
      s << "sensor_transform = " << internal::toml_matrix(c.sensor_transform) << "\n";
    }
  }
  for (const models::ControllerBlock& b : c.blocks) {
    s << "\n[[controller.blocks]]\ntype = \"" << block_kind_name(b.kind) << "\"\n";
    if (!b.channels.empty()) {
      s << "channels = [";
      for (std::size_t i = 0; i < b.channels.size(); ++i) {
        s << (i > 0 ? ", " : "") << b.channels[i] + 1;
      }
      s << "]";
      if (b.channels.size() == 1 && b.channels[0] < static_cast<int>(c.channel_names.size())) {
        s << "   # " << c.channel_names[static_cast<std::size_t>(b.channels[0])];
      }
      s << "\n";
    }
    if (const auto* p = std::get_if<models::PidBlock>(&b.kind)) {
      s << "kp = " << internal::toml_float(p->proportional_gain)
        << "\nTi = " << internal::toml_float(p->integral_time_s)
        << "\nkd = " << internal::toml_float(p->derivative_gain)
        << "\nTf = " << internal::toml_float(p->derivative_filter_time_s) << "\n";
    } else if (const auto* l = std::get_if<models::LowPass2Block>(&b.kind)) {
      s << "omega_rad_s = " << internal::toml_float(l->natural_frequency_rad_s)
        << "\nzeta = " << internal::toml_float(l->damping_ratio) << "\n";
    } else if (const auto* ll = std::get_if<models::LeadLagBlock>(&b.kind)) {
      s << "gain = " << internal::toml_float(ll->gain)
        << "\nzero_rad_s = " << internal::toml_float(ll->zero_frequency_rad_s)
        << "\npole_rad_s = " << internal::toml_float(ll->pole_frequency_rad_s) << "\n";
    } else if (const auto* n = std::get_if<models::NotchBlock>(&b.kind)) {
      s << "omega_rad_s = " << internal::toml_float(n->frequency_rad_s)
        << "\nzeta_zero = " << internal::toml_float(n->zero_damping)
        << "\nzeta_pole = " << internal::toml_float(n->pole_damping) << "\n";
    } else if (const auto* pz = std::get_if<models::PoleZeroPairBlock>(&b.kind)) {
      s << "zero_rad_s = " << internal::toml_float(pz->zero_frequency_rad_s)
        << "\nzeta_zero = " << internal::toml_float(pz->zero_damping)
        << "\npole_rad_s = " << internal::toml_float(pz->pole_frequency_rad_s)
        << "\nzeta_pole = " << internal::toml_float(pz->pole_damping) << "\n";
    } else {
      std::string message = "format_controller_section: a ";
      message += block_kind_name(b.kind);
      message += " block cannot be written to a machine file by ambra";
      throw std::invalid_argument(message);
    }
  }
  if (u != nullptr) {
    const double deg = 180.0 / std::numbers::pi;
    s << "\n[uncertainty]\n"
      << "bearing_gain = [" << internal::toml_float(u->gains.bearing_lower) << ", "
      << internal::toml_float(u->gains.bearing_upper)
      << "]\nbearing_phase_deg = " << internal::toml_float(u->phase_rad * deg)
      << "\nbearing_cross_coupling = " << internal::toml_float(u->cross_coupling)
      << "\nsensor_gain = [" << internal::toml_float(u->gains.sensor_lower) << ", "
      << internal::toml_float(u->gains.sensor_upper) << "]\nstructured_band_hz = ["
      << internal::toml_float(u->structured_min_hz) << ", "
      << internal::toml_float(u->structured_max_hz)
      << "]\nperformance_radius = " << internal::toml_float(u->performance_radius) << "\n";
  }
  return s.str();
}

std::string replace_controller_section(const std::string& text, const std::string& sections) {
  // Keep every line outside [controller], [[controller.blocks]] and [uncertainty]; put the new
  // sections where [controller] was.
  std::istringstream in(text);
  std::string line, out;
  bool skipping = false, inserted = false;
  while (std::getline(in, line)) {
    std::string trimmed = line.substr(0, line.find('#'));
    trimmed.erase(0, trimmed.find_first_not_of(" \t"));
    // A table header starts with [ or [[ and a key; a continuation line of a multi-line array
    // ("            [0.36, 1.0]]") starts with [ and a number.
    const std::size_t key_at = trimmed.rfind("[[", 0) == 0 ? 2 : 1;
    const bool header = !trimmed.empty() && trimmed[0] == '[' && trimmed.size() > key_at &&
                        (std::isalpha(static_cast<unsigned char>(trimmed[key_at])) ||
                         trimmed[key_at] == '"' || trimmed[key_at] == '_');
    if (header) {
      const bool ours = trimmed.rfind("[controller]", 0) == 0 ||
                        trimmed.rfind("[[controller.", 0) == 0 ||
                        trimmed.rfind("[uncertainty]", 0) == 0;
      if (ours && !inserted) {
        out += sections;
        out += "\n";
        inserted = true;
      }
      skipping = ours;
    }
    if (!skipping) {
      out += line;
      out += "\n";
    }
  }
  if (!inserted) {
    out += "\n";
    out += sections;
  }
  return out;
}

std::string format_modal_tuning_summary(const std::string& name,
                                        const synthesis::ModalTuningResult& r,
                                        const synthesis::ModalTuningTargets& t) {
  std::ostringstream s;
  const double deg = 180.0 / std::numbers::pi;
  s << "Modal controller redesign: " << name << " (paper 000, section 5)\n";
  s << "  targets: certified current-stiffness interval >= ["
    << fixed(t.uncertainty.gains.bearing_lower) << ", " << fixed(t.uncertainty.gains.bearing_upper)
    << "] with +-" << fixed(t.uncertainty.phase_rad * deg) << " deg phase and sensors ["
    << fixed(t.uncertainty.gains.sensor_lower) << ", " << fixed(t.uncertainty.gains.sensor_upper)
    << "]; regions outside the circle r = " << fixed(t.uncertainty.performance_radius)
    << " around -1;\n"
    << "           bending phase tolerance (" << fixed(t.bending_band_min_hz) << "-"
    << fixed(t.bending_band_max_hz) << " Hz, D-scaled) above the original's;\n"
    << "           controller gain max sigma(G_C) over " << fixed(t.controller_band_min_hz) << "-"
    << fixed(t.controller_band_max_hz) << " Hz ";
  if (std::isfinite(t.controller_gain_ratio)) {
    s << "at most " << fixed(t.controller_gain_ratio) << " x the original's\n";
  } else {
    s << "reported, not limited (--controller-gain-ratio)\n";
  }
  s << "  search: NLopt subplex, " << r.evaluations << " evaluations, score "
    << fixed(r.start_score) << " (modal equivalent) -> " << fixed(r.score)
    << " (>= 0: every target met)\n\n";
  s << "  speed [1/min]  design            certified interval    circle penetration  bending "
       "+-phase [deg]  controller peak [A/m]\n";
  const auto rows = [&](const char* label, const std::vector<synthesis::ModalMargins>& ms) {
    for (const auto& m : ms) {
      s << "  " << pad(fixed(m.speed_rpm), 15) << pad(label, 18);
      if (!m.nominal_stable) {
        s << "nominal loop unstable\n";
        continue;
      }
      std::string interval = "[";
      interval += fixed(m.gain_lower);
      interval += ", ";
      interval += fixed(m.gain_upper);
      interval += "]";
      std::string peak = fixed(m.controller_peak_a_per_m);
      peak += " at ";
      peak += fixed(m.controller_peak_hz);
      peak += " Hz";
      s << pad(interval, 22) << pad(fixed(m.penetration), 20) << pad(fixed(m.bending_phase_deg), 23)
        << peak << "\n";
    }
  };
  rows("original", r.original_margins);
  rows("modal equivalent", r.start_margins);
  rows("redesign", r.redesign_margins);
  s << "  (penetration > 0: inside the circle; the interval must contain ["
    << fixed(t.uncertainty.gains.bearing_lower) << ", " << fixed(t.uncertainty.gains.bearing_upper)
    << "])\n";
  s << "\nTargets met: " << (r.targets_met ? "yes" : "NO") << "\n";
  if (!r.targets_met) {
    for (std::size_t i = 0; i < r.redesign_margins.size(); ++i) {
      const synthesis::ModalMargins& m = r.redesign_margins[i];
      const synthesis::ModalMargins& o = r.original_margins[i];
      if (!m.nominal_stable) {
        s << "  at " << fixed(m.speed_rpm) << " 1/min the nominal loop is unstable\n";
        continue;
      }
      if (m.gain_lower > t.uncertainty.gains.bearing_lower) {
        s << "  at " << fixed(m.speed_rpm) << " 1/min the certificate stops at "
          << fixed(m.gain_lower) << " x the current stiffness, above "
          << fixed(t.uncertainty.gains.bearing_lower) << "\n";
      }
      if (m.gain_upper < t.uncertainty.gains.bearing_upper) {
        s << "  at " << fixed(m.speed_rpm) << " 1/min it stops at " << fixed(m.gain_upper)
          << ", below " << fixed(t.uncertainty.gains.bearing_upper) << "\n";
      }
      if (m.penetration > -t.performance_clearance) {
        s << "  at " << fixed(m.speed_rpm) << " 1/min the regions enter the circle by "
          << fixed(m.penetration) << "\n";
      }
      if (m.bending_phase_deg < o.bending_phase_deg) {
        s << "  at " << fixed(m.speed_rpm) << " 1/min the bending phase tolerance "
          << fixed(m.bending_phase_deg) << " deg is below the original's "
          << fixed(o.bending_phase_deg) << "\n";
      }
      if (i == 0 &&
          m.controller_peak_a_per_m > t.controller_gain_ratio * o.controller_peak_a_per_m) {
        s << "  the controller's peak gain " << fixed(m.controller_peak_a_per_m) << " A/m exceeds "
          << fixed(t.controller_gain_ratio) << " x the original's "
          << fixed(o.controller_peak_a_per_m) << "\n";
      }
    }
  }
  return s.str();
}

}  // namespace ambra::io

namespace ambra::io {

nlohmann::json state_space_json(const lti::StateSpace& g) {
  nlohmann::json poles = nlohmann::json::array();
  for (const std::complex<double>& p : lti::poles(g)) poles.push_back(json_complex(p));
  return {{"order", g.num_states()}, {"inputs", g.input_names()}, {"outputs", g.output_names()},
          {"a", json_matrix(g.a())}, {"b", json_matrix(g.b())},   {"c", json_matrix(g.c())},
          {"d", json_matrix(g.d())}, {"poles_rad_s", poles}};
}

nlohmann::json to_json(const synthesis::HinfSynthesisResult& r) {
  const synthesis::RankConditions& rc = r.rank_conditions;
  nlohmann::json trials = nlohmann::json::array();
  for (const synthesis::GammaTrial& t : r.trials) {
    trials.push_back({{"gamma", json_number(t.gamma)},
                      {"admissible", t.admissible},
                      {"infeasible", t.infeasible},
                      {"outcome", t.outcome}});
  }
  nlohmann::json j = {
      {"status", synthesis_status_name(r.status)},
      {"rank_conditions",
       {{"d12_full_column_rank", rc.d12_full_column_rank},
        {"d12_relative_min_singular_value", json_number(rc.d12_min_singular_value)},
        {"d21_full_row_rank", rc.d21_full_row_rank},
        {"d21_relative_min_singular_value", json_number(rc.d21_min_singular_value)},
        {"control_no_axis_zeros", rc.control_no_axis_zeros},
        {"control_axis_zero_distance", json_number(rc.control_axis_zero_distance)},
        {"measurement_no_axis_zeros", rc.measurement_no_axis_zeros},
        {"measurement_axis_zero_distance", json_number(rc.measurement_axis_zero_distance)},
        {"failures", rc.failures()}}},
      {"trials", trials}};
  if (r.status == synthesis::HinfSynthesisResult::Status::kOk) {
    j["gamma"] = json_number(r.gamma);
    j["gamma_infeasible"] = json_number(r.gamma_infeasible);
    j["gamma_not_reached"] = json_number(r.gamma_not_reached);
    j["closed_loop_norm"] = json_number(r.closed_loop_norm);
    j["closed_loop_spectral_abscissa_1_s"] = json_number(r.closed_loop_spectral_abscissa);
    j["rcond"] = {{"control", json_number(r.rcond[0])},
                  {"measurement", json_number(r.rcond[1])},
                  {"x_riccati", json_number(r.rcond[2])},
                  {"y_riccati", json_number(r.rcond[3])}};
    j["controller"] = state_space_json(r.controller);
  }
  return j;
}

nlohmann::json to_json(const BearingSynthesisResult& r) {
  nlohmann::json j = {{"configuration", configuration_name(r.options.configuration)},
                      {"minimize", target_name(r.options.target)},
                      {"control_weight", json_number(r.options.control_weight)},
                      {"p0_rad_s", json_number(r.pole_zero.p0_rad_s)},
                      {"z0_rad_s", json_number(r.pole_zero.z0_rad_s)},
                      {"unconstrained_bound", json_number(r.unconstrained_bound)},
                      {"status", synthesis_status_name(r.hinf.status)},
                      {"synthesis", to_json(r.hinf)}};
  if (r.hinf.status != synthesis::HinfSynthesisResult::Status::kOk) return j;
  j["achieved"] = json_number(r.achieved);
  j["bound"] = json_number(bound_of(r));
  j["bound_respected"] = r.bound_respected;
  j["theorem"] = r.theorem;
  j["constrained_bound"] = json_optional(r.constrained_bound);
  if (r.measured) {
    const auto& c = r.measured->constraint;
    j["constraint"] = {{"wc_rad_s", json_number(c.bandwidth_rad_s)},
                       {"rho", json_number(c.level)},
                       {"k", c.relative_degree},
                       {"t_bandwidth_rad_s", json_number(r.measured->t_bandwidth_rad_s)},
                       {"points_per_decade", r.measured->points_per_decade}};
  } else {
    j["constraint"] = nullptr;
  }
  j["loop"] = {{"stable", r.loop.stable},
               {"sensitivity_peak", json_number(r.loop.sensitivity)},
               {"sensitivity_peak_rad_s", json_number(r.loop.sensitivity_peak_rad_s)},
               {"complementary_peak", json_number(r.loop.complementary)},
               {"complementary_peak_rad_s", json_number(r.loop.complementary_peak_rad_s)},
               {"control_sensitivity_peak", json_number(r.loop.control_sensitivity)}};
  j["controller"] = state_space_json(r.controller);
  return j;
}

nlohmann::json to_json(const synthesis::ModalMargins& m) {
  return {{"speed_rpm", json_number(m.speed_rpm)},
          {"nominal_stable", m.nominal_stable},
          {"gain_lower", json_number(m.gain_lower)},
          {"gain_upper", json_number(m.gain_upper)},
          {"performance_penetration", json_number(m.penetration)},
          {"bending_phase_deg", json_number(m.bending_phase_deg)},
          {"controller_peak_a_per_m", json_number(m.controller_peak_a_per_m)},
          {"controller_peak_hz", json_number(m.controller_peak_hz)}};
}

nlohmann::json to_json(const synthesis::ModalChannelParameters& c) {
  return {{"kp", json_number(c.kp)},
          {"Ti_s", json_number(c.ti_s)},
          {"Td_s", json_number(c.td_s)},
          {"lowpass",
           {{"omega_rad_s", json_number(c.lowpass_rad_s)}, {"zeta", json_number(c.lowpass_zeta)}}},
          {"pole_zero_pair",
           {{"zero_rad_s", json_number(c.pair_zero_rad_s)},
            {"zeta_zero", json_number(c.pair_zero_zeta)},
            {"pole_rad_s", json_number(c.pair_pole_rad_s)},
            {"zeta_pole", json_number(c.pair_pole_zeta)}}}};
}

nlohmann::json to_json(const synthesis::ModalControllerParameters& p) {
  return {{"translation", to_json(p.translation)},
          {"tilt", to_json(p.tilt)},
          {"Tf_s", json_number(p.derivative_filter_s)}};
}

nlohmann::json to_json(const synthesis::ModalTuningResult& r) {
  nlohmann::json original = nlohmann::json::array(), start = nlohmann::json::array(),
                 redesign = nlohmann::json::array();
  for (const auto& m : r.original_margins) original.push_back(to_json(m));
  for (const auto& m : r.start_margins) start.push_back(to_json(m));
  for (const auto& m : r.redesign_margins) redesign.push_back(to_json(m));
  return {{"original", original},           {"modal_equivalent", start},
          {"redesign", redesign},           {"start_parameters", to_json(r.start)},
          {"parameters", to_json(r.tuned)}, {"start_score", json_number(r.start_score)},
          {"score", json_number(r.score)},  {"evaluations", r.evaluations},
          {"targets_met", r.targets_met}};
}

}  // namespace ambra::io
