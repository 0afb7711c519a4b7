#include "ambra/lti/hinf_norm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "ambra/numerics/constants.hpp"
#include "support/direct_response.hpp"
#include "support/random_matrix.hpp"

namespace ambra::lti {
namespace {

using Complex = std::complex<double>;
using Eigen::MatrixXd;
using numerics::kEps;

// The contract of hinf_norm() (its documentation): with the default options the value is within
// 1e-10 (relative) of the true norm. Written out, not read from the default under test, so that
// loosening the default fails these tests instead of loosening them.
constexpr double kTol = 1e-10;

MatrixXd mat(int rows, int cols, std::initializer_list<double> values) {
  MatrixXd m(rows, cols);
  auto it = values.begin();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = *it++;
  return m;
}

// k·ω_n²/(s² + 2ζω_n s + ω_n²) in controllable companion form.
StateSpace second_order(double wn, double zeta, double k = 1.0) {
  return StateSpace(mat(2, 2, {0.0, 1.0, -wn * wn, -2.0 * zeta * wn}), mat(2, 1, {0.0, 1.0}),
                    mat(1, 2, {k * wn * wn, 0.0}), mat(1, 1, {0.0}));
}

// Resonance peak of the standard second-order low pass (ζ < 1/√2): 1/(2ζ·sqrt(1-ζ²)) at
// ω_r = ω_n·sqrt(1 - 2ζ²), from d|G|²/dω = 0.
double second_order_peak(double zeta) { return 1.0 / (2.0 * zeta * std::sqrt(1.0 - zeta * zeta)); }

// How far from ω_r a frequency may lie whose |G| is within tol of the peak: with x = ω/ω_n,
// |G|⁻² = (1-x²)² + 4ζ²x² has curvature 8(1-2ζ²) at x_r and value 4ζ²(1-ζ²), so
// |G| drops by (1-2ζ²)Δx²/(2ζ²(1-ζ²)) relative; solving for a drop of tol gives Δx.
double second_order_peak_width(double wn, double zeta, double tol) {
  return wn * zeta * std::sqrt(2.0 * tol * (1.0 - zeta * zeta) / (1.0 - 2.0 * zeta * zeta));
}

// Series connection u → g1 → g2 written out here so that the all-pass cascades below do not
// depend on the library's interconnection code.
StateSpace cascade(const StateSpace& g1, const StateSpace& g2) {
  const int n1 = g1.num_states(), n2 = g2.num_states();
  MatrixXd a = MatrixXd::Zero(n1 + n2, n1 + n2);
  a.topLeftCorner(n1, n1) = g1.a();
  a.bottomLeftCorner(n2, n1) = g2.b() * g1.c();
  a.bottomRightCorner(n2, n2) = g2.a();
  MatrixXd b(n1 + n2, g1.num_inputs());
  b << g1.b(), g2.b() * g1.d();
  MatrixXd c(g2.num_outputs(), n1 + n2);
  c << g2.d() * g1.c(), g2.c();
  return StateSpace(a, b, c, g2.d() * g1.d());
}

double sigma_max_direct(const StateSpace& sys, double w) {
  const Eigen::MatrixXcd g = testing::direct_response(sys, Complex(0.0, w));
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(g).singularValues()(0);
}

TEST(HinfNorm, SecondOrderPeakMatchesClosedFormDownToZeta1e4) {
  // An arbitrary, non-round ω_n: nothing can sit on a convenient grid point.
  const double wn = 1234.567;
  for (double zeta : {0.5, 0.3, 0.1, 1e-2, 1e-3, 1e-4}) {
    SCOPED_TRACE(zeta);
    const HinfNorm r = hinf_norm(second_order(wn, zeta));
    ASSERT_EQ(r.status, HinfNorm::Status::kOk);
    const double peak = second_order_peak(zeta);
    // The contract 1e-10 plus rounding of |G(jω)|, ~ε/ζ ≤ 2.2e-12 relative at ζ = 1e-4 (the
    // solve with jωI - A has condition ~1/ζ): 2e-10 covers both.
    EXPECT_NEAR(r.value, peak, 2e-10 * peak);
    EXPECT_LE(r.value, peak * (1.0 + 1e-12)) << "a lower bound cannot exceed the true peak";
    // Factor 2 over the second-order estimate of the band where |G| is within tol of the peak
    // covers its higher-order terms.
    EXPECT_NEAR(r.peak_frequency_rad_s, wn * std::sqrt(1.0 - 2.0 * zeta * zeta),
                2.0 * second_order_peak_width(wn, zeta, kTol));
  }
}

TEST(HinfNorm, Zeta1e4PeakIsIndependentOfAnyFrequencyGrid) {
  // A fixed log grid of 2000 points over two decades has relative spacing 2.3e-3, 23 times the
  // resonance half-width ζ = 1e-4. Sliding ω_n across one grid cell makes the grid's maximum
  // swing from the peak to a fraction of it, while hinf_norm() must not move at all.
  const double zeta = 1e-4;
  const double peak = second_order_peak(zeta);
  const int n = 2000;
  const double ratio = std::pow(100.0, 1.0 / (n - 1));
  std::vector<double> grid;
  for (int k = 0; k < n; ++k) grid.push_back(100.0 * std::pow(ratio, k));
  const double on_grid = grid[1000];
  double worst_grid_max = std::numeric_limits<double>::infinity();
  for (int shift = 0; shift < 10; ++shift) {
    SCOPED_TRACE(shift);
    // ω_r, not ω_n, is placed relative to the grid; shift 5 puts it halfway between two points.
    const double wr = on_grid * std::pow(ratio, shift / 10.0);
    const double wn = wr / std::sqrt(1.0 - 2.0 * zeta * zeta);
    const StateSpace g = second_order(wn, zeta);
    const HinfNorm r = hinf_norm(g);
    ASSERT_EQ(r.status, HinfNorm::Status::kOk);
    // As in the closed-form test: contract 1e-10 plus rounding ε/ζ.
    EXPECT_NEAR(r.value, peak, 2e-10 * peak);
    double grid_max = 0.0;
    for (int k = 995; k <= 1005; ++k) grid_max = std::max(grid_max, sigma_max_direct(g, grid[k]));
    worst_grid_max = std::min(worst_grid_max, grid_max);
  }
  // Halfway between grid points the distance to ω_r is 1.15e-3·ω_r = 11.5 half-widths, so the
  // grid sees at most 1/sqrt(1 + 11.5²) ≈ 0.087 of the peak (Lorentzian shape near the
  // resonance); 0.2 leaves room for the approximation.
  EXPECT_LT(worst_grid_max, 0.2 * peak);
}

TEST(HinfNorm, FirstOrderNormIsInverseOfPoleAtDc) {
  for (double a : {1e-3, 1.0, 1e3}) {
    SCOPED_TRACE(a);
    const HinfNorm r = hinf_norm(
        StateSpace(mat(1, 1, {-a}), mat(1, 1, {1.0}), mat(1, 1, {1.0}), mat(1, 1, {0.0})));
    ASSERT_EQ(r.status, HinfNorm::Status::kOk);
    // The contract; the peak value at DC is a single well-conditioned division.
    EXPECT_NEAR(r.value, 1.0 / a, kTol / a);
    // |G| = 1/(a·sqrt(1 + ω²/a²)) stays within tol of 1/a only for ω ≤ a·sqrt(2·tol); factor 2
    // for the higher-order term.
    EXPECT_LE(r.peak_frequency_rad_s, 2.0 * a * std::sqrt(2.0 * kTol));
    EXPECT_GE(r.peak_frequency_rad_s, 0.0);
  }
}

TEST(HinfNorm, AllPassSystemsHaveUnitNorm) {
  // (s - a)/(s + a) = 1 - 2a/(s + a).
  const StateSpace first(mat(1, 1, {-3.0}), mat(1, 1, {1.0}), mat(1, 1, {-6.0}), mat(1, 1, {1.0}));
  // (s² - 2ζωs + ω²)/(s² + 2ζωs + ω²) = 1 - 4ζωs/(s² + 2ζωs + ω²).
  const auto second = [](double w, double zeta) {
    return StateSpace(mat(2, 2, {0.0, 1.0, -w * w, -2.0 * zeta * w}), mat(2, 1, {0.0, 1.0}),
                      mat(1, 2, {0.0, -4.0 * zeta * w}), mat(1, 1, {1.0}));
  };
  const std::vector<StateSpace> systems = {
      first, second(10.0, 0.01), second(250.0, 1e-3),
      cascade(cascade(first, second(10.0, 0.01)), second(250.0, 1e-3))};
  for (std::size_t i = 0; i < systems.size(); ++i) {
    SCOPED_TRACE(i);
    const HinfNorm r = hinf_norm(systems[i]);
    ASSERT_EQ(r.status, HinfNorm::Status::kOk);
    // |G(jω)| = 1 at every ω, so every iterate is 1 up to rounding (ε/ζ ≈ 2e-13 at ζ = 1e-3):
    // the contract 1e-10 is the binding term, doubled for that rounding.
    EXPECT_NEAR(r.value, 1.0, 2e-10);
  }
}

TEST(HinfNorm, MimoDiagonalNormIsLargestChannelAndInvariantUnderRotations) {
  // diag(1/(s+2), 10²/(s² + s + 10²), 3/(s+1)): channel norms 0.5 (DC), 1/(2ζ sqrt(1-ζ²)) with
  // ζ = 0.05, and 3 (DC).
  const double zeta = 0.05;
  MatrixXd a = MatrixXd::Zero(4, 4);
  a(0, 0) = -2.0;
  a.block(1, 1, 2, 2) = second_order(10.0, zeta).a();
  a(3, 3) = -1.0;
  MatrixXd b = MatrixXd::Zero(4, 3);
  b(0, 0) = 1.0;
  b(2, 1) = 1.0;
  b(3, 2) = 1.0;
  MatrixXd c = MatrixXd::Zero(3, 4);
  c(0, 0) = 1.0;
  c(1, 1) = 100.0;
  c(2, 3) = 3.0;
  const MatrixXd d = MatrixXd::Zero(3, 3);
  const double expected = std::max({0.5, second_order_peak(zeta), 3.0});

  const HinfNorm r = hinf_norm(StateSpace(a, b, c, d));
  ASSERT_EQ(r.status, HinfNorm::Status::kOk);
  // The contract, doubled for rounding of the singular values (~1e-15).
  EXPECT_NEAR(r.value, expected, 2e-10 * expected);
  EXPECT_NEAR(r.peak_frequency_rad_s, 10.0 * std::sqrt(1.0 - 2.0 * zeta * zeta),
              2.0 * second_order_peak_width(10.0, zeta, kTol));

  // U G V with orthogonal U, V has the same singular values at every ω.
  const Eigen::HouseholderQR<MatrixXd> qr_u(mat(3, 3, {1, 2, 0, -1, 3, 1, 2, 0, 1}));
  const Eigen::HouseholderQR<MatrixXd> qr_v(mat(3, 3, {0, 1, 1, 1, -2, 0, 3, 1, -1}));
  const MatrixXd u = qr_u.householderQ();
  const MatrixXd v = qr_v.householderQ();
  const HinfNorm rotated = hinf_norm(StateSpace(a, b * v, u * c, u * d * v));
  ASSERT_EQ(rotated.status, HinfNorm::Status::kOk);
  EXPECT_NEAR(rotated.value, expected, 2e-10 * expected);
}

TEST(HinfNorm, FeedthroughTermEntersTheNorm) {
  // 1 + 2ζω_n s/(s² + 2ζω_n s + ω_n²): the band pass is 1 with phase 0 at ω_n and |1 + BP| < 2
  // elsewhere, so the norm is exactly 2 at ω_n (1 without D).
  {
    const double wn = 50.0, zeta = 0.01;
    const StateSpace g(second_order(wn, zeta).a(), mat(2, 1, {0.0, 1.0}),
                       mat(1, 2, {0.0, 2.0 * zeta * wn}), mat(1, 1, {1.0}));
    const HinfNorm r = hinf_norm(g);
    ASSERT_EQ(r.status, HinfNorm::Status::kOk);
    EXPECT_NEAR(r.value, 2.0, 2e-10 * 2.0);  // contract, doubled for rounding
    // BP = 1/(1 + j·tan φ) = cos φ·e^{-jφ} with tan φ = (ω_n² - ω²)/(2ζω_nω) ≈ -(ω - ω_n)/(ζω_n),
    // and |1 + cos φ·e^{-jφ}|² = 1 + 3cos²φ: |G| drops by 3φ²/8 relative. A drop of tol allows
    // |φ| ≤ sqrt(8·tol/3), i.e. |ω - ω_n| ≤ ζω_n·sqrt(8·tol/3); factor 2 for higher orders.
    EXPECT_NEAR(r.peak_frequency_rad_s, wn, 2.0 * zeta * wn * std::sqrt(8.0 * kTol / 3.0));
  }
  // s²/(s² + 2ζω_n s + ω_n²) = 1 - (2ζω_n s + ω_n²)/(...): the high pass mirrors the low pass
  // under ω → ω_n²/ω, same peak 1/(2ζ sqrt(1-ζ²)), at ω_n/sqrt(1 - 2ζ²).
  {
    const double wn = 7.0, zeta = 1e-3;
    const StateSpace g(second_order(wn, zeta).a(), mat(2, 1, {0.0, 1.0}),
                       mat(1, 2, {-wn * wn, -2.0 * zeta * wn}), mat(1, 1, {1.0}));
    const HinfNorm r = hinf_norm(g);
    ASSERT_EQ(r.status, HinfNorm::Status::kOk);
    const double peak = second_order_peak(zeta);
    EXPECT_NEAR(r.value, peak, 2e-10 * peak);  // contract plus rounding ε/ζ
  }
  // 2 + 1/(s + 1): |G|² = (9 + 4ω²)/(1 + ω²) decreases from 9, so the norm 3 is at DC.
  {
    const HinfNorm r = hinf_norm(
        StateSpace(mat(1, 1, {-1.0}), mat(1, 1, {1.0}), mat(1, 1, {1.0}), mat(1, 1, {2.0})));
    ASSERT_EQ(r.status, HinfNorm::Status::kOk);
    EXPECT_NEAR(r.value, 3.0, kTol * 3.0);
  }
}

TEST(HinfNorm, NonSquareSystems) {
  // [1/(s+1); 0.5]: σ_max² = 1/(1 + ω²) + 0.25, largest at DC: sqrt(1.25). The transpose has the
  // same singular values. Exercises R (m×m) and S (p×p) of different sizes.
  const StateSpace tall(mat(1, 1, {-1.0}), mat(1, 1, {1.0}), mat(2, 1, {1.0, 0.0}),
                        mat(2, 1, {0.0, 0.5}));
  const StateSpace wide(mat(1, 1, {-1.0}), mat(1, 2, {1.0, 0.0}), mat(1, 1, {1.0}),
                        mat(1, 2, {0.0, 0.5}));
  for (const StateSpace* g : {&tall, &wide}) {
    const HinfNorm r = hinf_norm(*g);
    ASSERT_EQ(r.status, HinfNorm::Status::kOk);
    EXPECT_NEAR(r.value, std::sqrt(1.25), kTol * std::sqrt(1.25));
  }
}

TEST(HinfNorm, SupremumApproachedAtInfinityIsSigmaMaxOfD) {
  // (s + 1)/(s + 2) = 1 - 1/(s + 2): |G|² = (1 + ω²)/(4 + ω²) < 1 rises towards 1 as ω → ∞.
  const HinfNorm r = hinf_norm(
      StateSpace(mat(1, 1, {-2.0}), mat(1, 1, {1.0}), mat(1, 1, {-1.0}), mat(1, 1, {1.0})));
  ASSERT_EQ(r.status, HinfNorm::Status::kOk);
  EXPECT_NEAR(r.value, 1.0, kTol);
  EXPECT_EQ(r.peak_frequency_rad_s, std::numeric_limits<double>::max());
}

TEST(HinfNorm, BadlyScaledStatesGiveTheSameNorm) {
  // A state transformation x = T x̃ leaves G unchanged; T = diag(1e-6, 1e3) mimics a model in
  // metres and amperes next to one in micrometres and milliamperes.
  const double wn = 3000.0, zeta = 1e-3;
  const StateSpace g = second_order(wn, zeta);
  const Eigen::Vector2d t(1e-6, 1e3);
  const MatrixXd tm = t.asDiagonal();
  const MatrixXd tinv = t.cwiseInverse().asDiagonal();
  const HinfNorm r = hinf_norm(StateSpace(tinv * g.a() * tm, tinv * g.b(), g.c() * tm, g.d()));
  ASSERT_EQ(r.status, HinfNorm::Status::kOk);
  const double peak = second_order_peak(zeta);
  EXPECT_NEAR(r.value, peak, 2e-10 * peak);  // contract plus rounding ε/ζ
}

TEST(HinfNorm, AgreesWithRefinedDenseGridOnRandomMimoSystem) {
  // 10 random well-damped states plus a ζ = 0.02 resonance, 3 inputs, 2 outputs, random D.
  std::mt19937 gen(12345);
  const auto random = [&](int r, int c) { return testing::random_gaussian_matrix(gen, r, c); };
  const int n = 12;
  MatrixXd a = MatrixXd::Zero(n, n);
  a.topLeftCorner(10, 10) = random(10, 10) / std::sqrt(10.0);
  a.topLeftCorner(10, 10).diagonal().array() -= 2.0;
  a.bottomRightCorner(2, 2) = second_order(5.0, 0.02).a();
  const StateSpace g(a, random(n, 3), random(2, n), 0.3 * random(2, 3));

  const HinfNorm r = hinf_norm(g);
  ASSERT_EQ(r.status, HinfNorm::Status::kOk);

  // Second method: the maximum over a log grid of 20001 points on [1e-3, 1e3] (relative spacing
  // 7e-4, 57 times finer than the resonance's half-power band 2ζ = 0.04), then golden-section
  // refinement inside the bracketing grid cells.
  const int points = 20001;
  std::vector<double> w(points);
  for (int k = 0; k < points; ++k) w[k] = 1e-3 * std::pow(10.0, 6.0 * k / (points - 1));
  int best = 0;
  double grid_max = 0.0;
  for (int k = 0; k < points; ++k) {
    const double s = sigma_max_direct(g, w[k]);
    if (s > grid_max) {
      grid_max = s;
      best = k;
    }
  }
  ASSERT_GT(best, 0);
  ASSERT_LT(best, points - 1);
  double lo = std::log(w[best - 1]), hi = std::log(w[best + 1]);
  const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 100; ++it) {
    const double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
    if (sigma_max_direct(g, std::exp(x1)) > sigma_max_direct(g, std::exp(x2))) {
      hi = x2;
    } else {
      lo = x1;
    }
  }
  const double refined = std::max(grid_max, sigma_max_direct(g, std::exp(0.5 * (lo + hi))));
  // Both are the same supremum to within the contract 1e-10 (the golden section's value error is
  // of order ε at a smooth maximum); doubled for rounding in either evaluation.
  EXPECT_NEAR(r.value, refined, 2e-10 * refined);
  // Every grid value is a lower bound of the norm (up to rounding, ~1e-14 relative here).
  EXPECT_LE(grid_max, r.value * (1.0 + 1e-12));
  EXPECT_NEAR(std::log(r.peak_frequency_rad_s), 0.5 * (lo + hi),
              std::log(w[best + 1] / w[best - 1]));
}

// A mode c·ω²/(s² + 2ζω s + ω²) of the modal references below.
struct Mode {
  double w, zeta, c;
};

// |Σ_k c_k ω_k²/(s² + 2ζ_kω_k s + ω_k²)| at s = jω: the modal sum, no realization involved.
double modal_gain(const std::vector<Mode>& modes, double w) {
  Complex sum = 0.0;
  const Complex s(0.0, w);
  for (const Mode& m : modes) sum += m.c * m.w * m.w / (s * s + 2.0 * m.zeta * m.w * s + m.w * m.w);
  return std::abs(sum);
}

TEST(HinfNorm, CrossingsThatRoundingPushesOffTheAxisAreNotMissed) {
  // Modes Σ c_k ω_k²/(s² + 2ζ_kω_k s + ω_k²) spanning four decades, each in companion form
  // (entries up to ω_k² = 1e8), mixed by a non-orthogonal state transformation. The pair of
  // crossings around the peak comes out of the QR algorithm with real parts ~1e-5·|λ|: a test
  // "|Re λ| ≤ 1e-6·|λ|" alone misses them and stops 1.2e-3 below the norm (6 states; the
  // 4-state case missed by 2e-5 in an -O2 build: how far off the axis rounding pushes the pair
  // depends on the compiler's floating-point schedule).
  const std::vector<std::vector<Mode>> cases = {
      {{1.0, 1e-3, 1.0}, {1e4, 0.05, 3.0}},
      {{1.0, 1e-2, 1.0}, {1e4, 0.05, 3.0}, {30.0, 0.02, 3.0}}};
  for (const auto& modes : cases) {
    SCOPED_TRACE(modes.size());
    const int n = 2 * static_cast<int>(modes.size());
    MatrixXd a = MatrixXd::Zero(n, n), b = MatrixXd::Zero(n, 1), c = MatrixXd::Zero(1, n);
    for (int k = 0; k < n / 2; ++k) {
      const Mode& m = modes[static_cast<std::size_t>(k)];
      a.block(2 * k, 2 * k, 2, 2) = second_order(m.w, m.zeta).a();
      b(2 * k + 1, 0) = 1.0;
      c(0, 2 * k) = m.c * m.w * m.w;
    }
    MatrixXd t = MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) t(i, j) = 0.7;
    const MatrixXd t_inv = t.inverse();
    const HinfNorm r = hinf_norm(StateSpace(t_inv * a * t, t_inv * b, c * t, MatrixXd::Zero(1, 1)));
    ASSERT_EQ(r.status, HinfNorm::Status::kOk);

    // Reference from the modal formula (no realization involved): log grid of 2e5 points over
    // [0.1, 1e5] (spacing 6.9e-5, 29 points per half-power band of the sharpest mode), then
    // golden-section refinement in the best cell pair.
    const auto g = [&](double w) { return modal_gain(modes, w); };
    const int points = 200001;
    double best_w = 0.1, best = 0.0;
    for (int k = 0; k < points; ++k) {
      const double w = 0.1 * std::pow(1e6, static_cast<double>(k) / (points - 1));
      if (g(w) > best) {
        best = g(w);
        best_w = w;
      }
    }
    const double step = std::log(1e6) / (points - 1);
    double lo = std::log(best_w) - step, hi = std::log(best_w) + step;
    const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int it = 0; it < 100; ++it) {
      const double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
      if (g(std::exp(x1)) > g(std::exp(x2))) {
        hi = x2;
      } else {
        lo = x1;
      }
    }
    const double peak_w = std::exp(0.5 * (lo + hi));
    const double reference = std::max(best, g(peak_w));
    // Where the peak is: the modal formula at the reported frequency. A missed crossing ends at
    // another frequency, 2e-5 to 1.2e-3 below the norm; 1e-9 is the contract 1e-10 plus the
    // shift of the maximizer by the realization's rounding, which enters the value only
    // quadratically (observed: 2e-12).
    EXPECT_NEAR(g(r.peak_frequency_rad_s), reference, 1e-9 * reference);
    // The value is σ of the realization there, whose rounding a backward-stable solve bounds by
    // ε·κ(jωI − A) relative: the mixed companion forms make κ = 2.5e11 and 7e9 (observed
    // errors: 1e-13 and 5.6e-9, which depend on the Hessenberg reduction's rounding).
    const MatrixXd mixed = t_inv * a * t;
    const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(
        Complex(0.0, peak_w) * Eigen::MatrixXcd::Identity(n, n) - mixed.cast<Complex>());
    const double kappa = svd.singularValues()(0) / svd.singularValues()(n - 1);
    EXPECT_NEAR(r.value, reference, (1e-10 + kappa * kEps) * reference);
  }
}

TEST(HinfNorm, LargeModalSystemMatchesItsModalFormula) {
  // 75 modes, ω_k log-uniform in [1, 1e4] rad/s, ζ_k in [0.005, 0.05], in modal blocks mixed by
  // a random orthogonal Q (150 states: the lower bound ranked and the candidates screened by the
  // modal form, kModalBoundStates = 64). Reference from the modal sum itself: 4001 points over
  // ω_k·(1 ± 5ζ_k) around each mode, then golden section around the best. The grid spacing
  // 2.5e-3·ζω leaves the peak value 1e-6 below at worst before the refinement, which converges
  // to rounding; the orthogonal mixing keeps the realization's rounding near ε·‖A‖/(ζω) ≈ 1e-12.
  // 1e-9 is the contract 1e-10 plus that.
  std::mt19937 gen(2026);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Mode> modes;
  for (int k = 0; k < 75; ++k) {
    modes.push_back({std::pow(10.0, 4.0 * unit(gen)), 0.005 + 0.045 * unit(gen), unit(gen) - 0.5});
  }
  const int n = 150;
  MatrixXd a = MatrixXd::Zero(n, n), b = MatrixXd::Zero(n, 1), c = MatrixXd::Zero(1, n);
  for (int k = 0; k < 75; ++k) {
    const Mode& m = modes[static_cast<std::size_t>(k)];
    // [0 ω; −ω −2ζω]: the balanced companion form, so that the blocks' entries are of order ω.
    a(2 * k, 2 * k + 1) = m.w;
    a(2 * k + 1, 2 * k) = -m.w;
    a(2 * k + 1, 2 * k + 1) = -2.0 * m.zeta * m.w;
    b(2 * k + 1, 0) = 1.0;
    c(0, 2 * k) = m.c * m.w;  // G_k(s) = c_k ω_k²/(s² + 2ζ_kω_k s + ω_k²)
  }
  const MatrixXd q =
      Eigen::HouseholderQR<MatrixXd>(testing::random_gaussian_matrix(gen, n, n)).householderQ();
  const HinfNorm r =
      hinf_norm(StateSpace(q.transpose() * a * q, q.transpose() * b, c * q, MatrixXd::Zero(1, 1)));
  ASSERT_EQ(r.status, HinfNorm::Status::kOk);

  const auto g = [&](double w) { return modal_gain(modes, w); };
  double best = g(0.0), best_w = 0.0, cell = 0.0;
  for (const Mode& m : modes) {
    const double lo = m.w * (1.0 - 5.0 * m.zeta), hi = m.w * (1.0 + 5.0 * m.zeta);
    for (int k = 0; k <= 4000; ++k) {
      const double w = lo + (hi - lo) * k / 4000.0;
      if (g(w) > best) {
        best = g(w);
        best_w = w;
        cell = (hi - lo) / 4000.0;
      }
    }
  }
  double lo = best_w - cell, hi = best_w + cell;
  const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 100; ++it) {
    const double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
    if (g(x1) > g(x2)) {
      hi = x2;
    } else {
      lo = x1;
    }
  }
  const double reference = std::max(best, g(0.5 * (lo + hi)));
  EXPECT_NEAR(r.value, reference, 1e-9 * reference);
  EXPECT_NEAR(g(r.peak_frequency_rad_s), reference, 1e-9 * reference);
}

TEST(HinfNorm, UnstableAndMarginallyStableSystemsAreReported) {
  const StateSpace unstable(mat(1, 1, {1.0}), mat(1, 1, {1.0}), mat(1, 1, {1.0}), mat(1, 1, {0}));
  const StateSpace integrator(mat(1, 1, {0.0}), mat(1, 1, {1.0}), mat(1, 1, {1.0}),
                              mat(1, 1, {0.0}));
  const StateSpace oscillator = second_order(2.0, 0.0);
  for (const StateSpace* g : {&unstable, &integrator, &oscillator}) {
    const HinfNorm r = hinf_norm(*g);
    EXPECT_EQ(r.status, HinfNorm::Status::kUnstable);
    EXPECT_TRUE(std::isinf(r.value));
  }
}

TEST(HinfNorm, StaticGainIsLargestSingularValueOfD) {
  // [[3, 0], [4, 0]] has singular values 5 and 0.
  const HinfNorm r = hinf_norm(StateSpace::Gain(mat(2, 2, {3.0, 0.0, 4.0, 0.0})));
  ASSERT_EQ(r.status, HinfNorm::Status::kOk);
  EXPECT_NEAR(r.value, 5.0, 5.0 * 1e-14);  // one 2×2 SVD: rounding of a few ε relative
}

TEST(HinfNorm, IterationLimitLeavesALowerBound) {
  // s/((s + 1)(s + 100)): the initial bounds at the poles (ω = 1, 100) and at DC are all below
  // the peak 1/101 at ω = 10 (|G|⁻² = 10001 + 200·cosh(2 ln(ω/10))), and the first midpoint
  // (1 + 100)/2 is not 10, so one iteration cannot finish.
  const StateSpace g(mat(2, 2, {0.0, 1.0, -100.0, -101.0}), mat(2, 1, {0.0, 1.0}),
                     mat(1, 2, {0.0, 1.0}), mat(1, 1, {0.0}));
  const double initial = 1.0 / (std::sqrt(2.0) * std::sqrt(10001.0));  // |G(j1)| = |G(j100)|
  HinfNormOptions one;
  one.max_iterations = 1;
  const HinfNorm partial = hinf_norm(g, one);
  EXPECT_EQ(partial.status, HinfNorm::Status::kNotConverged);
  EXPECT_LT(partial.value, 1.0 / 101.0);
  EXPECT_GT(partial.value, initial);

  const HinfNorm full = hinf_norm(g);
  ASSERT_EQ(full.status, HinfNorm::Status::kOk);
  EXPECT_NEAR(full.value, 1.0 / 101.0, kTol / 101.0);
  // |G| drops by 200u²/10201 relative at u = ln(ω/10): within tol for |u| ≤ sqrt(51.005·tol);
  // factor 2 for higher orders.
  EXPECT_NEAR(std::log(full.peak_frequency_rad_s / 10.0), 0.0, 2.0 * std::sqrt(51.005 * kTol));
}

TEST(HinfNorm, RejectsBadOptions) {
  const StateSpace g = second_order(1.0, 0.5);
  HinfNormOptions bad;
  bad.relative_tolerance = 0.0;
  EXPECT_THROW(hinf_norm(g, bad), std::invalid_argument);
  bad.relative_tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(hinf_norm(g, bad), std::invalid_argument);
  bad = {};
  bad.max_iterations = 0;
  EXPECT_THROW(hinf_norm(g, bad), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::lti
