#include "ambra/lti/balancing.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <random>

#include "support/random_matrix.hpp"

namespace ambra::lti {
namespace {

using cd = std::complex<double>;

// A badly scaled system: a random 5-state one under the similarity diag(10^k), k = -6..6 apart.
// The well-scaled original is returned too: the transfer function's reference.
void badly_scaled(Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c,
                  Eigen::MatrixXd* a_ref = nullptr, Eigen::MatrixXd* b_ref = nullptr,
                  Eigen::MatrixXd* c_ref = nullptr) {
  std::mt19937 gen(11);
  a = testing::random_gaussian_matrix(gen, 5, 5);
  b = testing::random_gaussian_matrix(gen, 5, 2);
  c = testing::random_gaussian_matrix(gen, 3, 5);
  if (a_ref) *a_ref = a;
  if (b_ref) *b_ref = b;
  if (c_ref) *c_ref = c;
  Eigen::VectorXd t(5);
  t << 1e-6, 1e-3, 1.0, 1e3, 1e6;
  a = t.cwiseInverse().asDiagonal() * a * t.asDiagonal();
  b = t.cwiseInverse().asDiagonal() * b;
  c = c * t.asDiagonal();
}

// Each scaling is a power of two, so every entry of A, B and C changes by an exact power of two;
// the transfer function is that of the well-scaled system the bad one was made from (1e-9
// relative: the balanced realization keeps a spread the powers of two cannot remove); the balanced
// off-diagonal norms are within a factor 4 of each other per state (the dgebal rule: a power of two
// is kept only if it helps).
TEST(Balancing, DiagonalPowersOfTwoKeepTheTransferFunction) {
  for (const bool with_io : {false, true}) {
    Eigen::MatrixXd a0, b0, c0, ar, br, cr;
    badly_scaled(a0, b0, c0, &ar, &br, &cr);
    Eigen::MatrixXd a = a0, b = b0, c = c0;
    if (with_io) {
      balance_states_with_io(a, b, c);
    } else {
      balance_states(a, b, c);
    }
    for (Eigen::Index i = 0; i < 5; ++i) {
      for (Eigen::Index j = 0; j < 5; ++j) {
        int exponent = 0;
        EXPECT_EQ(std::frexp(a(i, j) / a0(i, j), &exponent), 0.5) << i << "," << j;
      }
    }
    for (const double w : {0.1, 1.0, 10.0}) {
      const auto h = [&](const Eigen::MatrixXd& aa, const Eigen::MatrixXd& bb,
                         const Eigen::MatrixXd& cc) {
        return Eigen::MatrixXcd(cc.cast<cd>() *
                                (cd(0.0, w) * Eigen::MatrixXcd::Identity(5, 5) - aa.cast<cd>())
                                    .fullPivLu()
                                    .solve(bb.cast<cd>()));
      };
      const Eigen::MatrixXcd h0 = h(ar, br, cr), h1 = h(a, b, c);
      EXPECT_LT((h1 - h0).norm(), 1e-9 * h0.norm()) << with_io << " " << w;
    }
    if (!with_io) {
      for (Eigen::Index j = 0; j < 5; ++j) {
        const double column = std::hypot(a.col(j).head(j).norm(), a.col(j).tail(4 - j).norm());
        const double row = std::hypot(a.row(j).head(j).norm(), a.row(j).tail(4 - j).norm());
        EXPECT_LT(std::abs(std::log2(column / row)), 2.0 + 1e-12) << j;
      }
    }
  }
}

// A system without inputs or outputs (B n×0, C 0×n, whose data pointers are null) balances as
// one whose B and C are zero columns and rows: neither contributes to the norms, so both
// routes must give the same A, bit for bit.
TEST(Balancing, NoInputsOrOutputsBalanceLikeZeroColumns) {
  for (const bool with_io : {false, true}) {
    Eigen::MatrixXd a0, b0, c0;
    badly_scaled(a0, b0, c0);
    Eigen::MatrixXd a_empty = a0, b_empty(5, 0), c_empty(0, 5);
    Eigen::MatrixXd a_zero = a0, b_zero = Eigen::MatrixXd::Zero(5, 1),
                    c_zero = Eigen::MatrixXd::Zero(1, 5);
    if (with_io) {
      balance_states_with_io(a_empty, b_empty, c_empty);
      balance_states_with_io(a_zero, b_zero, c_zero);
    } else {
      balance_states(a_empty, b_empty, c_empty);
      balance_states(a_zero, b_zero, c_zero);
    }
    EXPECT_EQ(a_empty, a_zero) << with_io;
    EXPECT_NE(a_empty, a0) << with_io;  // the badly scaled A was balanced at all
    EXPECT_EQ(b_empty.cols(), 0);
    EXPECT_EQ(c_empty.rows(), 0);
  }
}

// The StateSpace form keeps the names and the transfer function.
TEST(Balancing, StateSpaceFormKeepsNames) {
  Eigen::MatrixXd a, b, c;
  badly_scaled(a, b, c);
  const StateSpace g(a, b, c, Eigen::MatrixXd::Zero(3, 2), {"u1", "u2"}, {"y1", "y2", "y3"});
  const StateSpace balanced = balance_states_with_io(g);
  EXPECT_EQ(balanced.input_names(), g.input_names());
  EXPECT_EQ(balanced.output_names(), g.output_names());
  EXPECT_EQ(balanced.d(), g.d());
  EXPECT_LT(balanced.a().cwiseAbs().maxCoeff(), g.a().cwiseAbs().maxCoeff());
}

// The factor is a power of two (so scaling by it is exact) and the nearest one to to/from on a
// log scale; the exponent is clamped so that no factor overflows.
TEST(Balancing, PowerOfTwoRatioIsTheNearestPowerOfTwo) {
  EXPECT_EQ(power_of_two_ratio(1.0, 1.0), 1.0);
  EXPECT_EQ(power_of_two_ratio(3.0, 100.0), 32.0);  // 100/3 = 33.3, log2 = 5.06
  EXPECT_EQ(power_of_two_ratio(100.0, 3.0), 1.0 / 32.0);
  EXPECT_EQ(power_of_two_ratio(1.0, 0.75), 1.0);  // log2 0.75 = -0.415 rounds to 0
  EXPECT_EQ(power_of_two_ratio(1e-300, 1e300), std::ldexp(1.0, 1000));
}

}  // namespace
}  // namespace ambra::lti
