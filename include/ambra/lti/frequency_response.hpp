#pragma once

#include <Eigen/Dense>
#include <complex>
#include <span>
#include <vector>

#include "ambra/lti/state_space.hpp"
#include "ambra/lti/transfer_function.hpp"

namespace ambra::lti {

/// Outcome of evaluating G(s) at one point.
enum class ResponseStatus {
  kOk,      ///< value holds G(s)
  kAtPole,  ///< s is (numerically) a pole of G: value is not defined and is left empty
};

/// Frequency response G(jω_k), p×m per frequency.
struct FrequencyResponse {
  std::vector<double> omega_rad_s;
  std::vector<Eigen::MatrixXcd> values;  ///< values[k] = G(jω_k); empty matrix when at a pole
  std::vector<ResponseStatus> status;
  /// True when every point has status kOk.
  bool all_ok() const;
};

/// A state-space system in upper Hessenberg coordinates, H = Qᵀ A Q, B̃ = Qᵀ B, C̃ = C Q
/// (Laub, IEEE TAC 26(2), 1981; the method of SLICOT TB05AD). Built once in O(n³); then
///   G(s) = C̃ (sI - H)^-1 B̃ + D
/// costs O(n²·p) per point: the Hessenberg matrix sI - H = P·L·U is factored by Gaussian
/// elimination with adjacent-row partial pivoting (n-1 eliminations, O(n²)), B̃ is carried along
/// (O(n·m)), and C̃·U⁻¹ is formed by p row-oriented substitutions (O(n²·p)).
class HessenbergRealization {
 public:
  explicit HessenbergRealization(const StateSpace& sys);

  /// G(s), p×m. Sets *status to kAtPole (and returns an empty matrix) when s lies within the
  /// rounding error of an eigenvalue of A: |s - λ| ≤ 1e3·ε·max(1, ‖A‖₁), or when a pivot of the
  /// elimination underflows that scale.
  /// With `derivative`, also G'(s) = -C (sI - A)⁻² B (p×m) from the same factorization.
  Eigen::MatrixXcd evaluate(std::complex<double> s, ResponseStatus* status,
                            Eigen::MatrixXcd* derivative = nullptr) const;

  int num_states() const { return static_cast<int>(h_.rows()); }

 private:
  Eigen::MatrixXd h_, b_, c_, d_;
  std::vector<std::complex<double>> eigenvalues_;
  double pole_distance_tolerance_ = 0.0;
};

/// G(jω) at each ω [rad/s] by the Hessenberg method.
FrequencyResponse frequency_response(const StateSpace& sys, std::span<const double> omega_rad_s);
/// G(jω) by a dense LU solve of (jωI - A) X = B per frequency, O(n³) each: the reference that
/// the Hessenberg method is checked and benchmarked against.
FrequencyResponse frequency_response_dense(const StateSpace& sys,
                                           std::span<const double> omega_rad_s);
/// G(jω) of a transfer function by direct evaluation of each channel. A channel whose
/// denominator is numerically zero at jω (|d(jω)| ≤ 1e3·ε·Σ|d_k||ω|^k) gives kAtPole.
FrequencyResponse frequency_response(const TransferFunction& g,
                                     std::span<const double> omega_rad_s);

}  // namespace ambra::lti
