#pragma once

#include <vector>

#include "ambra/analysis/lti_analysis.hpp"
#include "ambra/io/limits_report.hpp"
#include "ambra/io/lti_file.hpp"

namespace ambra::io {

/// The figures of `ambra lti --out`, on the pole-aware grid over lti::default_frequency_range()
/// of the poles and zeros (rad/s inside, Hz on the axes):
/// bode.svg — magnitude |G_ij(jω)| (log–log) over the unwrapped phase arg G_ij [deg], one curve
/// per output–input pair, stacked on one frequency axis; bode.csv — frequency_hz, then per pair
/// magnitude and phase_deg; pole_zero.svg — poles (and transmission zeros) in the s-plane
/// [rad/s]; for a SISO system also nyquist.svg — L(jω) for ω ≥ 0 and its mirror, −1 and the
/// unit circle, equal aspect, clipped to the neighbourhood of −1.
std::vector<ReportFile> render_lti_figures(const LtiModel& model,
                                           const analysis::LtiAnalysis& result);

}  // namespace ambra::io
