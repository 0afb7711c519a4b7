#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambra/analysis/bearing_magnetics.hpp"
#include "ambra/io/limits_report.hpp"
#include "ambra/models/magnetic_bearing.hpp"

namespace ambra::io {

/// The document of `ambra magnetics --json` (docs/output-formats.md, "magnetics"): per bearing
/// the circuit as read, the centred values, the machine file's linear values, the load capacity,
/// the sweep and the spread; the options and the bearing_gain interval at the top level.
nlohmann::json to_json(const analysis::BearingMagneticsResult& r);

/// The human summary of `ambra magnetics`: per bearing the circuit, the centred k_C, k_p and
/// L_dyn beside the machine file's, the flux densities and current slew, the load capacity, and
/// the sweep's spread with the k_C factors against the file's bearing_gain.
std::string format_magnetics_summary(const analysis::BearingMagneticsResult& r);

/// magnetics.svg: k_C and k_p against the static load in two stacked panels, one curve per
/// bearing and gap over the points within the current limit; bearings with identical sweeps
/// share their curves.
std::vector<ReportFile> render_magnetics_figures(const analysis::BearingMagneticsResult& r);

}  // namespace ambra::io
