#pragma once

#include <Eigen/Dense>

#include "ambra/lti/state_space.hpp"

namespace ambra::lti {

/// Diagonal similarity A → T⁻¹AT, B → T⁻¹B, C → CT with T a diagonal of powers of two (exact in
/// floating point) that equalizes, state by state, the off-diagonal row and column 2-norms of A,
/// as LAPACK's dgebal does (B. N. Parlett, C. Reinsch, "Balancing a matrix for calculation of
/// eigenvalues and eigenvectors", Numer. Math. 13, 1969): at most 20 sweeps, a scaling kept only
/// if it brings the sum of the two norms below 0.95 of what it was. The eigenvalues of A and the
/// transfer function C(sI − A)⁻¹B are unchanged. A is n×n, B n×m, C p×n (m or p may be 0).
void balance_states(Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c);

/// The same kind of similarity chosen to balance the whole [A B; C 0] over the states (1-norms of
/// A's and C's columns against A's and B's rows, at most 50 sweeps, kept when the sum shrinks by
/// 5 %): the transfer function is unchanged while the Hessenberg solve of the frequency response
/// and the eigenvalues of the H∞ Hamiltonian become far less sensitive to rounding for badly
/// scaled models (modal states next to coil currents and 1e9 controller gains).
void balance_states_with_io(Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c);

/// `system` with its states scaled by balance_states_with_io(): the same transfer function, the
/// same input, output and state names (the states' units change by the powers of two of T).
StateSpace balance_states_with_io(const StateSpace& system);

/// The power of two nearest to to/from on a log scale, 2^round(log₂ to − log₂ from), its exponent
/// clamped to ±1000: a scaling factor that is exact in floating point. from, to > 0.
double power_of_two_ratio(double from, double to);

}  // namespace ambra::lti
