#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambra/analysis/rotor_analysis.hpp"
#include "ambra/io/limits_report.hpp"
#include "ambra/models/amb_machine.hpp"
#include "ambra/models/rotor_geometry.hpp"

namespace ambra::io {

/// `ambra rotor`'s JSON: mass properties, mesh, free-free frequencies, the non-collocated modes,
/// the modal rotor's matrices and the truncation error (docs/output-formats.md).
nlohmann::json to_json(const analysis::RotorAnalysis& result, const models::ModalRotor& rotor);

/// The text summary of `ambra rotor`.
std::string format_rotor_summary(const analysis::RotorAnalysis& result, const std::string& name);

/// rotor_modes.svg: the rotor's outline (outer contour from the shaft sections, disks, supports,
/// bearing and sensor planes) over one panel per mode shape (RotorAnalysis::mode_shapes), each
/// with the planes and, for a non-collocated mode, a warning naming the sensor and bearing with
/// the mode's node between them; rotor_modes.csv (z and each shape); with a Campbell diagram on
/// the supports, rotor_campbell.svg, rotor_campbell_damping.svg and rotor_campbell.csv.
std::vector<ReportFile> render_rotor_figures(const analysis::RotorAnalysis& result,
                                             const models::RotorGeometry& geometry,
                                             const models::AmbMachine& machine);

}  // namespace ambra::io
