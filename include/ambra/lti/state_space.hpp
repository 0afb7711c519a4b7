#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace ambra::lti {

/// Continuous-time linear time-invariant system
///   dx/dt = A x + B u,   y = C x + D u,
/// with n states, m inputs and p outputs: A is n×n, B n×m, C p×n, D p×m. Immutable once built.
/// Inputs, outputs and states carry names so that interconnections can be checked and reported;
/// unnamed signals default to "u1".., "y1".., "x1"...
class StateSpace {
 public:
  /// Throws std::invalid_argument naming the offending matrix when the dimensions do not fit,
  /// an entry is not finite, or a name list has the wrong length.
  StateSpace(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c, Eigen::MatrixXd d,
             std::vector<std::string> input_names = {}, std::vector<std::string> output_names = {},
             std::vector<std::string> state_names = {});

  /// A static gain y = D u (no states).
  static StateSpace Gain(Eigen::MatrixXd d, std::vector<std::string> input_names = {},
                         std::vector<std::string> output_names = {});

  const Eigen::MatrixXd& a() const { return a_; }
  const Eigen::MatrixXd& b() const { return b_; }
  const Eigen::MatrixXd& c() const { return c_; }
  const Eigen::MatrixXd& d() const { return d_; }
  int num_states() const { return static_cast<int>(a_.rows()); }
  int num_inputs() const { return static_cast<int>(b_.cols()); }
  int num_outputs() const { return static_cast<int>(c_.rows()); }
  bool is_siso() const { return num_inputs() == 1 && num_outputs() == 1; }
  const std::vector<std::string>& input_names() const { return input_names_; }
  const std::vector<std::string>& output_names() const { return output_names_; }
  const std::vector<std::string>& state_names() const { return state_names_; }

  /// Index of the named input/output; throws std::invalid_argument listing the names when absent.
  int input_index(const std::string& name) const;
  int output_index(const std::string& name) const;

 private:
  Eigen::MatrixXd a_, b_, c_, d_;
  std::vector<std::string> input_names_, output_names_, state_names_;
};

}  // namespace ambra::lti
