#include "ambra/io/lti_report.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <variant>

#include "ambra/io/svg_plot.hpp"
#include "ambra/lti/frequency_grid.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "io/plot_styles.hpp"
#include "io/text_format.hpp"

namespace ambra::io {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::vector<std::complex<double>> values(const std::vector<analysis::Root>& roots) {
  std::vector<std::complex<double>> v;
  for (const auto& r : roots) v.push_back(r.value_rad_s);
  return v;
}

}  // namespace

std::vector<ReportFile> render_lti_figures(const LtiModel& model,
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
