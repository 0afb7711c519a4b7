#pragma once

// Small dense semidefinite programs through DSDP 5.8 (Debian's libdsdp-dev; S. J.
// Benson, Y. Ye, "DSDP5: Software for semidefinite programming", ACM TOMS 34(3), 2008), in
// DSDP's dual form
//
//   maximize bᵀy   subject to   C_k − Σ_i y_i A_{k,i} ⪰ 0   for every block k,
//
// with real symmetric C_k, A_{k,i}. Used for the LMIs of the structured singular value.

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace ambra::numerics {

struct SdpBlock {
  Eigen::MatrixXd c;               ///< n_k×n_k symmetric
  std::vector<Eigen::MatrixXd> a;  ///< one n_k×n_k symmetric matrix per variable (or empty: 0)
};

struct SdpResult {
  bool converged = false;   ///< DSDP stopped with a solution (both problems feasible, bounded)
  bool unbounded = false;   ///< the objective is unbounded above
  bool infeasible = false;  ///< no y satisfies the constraints
  Eigen::VectorXd y;
  double objective = 0.0;
  std::string reason;  ///< DSDP's termination reason, in words
};

struct SdpOptions {
  double gap_tolerance = 1e-6;  ///< relative duality gap at which DSDP stops
  int max_iterations = 200;

  /// Throws std::invalid_argument naming the field: gap_tolerance in (0, 1), max_iterations in
  /// [1, 10⁵].
  void validate() const;
};

/// Solves the program. Throws std::invalid_argument when the sizes do not match, and
/// std::runtime_error when DSDP reports an error while setting up (not for a failure to
/// converge, which is a status in the result).
SdpResult solve_semidefinite_program(const Eigen::VectorXd& b, const std::vector<SdpBlock>& blocks,
                                     const SdpOptions& options = {});

}  // namespace ambra::numerics
