#pragma once

#include <vector>

#include "ambra/lti/state_space.hpp"

namespace ambra::lti {

/// Result of balanced_truncation().
struct BalancedTruncation {
  StateSpace reduced = StateSpace::Gain(Eigen::MatrixXd::Zero(1, 1));
  /// Hankel singular values of the stable part, decreasing (σ_1 = its Hankel norm).
  std::vector<double> hankel_singular_values;
  int unstable_states = 0;  ///< kept unreduced (Re λ ≥ stability boundary)
  /// The classic a-priori bounds on the error of the stable part's truncation:
  /// σ_{r+1} ≤ ‖G - G_r‖∞ ≤ 2 Σ_{i>r} σ_i (Glover 1984, Enns 1984).
  double error_lower_bound = 0.0;
  double error_upper_bound = 0.0;
};

/// Square-root Balance & Truncate model reduction (Tombs–Postlethwaite 1987) of the stable part
/// of `sys` to `order` states in all, by SLICOT AB09MD: G = G_s + G_u (additive decomposition
/// at Re λ = 0; G_u, the poles with Re λ ≥ 0, kept as it is), G_s truncated to order - n_u
/// states. D is kept. An order below n_u is raised to n_u; an order
/// above the minimal order of G_s is lowered to it. Throws std::invalid_argument for order < 0
/// or > n, or when the decomposition fails (eigenvalues too close to the boundary to separate).
BalancedTruncation balanced_truncation(const StateSpace& sys, int order);

}  // namespace ambra::lti
