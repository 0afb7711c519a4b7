#include "ambra/lti/model_reduction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/hinf_norm.hpp"
#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "support/random_matrix.hpp"

namespace ambra::lti {
namespace {

using Eigen::MatrixXd;

MatrixXd scalar(double v) { return MatrixXd::Constant(1, 1, v); }

// A random stable system: A = -(shifted) with eigenvalues of real part ≤ -0.1.
StateSpace random_stable(std::mt19937& gen, int n, int m, int p) {
  MatrixXd a = testing::random_gaussian_matrix(gen, n, n);
  const double shift =
      a.eigenvalues().real().maxCoeff() + 0.1 + 0.5 * static_cast<double>(gen() % 3);
  a -= shift * MatrixXd::Identity(n, n);
  return StateSpace(a, testing::random_gaussian_matrix(gen, n, m),
                    testing::random_gaussian_matrix(gen, p, n),
                    testing::random_gaussian_matrix(gen, p, m));
}

// Closed form: k/(s + a) has the one Hankel singular value |k|/(2a) (the Gramians of the
// realization ẋ = -a x + u, y = k x are P = 1/(2a), Q = k²/(2a), σ = sqrt(PQ)).
TEST(BalancedTruncation, FirstOrderHankelValue) {
  const BalancedTruncation r =
      balanced_truncation(StateSpace(scalar(-4.0), scalar(1.0), scalar(3.0), scalar(0.0)), 1);
  ASSERT_EQ(r.hankel_singular_values.size(), 1u);
  EXPECT_NEAR(r.hankel_singular_values[0], 3.0 / 8.0, 1e-14);
}

// The a-priori error bounds σ_{r+1} ≤ ‖G - G_r‖∞ ≤ 2 Σ_{i>r} σ_i, checked with the Hamiltonian
// H∞ norm (an independent computation) on random stable systems at every order.
TEST(BalancedTruncation, ErrorWithinTheHankelBounds) {
  std::mt19937 gen(1217);
  for (int trial = 0; trial < 6; ++trial) {
    const StateSpace g = random_stable(gen, 7, 2, 2);
    for (int order = 1; order < 7; ++order) {
      const BalancedTruncation r = balanced_truncation(g, order);
      ASSERT_EQ(r.reduced.num_states(), order);
      const StateSpace error =
          parallel(g, StateSpace(r.reduced.a(), r.reduced.b(), -r.reduced.c(), -r.reduced.d()));
      const double e = hinf_norm(error).value;
      // 1e-8 relative: the Hankel values come from a square-root method in double precision.
      EXPECT_GE(e, r.error_lower_bound * (1.0 - 1e-8)) << trial << " order " << order;
      EXPECT_LE(e, r.error_upper_bound * (1.0 + 1e-8)) << trial << " order " << order;
      EXPECT_TRUE(is_stable(r.reduced));
    }
  }
}

// The unstable part is kept whole: a pole at +1 survives any reduction.
TEST(BalancedTruncation, UnstablePartIsKept) {
  std::mt19937 gen(7);
  const StateSpace stable = random_stable(gen, 5, 1, 1);
  const StateSpace unstable(scalar(1.0), scalar(1.0), scalar(2.0), scalar(0.0));
  const StateSpace g = parallel(stable, unstable);
  const BalancedTruncation r = balanced_truncation(g, 3);
  EXPECT_EQ(r.unstable_states, 1);
  EXPECT_EQ(r.reduced.num_states(), 3);
  int rhp = 0;
  for (const auto& p : poles(r.reduced)) {
    if (p.real() > 0.0) {
      ++rhp;
      EXPECT_NEAR(p.real(), 1.0, 1e-10);
    }
  }
  EXPECT_EQ(rhp, 1);
  // Asking for fewer states than the unstable part has gives the unstable part.
  EXPECT_EQ(balanced_truncation(g, 0).reduced.num_states(), 1);
}

// Full order: the same transfer function (to rounding).
TEST(BalancedTruncation, FullOrderKeepsTheResponse) {
  std::mt19937 gen(99);
  const StateSpace g = random_stable(gen, 4, 1, 2);
  const BalancedTruncation r = balanced_truncation(g, 4);
  const std::vector<double> w{0.0, 0.3, 1.0, 10.0};
  const FrequencyResponse a = frequency_response(g, w), b = frequency_response(r.reduced, w);
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_LT((a.values[i] - b.values[i]).norm(), 1e-10 * a.values[i].norm()) << w[i];
  }
  EXPECT_THROW(balanced_truncation(g, 5), std::invalid_argument);
  EXPECT_THROW(balanced_truncation(g, -1), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::lti
