#include "ambra/numerics/argument_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ambra::numerics {
namespace {

std::string message_of(void (*check)(double, std::string_view), double value) {
  try {
    check(value, "options.field");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ArgumentChecks, ShortestDecimalReadsBackExactly) {
  for (const double v : {0.1, 1e-300, 1e300, -2.5, 1.0 / 3.0}) {
    EXPECT_EQ(std::stod(shortest_decimal(v)), v) << shortest_decimal(v);
  }
  EXPECT_EQ(shortest_decimal(1e-300), "1e-300");
  EXPECT_EQ(shortest_decimal(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(shortest_decimal(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(shortest_decimal(std::nan("")), "nan");
}

TEST(ArgumentChecks, MessagesNameTheFieldTheValueAndTheExpectation) {
  EXPECT_EQ(message_of(require_positive, 0.0), "options.field = 0: must be finite and > 0");
  EXPECT_EQ(message_of(require_positive, std::nan("")),
            "options.field = nan: must be finite and > 0");
  EXPECT_EQ(message_of(require_non_negative, -1e-300),
            "options.field = -1e-300: must be finite and >= 0");
  EXPECT_EQ(message_of(require_finite, std::numeric_limits<double>::infinity()),
            "options.field = inf: must be finite");
  EXPECT_EQ(message_of(require_positive, 1e-300), "");
  EXPECT_EQ(message_of(require_non_negative, 0.0), "");
  EXPECT_EQ(message_of(require_finite, -1e300), "");
}

TEST(ArgumentChecks, IntervalsAndCounts) {
  EXPECT_NO_THROW(require_in_closed(1.0, 0.0, 1.0, "f"));
  EXPECT_THROW(require_in_closed(1.0 + 1e-15, 0.0, 1.0, "f"), std::invalid_argument);
  EXPECT_THROW(require_in_closed(std::nan(""), 0.0, 1.0, "f"), std::invalid_argument);
  EXPECT_THROW(require_in_open(1.0, 0.0, 1.0, "f"), std::invalid_argument);
  EXPECT_NO_THROW(require_in_open(0.5, 0.0, 1.0, "f"));
  try {
    require_in_open(0.0, 0.0, 1.0, "options.fraction");
    ADD_FAILURE() << "0 is not in (0, 1)";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "options.fraction = 0: must be in (0, 1)");
  }
  EXPECT_NO_THROW(require_count(2, 2, 10, "n"));
  try {
    require_count(100001, 2, 100000, "options.points");
    ADD_FAILURE() << "above the limit";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "options.points = 100001: must be an integer in [2, 100000]");
  }
}

}  // namespace
}  // namespace ambra::numerics
