#pragma once

#include <complex>
#include <vector>

#include "ambra/lti/state_space.hpp"
#include "ambra/lti/transfer_function.hpp"

namespace ambra::lti {

/// Eigenvalues of A [rad/s], sorted by real part then imaginary part.
std::vector<std::complex<double>> poles(const StateSpace& sys);
/// Poles of a transfer function: those of its minimal realization.
std::vector<std::complex<double>> poles(const TransferFunction& g);

/// Finite invariant zeros [rad/s]: the finite values of s where the Rosenbrock system matrix
///   P(s) = [A - sI  B; C  D]
/// loses rank below its normal rank. Every system, square or not, is first reduced by orthogonal
/// compressions (Emami-Naeini and Van Dooren, Automatica 18, 1982; as SLICOT AB08ND) to a
/// regular pencil with the same finite zeros, whose generalized eigenvalues QZ then gives: the
/// direct QZ of P(s) would report spurious large "finite" zeros from rounded infinite ones and
/// fails on singular pencils such as g·[1 1; 1 1]. For a non-minimal system the zeros include
/// the uncontrollable and unobservable modes (decoupling zeros), as the rank definition implies.
/// Rank decisions at `tolerance`·‖[A B; C D]‖ after balancing. Sorted as poles().
std::vector<std::complex<double>> transmission_zeros(const StateSpace& sys,
                                                     double tolerance = 1e-10);

/// True when every pole has real part below -margin (strictly in the open left half plane).
/// With margin = 0 a pole on the imaginary axis counts as unstable.
bool is_stable(const StateSpace& sys, double margin = 0.0);

/// Result of a DC-gain computation.
struct DcGain {
  enum class Status { kOk, kPoleAtOrigin };
  Status status = Status::kOk;
  Eigen::MatrixXd value;  ///< G(0) = D - C A^-1 B, p×m; empty when status != kOk.
};
/// G(0) = D - C A^-1 B. A pole at s = 0 (A numerically singular) gives kPoleAtOrigin.
DcGain dc_gain(const StateSpace& sys);

}  // namespace ambra::lti
