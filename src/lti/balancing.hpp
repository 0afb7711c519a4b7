#pragma once

// Internal to the library: diagonal balancing of a state-space triple, shared by the zero and
// realization code (not a public header).

#include <Eigen/Dense>

namespace ambra::lti::internal {

// Diagonal similarity A -> T^-1 A T (B -> T^-1 B, C -> C T) with T a diagonal of powers of two
// (exact in floating point), equalizing state by state the off-diagonal row and column norms of
// A, as LAPACK dgebal does: at most 20 sweeps, a scaling kept only if it shrinks the sum of the
// two norms below 0.95 of what it was (the classic Parlett-Reinsch rule).
void balance_states(Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c);

}  // namespace ambra::lti::internal
