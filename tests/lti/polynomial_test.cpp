#include "ambra/lti/polynomial.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace ambra::lti {
namespace {

using Complex = std::complex<double>;

TEST(Polynomial, TrimsLeadingZerosAndReportsDegree) {
  const Polynomial p({0.0, 0.0, 1.0, 2.0});
  EXPECT_EQ(p.degree(), 1);
  EXPECT_EQ(p.coefficients(), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(Polynomial().degree(), -1);
  EXPECT_TRUE(Polynomial({0.0}).is_zero());
  EXPECT_EQ(p.coefficient_of_power(0), 2.0);
  EXPECT_EQ(p.coefficient_of_power(1), 1.0);
  EXPECT_EQ(p.coefficient_of_power(5), 0.0);
}

TEST(Polynomial, RejectsNonFiniteCoefficients) {
  EXPECT_THROW(Polynomial({1.0, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(Polynomial({HUGE_VAL}), std::invalid_argument);
}

TEST(Polynomial, EvaluatesLikeTheExpandedFormula) {
  // p(s) = 2s³ - 3s + 5; at s = 1 + 2j by hand: s² = -3 + 4j, s³ = -11 - 2j,
  // p = -22 - 4j - 3 - 6j + 5 = -20 - 10j (exact in binary, so compared exactly).
  const Polynomial p({2.0, 0.0, -3.0, 5.0});
  EXPECT_EQ(p.evaluate(Complex(1.0, 2.0)), Complex(-20.0, -10.0));
  EXPECT_EQ(p.evaluate(2.0), 15.0);
}

TEST(Polynomial, ArithmeticMatchesHandExpansion) {
  const Polynomial a({1.0, 1.0});   // s + 1
  const Polynomial b({1.0, -2.0});  // s - 2
  EXPECT_EQ((a * b).coefficients(), (std::vector<double>{1.0, -1.0, -2.0}));
  EXPECT_EQ((a + b).coefficients(), (std::vector<double>{2.0, -1.0}));
  EXPECT_EQ((a - a).degree(), -1);
  EXPECT_EQ((3.0 * a).coefficients(), (std::vector<double>{3.0, 3.0}));
  EXPECT_EQ(Polynomial({1.0, 0.0, 0.0, 4.0}).derivative().coefficients(),
            (std::vector<double>{3.0, 0.0, 0.0}));
}

TEST(Polynomial, FromRootsBuildsTheMonicProduct) {
  // (s + 1)(s² + 2s + 5): roots -1, -1 ± 2j.
  const Polynomial p =
      Polynomial::FromRoots({Complex(-1.0, 0.0), Complex(-1.0, 2.0), Complex(-1.0, -2.0)}, 2.0);
  const std::vector<double> expected{2.0, 6.0, 14.0, 10.0};
  ASSERT_EQ(p.degree(), 3);
  for (int k = 0; k <= 3; ++k) {
    // Products of small integers are exact except for the complex rounding of 2j·2j.
    EXPECT_NEAR(p.coefficients()[static_cast<std::size_t>(k)],
                expected[static_cast<std::size_t>(k)], 1e-14);
  }
  EXPECT_THROW(Polynomial::FromRoots({Complex(0.0, 1.0)}), std::invalid_argument);
}

TEST(Polynomial, RootsOfWidelyScaledPolynomialAreAccurate) {
  // Roots at -1, -1e2, -1e4 ± 3e4j: coefficients span 18 decades, as in AMB loops.
  const std::vector<Complex> expected{Complex(-1.0, 0.0), Complex(-1e2, 0.0), Complex(-1e4, 3e4),
                                      Complex(-1e4, -3e4)};
  const Polynomial p = Polynomial::FromRoots(expected);
  auto r = p.roots();
  ASSERT_EQ(r.size(), 4u);
  for (const auto& e : expected) {
    const auto nearest = *std::min_element(r.begin(), r.end(), [&](Complex x, Complex y) {
      return std::abs(x - e) < std::abs(y - e);
    });
    // Well-separated simple roots of a balanced companion matrix are found to ~1e-12 relative;
    // 1e-9 leaves room for the coefficient rounding of FromRoots.
    EXPECT_LT(std::abs(nearest - e) / std::abs(e), 1e-9) << e;
  }
}

TEST(Polynomial, ExactZeroRootsArePeeled) {
  const Polynomial p({1.0, 3.0, 0.0, 0.0});  // s²(s + 3)
  auto r = p.roots();
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0], Complex(0.0));
  EXPECT_EQ(r[1], Complex(0.0));
  EXPECT_NEAR(r[2].real(), -3.0, 1e-14);  // a 1×1 companion matrix: exact up to one division
  EXPECT_TRUE(Polynomial::Constant(4.0).roots().empty());
}

TEST(Polynomial, EvaluationScaleBoundsHornerTerms) {
  const Polynomial p({1.0, -2.0, 3.0});
  EXPECT_DOUBLE_EQ(p.evaluation_scale(Complex(0.0, 2.0)), 4.0 + 4.0 + 3.0);
}

}  // namespace
}  // namespace ambra::lti
