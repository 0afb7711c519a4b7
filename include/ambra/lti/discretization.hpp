#pragma once

#include "ambra/lti/state_space.hpp"

namespace ambra::lti {

/// A continuous system discretized by the bilinear (Tustin) transform at sample period T [s]:
/// x_{k+1} = Φ x_k + Γ u_k, y_k = C_d x_k + D_d u_k with Φ = (I − aA)⁻¹(I + aA),
/// Γ = T (I − aA)⁻¹ B, C_d = C (I − aA)⁻¹, D_d = D + a C (I − aA)⁻¹ B, a = T/2 (trapezoidal
/// integration of the state equation; G. F. Franklin, J. D. Powell, M. Workman, "Digital Control
/// of Dynamic Systems", 3rd ed., 1998, Section 6.3). Its response at z = e^{jωT} is the
/// continuous one at s = (2/T) tan(ωT/2) j. The result's matrices are those of a discrete-time
/// system (lti::StateSpace does not record the sample time). Throws std::invalid_argument for a
/// sample period that is not finite and > 0, or when I − aA is singular (a pole at s = 2/T).
StateSpace discretize_bilinear(const StateSpace& continuous, double sample_period_s);

}  // namespace ambra::lti
