#pragma once

#include <string>
#include <string_view>

namespace ambra::numerics {

// The checks every options struct's validate() and every parameter struct's validate() share:
// one message format, "FIELD = VALUE: must be ...", with VALUE in the shortest form that reads
// back to the same double (1e-300 stays 1e-300, where std::to_string would print 0.000000), and
// std::invalid_argument as the channel for input a caller can correct.

/// The shortest decimal form of `value` that reads back to the same double ("inf", "-inf",
/// "nan" for the non-finite ones).
std::string shortest_decimal(double value);

/// Throws std::invalid_argument("FIELD = VALUE: EXPECTATION").
[[noreturn]] void reject_argument(std::string_view field, double value,
                                  std::string_view expectation);

/// Finite (no NaN, no infinity).
void require_finite(double value, std::string_view field);
/// Finite and > 0.
void require_positive(double value, std::string_view field);
/// Finite and ≥ 0.
void require_non_negative(double value, std::string_view field);
/// Finite and in the closed interval [lower, upper].
void require_in_closed(double value, double lower, double upper, std::string_view field);
/// Finite and in the open interval (lower, upper).
void require_in_open(double value, double lower, double upper, std::string_view field);
/// An integer count in [lower, upper]: the upper end keeps an option from asking for a run of
/// hours or for more memory than the machine has.
void require_count(long long value, long long lower, long long upper, std::string_view field);

}  // namespace ambra::numerics
