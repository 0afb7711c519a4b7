#include "ambra/io/json_format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "ambra/numerics/constants.hpp"
#include "io/text_format.hpp"

namespace ambra::io {
namespace {

using numerics::kInf;
const double kNaN = std::nan("");

// docs/output-formats.md, "Numbers that are not finite": a finite number is a number, ±∞ the
// strings "inf" and "-inf", NaN null; the dumped text never holds a NaN or Infinity token.
TEST(JsonFormat, NumbersThatAreNotFiniteFollowThePolicy) {
  EXPECT_EQ(json_number(1.5), nlohmann::json(1.5));
  EXPECT_TRUE(json_number(1.5).is_number_float());
  EXPECT_EQ(json_number(-0.0).dump(), "-0.0");
  EXPECT_EQ(json_number(std::numeric_limits<double>::max()).dump(), "1.7976931348623157e+308");
  EXPECT_EQ(json_number(kInf), "inf");
  EXPECT_EQ(json_number(-kInf), "-inf");
  EXPECT_TRUE(json_number(kNaN).is_null());
  EXPECT_TRUE(json_optional(std::nullopt).is_null());
  EXPECT_EQ(json_optional(2.0), nlohmann::json(2.0));
  EXPECT_EQ(json_optional(kInf), "inf");
  EXPECT_EQ(json_numbers(std::vector<double>{1.0, kInf, kNaN}).dump(), "[1.0,\"inf\",null]");
  Eigen::VectorXd v(2);
  v << -kInf, 3.0;
  EXPECT_EQ(json_numbers(v).dump(), "[\"-inf\",3.0]");
  EXPECT_EQ(json_complex({kNaN, -kInf}).dump(), "[null,\"-inf\"]");
  Eigen::MatrixXd m(2, 2);
  m << 1.0, kInf, kNaN, -2.0;
  EXPECT_EQ(json_matrix(m).dump(), "[[1.0,\"inf\"],[null,-2.0]]");
}

TEST(JsonFormat, RootsCarryTheirFrequencyAndDampingNullAtTheOrigin) {
  const nlohmann::json j = roots_json(analysis::make_roots({{-3.0, 4.0}, {0.0, 0.0}}));
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["real_rad_s"].get<double>(), -3.0);
  EXPECT_EQ(j[0]["imag_rad_s"].get<double>(), 4.0);
  EXPECT_EQ(j[0]["natural_frequency_rad_s"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j[0]["natural_frequency_hz"].get<double>(), 5.0 / (2.0 * std::numbers::pi));
  EXPECT_EQ(j[0]["damping"].get<double>(), 0.6);
  EXPECT_TRUE(j[1]["damping"].is_null());
}

// The text side of the policy: "inf", "-inf", and NaN as "undefined", never "inf".
TEST(JsonFormat, TextWritesNaNAsUndefined) {
  EXPECT_EQ(internal::non_finite_text(kInf), "inf");
  EXPECT_EQ(internal::non_finite_text(-kInf), "-inf");
  EXPECT_EQ(internal::non_finite_text(kNaN), "undefined");
  EXPECT_EQ(internal::fixed(kNaN), "undefined");
  EXPECT_EQ(internal::fixed(-kInf), "-inf");
  EXPECT_EQ(internal::fixed(kInf), "inf");
  EXPECT_EQ(internal::fixed(1.23456789), "1.2346");
  EXPECT_EQ(internal::decimals(kNaN, 2), "undefined");
  EXPECT_EQ(internal::decimals(-kInf, 2), "-inf");
  EXPECT_EQ(internal::decimals(1.0, 2), "1.00");
}

}  // namespace
}  // namespace ambra::io
