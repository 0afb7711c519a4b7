#include "ambra/lti/frequency_response.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "support/direct_response.hpp"
#include "support/random_matrix.hpp"

namespace ambra::lti {
namespace {

using Complex = std::complex<double>;
using Eigen::MatrixXd;

// A random stable system whose A = -shift·I + R/√n has eigenvalues in a disc of radius ~1 around
// -shift: (jωI - A) then has condition number below ~10 at every ω (well conditioned).
StateSpace random_stable(int n, int m, int p, unsigned seed, double shift = 2.0) {
  std::mt19937 gen(seed);
  const auto random = [&](int r, int c) { return testing::random_gaussian_matrix(gen, r, c); };
  MatrixXd a = random(n, n) / std::sqrt(static_cast<double>(n));
  a.diagonal().array() -= shift;
  return StateSpace(a, random(n, m), random(p, n), random(p, m));
}

TEST(FrequencyResponse, HessenbergAgreesWithDenseSolveAndDirectSolve) {
  const StateSpace sys = random_stable(40, 3, 2, 7);
  std::vector<double> w;
  for (int k = 0; k < 25; ++k) w.push_back(0.01 * std::pow(10.0, 0.2 * k));
  const FrequencyResponse hess = frequency_response(sys, w);
  const FrequencyResponse dense = frequency_response_dense(sys, w);
  ASSERT_TRUE(hess.all_ok());
  ASSERT_TRUE(dense.all_ok());
  for (std::size_t k = 0; k < w.size(); ++k) {
    const Eigen::MatrixXcd ref = testing::direct_response(sys, Complex(0.0, w[k]));
    // Both are backward stable solves of a system with condition < ~10 (see random_stable):
    // forward errors are ~1e-14; the requirement is agreement to ~1e-10.
    EXPECT_LT(testing::relative_difference(hess.values[k], ref), 1e-10) << w[k];
    EXPECT_LT(testing::relative_difference(dense.values[k], ref), 1e-10) << w[k];
  }
}

TEST(FrequencyResponse, SecondOrderMatchesClosedForm) {
  // ωn²/(s² + 2ζωn s + ωn²) in companion form, ζ = 0.01, ωn = 1e3 rad/s.
  const double wn = 1e3, zeta = 0.01;
  MatrixXd a(2, 2);
  a << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
  const StateSpace sys(a, MatrixXd((MatrixXd(2, 1) << 0.0, wn * wn).finished()),
                       MatrixXd((MatrixXd(1, 2) << 1.0, 0.0).finished()), MatrixXd::Zero(1, 1));
  const TransferFunction tf(Polynomial({wn * wn}), Polynomial({1.0, 2.0 * zeta * wn, wn * wn}));
  const std::vector<double> w{1.0, 500.0, wn, wn * std::sqrt(1 - 2 * zeta * zeta), 2e3, 1e5};
  const FrequencyResponse hess = frequency_response(sys, w);
  const FrequencyResponse direct = frequency_response(tf, w);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const Complex s(0.0, w[k]);
    const Complex expected = wn * wn / (s * s + 2.0 * zeta * wn * s + wn * wn);
    // Backward-stable solves give relative errors up to ε·κ(jωI - A); with ‖A‖ ≈ 1e6 and the
    // eigenvalues 10 rad/s from the axis, κ ≲ 1e5, so ε·κ ≈ 2e-11: 1e-10 leaves a 5x margin.
    EXPECT_LT(std::abs(hess.values[k](0, 0) - expected) / std::abs(expected), 1e-10);
    EXPECT_LT(std::abs(direct.values[k](0, 0) - expected) / std::abs(expected), 1e-10);
  }
  // At resonance the phase is exactly -90° and the gain 1/(2ζ).
  EXPECT_NEAR(std::abs(hess.values[2](0, 0)), 1.0 / (2.0 * zeta), 1e-9);
  EXPECT_NEAR(std::arg(hess.values[2](0, 0)), -std::numbers::pi / 2.0, 1e-12);
}

TEST(FrequencyResponse, PointsOnPolesReturnStatusNotGarbage) {
  // Undamped oscillator with poles ±10j and an integrator (pole at 0).
  MatrixXd a = MatrixXd::Zero(3, 3);
  a(0, 1) = 1.0;
  a(1, 0) = -100.0;
  const StateSpace sys(a, MatrixXd::Ones(3, 1), MatrixXd::Ones(1, 3), MatrixXd::Zero(1, 1));
  const std::vector<double> w{0.0, 10.0, 10.0 * (1.0 + 1e-6), 3.0};
  const FrequencyResponse hess = frequency_response(sys, w);
  const FrequencyResponse dense = frequency_response_dense(sys, w);
  for (const FrequencyResponse* r : {&hess, &dense}) {
    EXPECT_EQ(r->status[0], ResponseStatus::kAtPole);
    EXPECT_EQ(r->status[1], ResponseStatus::kAtPole);
    EXPECT_TRUE(r->values[1].size() == 0);
    EXPECT_EQ(r->status[2], ResponseStatus::kOk);
    EXPECT_EQ(r->status[3], ResponseStatus::kOk);
    EXPECT_FALSE(r->all_ok());
  }
  // Off the pole by 1e-6 relative the answer is large but exact: compare with direct solve.
  EXPECT_LT(testing::relative_difference(hess.values[2],
                                         testing::direct_response(sys, Complex(0.0, w[2]))),
            1e-8);  // condition ~1e6 there: 1e-16·1e6 = 1e-10, with a 100x margin

  const TransferFunction tf(Polynomial({1.0}), Polynomial({1.0, 0.0, 100.0}));
  const FrequencyResponse tf_response = frequency_response(tf, w);
  EXPECT_EQ(tf_response.status[0], ResponseStatus::kOk);  // 1/100 at DC
  EXPECT_EQ(tf_response.status[1], ResponseStatus::kAtPole);
  EXPECT_EQ(tf_response.status[2], ResponseStatus::kOk);
}

TEST(FrequencyResponse, StaticGainHasNoStates) {
  const StateSpace k = StateSpace::Gain(MatrixXd::Constant(2, 2, 3.0));
  const std::vector<double> w{0.0, 1.0};
  const FrequencyResponse r = frequency_response(k, w);
  ASSERT_TRUE(r.all_ok());
  EXPECT_EQ(r.values[1](1, 0), Complex(3.0));
}

TEST(FrequencyResponse, HessenbergRealizationAtComplexPoints) {
  const StateSpace sys = random_stable(12, 2, 3, 11);
  const HessenbergRealization h(sys);
  EXPECT_EQ(h.num_states(), 12);
  for (Complex s : {Complex(1.0, 1.0), Complex(-0.5, 3.0), Complex(4.0, -2.0)}) {
    ResponseStatus st;
    const Eigen::MatrixXcd v = h.evaluate(s, &st);
    ASSERT_EQ(st, ResponseStatus::kOk);
    // Points away from the spectrum (|s - λ| ≳ 0.5): well conditioned, see the first test.
    EXPECT_LT(testing::relative_difference(v, testing::direct_response(sys, s)), 1e-11);
  }
}

TEST(FrequencyResponse, HessenbergRealizationGivesTheDerivative) {
  // G'(s) = -C (sI - A)⁻² B against the dense solve of the same formula, at points away from
  // the spectrum (well conditioned, as above): 1e-11. Also against a central difference of G,
  // whose truncation error h²·|G⁽³⁾|/6 at h = 1e-4 is ~1e-9 here: 1e-7.
  const StateSpace sys = random_stable(12, 2, 3, 11);
  const HessenbergRealization h(sys);
  for (Complex s : {Complex(1.0, 1.0), Complex(-0.5, 3.0), Complex(4.0, -2.0)}) {
    ResponseStatus st;
    Eigen::MatrixXcd derivative;
    const Eigen::MatrixXcd v = h.evaluate(s, &st, &derivative);
    ASSERT_EQ(st, ResponseStatus::kOk);
    EXPECT_LT(testing::relative_difference(v, testing::direct_response(sys, s)), 1e-11);
    const Eigen::MatrixXcd resolvent =
        (s * Eigen::MatrixXcd::Identity(12, 12) - sys.a().cast<Complex>()).inverse();
    const Eigen::MatrixXcd want =
        -sys.c().cast<Complex>() * resolvent * resolvent * sys.b().cast<Complex>();
    EXPECT_LT(testing::relative_difference(derivative, want), 1e-11);
    const double step = 1e-4;
    const Eigen::MatrixXcd central =
        (testing::direct_response(sys, s + step) - testing::direct_response(sys, s - step)) /
        (2.0 * step);
    EXPECT_LT(testing::relative_difference(derivative, central), 1e-7);
  }
  // A static gain has none.
  const HessenbergRealization k(StateSpace::Gain(Eigen::MatrixXd::Constant(1, 2, 3.0)));
  ResponseStatus st;
  Eigen::MatrixXcd derivative;
  k.evaluate(Complex(0.0, 1.0), &st, &derivative);
  EXPECT_EQ(derivative, Eigen::MatrixXcd::Zero(1, 2));
}

}  // namespace
}  // namespace ambra::lti
