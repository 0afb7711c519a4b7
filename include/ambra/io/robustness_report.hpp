#pragma once

#include <string>
#include <vector>

#include "ambra/analysis/robustness.hpp"
#include "ambra/io/html_report.hpp"
#include "ambra/io/limits_report.hpp"

namespace ambra::io {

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
