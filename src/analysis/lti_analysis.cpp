#include "ambra/analysis/lti_analysis.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/poles_zeros.hpp"

namespace ambra::analysis {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double to_hz(double omega_rad_s) { return omega_rad_s / (2.0 * std::numbers::pi); }

Frequency make_frequency(double omega_rad_s) {
  // hinf_norm() reports a supremum approached as ω → ∞ with the largest double.
  if (omega_rad_s >= std::numeric_limits<double>::max()) return {kInf, kInf};
  return {omega_rad_s, to_hz(omega_rad_s)};
}

// ---- JSON --------------------------------------------------------------------------------------

nlohmann::json number(double x) { return json_number(x); }

nlohmann::json matrix_json(const Eigen::MatrixXd& m) { return json_matrix(m); }

const char* hinf_status_name(lti::HinfNorm::Status status) {
  switch (status) {
    case lti::HinfNorm::Status::kOk:
      return "ok";
    case lti::HinfNorm::Status::kUnstable:
      return "unstable";
    case lti::HinfNorm::Status::kNotConverged:
      return "not_converged";
  }
  return "unknown";
}

const char* loop_status_name(LtiAnalysis::LoopStatus status) {
  switch (status) {
    case LtiAnalysis::LoopStatus::kOk:
      return "ok";
    case LtiAnalysis::LoopStatus::kNotSiso:
      return "not_siso";
    case LtiAnalysis::LoopStatus::kNotRequested:
      return "not_requested";
    case LtiAnalysis::LoopStatus::kNotWellPosed:
      return "not_well_posed";
  }
  return "unknown";
}

// ---- text --------------------------------------------------------------------------------------

std::string fmt(double x) {
  if (std::isnan(x)) return "-";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

std::string fmt(const std::optional<double>& x) { return x ? fmt(*x) : "-"; }

/// Columns right-aligned to their widest cell, the first column left-aligned.
class Table {
 public:
  explicit Table(std::vector<std::string> header) { rows_.push_back(std::move(header)); }
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void write(std::ostringstream& out, const std::string& indent) const {
    std::vector<std::size_t> widths;
    for (const auto& row : rows_) {
      widths.resize(std::max(widths.size(), row.size()), 0);
      for (std::size_t j = 0; j < row.size(); ++j) widths[j] = std::max(widths[j], row[j].size());
    }
    for (const auto& row : rows_) {
      std::string line = indent;
      for (std::size_t j = 0; j < row.size(); ++j) {
        const std::string pad(widths[j] - row[j].size(), ' ');
        line += j == 0 ? row[j] + pad : "  " + pad + row[j];
      }
      while (!line.empty() && line.back() == ' ') line.pop_back();
      out << line << '\n';
    }
  }

 private:
  std::vector<std::vector<std::string>> rows_;
};

void write_roots(std::ostringstream& out, const std::string& indent, const std::string& title,
                 const std::vector<Root>& roots) {
  out << indent << title << " (" << roots.size() << ")\n";
  if (roots.empty()) {
    out << indent << "  none\n";
    return;
  }
  Table table({"#", "real [rad/s]", "imag [rad/s]", "wn [rad/s]", "fn [Hz]", "damping [-]"});
  for (std::size_t k = 0; k < roots.size(); ++k) {
    const Root& r = roots[k];
    table.add({std::to_string(k + 1), fmt(r.value_rad_s.real()), fmt(r.value_rad_s.imag()),
               fmt(r.natural_frequency_rad_s), fmt(r.natural_frequency_hz), fmt(r.damping)});
  }
  table.write(out, indent + "  ");
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

LtiAnalysis analyze_lti(const io::LtiModel& model, const LtiAnalysisOptions& options) {
  LtiAnalysis result;
  result.name = model.name;
  result.description = model.description;
  result.source = model.source;
  result.overrides = model.overrides;

  const auto* tf = std::get_if<lti::TransferFunction>(&model.system);
  const lti::StateSpace ss = tf != nullptr ? lti::to_state_space(*tf, options.realization_tolerance)
                                           : std::get<lti::StateSpace>(model.system);
  result.form = tf != nullptr ? "transfer_function" : "state_space";
  result.order = ss.num_states();
  result.inputs = tf != nullptr ? tf->input_names() : ss.input_names();
  result.outputs = tf != nullptr ? tf->output_names() : ss.output_names();
  result.poles = make_roots(lti::poles(ss));
  result.transmission_zeros = make_roots(lti::transmission_zeros(ss, options.zero_tolerance));
  result.stable = lti::is_stable(ss);

  const lti::DcGain dc = lti::dc_gain(ss);
  result.dc_gain_status = dc.status == lti::DcGain::Status::kOk
                              ? LtiAnalysis::DcGainStatus::kOk
                              : LtiAnalysis::DcGainStatus::kPoleAtOrigin;
  if (dc.status == lti::DcGain::Status::kOk) result.dc_gain = dc.value;

  const lti::HinfNorm hinf = lti::hinf_norm(ss, options.hinf);
  result.hinf_status = hinf.status;
  result.hinf_iterations = hinf.iterations;
  if (hinf.status == lti::HinfNorm::Status::kUnstable) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    result.hinf_norm = kInf;
    result.hinf_peak = {nan, nan};
  } else {
    result.hinf_norm = hinf.value;
    result.hinf_peak = make_frequency(hinf.peak_frequency_rad_s);
  }

  if (!ss.is_siso()) {
    result.loop_status = LtiAnalysis::LoopStatus::kNotSiso;
  } else if (!options.compute_margins) {
    result.loop_status = LtiAnalysis::LoopStatus::kNotRequested;
  } else if (ss.d()(0, 0) == -1.0) {
    // 1 + L(s) → 0 as s → ∞: u = r - y has no solution, there is no closed loop to assess.
    result.loop_status = LtiAnalysis::LoopStatus::kNotWellPosed;
  } else {
    LoopMargins loop;
    loop.margins = tf != nullptr ? lti::stability_margins(*tf) : lti::stability_margins(ss);
    const lti::StateSpace unity = lti::StateSpace::Gain(Eigen::MatrixXd::Identity(1, 1));
    loop.closed_loop_poles = make_roots(lti::poles(lti::feedback(ss, unity)));
    loop.sensitivity_peak =
        loop.margins.modulus_margin > 0.0 ? 1.0 / loop.margins.modulus_margin : kInf;
    result.loop = std::move(loop);
  }
  return result;
}

nlohmann::json to_json(const LtiAnalysis& a) {
  nlohmann::json out;
  out["analysis"] = "lti";
  out["system"] = {{"name", a.name},
                   {"description", a.description},
                   {"source", a.source},
                   {"form", a.form},
                   {"overrides", a.overrides}};
  out["order"] = a.order;
  out["inputs"] = a.inputs;
  out["outputs"] = a.outputs;
  out["stable"] = a.stable;
  out["poles"] = roots_json(a.poles);
  out["transmission_zeros"] = roots_json(a.transmission_zeros);
  if (a.dc_gain_status == LtiAnalysis::DcGainStatus::kOk) {
    out["dc_gain"] = {{"status", "ok"}, {"value", matrix_json(a.dc_gain)}};
  } else {
    out["dc_gain"] = {{"status", "pole_at_origin"}, {"value", nullptr}};
  }
  out["hinf_norm"] = {{"status", hinf_status_name(a.hinf_status)},
                      {"value", number(a.hinf_norm)},
                      {"peak_frequency_rad_s", number(a.hinf_peak.rad_s)},
                      {"peak_frequency_hz", number(a.hinf_peak.hz)},
                      {"iterations", a.hinf_iterations}};
  nlohmann::json loop = {{"status", loop_status_name(a.loop_status)}};
  if (a.loop) {
    const lti::StabilityMargins& m = a.loop->margins;
    loop["closed_loop_stable"] = m.closed_loop_stable;
    loop["closed_loop_poles"] = roots_json(a.loop->closed_loop_poles);
    nlohmann::json gains = nlohmann::json::array();
    for (const auto& g : m.gain_margins) {
      gains.push_back({{"gain", number(g.gain)},
                       {"gain_db", number(g.gain_db)},
                       {"frequency_rad_s", number(g.frequency_rad_s)},
                       {"frequency_hz", number(to_hz(g.frequency_rad_s))}});
    }
    loop["gain_margins"] = std::move(gains);
    nlohmann::json phases = nlohmann::json::array();
    for (const auto& p : m.phase_margins) {
      phases.push_back({{"phase_deg", number(p.phase_deg)},
                        {"frequency_rad_s", number(p.frequency_rad_s)},
                        {"frequency_hz", number(to_hz(p.frequency_rad_s))},
                        {"delay_margin_s", number(p.delay_margin_s)}});
    }
    loop["phase_margins"] = std::move(phases);
    loop["delay_margin_s"] = number(m.delay_margin_s);
    loop["modulus_margin"] = number(m.modulus_margin);
    loop["sensitivity_peak"] = number(a.loop->sensitivity_peak);
    loop["sensitivity_peak_frequency_rad_s"] = number(m.sensitivity_peak_frequency_rad_s);
    loop["sensitivity_peak_frequency_hz"] = number(to_hz(m.sensitivity_peak_frequency_rad_s));
    loop["disk_margin"] = {{"alpha", number(m.disk_margin)},
                           {"gain_lower", number(m.disk_gain_lower)},
                           {"gain_upper", number(m.disk_gain_upper)},
                           {"phase_deg", number(m.disk_phase_deg)}};
  }
  out["loop"] = std::move(loop);
  return out;
}

std::string format_summary(const LtiAnalysis& a) {
  std::ostringstream out;
  std::vector<std::pair<std::string, std::string>> fields;
  fields.emplace_back("system", a.name);
  if (!a.description.empty()) fields.emplace_back("description", a.description);
  fields.emplace_back("file", a.source);
  fields.emplace_back("overrides", a.overrides.empty() ? "none" : join(a.overrides));
  fields.emplace_back("form", a.form == "state_space" ? "state space" : "transfer function");
  fields.emplace_back("order", std::to_string(a.order) + (a.order == 1 ? " state" : " states"));
  fields.emplace_back("inputs", std::to_string(a.inputs.size()) + " (" + join(a.inputs) + ")");
  fields.emplace_back("outputs", std::to_string(a.outputs.size()) + " (" + join(a.outputs) + ")");
  fields.emplace_back("stable", a.stable ? "yes" : "no");
  std::size_t width = 0;
  for (const auto& field : fields) width = std::max(width, field.first.size());
  for (const auto& [key, value] : fields) {
    out << key << std::string(width + 2 - key.size(), ' ') << value << '\n';
  }
  out << '\n';
  write_roots(out, "", "Poles", a.poles);
  out << '\n';
  write_roots(out, "", "Transmission zeros", a.transmission_zeros);
  out << '\n';

  out << "DC gain G(0) [output/input]\n";
  if (a.dc_gain_status == LtiAnalysis::DcGainStatus::kOk) {
    std::vector<std::string> header{""};
    header.insert(header.end(), a.inputs.begin(), a.inputs.end());
    Table table(header);
    for (Eigen::Index i = 0; i < a.dc_gain.rows(); ++i) {
      std::vector<std::string> row{a.outputs[static_cast<std::size_t>(i)]};
      for (Eigen::Index j = 0; j < a.dc_gain.cols(); ++j) row.push_back(fmt(a.dc_gain(i, j)));
      table.add(row);
    }
    table.write(out, "  ");
  } else {
    out << "  not defined: pole at the origin\n";
  }
  out << '\n';

  out << "Hinf norm\n";
  if (a.hinf_status == lti::HinfNorm::Status::kUnstable) {
    out << "  not defined: the system is unstable\n";
  } else {
    Table table({"", "value [-]", "peak at [rad/s]", "peak at [Hz]", "iterations"});
    table.add({"||G||inf", fmt(a.hinf_norm), fmt(a.hinf_peak.rad_s), fmt(a.hinf_peak.hz),
               std::to_string(a.hinf_iterations)});
    table.write(out, "  ");
    if (a.hinf_status == lti::HinfNorm::Status::kNotConverged) {
      out << "  (not converged: the value is a lower bound)\n";
    }
  }
  out << '\n';

  out << "Loop margins (the system as loop transfer function L, closed loop 1/(1+L))\n";
  switch (a.loop_status) {
    case LtiAnalysis::LoopStatus::kNotSiso:
      out << "  not computed: defined for single-input single-output systems only\n";
      return out.str();
    case LtiAnalysis::LoopStatus::kNotRequested:
      out << "  not computed: not requested\n";
      return out.str();
    case LtiAnalysis::LoopStatus::kNotWellPosed:
      out << "  not computed: D = -1, the closed loop is not well posed\n";
      return out.str();
    case LtiAnalysis::LoopStatus::kOk:
      break;
  }
  const lti::StabilityMargins& m = a.loop->margins;
  out << "  closed loop stable  " << (m.closed_loop_stable ? "yes" : "no") << "\n\n";
  out << "  Gain margins (" << m.gain_margins.size() << ")\n";
  if (m.gain_margins.empty()) {
    out << "    none: no phase crossover\n";
  } else {
    Table table({"#", "gain [-]", "gain [dB]", "at [rad/s]", "at [Hz]"});
    for (std::size_t k = 0; k < m.gain_margins.size(); ++k) {
      const auto& g = m.gain_margins[k];
      table.add({std::to_string(k + 1), fmt(g.gain), fmt(g.gain_db), fmt(g.frequency_rad_s),
                 fmt(to_hz(g.frequency_rad_s))});
    }
    table.write(out, "    ");
  }
  out << "  Phase margins (" << m.phase_margins.size() << ")\n";
  if (m.phase_margins.empty()) {
    out << "    none: no gain crossover\n";
  } else {
    Table table({"#", "phase [deg]", "at [rad/s]", "at [Hz]", "delay margin [s]"});
    for (std::size_t k = 0; k < m.phase_margins.size(); ++k) {
      const auto& p = m.phase_margins[k];
      table.add({std::to_string(k + 1), fmt(p.phase_deg), fmt(p.frequency_rad_s),
                 fmt(to_hz(p.frequency_rad_s)), fmt(p.delay_margin_s)});
    }
    table.write(out, "    ");
  }
  out << '\n';
  Table summary({"", "value", "at [rad/s]", "at [Hz]"});
  summary.add({"delay margin [s]", fmt(m.delay_margin_s), "", ""});
  summary.add({"modulus margin [-]", fmt(m.modulus_margin), "", ""});
  summary.add({"sensitivity peak ||S||inf [-]", fmt(a.loop->sensitivity_peak),
               fmt(m.sensitivity_peak_frequency_rad_s),
               fmt(to_hz(m.sensitivity_peak_frequency_rad_s))});
  summary.add({"disk margin alpha [-]", fmt(m.disk_margin), "", ""});
  summary.add({"disk gain range [-]",
               "[" + fmt(m.disk_gain_lower) + ", " + fmt(m.disk_gain_upper) + "]", "", ""});
  summary.add({"disk phase range [deg]", "+/-" + fmt(m.disk_phase_deg), "", ""});
  summary.write(out, "  ");
  out << '\n';
  write_roots(out, "  ", "Closed-loop poles", a.loop->closed_loop_poles);
  return out.str();
}

}  // namespace ambra::analysis
