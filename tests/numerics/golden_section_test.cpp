#include "ambra/numerics/golden_section.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ambra::numerics {
namespace {

// A parabola's minimum at 0.3: the bracket shrinks by 1/φ per step, so 1e-10 wide after 48 steps
// on [0, 1]. Within √ε·0.3 ≈ 5e-9 of the minimum the values differ only by rounding, so the
// argument is found to 1e-8 (not to the bracket), the value to 1e-12.
TEST(GoldenSection, FindsTheMinimumOfAUnimodalFunction) {
  int calls = 0;
  const GoldenMinimum m = golden_section_minimum(
      [&](double x) {
        ++calls;
        return (x - 0.3) * (x - 0.3) + 2.0;
      },
      0.0, 1.0, 1e-10, 200);
  EXPECT_NEAR(m.argument, 0.3, 1e-8);
  EXPECT_NEAR(m.value, 2.0, 1e-12);
  // ⌈log(1e-10)/log(0.618)⌉ = 48 steps plus the two first evaluations.
  EXPECT_LE(calls, 52);
}

// The step limit and the early stop: `enough` ends the search at the first value below it, and
// max_steps bounds the evaluations whatever the tolerance.
TEST(GoldenSection, StopsAtEnoughAndAtTheStepLimit) {
  int calls = 0;
  const auto f = [&](double x) {
    ++calls;
    return std::cos(x);
  };
  const GoldenMinimum early = golden_section_minimum(f, 2.0, 4.0, 1e-14, 200, -0.9);
  EXPECT_LT(early.value, -0.9);
  EXPECT_LT(calls, 10);
  calls = 0;
  const GoldenMinimum limited = golden_section_minimum(f, 2.0, 4.0, 0.0, 5);
  EXPECT_EQ(calls, 2 + 5);
  EXPECT_EQ(limited.value, std::cos(limited.argument));
  EXPECT_LE(limited.value, std::cos(2.0 + 0.381966 * 2.0));
}

// A function that is not quasiconvex: the result is still an attained value (the smallest one
// seen), never an extrapolation, so a caller using it as an upper bound of the minimum is safe.
TEST(GoldenSection, ReturnsAnAttainedValueForAnyFunction) {
  const auto f = [](double x) { return std::sin(20.0 * x) + 0.1 * x; };
  const GoldenMinimum m = golden_section_minimum(f, 0.0, 3.0, 1e-9, 100);
  EXPECT_EQ(m.value, f(m.argument));
  EXPECT_GE(m.argument, 0.0);
  EXPECT_LE(m.argument, 3.0);
}

}  // namespace
}  // namespace ambra::numerics
