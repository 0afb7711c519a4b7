#include "ambra/lti/state_space.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ambra::lti {
namespace {

using Eigen::MatrixXd;

TEST(StateSpace, StoresMatricesAndDefaultNames) {
  const StateSpace sys(MatrixXd::Identity(2, 2), MatrixXd::Ones(2, 1), MatrixXd::Ones(3, 2),
                       MatrixXd::Zero(3, 1));
  EXPECT_EQ(sys.num_states(), 2);
  EXPECT_EQ(sys.num_inputs(), 1);
  EXPECT_EQ(sys.num_outputs(), 3);
  EXPECT_FALSE(sys.is_siso());
  EXPECT_EQ(sys.input_names(), (std::vector<std::string>{"u1"}));
  EXPECT_EQ(sys.output_names(), (std::vector<std::string>{"y1", "y2", "y3"}));
  EXPECT_EQ(sys.state_names(), (std::vector<std::string>{"x1", "x2"}));
  EXPECT_EQ(sys.output_index("y2"), 1);
}

TEST(StateSpace, RejectsEveryDimensionMismatchNamingTheMatrix) {
  const auto expect_message = [](auto&& make, const std::string& fragment) {
    try {
      make();
      FAIL() << "no exception for: " << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_message([] { StateSpace(MatrixXd(2, 3), MatrixXd(2, 1), MatrixXd(1, 2), MatrixXd(1, 1)); },
                 "A must be square, got 2x3");
  expect_message(
      [] {
        StateSpace(MatrixXd::Zero(2, 2), MatrixXd::Zero(3, 1), MatrixXd::Zero(1, 2),
                   MatrixXd::Zero(1, 1));
      },
      "B must have as many rows as A (2), got 3x1");
  expect_message(
      [] {
        StateSpace(MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 1), MatrixXd::Zero(1, 3),
                   MatrixXd::Zero(1, 1));
      },
      "C must have as many columns as A (2)");
  expect_message(
      [] {
        StateSpace(MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 1), MatrixXd::Zero(1, 2),
                   MatrixXd::Zero(2, 1));
      },
      "D must be 1x1");
  expect_message(
      [] {
        StateSpace(MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1),
                   MatrixXd::Zero(1, 1), {"a", "b"});
      },
      "2 input names given for 1 inputs");
  MatrixXd bad = MatrixXd::Zero(1, 1);
  bad(0, 0) = std::nan("");
  expect_message(
      [&] { StateSpace(bad, MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1)); },
      "not finite");
  const StateSpace ok(MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1),
                      MatrixXd::Zero(1, 1), {"force"}, {"position"});
  expect_message([&] { (void)ok.input_index("current"); }, "the inputs are: 'force'");
}

TEST(StateSpace, GainHasNoStates) {
  const StateSpace k = StateSpace::Gain(MatrixXd::Constant(2, 3, 4.0));
  EXPECT_EQ(k.num_states(), 0);
  EXPECT_EQ(k.num_inputs(), 3);
  EXPECT_EQ(k.num_outputs(), 2);
  EXPECT_EQ(k.d()(1, 2), 4.0);
}

}  // namespace
}  // namespace ambra::lti
