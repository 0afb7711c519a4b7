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

// The same similarity chosen to balance the whole [A B; C 0] over the states (column norms of
// A and C against row norms of A and B, 1-norms, at most 50 sweeps, kept when the sum shrinks
// by 5%): the transfer function is unchanged while the Hessenberg solve of the frequency
// response and the eigenvalues of the H-inf Hamiltonian become far less sensitive to rounding
// for badly scaled models (modal states next to coil currents and 1e9 controller gains).
void balance_states_with_io(Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c);

}  // namespace ambra::lti::internal
