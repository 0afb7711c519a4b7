#pragma once

// The worst member of a gain box by search: the ground truth the certified methods are judged
// by, and the stability boundary along a line of parameters.

#include "ambra/analysis/uncertain_loop.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::analysis {

/// A certified bracket of the stability boundary along p(t) = origin + t·direction: p(t) is
/// stable for every t in [0, stable] checked (steps of max_t/steps, then bisection) and p(unstable)
/// is not (closed-loop eigenvalue in Re ≥ 0). unstable = ∞ when no instability up to max_t.
struct StabilityBoundary {
  double stable = 0.0;
  double unstable = 0.0;
};

StabilityBoundary stability_boundary_along(const models::AmbMachine& machine, double speed_rad_s,
                                           const GainParameters& origin,
                                           const GainParameters& direction, double max_t,
                                           int steps = 64);

/// The worst member of a box: the largest closed-loop abscissa over its vertices, points on
/// every edge, random interior points, and a coordinate-wise golden-section ascent from the best
/// three — the ground truth the certified methods are judged by (a search, so an unstable
/// member it finds is a proof, a stable verdict is the best of a dense search).
struct WorstCase {
  double abscissa = 0.0;  ///< largest real part of a closed-loop eigenvalue found [1/s]
  GainParameters parameters;
  int evaluations = 0;
};

/// stop_at_instability: return as soon as an unstable member is found.
WorstCase find_worst_case(const models::AmbMachine& machine, double speed_rad_s, const GainBox& box,
                          bool stop_at_instability = false);

}  // namespace ambra::analysis
