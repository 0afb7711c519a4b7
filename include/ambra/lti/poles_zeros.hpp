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

/// Where the poles of a system lie with respect to the imaginary axis, decided with a band around
/// the axis so that rounding cannot decide a verdict: a pole at exactly 0 (a free integrator) that
/// the eigensolver returns as -7e-17 is marginal, not stable.
enum class StabilityVerdict {
  kStable,    ///< every pole has Re λ < -band
  kMarginal,  ///< none has Re λ > band, at least one lies within the band of the axis
  kUnstable,  ///< a pole has Re λ > band
};

/// Half-width [rad/s] of the band around the imaginary axis within which an eigenvalue of A is
/// taken as lying on the axis: 1e3·ε·‖A_b‖₁, A_b the balanced A (balance_states). The QR
/// algorithm returns the exact eigenvalues of A_b + E with ‖E‖ a modest multiple of ε‖A_b‖
/// (Golub, Van Loan, Matrix Computations, 4th ed., 7.5.6), and a simple eigenvalue moves by at
/// most ‖E‖ times its condition number (eq. 7.2.4): the factor 1e3 covers condition numbers up
/// to a thousand, that of balanced physical models. A defective eigenvalue on the axis (a Jordan
/// block, e.g. a double integrator in rotated coordinates) moves by (ε‖A‖)^(1/k) and may lie
/// outside the band. A is n×n; 0 for n = 0.
double imaginary_axis_band(const Eigen::MatrixXd& a);

/// The verdict on `poles` [rad/s] for the band [rad/s] of imaginary_axis_band().
StabilityVerdict classify_poles(const std::vector<std::complex<double>>& poles, double band);

/// Result of a DC-gain computation.
struct DcGain {
  enum class Status { kOk, kPoleAtOrigin };
  Status status = Status::kOk;
  Eigen::MatrixXd value;  ///< G(0) = D - C A^-1 B, p×m; empty when status != kOk.
};
/// G(0) = D - C A^-1 B. A pole at s = 0 (A numerically singular) gives kPoleAtOrigin.
DcGain dc_gain(const StateSpace& sys);

}  // namespace ambra::lti
