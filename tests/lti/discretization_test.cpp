#include "ambra/lti/discretization.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "support/random_matrix.hpp"

namespace ambra::lti {
namespace {

using cd = std::complex<double>;

Eigen::MatrixXcd response(const StateSpace& g, cd x) {
  const Eigen::Index n = g.num_states();
  return g.c().cast<cd>() * (x * Eigen::MatrixXcd::Identity(n, n) - g.a().cast<cd>())
                                .partialPivLu()
                                .solve(g.b().cast<cd>()) +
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

StateSpace first_order_lag(double a) {
  return StateSpace(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Constant(1, 1, a),
                    Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Zero(1, 1));
}

// a/(s + a) behind a zero-order hold: G(z) = (1 − e^{−aT})/(z − e^{−aT}) (Franklin, Powell,
// Workman 1998, table of z-transforms); with a delay τ = T − mT (ℓ = 1), the modified
// z-transform G(z) = ((1 − e^{−amT}) z + e^{−amT} − e^{−aT}) / (z (z − e^{−aT})), which the
// state equation's two integrals give by hand (∫₀^{mT} a e^{−aη} dη and e^{−amT} ∫₀^{(1−m)T}
// …). Compared at points on and off the unit circle; the matrix exponential's Padé
// approximant is accurate to a few ulps: 1e-13 relative.
TEST(Discretization, ZeroOrderHoldOfALagWithAFractionalDelayHasTheClosedForm) {
  const double a = 300.0, t = 1e-3;
  const double p = std::exp(-a * t);
  for (const double tau : {0.0, 0.3e-3}) {
    const StateSpace d = discretize_zoh(first_order_lag(a), t, tau);
    EXPECT_EQ(d.num_states(), tau == 0.0 ? 1 : 2);
    const double m = tau == 0.0 ? 0.0 : 1.0 - tau / t;
    for (const cd z : {cd(1.3, 0.2), std::exp(cd(0.0, 0.7)), cd(-0.4, 0.9)}) {
      const cd expected =
          tau == 0.0
              ? (1.0 - p) / (z - p)
              : ((1.0 - std::exp(-a * m * t)) * z + std::exp(-a * m * t) - p) / (z * (z - p));
      const cd got = response(d, z)(0, 0);
      EXPECT_LT(std::abs(got - expected), 1e-13 * std::abs(expected)) << tau << " " << z;
    }
  }
}

// The double integrator 1/s² behind a ZOH: G(z) = T²(z + 1)/(2(z − 1)²) (the same table).
TEST(Discretization, ZeroOrderHoldOfADoubleIntegratorHasTheClosedForm) {
  Eigen::MatrixXd a(2, 2);
  a << 0.0, 1.0, 0.0, 0.0;
  const StateSpace g(a, Eigen::Vector2d(0.0, 1.0), Eigen::RowVector2d(1.0, 0.0),
                     Eigen::MatrixXd::Zero(1, 1));
  const double t = 2e-4;
  const StateSpace d = discretize_zoh(g, t);
  for (const cd z : {cd(1.1, 0.3), std::exp(cd(0.0, 2.0)), cd(0.2, -0.5)}) {
    const cd expected = t * t * (z + 1.0) / (2.0 * (z - 1.0) * (z - 1.0));
    EXPECT_LT(std::abs(response(d, z)(0, 0) - expected), 1e-13 * std::abs(expected)) << z;
  }
}

// The step response of a/(s + a) delayed by τ, sampled at t_k = kT, is 1 − e^{−a(kT − τ)} for
// kT ≥ τ and 0 before: the discrete system must reproduce it exactly (to rounding) for any τ,
// fractional or whole, including the direct feedthrough of a D ≠ 0 (a lead 1 + a/(s + a), whose
// step response is 2 − e^{−a(t − τ)} after τ). 40 samples of a recursion: 1e-13 absolute.
TEST(Discretization, ZeroOrderHoldWithDelayReproducesTheSampledStepResponse) {
  const double a = 500.0, t = 1e-3;
  for (const bool feedthrough : {false, true}) {
    StateSpace g = first_order_lag(a);
    if (feedthrough) g = StateSpace(g.a(), g.b(), g.c(), Eigen::MatrixXd::Constant(1, 1, 1.0));
    for (const double tau : {0.0, 0.25e-3, 1e-3, 1.6e-3, 2.5e-3, 3.0e-3}) {
      const StateSpace d = discretize_zoh(g, t, tau);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(d.num_states());
      for (int k = 0; k < 40; ++k) {
        const double y = (d.c() * x + d.d() * Eigen::VectorXd::Ones(1))(0);
        const double time = k * t;
        // A sample exactly at τ sees the step (u is right-continuous: held from its instant).
        const bool after = time >= tau - 1e-15;
        const double expected =
            after ? (feedthrough ? 2.0 : 1.0) - std::exp(-a * (time - tau)) : 0.0;
        EXPECT_NEAR(y, expected, 1e-13) << "tau " << tau << " k " << k << " D " << feedthrough;
        x = d.a() * x + d.b() * Eigen::VectorXd::Ones(1);
      }
    }
  }
}

// The continuous limit: as T → 0 the ZOH equivalent's response on the unit circle approaches
// the continuous one, G_d(e^{jωT}) = G(jω)(1 + O(ωT)) (the hold's half-sample lag e^{−jωT/2}
// to first order); and with a delay τ held fixed, G(jω) e^{−jωτ}. Random stable 4-state 2×2
// system at ω = 100 rad/s: the error falls tenfold with T (between 0.5 and 2 ωT relative).
TEST(Discretization, ZeroOrderHoldApproachesTheContinuousResponse) {
  std::mt19937 gen(11);
  Eigen::MatrixXd a = testing::random_gaussian_matrix(gen, 4, 4) * 100.0;
  a -= (Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues().real().maxCoeff() + 50.0) *
       Eigen::MatrixXd::Identity(4, 4);
  const StateSpace g(a, testing::random_gaussian_matrix(gen, 4, 2),
                     testing::random_gaussian_matrix(gen, 2, 4), Eigen::MatrixXd::Zero(2, 2));
  const double w = 100.0, tau = 2e-4;
  const Eigen::MatrixXcd continuous = response(g, cd(0.0, w)) * std::exp(cd(0.0, -w * tau));
  for (const double t : {1e-4, 1e-5, 1e-6}) {
    const StateSpace d = discretize_zoh(g, t, tau);
    const Eigen::MatrixXcd sampled = response(d, std::exp(cd(0.0, w * t)));
    const double error = (sampled - continuous).norm() / continuous.norm();
    EXPECT_LT(error, 2.0 * w * t) << t;
    EXPECT_GT(error, 0.1 * w * t) << t;  // the hold's lag is there: not the continuous model
  }
}

// discrete_frequency_response evaluates on the unit circle: the closed form of the lag above.
TEST(Discretization, DiscreteFrequencyResponseIsOnTheUnitCircle) {
  const double a = 300.0, t = 1e-3, p = std::exp(-a * t);
  const StateSpace d = discretize_zoh(first_order_lag(a), t);
  const std::vector<double> omega{1.0, 100.0, 3000.0};
  const FrequencyResponse r = discrete_frequency_response(d, t, omega);
  ASSERT_TRUE(r.all_ok());
  for (std::size_t k = 0; k < omega.size(); ++k) {
    const cd z = std::exp(cd(0.0, omega[k] * t));
    EXPECT_LT(std::abs(r.values[k](0, 0) - (1.0 - p) / (z - p)), 1e-13) << omega[k];
  }
}

TEST(Discretization, ZeroOrderHoldRefusesBadPeriodsAndDelays) {
  const StateSpace g = first_order_lag(1.0);
  EXPECT_THROW((void)discretize_zoh(g, 0.0), std::invalid_argument);
  EXPECT_THROW((void)discretize_zoh(g, -1e-3), std::invalid_argument);
  EXPECT_THROW((void)discretize_zoh(g, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_THROW((void)discretize_zoh(g, 1e-3, -1e-4), std::invalid_argument);
  EXPECT_THROW((void)discretize_zoh(g, 1e-3, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_THROW((void)discretize_zoh(g, 1e-3, 2.0), std::invalid_argument);  // 2000 periods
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
