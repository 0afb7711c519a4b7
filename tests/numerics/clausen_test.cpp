#include "ambra/numerics/clausen.hpp"

#include <gtest/gtest.h>

#include <boost/math/quadrature/tanh_sinh.hpp>
#include <cmath>
#include <numbers>

#include "ambra/numerics/constants.hpp"

namespace ambra::numerics {
namespace {

using numerics::kPi;

TEST(NumericsClausen, KnownValues) {
  // Catalan's constant and Cl₂(π/3) to 16 digits (OEIS A006752, A143298). The series is summed
  // to below 1e-17 relative, so 4 ulps (≈1e-15) covers the rounding of ~30 terms.
  EXPECT_NEAR(clausen_cl2(kPi / 2.0), 0.91596559417721901505, 1e-15);
  EXPECT_NEAR(clausen_cl2(kPi / 3.0), 1.01494160640965362502, 1e-15);
  EXPECT_EQ(clausen_cl2(0.0), 0.0);
  EXPECT_NEAR(clausen_cl2(kPi), 0.0, 1e-15);
}

TEST(NumericsClausen, SymmetriesAndPeriod) {
  for (double t : {0.1, 0.7, 1.9, 2.8}) {
    // Odd and 2π-periodic; the reduction costs one rounding of θ mod 2π: 1e-14 absolute.
    EXPECT_NEAR(clausen_cl2(-t), -clausen_cl2(t), 1e-15);
    EXPECT_NEAR(clausen_cl2(t + 2.0 * kPi), clausen_cl2(t), 1e-14);
    EXPECT_NEAR(clausen_cl2(2.0 * kPi - t), -clausen_cl2(t), 1e-14);
  }
}

TEST(NumericsClausen, AgreesWithTheDefiningIntegral) {
  // Cl₂(θ) = -∫₀^θ log(2 sin(z/2)) dz by tanh-sinh quadrature, which handles the logarithmic
  // endpoint singularity at z = 0. Its error estimate is ~1e-15; 1e-13 absolute allows for it.
  boost::math::quadrature::tanh_sinh<double> rule;
  for (double t : {1e-3, 0.2, 1.0, 2.0, 3.0, 3.1}) {
    const double q =
        -rule.integrate([](double z) { return std::log(2.0 * std::sin(z / 2.0)); }, 0.0, t);
    EXPECT_NEAR(clausen_cl2(t), q, 1e-13) << t;
  }
}

TEST(NumericsClausen, AgreesWithTheFourierSeries) {
  // Σ sin(nθ)/n² converges like 1/N: with N = 2e6 terms the truncation error is below
  // 1/N = 5e-7, so compare to 1e-6.
  for (double t : {0.5, 1.5, 2.5}) {
    double sum = 0.0;
    for (int n = 1; n <= 2000000; ++n) sum += std::sin(n * t) / (static_cast<double>(n) * n);
    EXPECT_NEAR(clausen_cl2(t), sum, 1e-6) << t;
  }
}

}  // namespace
}  // namespace ambra::numerics
