#include "ambra/lti/transfer_function.hpp"

#include <gtest/gtest.h>

namespace ambra::lti {
namespace {

using Complex = std::complex<double>;

TEST(TransferFunction, SisoEvaluatesTheRatio) {
  // G(s) = (s + 2)/(s² + 2s + 2) at s = j: (2 + j)/(1 + 2j) = (2 + j)(1 - 2j)/5 = (4 - 3j)/5.
  const TransferFunction g(Polynomial({1.0, 2.0}), Polynomial({1.0, 2.0, 2.0}), "force", "x");
  const Eigen::MatrixXcd v = g.evaluate(Complex(0.0, 1.0));
  // Two Horner evaluations and one complex division: a few ulps.
  EXPECT_NEAR(std::abs(v(0, 0) - Complex(0.8, -0.6)), 0.0, 1e-15);
  EXPECT_TRUE(g.is_siso());
  EXPECT_TRUE(g.is_proper());
  EXPECT_EQ(g.channel(0, 0).relative_degree(), 1);
  EXPECT_EQ(g.input_names().front(), "force");
  EXPECT_EQ(g.output_names().front(), "x");
}

TEST(TransferFunction, MimoShapeNamesAndProperness) {
  const RationalFunction one_over_s{Polynomial({1.0}), Polynomial({1.0, 0.0})};
  const RationalFunction improper{Polynomial({1.0, 0.0, 0.0}), Polynomial({1.0, 1.0})};
  const TransferFunction g(
      {{one_over_s, one_over_s, one_over_s}, {one_over_s, improper, one_over_s}});
  EXPECT_EQ(g.num_outputs(), 2);
  EXPECT_EQ(g.num_inputs(), 3);
  EXPECT_FALSE(g.is_proper());
  EXPECT_EQ(g.input_names(), (std::vector<std::string>{"u1", "u2", "u3"}));
}

TEST(TransferFunction, RejectsRaggedRowsAndZeroDenominators) {
  const RationalFunction ok{Polynomial({1.0}), Polynomial({1.0, 1.0})};
  EXPECT_THROW(TransferFunction({{ok, ok}, {ok}}), std::invalid_argument);
  EXPECT_THROW(TransferFunction(Polynomial({1.0}), Polynomial()), std::invalid_argument);
  EXPECT_THROW(TransferFunction({{ok}}, {"a", "b"}), std::invalid_argument);
  EXPECT_THROW(TransferFunction(std::vector<std::vector<RationalFunction>>{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace ambra::lti
