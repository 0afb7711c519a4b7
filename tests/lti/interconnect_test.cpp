#include "ambra/lti/interconnect.hpp"

#include <gtest/gtest.h>

#include "support/direct_response.hpp"

namespace ambra::lti {
namespace {

using Complex = std::complex<double>;
using Eigen::MatrixXd;
using testing::direct_response;

// First-order lag k/(s + a) as a one-state system.
StateSpace lag(double k, double a, std::string in = "u1", std::string out = "y1") {
  return StateSpace(MatrixXd::Constant(1, 1, -a), MatrixXd::Constant(1, 1, k), MatrixXd::Ones(1, 1),
                    MatrixXd::Zero(1, 1), {std::move(in)}, {std::move(out)});
}

// Lead (s + z)/(s + p) = 1 + (z - p)/(s + p): has direct feedthrough 1.
StateSpace lead(double z, double p) {
  return StateSpace(MatrixXd::Constant(1, 1, -p), MatrixXd::Ones(1, 1),
                    MatrixXd::Constant(1, 1, z - p), MatrixXd::Ones(1, 1));
}

const Complex kPoints[] = {{0.0, 0.3}, {0.0, 2.0}, {1.5, -0.7}, {-0.2, 10.0}};

// Each comparison below is between two formulas of a few flops on O(1) numbers: 1e-13
// relative is ~500 ulps, generous for that and tight enough to catch any wrong sign or term.
constexpr double kResponseTol = 1e-13;

TEST(Interconnect, SeriesIsTheProductOfResponses) {
  const StateSpace g1 = lag(2.0, 1.0, "i_ref", "force");
  const StateSpace g2 = lead(3.0, 7.0);
  const StateSpace g = series(g1, g2);
  EXPECT_EQ(g.input_names().front(), "i_ref");
  EXPECT_EQ(g.output_names().front(), "y1");
  for (Complex s : kPoints) {
    const Complex expected = 2.0 / (s + 1.0) * (s + 3.0) / (s + 7.0);
    EXPECT_NEAR(std::abs(direct_response(g, s)(0, 0) - expected) / std::abs(expected), 0.0,
                kResponseTol);
  }
}

TEST(Interconnect, ParallelIsTheSumOfResponses) {
  const StateSpace g = parallel(lag(2.0, 1.0), lead(3.0, 7.0));
  for (Complex s : kPoints) {
    const Complex expected = 2.0 / (s + 1.0) + (s + 3.0) / (s + 7.0);
    EXPECT_NEAR(std::abs(direct_response(g, s)(0, 0) - expected) / std::abs(expected), 0.0,
                kResponseTol);
  }
  EXPECT_THROW(parallel(lag(1, 1), append(lag(1, 1), lag(1, 1))), std::invalid_argument);
}

TEST(Interconnect, NegativeAndPositiveFeedbackWithFeedthrough) {
  const StateSpace g1 = lead(3.0, 7.0);  // D1 = 1
  const StateSpace g2 = lead(0.5, 2.0);  // D2 = 1: the algebraic loop must be resolved
  const StateSpace neg = feedback(g1, g2);
  const StateSpace pos = feedback(g1, lag(0.25, 2.0), FeedbackSign::kPositive);
  for (Complex s : kPoints) {
    const Complex l1 = (s + 3.0) / (s + 7.0);
    const Complex expected_neg = l1 / (1.0 + l1 * (s + 0.5) / (s + 2.0));
    const Complex expected_pos = l1 / (1.0 - l1 * 0.25 / (s + 2.0));
    EXPECT_NEAR(std::abs(direct_response(neg, s)(0, 0) - expected_neg) / std::abs(expected_neg),
                0.0, kResponseTol);
    EXPECT_NEAR(std::abs(direct_response(pos, s)(0, 0) - expected_pos) / std::abs(expected_pos),
                0.0, kResponseTol);
  }
}

TEST(Interconnect, MimoFeedbackMatchesTheMatrixFormula) {
  // (I + G1 G2)^-1 G1 with 2x2 blocks, compared against the formula evaluated with Eigen.
  const StateSpace g1 = append(lag(2.0, 1.0), lead(3.0, 7.0));
  MatrixXd k(2, 2);
  k << 1.0, 0.36, 0.36, 1.0;  // the cross-coupled gain shape of paper 000's controller
  const StateSpace g2 = StateSpace::Gain(k);
  const StateSpace cl = feedback(g1, g2);
  for (Complex s : kPoints) {
    const Eigen::MatrixXcd l1 = direct_response(g1, s);
    const Eigen::MatrixXcd expected =
        (Eigen::MatrixXcd::Identity(2, 2) + l1 * k.cast<Complex>()).inverse() * l1;
    EXPECT_LT(testing::relative_difference(direct_response(cl, s), expected), kResponseTol);
  }
}

TEST(Interconnect, IllPosedFeedbackIsRejected) {
  // D1 = 1, D2 = -1 under negative feedback: I + D1·D2 = 0.
  const StateSpace g2 = StateSpace::Gain(MatrixXd::Constant(1, 1, -1.0));
  EXPECT_THROW(feedback(lead(3.0, 7.0), g2), std::invalid_argument);
  EXPECT_THROW(feedback(lag(1, 1), StateSpace::Gain(MatrixXd::Ones(2, 1))), std::invalid_argument);
}

// Static gains (0 states: empty A, B, C, whose data pointers are null) through every
// interconnection: the closed forms with k = 3 beside the lag 2/(s + 1).
TEST(Interconnect, StaticGainsWithoutStates) {
  const StateSpace k(MatrixXd(0, 0), MatrixXd(0, 1), MatrixXd(1, 0), MatrixXd::Constant(1, 1, 3.0));
  const StateSpace g = lag(2.0, 1.0);
  const StateSpace kk = series(k, k);
  ASSERT_EQ(kk.num_states(), 0);
  EXPECT_EQ(kk.d()(0, 0), 9.0);
  const StateSpace closed_gain = feedback(k, k);  // 3/(1 + 9), no states
  EXPECT_NEAR(closed_gain.d()(0, 0), 0.3, 1e-15);
  const StateSpace both = append(k, append(k, g));
  ASSERT_EQ(both.num_states(), 1);
  for (Complex s : kPoints) {
    const Complex lag_value = 2.0 / (s + 1.0);
    const std::pair<StateSpace, Complex> cases[] = {
        {series(k, g), 3.0 * lag_value},
        {series(g, k), 3.0 * lag_value},
        {parallel(k, g), 3.0 + lag_value},
        {feedback(g, k), lag_value / (1.0 + 3.0 * lag_value)},
        {feedback(k, g), 3.0 / (1.0 + 3.0 * lag_value)}};
    for (const auto& [system, expected] : cases) {
      EXPECT_NEAR(std::abs(direct_response(system, s)(0, 0) - expected) / std::abs(expected), 0.0,
                  kResponseTol);
    }
    const Eigen::MatrixXcd h = direct_response(both, s);
    EXPECT_EQ(h(0, 1), Complex(0.0));
    EXPECT_NEAR(std::abs(h(2, 2) - lag_value), 0.0, kResponseTol * std::abs(lag_value));
  }
  const StateSpace picked = select(both, std::vector<int>{1}, std::vector<int>{1});
  EXPECT_EQ(picked.d()(0, 0), 3.0);
}

TEST(Interconnect, AppendSelectAndRenameCarryNames) {
  const StateSpace g =
      append({lag(1.0, 1.0, "ix", "fx"), lag(2.0, 2.0, "iy", "fy"), lag(3.0, 3.0, "iz", "fz")});
  EXPECT_EQ(g.num_states(), 3);
  EXPECT_EQ(g.input_names(), (std::vector<std::string>{"ix", "iy", "iz"}));
  const StateSpace sub =
      select(g, std::vector<std::string>{"iz", "ix"}, std::vector<std::string>{"fz"});
  EXPECT_EQ(sub.input_names(), (std::vector<std::string>{"iz", "ix"}));
  for (Complex s : kPoints) {
    const Eigen::MatrixXcd v = direct_response(sub, s);
    EXPECT_NEAR(std::abs(v(0, 0) - 3.0 / (s + 3.0)), 0.0, kResponseTol);
    EXPECT_NEAR(std::abs(v(0, 1)), 0.0, kResponseTol);  // no coupling from ix to fz
  }
  EXPECT_THROW(select(g, std::vector<std::string>{"nope"}, std::vector<std::string>{"fx"}),
               std::invalid_argument);
  EXPECT_THROW(select(g, std::vector<int>{3}, std::vector<int>{0}), std::invalid_argument);
  const StateSpace r = rename(sub, {}, {"axial"});
  EXPECT_EQ(r.output_names().front(), "axial");
  EXPECT_EQ(r.input_names(), sub.input_names());
}

}  // namespace
}  // namespace ambra::lti
