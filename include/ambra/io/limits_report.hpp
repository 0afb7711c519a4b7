#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "ambra/analysis/limits.hpp"

namespace ambra::io {

/// A file of a report: its name inside the output folder and its whole content.
struct ReportFile {
  std::string name;
  std::string content;
};

/// limits.json without ambra_version and source (docs/output-formats.md, "limits"), with the
/// names other tools rely on: plant.{p0,z0,L,kI,kx}, B_CM, box.{best,worst}.B_CM with their
/// parameters, theorems.{S_PM,T_PM,S_CM,T_CM} (when a constraint was given), sweeps, surfaces.
/// An infinite bound is "inf" (json_number()).
nlohmann::json to_json(const analysis::LimitsResult& r);

/// The human summary of `ambra limits`: the plant, Table 3's bounds with their robustness
/// meaning, the theorems (when a constraint was given), the γ = 0.6 increase, the box's best and
/// worst cases with their parameters, and the verdict. Plain text, aligned columns, units.
std::string format_limits_summary(const analysis::LimitsResult& r);

/// The figures of paper 003 for this bearing as SVG, and their data as CSV:
/// figure3_S_PM.svg ... figure6_T_CM.svg (bounds against ω_c per ρ and k, ISO zone limits drawn),
/// figure7_parameters.svg (B_CM against each parameter relative to nominal), figure8_gamma.svg,
/// and sweeps.csv, surfaces.csv.
std::vector<ReportFile> render_limits_figures(const analysis::LimitsResult& r);

}  // namespace ambra::io
