#include "ambra/numerics/argument_checks.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace ambra::numerics {

std::string shortest_decimal(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0.0 ? "inf" : "-inf";
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (error != std::errc()) return std::to_string(value);
  return std::string(buffer, end);
}

void reject_argument(std::string_view field, double value, std::string_view expectation) {
  throw std::invalid_argument(std::string(field) + " = " + shortest_decimal(value) + ": " +
                              std::string(expectation));
}

void require_finite(double value, std::string_view field) {
  if (!std::isfinite(value)) reject_argument(field, value, "must be finite");
}

void require_positive(double value, std::string_view field) {
  if (!(std::isfinite(value) && value > 0.0)) {
    reject_argument(field, value, "must be finite and > 0");
  }
}

void require_non_negative(double value, std::string_view field) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    reject_argument(field, value, "must be finite and >= 0");
  }
}

void require_in_closed(double value, double lower, double upper, std::string_view field) {
  if (!(std::isfinite(value) && value >= lower && value <= upper)) {
    reject_argument(field, value,
                    "must be in [" + shortest_decimal(lower) + ", " + shortest_decimal(upper) + "]");
  }
}

void require_in_open(double value, double lower, double upper, std::string_view field) {
  if (!(std::isfinite(value) && value > lower && value < upper)) {
    reject_argument(field, value,
                    "must be in (" + shortest_decimal(lower) + ", " + shortest_decimal(upper) + ")");
  }
}

void require_count(long long value, long long lower, long long upper, std::string_view field) {
  if (value < lower || value > upper) {
    throw std::invalid_argument(std::string(field) + " = " + std::to_string(value) +
                                ": must be an integer in [" + std::to_string(lower) + ", " +
                                std::to_string(upper) + "]");
  }
}

}  // namespace ambra::numerics
