#pragma once

#include <string>
#include <vector>

#include "ambra/analysis/machine_poles.hpp"
#include "ambra/analysis/machine_stability.hpp"
#include "ambra/io/limits_report.hpp"

namespace ambra::io {

/// Summary of `ambra poles`: open-loop RHP poles, closed-loop stability by eigenvalues and by
/// the generalized Nyquist criterion, and the closed-loop poles with mode and whirl.
std::string format_stability_summary(const analysis::MachineStability& result);

/// Summary of `ambra campbell`: stability over the speed range, the least damped pole, and the
/// poles at standstill and top speed.
std::string format_campbell_summary(const analysis::CampbellResult& result);

/// campbell.svg (natural frequency vs speed, per mode and whirl), campbell_damping.svg and
/// campbell.csv.
std::vector<ReportFile> render_campbell_figures(const analysis::CampbellResult& result);

/// poles.svg (closed-loop poles in the s-plane, Hz) and poles.csv.
std::vector<ReportFile> render_stability_figures(const analysis::MachineStability& result);

}  // namespace ambra::io
