#include "ambra/lti/discretization.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "support/random_matrix.hpp"

namespace ambra::lti {
namespace {

using cd = std::complex<double>;

Eigen::MatrixXcd response(const StateSpace& g, cd x) {
  const Eigen::Index n = g.num_states();
  return g.c().cast<cd>() *
             (x * Eigen::MatrixXcd::Identity(n, n) - g.a().cast<cd>()).partialPivLu().solve(
                 g.b().cast<cd>()) +
         g.d().cast<cd>();
}

// 1/(s + 1) by hand: with a = T/2, Φ = (1 − a)/(1 + a), Γ = T/(1 + a), C_d = 1/(1 + a),
// D_d = a/(1 + a). A handful of roundings: 1e-15.
TEST(Discretization, FirstOrderLagHasTheClosedForm) {
  const double t = 0.1, a = 0.05;
  const StateSpace g(Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Constant(1, 1, 1.0),
                     Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Zero(1, 1));
  const StateSpace d = discretize_bilinear(g, t);
  EXPECT_NEAR(d.a()(0, 0), (1.0 - a) / (1.0 + a), 1e-15);
  EXPECT_NEAR(d.b()(0, 0), t / (1.0 + a), 1e-15);
  EXPECT_NEAR(d.c()(0, 0), 1.0 / (1.0 + a), 1e-15);
  EXPECT_NEAR(d.d()(0, 0), a / (1.0 + a), 1e-15);
}

// The defining property on a random stable 6-state, 2×3 system: H_d(e^{jωT}) = H(jω') with
// ω' = (2/T) tan(ωT/2), up to the Nyquist frequency. Two LU solves of well-conditioned 6×6
// systems: 1e-10 relative.
TEST(Discretization, ResponseOnTheUnitCircleIsTheWarpedContinuousOne) {
  std::mt19937 gen(7);
  Eigen::MatrixXd a = testing::random_gaussian_matrix(gen, 6, 6);
  a -= (Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues().real().maxCoeff() + 1.0) *
       Eigen::MatrixXd::Identity(6, 6);
  const StateSpace g(a, testing::random_gaussian_matrix(gen, 6, 3),
                     testing::random_gaussian_matrix(gen, 2, 6),
                     testing::random_gaussian_matrix(gen, 2, 3));
  const double t = 1e-3;
  const StateSpace d = discretize_bilinear(g, t);
  for (const double fraction : {0.001, 0.1, 0.5, 0.9}) {
    const double w = fraction * std::numbers::pi / t;
    const Eigen::MatrixXcd hd = response(d, std::exp(cd(0.0, w * t)));
    const Eigen::MatrixXcd hc = response(g, cd(0.0, 2.0 / t * std::tan(w * t / 2.0)));
    EXPECT_LT((hd - hc).norm(), 1e-10 * hc.norm()) << fraction;
  }
}

TEST(Discretization, BadPeriodsAndAPoleAtTwoOverTAreRefused) {
  const StateSpace g(Eigen::MatrixXd::Constant(1, 1, 20.0), Eigen::MatrixXd::Constant(1, 1, 1.0),
                     Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Zero(1, 1));
  EXPECT_THROW((void)discretize_bilinear(g, 0.0), std::invalid_argument);
  EXPECT_THROW((void)discretize_bilinear(g, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_THROW((void)discretize_bilinear(g, 0.1), std::invalid_argument);  // 2/T = 20
  EXPECT_NO_THROW((void)discretize_bilinear(g, 0.2));
}

}  // namespace
}  // namespace ambra::lti
