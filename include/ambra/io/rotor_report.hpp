#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "ambra/analysis/rotor_analysis.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::io {

/// `ambra rotor`'s JSON: mass properties, mesh, free-free frequencies, the non-collocated modes,
/// the modal rotor's matrices and the truncation error (docs/output-formats.md).
nlohmann::json to_json(const analysis::RotorAnalysis& result, const models::ModalRotor& rotor);

/// The text summary of `ambra rotor`.
std::string format_rotor_summary(const analysis::RotorAnalysis& result, const std::string& name);

}  // namespace ambra::io
