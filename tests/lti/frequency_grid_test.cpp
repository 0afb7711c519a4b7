#include "ambra/lti/frequency_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "ambra/numerics/constants.hpp"

namespace ambra::lti {
namespace {

using Complex = std::complex<double>;

using numerics::kNaN;

// Poles -ζω_n ± jω_n·sqrt(1-ζ²) of ω_n²/(s² + 2ζω_n s + ω_n²).
std::vector<Complex> resonance_poles(double wn, double zeta) {
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return {{-zeta * wn, wd}, {-zeta * wn, -wd}};
}

// |ω_n²/((jω)² + 2ζω_n·jω + ω_n²)| evaluated from the formula, not from library code.
double resonance_magnitude(double wn, double zeta, double w) {
  const Complex s(0.0, w);
  return std::abs(wn * wn / (s * s + 2.0 * zeta * wn * s + wn * wn));
}

bool strictly_increasing(const std::vector<double>& w) {
  return std::adjacent_find(w.begin(), w.end(), [](double a, double b) { return !(a < b); }) ==
         w.end();
}

TEST(FrequencyGrid, LogGridHasExactEndsAndConstantRatio) {
  const std::vector<double> w = log_grid(0.1, 1000.0, 41);
  ASSERT_EQ(w.size(), 41u);
  EXPECT_EQ(w.front(), 0.1);
  EXPECT_EQ(w.back(), 1000.0);
  // 4 decades in 40 steps: ratio 10^0.1 between neighbours. Each point comes from one exp() of
  // an interpolated logarithm, correct to a few ulps of the log (~1e-15 relative here); 1e-13
  // allows for the ratio of two such points.
  const double ratio = std::pow(10.0, 0.1);
  for (std::size_t k = 1; k < w.size(); ++k) EXPECT_NEAR(w[k] / w[k - 1], ratio, 1e-13);
}

TEST(FrequencyGrid, LinearGridHasExactEndsAndConstantStep) {
  const std::vector<double> w = linear_grid(0.0, 50.0, 101);
  ASSERT_EQ(w.size(), 101u);
  EXPECT_EQ(w.front(), 0.0);
  EXPECT_EQ(w.back(), 50.0);
  // Step 0.5; each point is ω_min + t·span with one rounding of ~ε·50 ≈ 1e-14.
  for (std::size_t k = 1; k < w.size(); ++k) EXPECT_NEAR(w[k] - w[k - 1], 0.5, 1e-13);
}

TEST(FrequencyGrid, RejectsBadRanges) {
  EXPECT_THROW(log_grid(0.0, 10.0, 10), std::invalid_argument);
  EXPECT_THROW(log_grid(-1.0, 10.0, 10), std::invalid_argument);
  EXPECT_THROW(log_grid(10.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(log_grid(1.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(log_grid(1.0, 10.0, 1), std::invalid_argument);
  EXPECT_THROW(log_grid(1.0, std::numeric_limits<double>::infinity(), 10), std::invalid_argument);
  EXPECT_THROW(log_grid(kNaN, 10.0, 10), std::invalid_argument);
  EXPECT_THROW(linear_grid(5.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(linear_grid(0.0, 1.0, 0), std::invalid_argument);
  EXPECT_THROW(pole_aware_grid({}, 0.0, 10.0), std::invalid_argument);
  EXPECT_THROW(pole_aware_grid({{kNaN, 1.0}}, 1.0, 10.0), std::invalid_argument);
  PoleAwareGridOptions bad;
  bad.points_per_resonance = -1;
  EXPECT_THROW(pole_aware_grid({}, 1.0, 10.0, bad), std::invalid_argument);
  bad = {};
  bad.base_points = 1;
  EXPECT_THROW(pole_aware_grid({}, 1.0, 10.0, bad), std::invalid_argument);
  bad = {};
  bad.damping_threshold = -0.1;
  EXPECT_THROW(pole_aware_grid({}, 1.0, 10.0, bad), std::invalid_argument);
}

TEST(FrequencyGrid, ResonanceWithZeta1e4HasPointsInItsHalfPowerBand) {
  const double wn = 1000.0 * std::numbers::pi;  // not a point of any round log grid
  const double zeta = 1e-4;
  const PoleAwareGridOptions options;
  const std::vector<double> w = pole_aware_grid(resonance_poles(wn, zeta), 1.0, 1e5, options);
  EXPECT_TRUE(strictly_increasing(w));
  EXPECT_EQ(w.front(), 1.0);
  EXPECT_EQ(w.back(), 1e5);

  // Half-power band of the resonance: |Im λ| ± |Re λ|.
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double half_width = zeta * wn;
  const auto in_band =
      std::count_if(w.begin(), w.end(), [&](double x) { return std::abs(x - wd) <= half_width; });
  // The cluster's N = 41 phases θ_k = -π/2 + π(k+1)/(N+1) lie in |θ| ≤ π/4 (|tan θ| ≤ 1) for
  // 21 of them, about half as the header promises.
  EXPECT_GE(in_band, (options.points_per_resonance + 1) / 2);
  EXPECT_NE(std::find(w.begin(), w.end(), wd), w.end()) << "ω_d must be a grid point";

  // The 400-point background grid alone (spacing 2.9%, 146 times the band's relative width
  // 2e-4) has no point in the band for this ω_n: that is what the cluster is for.
  const std::vector<double> plain = log_grid(1.0, 1e5, options.base_points);
  EXPECT_EQ(std::count_if(plain.begin(), plain.end(),
                          [&](double x) { return std::abs(x - wd) <= half_width; }),
            0);
}

// The same pole twice, the second copy a few ulps off (as x and y of an isotropic machine come
// out of an eigenvalue solver), gives the grid of the pole alone: no near-duplicate points.
TEST(FrequencyGrid, RepeatedPolesThatDifferByRoundingGiveOneCluster) {
  const double wn = 2.0 * std::numbers::pi * 557.0;
  std::vector<std::complex<double>> once = resonance_poles(wn, 0.02);
  std::vector<std::complex<double>> twice = once;
  for (const auto& p : once)
    twice.push_back(p * (1.0 + 4.0 * std::numeric_limits<double>::epsilon()));
  const std::vector<double> a = pole_aware_grid(once, 10.0, 1e5);
  const std::vector<double> b = pole_aware_grid(twice, 10.0, 1e5);
  EXPECT_EQ(a.size(), b.size());
  EXPECT_TRUE(strictly_increasing(b));
  for (std::size_t k = 1; k < b.size(); ++k) EXPECT_GT(b[k] - b[k - 1], 1e-12 * b[k]) << k;
}

TEST(FrequencyGrid, PoleAwareGridCatchesClosedFormResonancePeak) {
  // Peak of the second-order low pass: 1/(2ζ sqrt(1-ζ²)) at ω_n sqrt(1 - 2ζ²).
  for (double zeta : {1e-4, 1e-3}) {
    SCOPED_TRACE(zeta);
    const double wn = 2.0 * std::numbers::pi * 437.3;
    const std::vector<double> w = pole_aware_grid(resonance_poles(wn, zeta), 10.0, 1e5);
    double grid_max = 0.0;
    for (double x : w) grid_max = std::max(grid_max, resonance_magnitude(wn, zeta, x));
    const double peak = 1.0 / (2.0 * zeta * std::sqrt(1.0 - zeta * zeta));
    // At the grid point ω_d, |G|⁻² = ζ⁴ + 4ζ²(1-ζ²) against 4ζ²(1-ζ²) at the peak: |G| falls
    // short by ζ²/8 relative (1.25e-9 at ζ = 1e-4, 1.25e-7 at 1e-3), plus rounding of the
    // formula evaluation ~ε/ζ ≤ 2e-12. 1e-6 bounds both.
    EXPECT_LE(grid_max, peak * (1.0 + 1e-12));
    EXPECT_NEAR(grid_max, peak, 1e-6 * peak);
  }
}

TEST(FrequencyGrid, ClustersOnlyLightlyDampedPolesInsideTheRange) {
  const PoleAwareGridOptions options;
  const std::vector<double> plain = log_grid(1.0, 1e3, options.base_points);
  // ζ = 0.5 is above the threshold 0.3, a real pole has no resonance, ω_d = 1e4 is outside.
  const std::vector<Complex> ignored = {{-5.0, 5.0 * std::sqrt(3.0)},
                                        {-5.0, -5.0 * std::sqrt(3.0)},
                                        {-3.0, 0.0},
                                        {-1.0, 1e4},
                                        {-1.0, -1e4}};
  EXPECT_EQ(pole_aware_grid(ignored, 1.0, 1e3, options), plain);

  // A lightly damped unstable pair (the open-loop bearing's pole is real; a gyroscopic whirl
  // mode can be oscillatory and unstable) is refined like a stable one.
  const std::vector<double> w = pole_aware_grid({{+0.01, 50.0}, {+0.01, -50.0}}, 1.0, 1e3);
  const auto in_band =
      std::count_if(w.begin(), w.end(), [](double x) { return std::abs(x - 50.0) <= 0.01; });
  EXPECT_GE(in_band, (options.points_per_resonance + 1) / 2);  // as for the stable resonance
  EXPECT_TRUE(strictly_increasing(w));
}

TEST(FrequencyGrid, ClusterPointsOutsideTheRangeAreDropped) {
  // ω_d = 12 near the lower edge 10 with ζ = 0.2 (half-width ζω_n = 2.449): the cluster point
  // ω_d + 2.449·tan θ_k stays ≥ 10 only for tan θ_k ≥ -0.8165, i.e. θ_k ≥ -39.2°. With
  // θ_k = -90° + 180°(k+1)/42 that keeps k+1 = 12..20 below ω_d (9 points) and k+1 = 22..41
  // above it (20 points, the largest 12 + 2.449·tan(85.7°) = 44.6 < 100).
  const double zeta = 0.2;
  const double wd = 12.0;
  const double wn = wd / std::sqrt(1.0 - zeta * zeta);
  const std::vector<Complex> poles = {{-zeta * wn, wd}, {-zeta * wn, -wd}};
  const PoleAwareGridOptions options;
  const std::vector<double> w = pole_aware_grid(poles, 10.0, 100.0, options);
  const std::vector<double> base = log_grid(10.0, 100.0, options.base_points);
  EXPECT_EQ(w.front(), 10.0);
  EXPECT_EQ(w.back(), 100.0);
  EXPECT_TRUE(strictly_increasing(w));
  // Cluster points are the ones not on the background grid (a coincidence to the last bit is
  // practically impossible for these irrational values).
  int below = 0, above = 0;
  for (double x : w) {
    if (std::binary_search(base.begin(), base.end(), x)) continue;
    // 1e-12 relative separates ω_d (and the θ = 0 point, equal to it to rounding) from the
    // nearest cluster points, 2.449·tan(180°/42) = 0.18 away.
    if (x < wd * (1.0 - 1e-12)) ++below;
    if (x > wd * (1.0 + 1e-12)) ++above;
  }
  EXPECT_EQ(below, 9);
  EXPECT_EQ(above, 20);
}

TEST(FrequencyGrid, DefaultRangeSpansTwoDecadesBeyondTheDynamics) {
  const auto [lo, hi] =
      default_frequency_range({{-2.0, 0.0}, {-30.0, 40.0}, {-30.0, -40.0}}, {{-500.0, 0.0}});
  // Smallest magnitude 2, largest 500 (|−30 ± 40j| = 50 < 500): exact arithmetic.
  EXPECT_DOUBLE_EQ(lo, 0.02);
  EXPECT_DOUBLE_EQ(hi, 5e4);

  // An integrator (pole at 0) does not stretch the range; neither does its rounding residue.
  const auto [lo2, hi2] = default_frequency_range({{0.0, 0.0}, {1e-14, 0.0}, {-10.0, 0.0}}, {});
  EXPECT_DOUBLE_EQ(lo2, 0.1);
  EXPECT_DOUBLE_EQ(hi2, 1000.0);

  const auto [lo3, hi3] = default_frequency_range({{0.0, 0.0}}, {});
  EXPECT_EQ(lo3, 1e-2);
  EXPECT_EQ(hi3, 1e2);
  const auto [lo4, hi4] = default_frequency_range({}, {});
  EXPECT_EQ(lo4, 1e-2);
  EXPECT_EQ(hi4, 1e2);

  EXPECT_THROW(default_frequency_range({{kNaN, 0.0}}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::lti
