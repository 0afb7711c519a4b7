#pragma once

#include <string>
#include <variant>
#include <vector>

#include "ambra/lti/state_space.hpp"
#include "ambra/lti/transfer_function.hpp"

namespace ambra::models {

/// A linear time-invariant system as a system file describes it (format: docs/machine-files.md),
/// read by io::read_lti_file() and analysed by analysis::analyze_lti(). A plain value: nothing in
/// it refers back to the file, and no analysis changes it.
struct LtiModel {
  std::string name;                    ///< system.name
  std::string description;             ///< system.description ("" when absent)
  std::string source;                  ///< the file it was read from, as named by the caller
  std::vector<std::string> overrides;  ///< the --set assignments applied, as path=value
  /// The system as written: [state_space] or [transfer_function]. SI units throughout (time in
  /// s, so A in 1/s and every pole in rad/s).
  std::variant<lti::StateSpace, lti::TransferFunction> system;
};

}  // namespace ambra::models
