#pragma once

#include <complex>
#include <string>
#include <vector>

#include "ambra/lti/polynomial.hpp"
#include "ambra/lti/state_space.hpp"

namespace ambra::lti {

/// One channel n(s)/d(s) of a transfer function. The denominator is never the zero polynomial.
struct RationalFunction {
  Polynomial numerator;
  Polynomial denominator = Polynomial::Constant(1.0);

  /// n(s)/d(s) by Horner evaluation.
  std::complex<double> evaluate(std::complex<double> s) const;
  /// deg d - deg n; a zero numerator has relative degree "infinite", reported as a large number.
  int relative_degree() const;
  bool is_proper() const { return numerator.degree() <= denominator.degree(); }
};

/// Continuous-time transfer function matrix G(s), p outputs × m inputs, one RationalFunction per
/// channel G_ij = n_ij/d_ij. Immutable once built.
class TransferFunction {
 public:
  /// SISO n(s)/d(s). Throws std::invalid_argument for a zero denominator.
  TransferFunction(Polynomial numerator, Polynomial denominator, std::string input_name = "u1",
                   std::string output_name = "y1");
  /// MIMO from channels[output][input]. Throws std::invalid_argument for ragged rows, a zero
  /// denominator or wrong-length name lists.
  TransferFunction(std::vector<std::vector<RationalFunction>> channels,
                   std::vector<std::string> input_names = {},
                   std::vector<std::string> output_names = {});

  int num_inputs() const;
  int num_outputs() const { return static_cast<int>(channels_.size()); }
  bool is_siso() const { return num_inputs() == 1 && num_outputs() == 1; }
  bool is_proper() const;
  const RationalFunction& channel(int output, int input) const { return channels_[output][input]; }
  const std::vector<std::vector<RationalFunction>>& channels() const { return channels_; }
  const std::vector<std::string>& input_names() const { return input_names_; }
  const std::vector<std::string>& output_names() const { return output_names_; }

  /// G(s), p×m, by direct evaluation of every channel.
  Eigen::MatrixXcd evaluate(std::complex<double> s) const;

 private:
  std::vector<std::vector<RationalFunction>> channels_;
  std::vector<std::string> input_names_, output_names_;
};

/// Minimal state-space realization of a proper transfer function: each column is realized in
/// controllable companion form over the least common denominator of its channels, then the
/// uncontrollable and unobservable parts are removed by orthogonal staircase reductions
/// (Kalman decomposition, as SLICOT TB01PD). Throws std::invalid_argument for improper G.
/// `tolerance` is the relative rank tolerance of the staircase steps.
StateSpace to_state_space(const TransferFunction& g, double tolerance = 1e-10);

/// How far a realization `ss` of `g` is from it: the largest ‖G_ss(s) − G(s)‖_F / ‖G(s)‖_F over
/// s = j and s = |r|·(0.3 + 0.9j) for every root r of every denominator (each channel's own
/// frequency scales, off the axis and off the poles); points where either side is not finite
/// are skipped. Rounding gives ~1e-12 for balanced realizations; a realization whose rank
/// decisions dropped dynamics (coefficients over hundreds of decades) is off by O(1).
double realization_mismatch(const TransferFunction& g, const StateSpace& ss);

/// The realization_mismatch() above which a transfer function counts as not realizable in double
/// precision: far above the rounding of a balanced realization, far below a dropped mode.
inline constexpr double kMaxRealizationMismatch = 1e-6;

/// Transfer function of a state-space system: for each channel,
///   G_ij(s) = c_i (sI - A)^-1 b_j + d_ij = [det(sI - A + b_j c_i) - det(sI - A)] / det(sI - A) +
///   d_ij
/// (the rank-one determinant identity), followed by cancellation of common pole/zero pairs closer
/// than `cancellation_tolerance` (relative).
TransferFunction to_transfer_function(const StateSpace& sys, double cancellation_tolerance = 1e-8);

/// Remove the uncontrollable and unobservable states (orthogonal staircase, rank decisions at
/// relative tolerance `tolerance`). The result has the same transfer function.
StateSpace minimal_realization(const StateSpace& sys, double tolerance = 1e-10);

}  // namespace ambra::lti
