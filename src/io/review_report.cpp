#include "ambra/io/review_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "ambra/analysis/sensitivity_bounds.hpp"
#include "ambra/io/enum_names.hpp"
#include "ambra/io/machine_report.hpp"
#include "ambra/io/robustness_report.hpp"
#include "ambra/io/rotor_report.hpp"
#include "ambra/io/svg_plot.hpp"
#include "plot_styles.hpp"
#include "text_format.hpp"

namespace ambra::io {

namespace {

using internal::fixed;
using Level = VerdictItem::Level;

std::string speed_tag(double rpm) { return std::to_string(std::lround(rpm)); }

std::string interval(double lo, double hi, int digits = 4) {
  return "[" + fixed(lo, digits) + ", " + fixed(hi, digits) + "]";
}

HtmlBlock paragraph(std::string text, std::string speed = {}) {
  HtmlBlock b;
  b.kind = HtmlBlock::Kind::kParagraph;
  b.text = std::move(text);
  b.speed_rpm = std::move(speed);
  return b;
}

HtmlBlock preformatted(std::string text, std::string speed = {}) {
  HtmlBlock b = paragraph(std::move(text), std::move(speed));
  b.kind = HtmlBlock::Kind::kPreformatted;
  return b;
}

HtmlBlock table_block(HtmlTable table, std::string speed = {}) {
  HtmlBlock b;
  b.kind = HtmlBlock::Kind::kTable;
  b.table = std::move(table);
  b.speed_rpm = std::move(speed);
  return b;
}

// Collects the report's files; figures are written beside report.html and shown inline.
class ReviewWriter {
 public:
  HtmlBlock figure(const ReportFile& svg, std::string caption, std::string speed = {}) {
    files_.push_back(svg);
    HtmlBlock b;
    b.kind = HtmlBlock::Kind::kFigure;
    b.figure = {svg.content, std::move(caption), svg.name};
    b.speed_rpm = std::move(speed);
    return b;
  }
  HtmlBlock table(HtmlTable t, std::string speed = {}) {
    if (!t.file.empty()) files_.push_back({t.file, table_to_csv(t)});
    return table_block(std::move(t), std::move(speed));
  }
  void add(ReportFile f) { files_.push_back(std::move(f)); }
  std::vector<ReportFile> take() { return std::move(files_); }

 private:
  std::vector<ReportFile> files_;
};

// The figures of one analysis renamed per speed ("0rpm_poles.svg") so that speeds do not collide;
// CSV data goes to the writer, SVGs are returned by name.
std::map<std::string, ReportFile> per_speed(std::vector<ReportFile> files, const std::string& tag,
                                            ReviewWriter& writer) {
  std::map<std::string, ReportFile> svgs;
  for (auto& f : files) {
    const std::string base = f.name;
    if (f.name.find("rpm") == std::string::npos) f.name = tag + "rpm_" + f.name;
    if (base.size() > 4 && base.compare(base.size() - 4, 4, ".svg") == 0) {
      svgs.emplace(base, std::move(f));
    } else {
      writer.add(std::move(f));
    }
  }
  return svgs;
}

void check_lengths(const MachineReviewInputs& in) {
  const std::size_t n = in.speeds_rpm.size();
  if (n == 0 || in.stability.size() != n || in.nyquist.size() != n || in.loci.size() != n ||
      in.sensitivity.size() != n || (!in.robustness.empty() && in.robustness.size() != n)) {
    throw std::invalid_argument(
        "machine review: one stability, nyquist, loci and sensitivity result (and robustness "
        "result, if any) per speed expected");
  }
}

Level zone_level(char zone) {
  if (zone == 'A' || zone == 'B') return Level::kPass;
  return zone == 'C' ? Level::kWarning : Level::kFail;
}

// "50000" of "nyquist_bending_50000rpm.svg".
std::string speed_of_file(const std::string& name) {
  const auto begin = name.rfind('_') + 1;
  return name.substr(begin, name.find("rpm", begin) - begin);
}

std::vector<std::string> bound_row(const std::string& name, const std::string& equation,
                                   const analysis::BoundMeaning& b) {
  return {name, equation, fixed(b.bound, 5), fixed(b.margin, 5), std::string(1, b.best_zone)};
}

std::string bearing_line(const models::LevitationBearingParameters& b) {
  return "R = " + fixed(b.resistance_ohm) + " ohm, I0 = " + fixed(b.bias_current_a) +
         " A, G0 = " + fixed(b.nominal_gap_m * 1e3) + " mm, m = " + fixed(b.mass_kg) +
         " kg, N^2 A_g = " + fixed(b.turns * b.turns * b.gap_area_m2) + " m^2";
}

nlohmann::json verdict_json(const std::vector<VerdictItem>& verdict) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& item : verdict) {
    a.push_back({{"question", item.question},
                 {"answer", item.answer},
                 {"level", verdict_level_name(item.level)}});
  }
  return a;
}

}  // namespace

std::vector<VerdictItem> machine_verdict(const MachineReviewInputs& in) {
  check_lengths(in);
  const auto& u = in.machine.uncertainty;
  std::vector<VerdictItem> v;
  {
    bool stable = true, consistent = true;
    std::string answer;
    for (const auto& s : in.stability) {
      stable = stable && s.closed_loop_stable;
      consistent = consistent && s.nyquist_consistent;
      if (!answer.empty()) answer += "; ";
      answer += fixed(s.speed_rpm, 5) +
                " 1/min: " + (s.closed_loop_stable ? "stable" : "UNSTABLE") + " (" +
                std::to_string(s.closed_loop_rhp_poles) + " closed-loop RHP poles)";
    }
    if (!consistent) answer += "; eigenvalues and the Nyquist criterion DISAGREE";
    v.push_back({"Nominally stable at the analysed speeds?", answer,
                 stable && consistent ? Level::kPass : Level::kFail});
  }
  {
    const auto& c = in.campbell;
    std::string answer =
        c.stable_over_range
            ? "yes, at " + std::to_string(c.points.size()) + " speeds from " +
                  fixed(c.points.front().speed_rpm, 5) + " to " +
                  fixed(c.points.back().speed_rpm, 5) + " 1/min"
            : "NO: first unstable at " + fixed(c.first_unstable_speed_rpm, 5) + " 1/min";
    answer += "; least damped pole zeta " + fixed(c.min_damping) + " at " +
              fixed(c.min_damping_frequency_hz) + " Hz (" + c.min_damping_mode + ", " +
              fixed(c.min_damping_speed_rpm, 5) + " 1/min)";
    v.push_back({"Stable over the whole speed range (Campbell)?", answer,
                 c.stable_over_range ? Level::kPass : Level::kFail});
  }
  const double required_phase_deg = u.phase_rad * 180.0 / std::numbers::pi;
  // The diagram, the performance circle and the sensitivities presume a stable nominal loop;
  // where it is not, those answers are failures, not margins.
  bool any_unstable = false;
  for (std::size_t k = 0; k < in.nyquist.size(); ++k) {
    const auto& r = in.nyquist[k];
    const std::string at = " at " + fixed(r.speed_rpm, 5) + " 1/min";
    const std::string required = interval(u.gains.bearing_lower, u.gains.bearing_upper, 3);
    if (!in.stability[k].closed_loop_stable || !r.nominal_stable) {
      any_unstable = true;
      v.push_back({"Certified gain and phase tolerance" + at + "?",
                   "none: the nominal closed loop is unstable, so the diagram certifies nothing",
                   Level::kFail});
      continue;
    }
    if (!r.nominal_certified) {
      v.push_back({"Certified gain tolerance" + at + " covers " + required + "?",
                   "no certificate: -1 lies inside the nominal regions", Level::kFail});
    } else {
      v.push_back({"Certified gain tolerance" + at + " covers " + required + "?",
                   std::string(r.design_covered ? "yes" : "NO") + ": the regions certify K_B in " +
                       interval(r.robust_gain.lower, r.robust_gain.upper) +
                       " (exact for k*I: " + interval(r.exact_gain.lower, r.exact_gain.upper) + ")",
                   r.design_covered ? Level::kPass : Level::kFail});
    }
    const bool phase_ok = r.nominal_certified && r.robust_phase_deg >= required_phase_deg;
    if (required_phase_deg > 0.0) {
      v.push_back(
          {"Certified phase tolerance" + at + " covers +-" + fixed(required_phase_deg, 3) + " deg?",
           std::string(phase_ok ? "yes" : "NO") + ": +-" + fixed(r.robust_phase_deg) +
               " deg certified at unit gains",
           phase_ok ? Level::kPass : Level::kFail});
    } else {
      v.push_back({"Phase tolerance" + at + "?",
                   "+-" + fixed(r.robust_phase_deg) +
                       " deg certified at unit gains (the file requires none: "
                       "uncertainty.bearing_phase_deg = 0)",
                   r.nominal_certified ? Level::kInformation : Level::kFail});
    }
    for (const auto& p : r.performance) {
      if (std::abs(p.scale - 1.0) > 1e-12) continue;
      v.push_back({"Regions outside the performance circle (r = " + fixed(u.performance_radius, 2) +
                       ")" + at + "?",
                   (p.depth > 0 ? "NO: they enter it by " : "yes: clear by ") +
                       fixed(std::abs(p.depth)) + " at " + fixed(p.frequency_hz) + " Hz",
                   p.depth > 0 ? Level::kWarning : Level::kPass});
    }
  }
  // ISO 14839-3: the worst zone of each bearing axis over the speeds.
  std::map<std::string, std::pair<analysis::ChannelSensitivityPeak, double>> worst;
  std::vector<std::string> order;
  for (const auto& s : in.sensitivity) {
    for (const auto& c : s.input_channels) {
      auto it = worst.find(c.channel);
      if (it == worst.end()) {
        order.push_back(c.channel);
        worst.emplace(c.channel, std::make_pair(c, s.speed_rpm));
      } else if (c.peak > it->second.first.peak) {
        it->second = {c, s.speed_rpm};
      }
    }
  }
  for (const auto& name : order) {
    const auto& [c, rpm] = worst.at(name);
    if (any_unstable) {
      v.push_back({"ISO 14839-3 zone of axis " + name + "?",
                   "none: |S| of an unstable closed loop is not its sensitivity", Level::kFail});
      continue;
    }
    v.push_back({"ISO 14839-3 zone of axis " + name + "?",
                 std::string("zone ") + c.zone + ": peak |S| " + fixed(c.peak) + " at " +
                     fixed(c.frequency_hz) + " Hz, " + fixed(rpm, 5) + " 1/min",
                 zone_level(c.zone)});
  }
  for (const auto& r : in.robustness) {
    const auto exact = std::find_if(r.methods.begin(), r.methods.end(),
                                    [](const auto& m) { return m.name == "worst_case_search"; });
    if (exact == r.methods.end()) continue;
    const bool robust = exact->margin >= 1.0;
    v.push_back(
        {"Robustly stable for the file's whole set at " + fixed(r.speed_rpm, 5) + " 1/min (K_B " +
             interval(r.full_set.bearing_lower, r.full_set.bearing_upper, 3) + ", K_S " +
             interval(r.full_set.sensor_lower, r.full_set.sensor_upper, 3) + ")?",
         std::string(robust ? "yes" : "NO") + ": worst-case-search margin " + fixed(exact->margin) +
             (robust ? ""
                     : ", the worst member has a closed-loop eigenvalue at Re = " +
                           fixed(r.exact_full.abscissa) + " 1/s") +
             "; mixed mu peak " + fixed(r.mu_mixed_full.peak_upper),
         robust ? Level::kPass : Level::kFail});
  }
  if (in.hammer) {
    const simulation::GainStudy& h = *in.hammer;
    std::string failures;
    for (std::size_t k = 0; k < h.runs.size(); ++k) {
      const double g = h.gain_factors[k];
      if (g < u.gains.bearing_lower - 1e-9 || g > u.gains.bearing_upper + 1e-9) continue;
      if (h.runs[k].verdict != simulation::Verdict::kStable) {
        failures +=
            (failures.empty() ? "" : ", ") + fixed(g) + " " + verdict_name(h.runs[k].verdict);
      }
    }
    const double impulse = h.options.pulses.empty() ? 0.0 : h.options.pulses.front().impulse_n_s;
    v.push_back({"Large-signal stable in the hammer test (" + fixed(impulse) +
                     " N*s at bearing 1, standstill) for every gain in " +
                     interval(u.gains.bearing_lower, u.gains.bearing_upper, 3) + "?",
                 std::string(failures.empty() ? "yes" : "NO (" + failures + ")") +
                     ": stable up to gain " + fixed(h.large_signal_limit) +
                     " of the gains run; linear interval " +
                     interval(h.linear_limit_circuit.lower, h.linear_limit_circuit.upper, 3) +
                     " with the magnetic circuit's linearization",
                 failures.empty() ? Level::kPass : Level::kFail});
  }
  if (in.rotor) {
    const analysis::RotorAnalysis& r = in.rotor->analysis;
    double poles = 0.0, plant = 0.0;
    for (const analysis::RotorTruncationAtSpeed& t : r.truncation.speeds) {
      poles = std::max(poles, t.pole_error);
      plant = std::max(plant, t.response_error);
    }
    // 1 % on the poles is what a designer reads off a Campbell diagram; beyond it the kept modes
    // do not represent the rotor the controller sees (docs/machine-files.md, the rotor by
    // geometry): a warning, since the machine's verdicts rest on the reduced model.
    v.push_back({"Does the reduced rotor (" + std::to_string(r.truncation.kept_modes) + " of " +
                     std::to_string(r.truncation.full_modes) +
                     " modes) represent the finite-element rotor in the loop?",
                 "closed-loop poles within " + fixed(100.0 * poles) + " %, plant within " +
                     fixed(100.0 * plant) + " % up to " + fixed(r.truncation.band_hz) +
                     " Hz (standstill and top speed)",
                 poles <= 0.01 ? Level::kPass : Level::kWarning});
    std::string modes;
    for (const analysis::NonCollocatedMode& m : r.non_collocated) {
      modes += (modes.empty() ? "" : "; ") + m.mode_name + " (" + fixed(m.frequency_hz) +
               " Hz) between sensor " + std::to_string(m.sensor + 1) + " and bearing " +
               std::to_string(m.bearing + 1);
    }
    v.push_back({"Does a kept mode have a node between a sensor and its bearing?",
                 modes.empty() ? "no" : "yes: " + modes + " (non-collocated; see the rotor page)",
                 modes.empty() ? Level::kPass : Level::kWarning});
  }
  return v;
}

std::vector<ReportFile> render_machine_review(const MachineReviewInputs& in,
                                              const ReportProvenance& provenance) {
  check_lengths(in);
  const auto& u = in.machine.uncertainty;
  ReviewWriter w;
  HtmlReport report;
  report.title = "ambra design review: " + in.machine.name;
  report.subtitle =
      "Rotor-bearing-controller analysis after Lantto, Antila and Tommila "
      "(paper 000): stability, generalized Nyquist margins, loci, sensitivity and "
      "the ISO 14839-3 zones" +
      std::string(in.robustness.empty() ? "" : ", robustness methods compared");
  for (double rpm : in.speeds_rpm) report.speeds_rpm.push_back(speed_tag(rpm));
  report.verdict = machine_verdict(in);
  report.version = provenance.version;
  report.reproduce_command = provenance.command;
  report.source = provenance.source;
  const auto& n0 = in.nyquist.front();
  report.assumptions = {
      "Current-stiffness factors K_B: " + n0.gain_set + ", required " +
          interval(u.gains.bearing_lower, u.gains.bearing_upper, 3) + " with phase +-" +
          fixed(u.phase_rad * 180.0 / std::numbers::pi, 3) + " deg.",
      "Sensor factors K_S in " + interval(u.gains.sensor_lower, u.gains.sensor_upper, 3) +
          ", x and y of a plane equal (the regions include the 4 sensor corners).",
      n0.structured ? "Structured (D-scaled, D = diag(1, d, 1, d)) regions in " +
                          fixed(u.structured_min_hz) + "-" + fixed(u.structured_max_hz) + " Hz."
                    : "Unstructured regions at every frequency.",
      "Frequency grid: " + std::to_string(n0.frequency_hz.size()) + " points from " +
          fixed(n0.frequency_hz.front()) + " to " + fixed(n0.frequency_hz.back()) +
          " Hz, clustered at lightly damped poles; certificates hold at the frequencies "
          "evaluated (grid plus refinements), not between them.",
      "Speeds analysed: " +
          [&] {
            std::string s;
            for (double rpm : in.speeds_rpm) s += (s.empty() ? "" : ", ") + fixed(rpm, 5);
            return s;
          }() +
          " 1/min; Campbell sweep at " + std::to_string(in.campbell.points.size()) + " speeds.",
      "Performance circle of radius " + fixed(u.performance_radius, 2) +
          " around -1; ISO 14839-3 zone limits 3, 4, 5 on |S_ii| with the other loops closed."};
  if (!in.robustness.empty()) {
    report.assumptions.push_back(
        "Robustness comparison: independent K_B factors with nominal sensors for the intervals; "
        "the file's full set for the margins; mixed mu with -3D <= G <= 3D, tolerance 1e-4 "
        "(docs/robustness-methods.md).");
  }

  // Stability and poles.
  HtmlSection stability{"stability", "Stability and poles", {}};
  stability.blocks.push_back(paragraph(
      "Closed-loop poles at each analysed speed with mode and whirl (hover a point), and the "
      "generalized Nyquist criterion checked against the eigenvalues."));
  for (const auto& s : in.stability) {
    const std::string tag = speed_tag(s.speed_rpm);
    auto figures = per_speed(render_stability_figures(s), tag, w);
    stability.blocks.push_back(w.figure(figures.at("poles.svg"),
                                        "Closed-loop poles at " + fixed(s.speed_rpm, 5) +
                                            " 1/min (upper half plane, in Hz; hover a point).",
                                        tag));
    HtmlTable t{"Closed-loop poles at " + fixed(s.speed_rpm, 5) + " 1/min",
                {"Re [rad/s]", "Im [rad/s]", "f_n [Hz]", "damping [-]", "mode", "whirl"},
                {},
                tag + "rpm_poles_table.csv"};
    for (const auto& p : s.closed_loop_poles) {
      t.rows.push_back({fixed(p.root.value_rad_s.real(), 6), fixed(p.root.value_rad_s.imag(), 6),
                        fixed(p.root.natural_frequency_hz, 5),
                        fixed(p.root.damping.value_or(0.0), 4), p.mode_name, whirl_name(p.whirl)});
    }
    stability.blocks.push_back(w.table(std::move(t), tag));
    stability.blocks.push_back(preformatted(format_stability_summary(s), tag));
  }
  report.sections.push_back(std::move(stability));

  HtmlSection campbell{"campbell", "Campbell", {}};
  {
    auto files = render_campbell_figures(in.campbell);
    for (auto& f : files) {
      if (f.name == "campbell.svg") {
        campbell.blocks.push_back(w.figure(f,
                                           "Natural frequencies of the closed-loop poles "
                                           "against speed, per mode and whirl direction."));
      } else if (f.name == "campbell_damping.svg") {
        campbell.blocks.push_back(
            w.figure(f, "Damping ratio of the closed-loop poles against speed (log scale)."));
      } else {
        w.add(std::move(f));
      }
    }
    campbell.blocks.push_back(preformatted(format_campbell_summary(in.campbell)));
  }
  report.sections.push_back(std::move(campbell));

  // Generalized Nyquist diagram.
  HtmlSection nyquist{"nyquist", "Generalized Nyquist", {}};
  nyquist.blocks.push_back(paragraph(
      "Paper 000's diagram: the eigenvalue regions (numerical ranges) of L0 over the sensor "
      "corners, multiplied by the gain set of K_B. The closed loop is stable for every K_B of the "
      "set while -1 stays outside; the certified gain and phase intervals are the largest for "
      "which it does, and the regions should stay out of the performance circle."));
  {
    HtmlTable t{"Certified margins (generalized Nyquist diagram)",
                {"speed [1/min]", "certified K_B lower", "certified K_B upper", "exact k*I lower",
                 "exact k*I upper", "certified phase [deg]", "required interval covered",
                 "sampled K_B unstable"},
                {},
                "nyquist_margins.csv"};
    for (const auto& r : in.nyquist) {
      t.rows.push_back(
          {fixed(r.speed_rpm, 5), r.nominal_certified ? fixed(r.robust_gain.lower, 5) : "none",
           r.nominal_certified ? fixed(r.robust_gain.upper, 5) : "none",
           fixed(r.exact_gain.lower, 5), fixed(r.exact_gain.upper, 5), fixed(r.robust_phase_deg, 5),
           r.design_covered ? "yes" : "no",
           std::to_string(r.sampled_unstable) + " of " + std::to_string(r.sampled_gain_matrices)});
    }
    nyquist.blocks.push_back(w.table(std::move(t)));
    for (const auto& f : render_generalized_nyquist_figures(in.nyquist, u)) {
      const bool bending = f.name.find("bending") != std::string::npos;
      const std::string tag = speed_of_file(f.name);
      nyquist.blocks.push_back(w.figure(
          f,
          bending ? "The bending-mode band, 800-1100 Hz in 1 Hz steps (structured regions in "
                    "orange where D-scaling is used)."
                  : "Figure 4 of paper 000: regions at 5 ... 800 Hz (hundreds filled), the "
                    "performance circle of radius " +
                        fixed(u.performance_radius, 2) + " around -1 (green).",
          tag));
    }
    // The regions' outlines as data.
    std::string csv = "speed_rpm,frequency_hz,structured,vertex,re,im\n";
    for (const auto& r : in.nyquist) {
      for (const auto& region : r.regions) {
        for (std::size_t k = 0; k < region.vertices.size(); ++k) {
          csv += fixed(r.speed_rpm, 6) + "," + fixed(region.frequency_hz, 8) + "," +
                 (region.structured ? "1" : "0") + "," + std::to_string(k) + "," +
                 fixed(region.vertices[k].real(), 10) + "," + fixed(region.vertices[k].imag(), 10) +
                 "\n";
        }
      }
    }
    w.add({"nyquist_regions.csv", csv});
  }
  report.sections.push_back(std::move(nyquist));

  HtmlSection loci{"loci", "Loci and singular values", {}};
  for (const auto& l : in.loci) {
    const std::string tag = speed_tag(l.speed_rpm);
    auto figures = per_speed(render_loci_figures(l), tag, w);
    const std::string at = " at " + fixed(l.speed_rpm, 5) + " 1/min";
    loci.blocks.push_back(w.figure(figures.at("loci.svg"),
                                   "Characteristic loci of L0" + at +
                                       " near -1 with the unit "
                                       "circle.",
                                   tag));
    loci.blocks.push_back(w.figure(figures.at("loop_bode.svg"),
                                   "Bode diagram of the loop channels l_ii of L0" + at +
                                       " (each bearing axis' own loop, the others open).",
                                   tag));
    loci.blocks.push_back(w.figure(figures.at("principal_gains.svg"),
                                   "Principal gains (singular values) of L0" + at + ".", tag));
    loci.blocks.push_back(w.figure(figures.at("dominance.svg"),
                                   "Gershgorin row ratio to -1 (with and without Mees' scaling) "
                                   "and Henrici's departure from normality" +
                                       at + ".",
                                   tag));
    loci.blocks.push_back(preformatted(format_loci_summary(l), tag));
  }
  report.sections.push_back(std::move(loci));

  HtmlSection sensitivity{"sensitivity", "Sensitivity and ISO zones", {}};
  {
    HtmlTable t{"Peak channel sensitivity |S_ii| (other loops closed) and ISO 14839-3 zone",
                {"speed [1/min]", "axis", "peak |S_ii| [-]", "at [Hz]", "zone"},
                {},
                "sensitivity_zones.csv"};
    for (const auto& s : in.sensitivity) {
      for (const auto& c : s.input_channels) {
        t.rows.push_back({fixed(s.speed_rpm, 5), c.channel, fixed(c.peak, 5),
                          fixed(c.frequency_hz, 5), std::string(1, c.zone)});
      }
    }
    sensitivity.blocks.push_back(w.table(std::move(t)));
  }
  for (const auto& s : in.sensitivity) {
    const std::string tag = speed_tag(s.speed_rpm);
    auto figures = per_speed(render_sensitivity_figures(s), tag, w);
    const std::string at = " at " + fixed(s.speed_rpm, 5) + " 1/min";
    sensitivity.blocks.push_back(
        w.figure(figures.at("channel_sensitivity.svg"),
                 "Channel sensitivity |S_ii|" + at + " with the ISO 14839-3 zones A-D.", tag));
    sensitivity.blocks.push_back(w.figure(
        figures.at("sensitivity.svg"),
        "Largest singular values of S and T at the plant input and output" + at + ".", tag));
  }
  report.sections.push_back(std::move(sensitivity));

  if (!in.robustness.empty()) {
    HtmlSection robust{"robustness", "Robustness methods", {}};
    robust.blocks.push_back(paragraph(
        "The same real gain uncertainty judged by every method: each one's certified interval "
        "of independent current-stiffness factors (sensors nominal), the margin of the file's "
        "full set (>= 1 is robustly stable) and its time; the worst-case search (a search, not a "
        "proof) is the "
        "reference."));
    robust.blocks.push_back(w.table(robustness_methods_table(in.robustness)));
    for (const auto& r : in.robustness) {
      const std::string tag = speed_tag(r.speed_rpm);
      for (auto& f : render_mu_figure(r)) {
        if (!f.name.ends_with(".svg")) {
          w.add(std::move(f));
          continue;
        }
        robust.blocks.push_back(
            w.figure(f,
                     "Structured singular value over frequency for the full set; peak " +
                         fixed(r.mu_mixed_full.peak_upper) + " at " +
                         fixed(r.mu_mixed_full.peak_upper_frequency_hz) + " Hz (margin 1/peak).",
                     tag));
      }
    }
    robust.blocks.push_back(preformatted(format_robustness_summary(in.robustness)));
    report.sections.push_back(std::move(robust));
  }

  if (in.hammer) {
    const simulation::GainStudy& h = *in.hammer;
    HtmlSection large{"large-signal", "Large signals: hammer test", {}};
    large.blocks.push_back(paragraph(
        "Paper 000's hammer test in the time domain: a blow at bearing 1 for each controller gain "
        "factor, with the bearings' nonlinear magnetic circuit, the amplifiers' current and "
        "voltage limits and the touchdown bearings; the verdict of each run beside the linear "
        "stability interval of the same loop (docs/large-signal.md)."));
    HtmlTable runs{"Hammer test: one run per gain factor",
                   {"gain", "verdict", "peak radius bearing 1 [um]", "coil current [A]",
                    "voltage [V]", "time at I_max [%]", "time at V_max [%]", "contacts"},
                   {},
                   "hammer_runs.csv"};
    for (std::size_t k = 0; k < h.runs.size(); ++k) {
      const simulation::SimulationResult& r = h.runs[k];
      runs.rows.push_back({fixed(h.gain_factors[k]), verdict_name(r.verdict),
                           fixed(r.peaks.bearing_radius_m.front() * 1e6),
                           fixed(r.peaks.coil_current_a), fixed(r.peaks.coil_voltage_v),
                           fixed(100.0 * r.peaks.current_limited_fraction),
                           fixed(100.0 * r.peaks.voltage_saturated_fraction),
                           std::to_string(r.peaks.contact_events)});
    }
    large.blocks.push_back(w.table(runs));
    const std::map<std::string, std::string> captions = {
        {"simulate-displacement.svg", "Displacement of bearing 1 in x after the blow."},
        {"simulate-orbit.svg", "Orbit of bearing 1."},
        {"simulate-current.svg", "Largest coil current (limit: max_current_a)."}};
    for (ReportFile& f : render_simulation_files(h)) {
      const auto caption = captions.find(f.name);
      if (caption == captions.end()) continue;  // the per-run traces stay with `ambra simulate`
      f.name = "hammer_" + f.name;
      large.blocks.push_back(w.figure(
          f, caption->second, speed_tag(models::rad_s_to_rpm(h.options.speed.start_rad_s))));
    }
    large.blocks.push_back(preformatted(format_simulation_summary(h)));
    report.sections.push_back(std::move(large));
  }

  if (in.rotor) {
    const analysis::RotorAnalysis& r = in.rotor->analysis;
    HtmlSection page{"rotor", "Rotor by geometry", {}};
    page.blocks.push_back(paragraph(
        "The rotor built from its geometry: Timoshenko beam elements with the disks and the "
        "non-structural masses, its free-free modes, and the modal rotor of the machine model "
        "(the kept modes), whose truncation error is measured against the full finite-element "
        "model in the same loop (docs/machine-files.md)."));
    const std::map<std::string, std::string> captions = {
        {"rotor_modes.svg",
         "The rotor's outline with its bearing (solid), sensor (dashed) and support (dotted) "
         "planes, and the free-free mode shapes; a warning where a kept mode has a node between "
         "a sensor and its bearing."},
        {"rotor_campbell.svg",
         "Campbell diagram of the full finite-element rotor on its passive supports (AMBs off)."},
        {"rotor_campbell_damping.svg", "Damping of the rotor's poles on its passive supports."}};
    for (ReportFile& f : render_rotor_figures(r, in.rotor->geometry, in.machine)) {
      const auto caption = captions.find(f.name);
      if (caption == captions.end()) {
        w.add(std::move(f));
      } else {
        page.blocks.push_back(w.figure(f, caption->second));
      }
    }
    page.blocks.push_back(preformatted(format_rotor_summary(r, in.machine.name)));
    report.sections.push_back(std::move(page));
  }

  nlohmann::json json;
  json["ambra_version"] = provenance.version;
  json["command"] = provenance.command;
  json["machine"] = in.machine.name;
  json["verdict"] = verdict_json(report.verdict);
  auto list = [](const auto& results) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& r : results) a.push_back(to_json(r));
    return a;
  };
  json["stability"] = list(in.stability);
  json["campbell"] = to_json(in.campbell);
  json["nyquist"] = list(in.nyquist);
  json["loci"] = list(in.loci);
  json["sensitivity"] = list(in.sensitivity);
  if (!in.robustness.empty()) json["robustness"] = list(in.robustness);
  if (in.hammer) json["hammer"] = to_json(*in.hammer);
  if (in.rotor) json["rotor"] = to_json(in.rotor->analysis, in.machine.rotor);

  std::vector<ReportFile> files = w.take();
  files.push_back({"report.json", json.dump(2) + "\n"});
  files.push_back({"report.html", render_html_report(report)});
  return files;
}

std::vector<VerdictItem> limits_verdict(const analysis::LimitsResult& r) {
  const auto& u = r.unconstrained;
  std::vector<VerdictItem> v;
  v.push_back({"Can the bearing run self-sensing, and how robustly?", r.verdict,
               zone_level(u.sensitivity_cm.best_zone)});
  v.push_back({"Best achievable ||S||inf self-sensing (B_CM, eq. 16)?",
               fixed(u.b_cm) + " for any stabilizing controller: the Nyquist curve comes within " +
                   fixed(u.sensitivity_cm.margin) + " of -1; ISO 14839-3 zone " +
                   u.sensitivity_cm.best_zone + " at best",
               zone_level(u.sensitivity_cm.best_zone)});
  v.push_back({"Position-sensed limits (eqs. 11-12)?",
               "||S||inf > " + fixed(u.sensitivity_pm.bound) + " and ||T||inf > " +
                   fixed(u.complementary_pm.bound) +
                   ": no limit beyond 1 without a bandwidth constraint (zone A reachable)",
               Level::kInformation});
  v.push_back({"Worst bearing of the tolerance box (eq. 18)?",
               "B_CM " + fixed(r.box.worst.b_cm) + " (zone " +
                   analysis::iso14839_zone(r.box.worst.b_cm) + ") at " +
                   bearing_line(r.box.worst.bearing) + "; best " + fixed(r.box.best.b_cm),
               zone_level(analysis::iso14839_zone(r.box.worst.b_cm))});
  if (r.theorems) {
    const auto& t = *r.theorems;
    std::string answer = "||T|| PM >= " + fixed(t.complementary_pm.bound) +
                         ", ||S|| CM >= " + fixed(t.sensitivity_cm.bound) +
                         ", ||T|| CM >= " + fixed(t.complementary_cm.bound);
    if (t.sensitivity_pm) answer = "||S|| PM >= " + fixed(t.sensitivity_pm->bound) + ", " + answer;
    v.push_back({"With the roll-off constraint wc = " + fixed(t.constraint.bandwidth_rad_s) +
                     " rad/s, rho = " + fixed(t.constraint.level) +
                     ", k = " + std::to_string(t.constraint.relative_degree) + " (Theorems 3-6)?",
                 answer, zone_level(t.sensitivity_cm.best_zone)});
  }
  return v;
}

std::vector<ReportFile> render_limits_review(const analysis::LimitsResult& r,
                                             const ReportProvenance& provenance) {
  ReviewWriter w;
  HtmlReport report;
  report.title = "ambra limits report: " + r.name;
  report.subtitle =
      "Controller-independent robustness limits of a 1-DOF levitation bearing, "
      "position-sensed (PM) and self-sensing (CM), after Thibeault, Smith, Paden "
      "and Antaki (paper 003)";
  report.verdict = limits_verdict(r);
  report.version = provenance.version;
  report.reproduce_command = provenance.command;
  report.source = provenance.source;
  report.assumptions = {
      "Linearized at the bias point: " + bearing_line(r.bearing) +
          ", derating gamma = " + fixed(r.bearing.derating) + ".",
      "Bounds hold for every stabilizing LTI controller (Bode and Poisson integrals); ISO "
      "14839-3 zone limits 3, 4, 5 on ||S||inf, applied to ||T||inf as a reading.",
      "Tolerance box: " + std::to_string(r.box.vertices_checked) + " vertices and " +
          std::to_string(r.box.interior_samples) + " interior points (extremes at vertices: " +
          (r.box.vertices_are_extreme ? "yes" : "NO") + ")."};

  HtmlSection bounds{"bounds", "Bounds (Table 3)", {}};
  {
    HtmlTable plant{"The plant",
                    {"quantity", "value", "unit"},
                    {{"L", fixed(r.plant.inductance_h * 1e3), "mH"},
                     {"k_I", fixed(r.plant.current_gain), "m/(A s^2)"},
                     {"k_x", fixed(r.plant.position_gain), "1/s^2"},
                     {"unstable pole p0", fixed(r.plant.p0_rad_s), "rad/s"},
                     {"self-sensing zero z0", fixed(r.plant.z0_rad_s), "rad/s"},
                     {"Bode integral pi p0", fixed(r.unconstrained.bode_integral), "rad/s"}},
                    "limits_plant.csv"};
    bounds.blocks.push_back(w.table(std::move(plant)));
    const auto& u = r.unconstrained;
    HtmlTable t{"Lower bounds for any stabilizing controller (Table 3)",
                {"bound", "equation", "lower bound [-]", "1/bound [-]", "best ISO zone"},
                {bound_row("||S|| position-sensed", "eq. 11", u.sensitivity_pm),
                 bound_row("||T|| position-sensed", "eq. 12", u.complementary_pm),
                 bound_row("||S|| self-sensing", "eq. 13", u.sensitivity_cm),
                 bound_row("||T|| self-sensing", "eq. 14", u.complementary_cm)},
                "limits_table3.csv"};
    bounds.blocks.push_back(w.table(std::move(t)));
    if (r.theorems) {
      const auto& th = *r.theorems;
      HtmlTable c{
          "With |T(jw)| <= rho (wc/w)^k beyond wc = " + fixed(th.constraint.bandwidth_rad_s) +
              " rad/s, rho = " + fixed(th.constraint.level) +
              ", k = " + std::to_string(th.constraint.relative_degree),
          {"bound", "theorem", "lower bound [-]", "1/bound [-]", "best ISO zone"},
          {},
          "limits_theorems.csv"};
      if (th.sensitivity_pm) {
        c.rows.push_back(bound_row("||S|| position-sensed", "Theorem 3", *th.sensitivity_pm));
      }
      c.rows.push_back(bound_row("||T|| position-sensed", "Theorem 4", th.complementary_pm));
      c.rows.push_back(bound_row("||S|| self-sensing", "Theorem 5", th.sensitivity_cm));
      c.rows.push_back(bound_row("||T|| self-sensing", "Theorem 6", th.complementary_cm));
      bounds.blocks.push_back(w.table(std::move(c)));
    }
  }
  HtmlSection rolloff{"rolloff", "Bandwidth and roll-off", {}};
  rolloff.blocks.push_back(paragraph(
      "Figures 3-6 of paper 003: each bound against the closed-loop bandwidth wc for roll-off "
      "levels rho and relative degrees k, with the ISO 14839-3 zones."));
  HtmlSection sweeps{"sweeps", "Parameters and tolerances", {}};
  for (auto& f : render_limits_figures(r)) {
    const std::string& n = f.name;
    if (n.rfind("figure", 0) == 0 && n.find("parameters") == std::string::npos &&
        n.find("gamma") == std::string::npos) {
      rolloff.blocks.push_back(w.figure(f, "Paper 003, " + n.substr(0, n.size() - 4) + "."));
    } else if (n == "figure7_parameters.svg") {
      sweeps.blocks.push_back(w.figure(
          f, "Figure 7: B_CM with one parameter varied at a time, relative to its nominal."));
    } else if (n == "figure8_gamma.svg") {
      sweeps.blocks.push_back(
          w.figure(f,
                   "Figure 8: B_CM against the derating factor gamma of eq. 17; gamma = 0.6 "
                   "raises it by " +
                       fixed(100.0 * r.derating_0_6_increase, 3) + " %."));
    } else {
      w.add(std::move(f));
    }
  }
  {
    HtmlTable box{
        "Tolerance box (eq. 18): best and worst bearing",
        {"case", "B_CM [-]", "zone", "p0 [rad/s]", "z0 [rad/s]", "parameters"},
        {{"best", fixed(r.box.best.b_cm, 5),
          std::string(1, analysis::iso14839_zone(r.box.best.b_cm)), fixed(r.box.best.p0_rad_s, 5),
          fixed(r.box.best.z0_rad_s, 5), bearing_line(r.box.best.bearing)},
         {"worst", fixed(r.box.worst.b_cm, 5),
          std::string(1, analysis::iso14839_zone(r.box.worst.b_cm)), fixed(r.box.worst.p0_rad_s, 5),
          fixed(r.box.worst.z0_rad_s, 5), bearing_line(r.box.worst.bearing)}},
        "limits_box.csv"};
    sweeps.blocks.push_back(w.table(std::move(box)));
  }
  HtmlSection summary{"summary", "Summary", {preformatted(format_limits_summary(r))}};
  report.sections = {std::move(bounds), std::move(rolloff), std::move(sweeps), std::move(summary)};

  nlohmann::json json;
  json["ambra_version"] = provenance.version;
  json["command"] = provenance.command;
  json["machine"] = r.name;
  json["verdict"] = verdict_json(report.verdict);
  json["limits"] = to_json(r);
  std::vector<ReportFile> files = w.take();
  files.push_back({"report.json", json.dump(2) + "\n"});
  files.push_back({"report.html", render_html_report(report)});
  return files;
}

}  // namespace ambra::io
