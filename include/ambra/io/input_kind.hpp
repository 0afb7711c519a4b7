#pragma once

#include <string>

namespace ambra::io {

/// Which kind of machine a TOML input file describes, by its tables.
enum class InputKind {
  kRotorMachine,       ///< paper 000: [rotor], [[bearings]], [sensors], [controller]
  kLevitationBearing,  ///< paper 003: [bearing] (and [limits])
};

/// kLevitationBearing when the file has a [bearing] table and no [rotor] table, otherwise
/// kRotorMachine: that reader then reports whatever is missing or malformed, with the file,
/// line and field (also for a file that cannot be read or parsed).
InputKind detect_input_kind(const std::string& path);

}  // namespace ambra::io
