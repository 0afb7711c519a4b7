#pragma once

#include <string>
#include <vector>

#include "ambra/analysis/robustness.hpp"

namespace ambra::io {

/// The comparison of methods as a table per speed (`ambra robustness`): each method's
/// certified interval of independent current-stiffness factors, the margin of the file's full
/// set and the time, then the mixed-μ peak with its destabilizing parameters.
std::string format_robustness_summary(const std::vector<analysis::RobustnessComparison>& results);

}  // namespace ambra::io
