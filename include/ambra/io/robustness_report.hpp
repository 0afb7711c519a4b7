#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambra/analysis/robustness.hpp"
#include "ambra/io/html_report.hpp"
#include "ambra/io/limits_report.hpp"

namespace ambra::io {

/// Mixed μ over frequency: mixed, centre_stable, the peaks of the upper and lower bound with
/// their frequencies [Hz], margin (1/peak_upper), lmi_solves, points [{frequency_hz, lower,
/// upper}] and, with a lower bound, destabilizing_parameters and destabilizing_pole [re, im].
nlohmann::json to_json(const analysis::MuSweep& sweep);

/// robustness.json of one speed (docs/output-formats.md, "robustness"): the full set, every
/// method's interval, margin and time, the full set's μ sweep without its points, the bound of
/// μ's lower bound and the exact search's worst abscissa.
nlohmann::json to_json(const analysis::RobustnessComparison& result);

/// The comparison of methods as a table per speed (`ambra robustness`): each method's
/// certified interval of independent current-stiffness factors, the margin of the file's full
/// set and the time, then the mixed-μ peak with its destabilizing parameters.
std::string format_robustness_summary(const std::vector<analysis::RobustnessComparison>& results);

/// The comparison as a table (file robustness_methods.csv): speed [1/min], method, K_B lower and
/// upper ("none" when not even the nominal loop passes), margin of the set, time [s], certified.
HtmlTable robustness_methods_table(const std::vector<analysis::RobustnessComparison>& results);

/// Mixed μ of the file's set over frequency at one speed: <rpm>rpm_mu.svg (upper bound, the
/// fixed-frequency lower bounds and the frequency-crossing lower bound at the peak, with the
/// robust-stability limit μ = 1) and <rpm>rpm_mu.csv (frequency_hz, mu_upper, mu_lower).
std::vector<ReportFile> render_mu_figure(const analysis::RobustnessComparison& result);

/// What `ambra robustness --out` writes besides the JSON: robustness_methods.csv and the μ
/// figure of every speed.
std::vector<ReportFile> render_robustness_figures(
    const std::vector<analysis::RobustnessComparison>& results);

}  // namespace ambra::io
