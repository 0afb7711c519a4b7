#include "ambra/numerics/clausen.hpp"

#include <cmath>
#include <numbers>

#include "ambra/numerics/constants.hpp"

namespace ambra::numerics {

namespace {

// ζ(2k), k ≥ 1. The first four are exact closed forms (Euler); from k = 5 on (s = 2k ≥ 10) the
// sum to n = 10 plus the Euler-Maclaurin tail N^{1-s}/(s-1) - N^{-s}/2 + s·N^{-s-1}/12
// - s(s+1)(s+2)·N^{-s-3}/720 leaves an error below 1e-14·N^{-s}, far under one ulp of ζ ≈ 1.
double zeta_even(int k) {
  constexpr double pi2 = std::numbers::pi * std::numbers::pi;
  switch (k) {
    case 1:
      return pi2 / 6.0;
    case 2:
      return pi2 * pi2 / 90.0;
    case 3:
      return pi2 * pi2 * pi2 / 945.0;
    case 4:
      return pi2 * pi2 * pi2 * pi2 / 9450.0;
    default:
      break;
  }
  const double s = 2.0 * k;
  constexpr double n_max = 10.0;
  double sum = 0.0;
  for (int n = 1; n <= 10; ++n) sum += std::pow(static_cast<double>(n), -s);
  return sum + std::pow(n_max, 1.0 - s) / (s - 1.0) - 0.5 * std::pow(n_max, -s) +
         s * std::pow(n_max, -s - 1.0) / 12.0 -
         s * (s + 1.0) * (s + 2.0) * std::pow(n_max, -s - 3.0) / 720.0;
}

}  // namespace

double clausen_cl2(double theta) {
  using numerics::kTwoPi;
  if (!std::isfinite(theta)) return std::nan("");
  // Reduce to [0, π] with period 2π and odd symmetry.
  double t = std::fmod(theta, kTwoPi);
  if (t < 0.0) t += kTwoPi;
  double sign = 1.0;
  if (t > std::numbers::pi) {
    t = kTwoPi - t;
    sign = -1.0;
  }
  if (t == 0.0) return 0.0;
  double sum = t - t * std::log(t);
  const double ratio = (t / kTwoPi) * (t / kTwoPi);
  double power = t * ratio;  // θ^{2k+1}/(2π)^{2k} for k = 1
  for (int k = 1; k < 200; ++k) {
    const double term = 2.0 * zeta_even(k) * power / (2.0 * k * (2.0 * k + 1.0));
    sum += term;
    if (term < 1e-17 * std::abs(sum)) break;
    power *= ratio;
  }
  return sign * sum;
}

}  // namespace ambra::numerics
