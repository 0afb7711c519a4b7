#include "ambra/lti/discretization.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "ambra/numerics/argument_checks.hpp"

namespace ambra::lti {

StateSpace discretize_bilinear(const StateSpace& continuous, double sample_period_s) {
  numerics::require_positive(sample_period_s, "discretize_bilinear: sample_period_s");
  const double a = 0.5 * sample_period_s;
  const Eigen::Index n = continuous.num_states();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::FullPivLU<Eigen::MatrixXd> m(identity - a * continuous.a());
  if (n > 0 && !m.isInvertible()) {
    throw std::invalid_argument(
        "discretize_bilinear: I - (T/2) A is singular (a pole at s = 2/T); choose another "
        "sample period");
  }
  const Eigen::MatrixXd m_inv = n > 0 ? Eigen::MatrixXd(m.inverse()) : Eigen::MatrixXd(0, 0);
  return StateSpace(m_inv * (identity + a * continuous.a()),
                    sample_period_s * m_inv * continuous.b(), continuous.c() * m_inv,
                    continuous.d() + a * continuous.c() * m_inv * continuous.b(),
                    continuous.input_names(), continuous.output_names());
}

}  // namespace ambra::lti
