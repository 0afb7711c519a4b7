#include "ambra/io/lti_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <variant>

#include "ambra/io/enum_names.hpp"
#include "ambra/io/json_format.hpp"
#include "ambra/io/svg_plot.hpp"
#include "ambra/lti/frequency_grid.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/constants.hpp"
#include "plot_styles.hpp"
#include "text_format.hpp"

namespace ambra::io {

namespace {

using numerics::kTwoPi;

std::vector<std::complex<double>> values(const std::vector<analysis::Root>& roots) {
  std::vector<std::complex<double>> v;
  for (const auto& r : roots) v.push_back(r.value_rad_s);
  return v;
}

}  // namespace

std::vector<ReportFile> render_lti_figures(const models::LtiModel& model,
                                           const analysis::LtiAnalysis& result) {
  const auto poles = values(result.poles);
  const auto zeros = values(result.transmission_zeros);
  const auto [lo, hi] = lti::default_frequency_range(poles, zeros);
  const std::vector<double> omega = lti::pole_aware_grid(poles, lo, hi);
  const lti::FrequencyResponse response = std::visit(
      [&](const auto& sys) { return lti::frequency_response(sys, omega); }, model.system);
  const auto outputs = static_cast<int>(result.outputs.size());
  const auto inputs = static_cast<int>(result.inputs.size());

  std::vector<PlotSeries> magnitude, phase;
  std::ostringstream csv;
  csv.precision(10);
  csv << "frequency_hz";
  for (int i = 0; i < outputs; ++i) {
    for (int j = 0; j < inputs; ++j) {
      const std::string pair = result.outputs[static_cast<std::size_t>(i)] + "/" +
                               result.inputs[static_cast<std::size_t>(j)];
      magnitude.push_back({pair, {}, {}, false});
      phase.push_back({pair, {}, {}, false});
      csv << ",magnitude " << pair << ",phase_deg " << pair;
    }
  }
  csv << '\n';
  // Unwrapped along the grid per channel (last phase of each channel).
  std::vector<double> last(magnitude.size(), std::nan(""));
  for (std::size_t k = 0; k < omega.size(); ++k) {
    const double hz = omega[k] / kTwoPi;
    csv << hz;
    for (int i = 0; i < outputs; ++i) {
      for (int j = 0; j < inputs; ++j) {
        const auto c = static_cast<std::size_t>(i * inputs + j);
        double mag = std::nan(""), deg = std::nan("");
        if (response.status[k] == lti::ResponseStatus::kOk) {
          const std::complex<double> g = response.values[k](i, j);
          mag = std::abs(g);
          deg = internal::unwrapped_degrees(g, last[c]);
          if (mag > 0.0) last[c] = deg;
        }
        magnitude[c].x.push_back(hz);
        magnitude[c].y.push_back(mag);
        phase[c].x.push_back(hz);
        phase[c].y.push_back(mag > 0.0 ? deg : std::nan(""));
        if (std::isfinite(mag)) {
          csv << ',' << mag << ',' << deg;
        } else {
          csv << ",,";  // at a pole on the axis: no value (the curve breaks there)
        }
      }
    }
    csv << '\n';
  }
  std::vector<ReportFile> files{
      {"bode.svg",
       internal::render_bode(std::move(magnitude), std::move(phase), "Bode diagram - " + model.name,
                             "magnitude [output/input]", "Phase - " + model.name, "phase [deg]")},
      {"bode.csv", csv.str()}};

  PlotSeries pole_series{"poles", {}, {}, true, false};
  for (const auto& p : result.poles) {
    pole_series.x.push_back(p.value_rad_s.real());
    pole_series.y.push_back(p.value_rad_s.imag());
    pole_series.point_labels.push_back(internal::fixed(p.natural_frequency_hz) + " Hz, zeta " +
                                       internal::fixed(p.damping.value_or(0.0)));
  }
  PlotSeries zero_series{"transmission zeros", {}, {}, true, false};
  zero_series.color = "#D55E00";
  for (const auto& z : result.transmission_zeros) {
    zero_series.x.push_back(z.value_rad_s.real());
    zero_series.y.push_back(z.value_rad_s.imag());
    zero_series.point_labels.push_back(internal::fixed(z.natural_frequency_hz) + " Hz");
  }
  PlotOptions pz;
  pz.title = "Poles and zeros - " + model.name;
  pz.x_label = "Re s [rad/s]";
  pz.y_label = "Im s [rad/s]";
  std::vector<PlotSeries> roots{pole_series};
  if (!zero_series.x.empty()) roots.push_back(zero_series);
  if (!pole_series.x.empty()) files.push_back({"pole_zero.svg", render_line_plot(roots, pz)});

  if (outputs == 1 && inputs == 1) {
    PlotSeries positive{"L(jw), w > 0", {}, {}, false};
    PlotSeries negative{"w < 0 (mirror)", {}, {}, false};
    negative.dashed = true;
    negative.color = positive.color = "#0072B2";
    for (std::size_t k = 0; k < omega.size(); ++k) {
      if (response.status[k] != lti::ResponseStatus::kOk) {
        positive.x.push_back(std::nan(""));
        positive.y.push_back(std::nan(""));
        continue;
      }
      const std::complex<double> l = response.values[k](0, 0);
      positive.x.push_back(l.real());
      positive.y.push_back(l.imag());
      negative.x.push_back(l.real());
      negative.y.push_back(-l.imag());
    }
    PlotSeries circle = internal::circle_series("unit circle", 0.0, 1.0);
    circle.color = "#888888";
    PlotSeries critical{"-1", {-1.0}, {0.0}, true, false};
    critical.color = "#CC0000";
    files.push_back({"nyquist.svg", render_line_plot({positive, negative, circle, critical},
                                                     internal::complex_plane_plot(
                                                         "Nyquist diagram of L - " + model.name,
                                                         -3.0, 1.5, -2.0, 2.0))});
  }
  return files;
}

}  // namespace ambra::io

namespace ambra::io {

namespace {

using analysis::LtiAnalysis;
using analysis::Root;

double to_hz(double omega_rad_s) { return omega_rad_s / kTwoPi; }

// %.6g, with the text policy for numbers that are not finite (internal::non_finite_text).
std::string fmt(double x) {
  if (!std::isfinite(x)) return internal::non_finite_text(x);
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

}  // namespace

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
  out["stability"] = stability_verdict_name(a.stability);
  out["poles"] = roots_json(a.poles);
  out["transmission_zeros"] = roots_json(a.transmission_zeros);
  out["dc_gain"] = {
      {"status", dc_gain_status_name(a.dc_gain_status)},
      {"value", a.dc_gain_status == LtiAnalysis::DcGainStatus::kOk ? json_matrix(a.dc_gain)
                                                                   : nlohmann::json(nullptr)}};
  out["hinf_norm"] = {{"status", hinf_status_name(a.hinf_status)},
                      {"value", json_number(a.hinf_norm)},
                      {"peak_frequency_rad_s", json_number(a.hinf_peak.rad_s)},
                      {"peak_frequency_hz", json_number(a.hinf_peak.hz)},
                      {"iterations", a.hinf_iterations}};
  nlohmann::json loop = {{"status", loop_status_name(a.loop_status)}};
  if (a.loop) {
    const lti::StabilityMargins& m = a.loop->margins;
    loop["closed_loop_stable"] = m.closed_loop_stable;
    loop["closed_loop_stability"] = stability_verdict_name(a.loop->closed_loop_stability);
    loop["consistent_with_poles"] = a.loop->consistent;
    loop["closed_loop_poles"] = roots_json(a.loop->closed_loop_poles);
    nlohmann::json gains = nlohmann::json::array();
    for (const auto& g : m.gain_margins) {
      gains.push_back({{"gain", json_number(g.gain)},
                       {"gain_db", json_number(g.gain_db)},
                       {"frequency_rad_s", json_number(g.frequency_rad_s)},
                       {"frequency_hz", json_number(to_hz(g.frequency_rad_s))}});
    }
    loop["gain_margins"] = std::move(gains);
    nlohmann::json phases = nlohmann::json::array();
    for (const auto& p : m.phase_margins) {
      phases.push_back({{"phase_deg", json_number(p.phase_deg)},
                        {"frequency_rad_s", json_number(p.frequency_rad_s)},
                        {"frequency_hz", json_number(to_hz(p.frequency_rad_s))},
                        {"delay_margin_s", json_number(p.delay_margin_s)}});
    }
    loop["phase_margins"] = std::move(phases);
    loop["delay_margin_s"] = json_number(m.delay_margin_s);
    loop["modulus_margin"] = json_number(m.modulus_margin);
    loop["sensitivity_peak"] = json_number(a.loop->sensitivity_peak);
    loop["sensitivity_peak_frequency_rad_s"] = json_number(m.sensitivity_peak_frequency_rad_s);
    loop["sensitivity_peak_frequency_hz"] = json_number(to_hz(m.sensitivity_peak_frequency_rad_s));
    loop["disk_margin"] = {{"alpha", json_number(m.disk_margin)},
                           {"gain_lower", json_number(m.disk_gain_lower)},
                           {"gain_upper", json_number(m.disk_gain_upper)},
                           {"phase_deg", json_number(m.disk_phase_deg)}};
  }
  out["loop"] = std::move(loop);
  return out;
}

std::string format_lti_summary(const LtiAnalysis& a) {
  std::ostringstream out;
  std::vector<std::pair<std::string, std::string>> fields;
  fields.emplace_back("system", a.name);
  if (!a.description.empty()) fields.emplace_back("description", a.description);
  fields.emplace_back("file", a.source);
  fields.emplace_back("overrides",
                      a.overrides.empty() ? "none" : internal::comma_separated(a.overrides));
  fields.emplace_back("form", a.form == "state_space" ? "state space" : "transfer function");
  fields.emplace_back("order", std::to_string(a.order) + (a.order == 1 ? " state" : " states"));
  fields.emplace_back(
      "inputs", std::to_string(a.inputs.size()) + " (" + internal::comma_separated(a.inputs) + ")");
  fields.emplace_back("outputs", std::to_string(a.outputs.size()) + " (" +
                                     internal::comma_separated(a.outputs) + ")");
  fields.emplace_back("stable", a.stable ? "yes"
                                : a.stability == lti::StabilityVerdict::kMarginal
                                    ? "no (marginal: a pole on the imaginary axis)"
                                    : "no");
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
    out << (a.stability == lti::StabilityVerdict::kMarginal
                ? "  not defined: a pole on the imaginary axis\n"
                : "  not defined: the system is unstable\n");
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
  out << "  closed loop stable  "
      << (m.closed_loop_stable ? "yes"
          : a.loop->closed_loop_stability == lti::StabilityVerdict::kMarginal
              ? "no (marginal: a closed-loop pole on the imaginary axis)"
              : "no")
      << "\n";
  if (!a.loop->consistent) {
    out << "  INCONCLUSIVE: the roots of d + n and the closed-loop eigenvalues disagree\n";
  }
  out << "\n";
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

}  // namespace ambra::io
