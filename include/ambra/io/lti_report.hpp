#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ambra/analysis/lti_analysis.hpp"
#include "ambra/io/limits_report.hpp"
#include "ambra/io/lti_file.hpp"

namespace ambra::io {

/// lti.json without ambra_version (docs/output-formats.md, "lti"; docs/machine-files.md, "JSON
/// layout"): every number of the analysis, as json_number() writes it (an undefined value is null
/// with a status string next to it; +∞ and −∞ are the strings "inf" and "-inf").
nlohmann::json to_json(const analysis::LtiAnalysis& analysis);

/// The summary of `ambra lti`: aligned columns with units in the headers, frequencies in rad/s
/// and Hz. Shows no number that to_json() does not carry.
std::string format_lti_summary(const analysis::LtiAnalysis& analysis);

/// The figures of `ambra lti --out`, on the pole-aware grid over lti::default_frequency_range()
/// of the poles and zeros (rad/s inside, Hz on the axes):
/// bode.svg — magnitude |G_ij(jω)| (log–log) over the unwrapped phase arg G_ij [deg], one curve
/// per output–input pair, stacked on one frequency axis; bode.csv — frequency_hz, then per pair
/// magnitude and phase_deg; pole_zero.svg — poles (and transmission zeros) in the s-plane
/// [rad/s]; for a SISO system also nyquist.svg — L(jω) for ω ≥ 0 and its mirror, −1 and the
/// unit circle, equal aspect, clipped to the neighbourhood of −1.
std::vector<ReportFile> render_lti_figures(const models::LtiModel& model,
                                           const analysis::LtiAnalysis& result);

}  // namespace ambra::io
