#include "ambra/lti/margins.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "ambra/numerics/constants.hpp"
#include "support/coefficients.hpp"

namespace ambra::lti {
namespace {

using Complex = std::complex<double>;
using testing::Coefficients;

using numerics::kPi;
constexpr double kDeg = 180.0 / kPi;
using numerics::kInf;

// Crossover frequencies are Newton-polished to rounding level; what is left is the rounding of
// evaluating L, a few ε times the crossover's condition (|ω·d log L/dω|⁻¹, of order one for these
// loops). 1e-12 relative leaves a factor ~100.
constexpr double kFrequencyTolerance = 1e-12;
// Gains and phases at a crossover inherit the frequency error times d/d ln ω of log|L| or ∠L (at
// most a few for these loops) plus one evaluation's rounding: 1e-11 relative, 1e-9 degrees.
constexpr double kGainTolerance = 1e-11;
constexpr double kPhaseToleranceDeg = 1e-9;
// Modulus and disk margins come from hinf_norm() with relative tolerance 1e-10, checked against
// closed forms or a golden-section refined dense grid (accurate to ~ε at a smooth extremum):
// 2e-10 relative allows the contract plus rounding.
constexpr double kNormTolerance = 2e-10;

using testing::conv;
using testing::polyval;

struct TestLoop {
  Coefficients num, den;
  Complex operator()(double w) const {
    const Complex s(0.0, w);
    return polyval(num, s) / polyval(den, s);
  }
  TransferFunction tf() const { return TransferFunction(Polynomial(num), Polynomial(den)); }
};

// Root of f on [lo, hi] by bisection, f(lo) and f(hi) of opposite signs: an answer independent
// of the library's polynomial roots and Newton steps.
double bisect(const std::function<double(double)>& f, double lo, double hi) {
  double flo = f(lo);
  for (int it = 0; it < 200 && hi - lo > 4e-16 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double fm = f(mid);
    if ((fm < 0.0) == (flo < 0.0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// max over ω > 0 of f: a log grid of 20001 points over [w_lo, w_hi], then golden-section search
// inside the best grid cell pair (the loops here are smooth with well separated extrema, so the
// bracket holds the global maximum). f_ends: the largest value at the ends ω = 0, ω → ∞.
double dense_max(const std::function<double(double)>& f, double w_lo, double w_hi, double f_ends) {
  const int n = 20001;
  std::vector<double> w(n);
  for (int k = 0; k < n; ++k) w[k] = w_lo * std::pow(w_hi / w_lo, static_cast<double>(k) / (n - 1));
  int best = 0;
  for (int k = 1; k < n; ++k)
    if (f(w[k]) > f(w[best])) best = k;
  double lo = std::log(w[std::max(best - 1, 0)]), hi = std::log(w[std::min(best + 1, n - 1)]);
  const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 100; ++it) {
    const double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
    if (f(std::exp(x1)) > f(std::exp(x2))) {
      hi = x2;
    } else {
      lo = x1;
    }
  }
  return std::max({f(w[best]), f(std::exp(0.5 * (lo + hi))), f_ends});
}

// ω = 0 and ω → ∞ are limits of the grid, added explicitly where L is finite there.
std::vector<double> end_values(const TestLoop& l, const std::function<double(Complex)>& f) {
  std::vector<double> v;
  v.push_back(f(l.num.size() == l.den.size() ? l.num.front() / l.den.front() : 0.0));
  if (l.den.back() != 0.0) v.push_back(f(l.num.back() / l.den.back()));
  return v;
}

double sensitivity_peak(const TestLoop& l, double w_lo, double w_hi) {
  const auto s = [](Complex lv) { return 1.0 / std::abs(1.0 + lv); };
  const std::vector<double> ends = end_values(l, s);
  return dense_max([&](double w) { return s(l(w)); }, w_lo, w_hi,
                   *std::max_element(ends.begin(), ends.end()));
}

double disk_peak(const TestLoop& l, double w_lo, double w_hi) {
  const auto s_half = [](Complex lv) { return std::abs(1.0 / (1.0 + lv) - 0.5); };
  const std::vector<double> ends = end_values(l, s_half);
  return dense_max([&](double w) { return s_half(l(w)); }, w_lo, w_hi,
                   *std::max_element(ends.begin(), ends.end()));
}

void expect_disk_consistent(const StabilityMargins& m) {
  // Definitions of the header given α.
  const double a = m.disk_margin;
  EXPECT_NEAR(m.disk_gain_lower, std::max(0.0, (2.0 - a) / (2.0 + a)), 1e-15);
  if (a < 2.0) {
    EXPECT_NEAR(m.disk_gain_upper, (2.0 + a) / (2.0 - a), 1e-12 * m.disk_gain_upper);
  }
  EXPECT_NEAR(m.disk_phase_deg, 2.0 * std::atan(a / 2.0) * kDeg, 1e-12);
}

TEST(Margins, IntegratingThirdOrderLoopHasTextbookMargins) {
  // L = k/(s(s+1)(s+2)): L(jω) = k/(-3ω² + jω(2 - ω²)), real at ω = √2 with L = -k/6, so the
  // gain margin is 6/k (Routh: stable for 0 < k < 6).
  const double k = 2.0;
  const TestLoop l{{k}, {1.0, 3.0, 2.0, 0.0}};
  const StabilityMargins m = stability_margins(l.tf());
  EXPECT_TRUE(m.closed_loop_stable);

  ASSERT_EQ(m.gain_margins.size(), 1u);
  EXPECT_NEAR(m.gain_margins[0].frequency_rad_s, std::sqrt(2.0),
              kFrequencyTolerance * std::sqrt(2.0));
  EXPECT_NEAR(m.gain_margins[0].gain, 6.0 / k, kGainTolerance * 6.0 / k);
  EXPECT_NEAR(m.gain_margins[0].gain_db, 20.0 * std::log10(6.0 / k), 1e-10);

  // |L| = 1 ⇔ x(x+1)(x+4) = k², x = ω²; one positive root.
  const double x = bisect([&](double v) { return v * (v + 1.0) * (v + 4.0) - k * k; }, 0.0, 10.0);
  const double wgc = std::sqrt(x);
  const double pm = 90.0 - (std::atan(wgc) + std::atan(wgc / 2.0)) * kDeg;
  ASSERT_EQ(m.phase_margins.size(), 1u);
  EXPECT_NEAR(m.phase_margins[0].frequency_rad_s, wgc, kFrequencyTolerance * wgc);
  EXPECT_NEAR(m.phase_margins[0].phase_deg, pm, kPhaseToleranceDeg);
  EXPECT_NEAR(m.phase_margins[0].delay_margin_s, pm / kDeg / wgc, 1e-11 * pm / kDeg / wgc);
  EXPECT_DOUBLE_EQ(m.delay_margin_s, m.phase_margins[0].delay_margin_s);

  const double s_peak = sensitivity_peak(l, 1e-3, 1e3);
  EXPECT_NEAR(m.modulus_margin, 1.0 / s_peak, kNormTolerance / s_peak);
  const double d_peak = disk_peak(l, 1e-3, 1e3);
  EXPECT_NEAR(m.disk_margin, 1.0 / d_peak, kNormTolerance / d_peak);
  expect_disk_consistent(m);
  // A disk margin is a simultaneous gain/phase guarantee, hence inside the classical margins.
  EXPECT_LT(m.disk_gain_upper, m.gain_margins[0].gain);
  EXPECT_LT(m.disk_phase_deg, m.phase_margins[0].phase_deg);
}

TEST(Margins, IntegratingThirdOrderLoopBeyondCriticalGainIsUnstable) {
  // k = 8 > 6: the gain margin 6/8 < 1 says the gain must come down; PM < 0, no delay margin.
  const double k = 8.0;
  const StabilityMargins m = stability_margins(TestLoop{{k}, {1.0, 3.0, 2.0, 0.0}}.tf());
  EXPECT_FALSE(m.closed_loop_stable);
  ASSERT_EQ(m.gain_margins.size(), 1u);
  EXPECT_NEAR(m.gain_margins[0].gain, 0.75, kGainTolerance * 0.75);
  ASSERT_EQ(m.phase_margins.size(), 1u);
  EXPECT_LT(m.phase_margins[0].phase_deg, 0.0);
  EXPECT_EQ(m.phase_margins[0].delay_margin_s, 0.0);
  // Modulus and disk margins are 0 when the closed loop is unstable.
  EXPECT_EQ(m.modulus_margin, 0.0);
  EXPECT_EQ(m.disk_margin, 0.0);
}

TEST(Margins, TripleLagLoopClosedForms) {
  // L = k/(s+1)³: phase -3·atan(ω) = -180° at ω = tan 60° = √3 where |L| = k/8: GM = 8/k.
  // |L| = 1 at (1 + ω²)^(3/2) = k: ω_gc = sqrt(k^(2/3) - 1); PM = 180° - 3·atan(ω_gc).
  const double k = 4.0;
  const TestLoop l{{k}, {1.0, 3.0, 3.0, 1.0}};
  const StabilityMargins m = stability_margins(l.tf());
  EXPECT_TRUE(m.closed_loop_stable);  // Routh: k < 8
  ASSERT_EQ(m.gain_margins.size(), 1u) << "L(0) = k > 0 is no phase crossover";
  EXPECT_NEAR(m.gain_margins[0].frequency_rad_s, std::sqrt(3.0),
              kFrequencyTolerance * std::sqrt(3.0));
  EXPECT_NEAR(m.gain_margins[0].gain, 8.0 / k, kGainTolerance * 8.0 / k);
  const double wgc = std::sqrt(std::pow(k, 2.0 / 3.0) - 1.0);
  ASSERT_EQ(m.phase_margins.size(), 1u);
  EXPECT_NEAR(m.phase_margins[0].frequency_rad_s, wgc, kFrequencyTolerance * wgc);
  const double pm = 180.0 - 3.0 * std::atan(wgc) * kDeg;
  EXPECT_NEAR(m.phase_margins[0].phase_deg, pm, kPhaseToleranceDeg);
  EXPECT_NEAR(m.delay_margin_s, pm / kDeg / wgc, 1e-11 * pm / kDeg / wgc);

  const double s_peak = sensitivity_peak(l, 1e-3, 1e3);
  EXPECT_NEAR(m.modulus_margin, 1.0 / s_peak, kNormTolerance / s_peak);
  const double d_peak = disk_peak(l, 1e-3, 1e3);
  EXPECT_NEAR(m.disk_margin, 1.0 / d_peak, kNormTolerance / d_peak);
  expect_disk_consistent(m);
}

TEST(Margins, DoubleIntegratorWithLagHasClosedFormModulusAndDiskMargins) {
  // L = k/(s(s+1)), with x = ω²:
  //   |S|² = x(1+x)/((k-x)² + x), stationary where 2x² - 2kx - k = 0: x* = (k + sqrt(k²+2k))/2;
  //   |S - 1/2|² = ((x+k)² + x)/(4((x-k)² + x)), stationary at x = k, value (4k+1)/4, so the
  //   balanced disk margin is α = 2/sqrt(4k+1);
  //   |L| = 1 at x² + x = k²; PM = 90° - atan(ω_gc); no phase crossover (∠L > -180°).
  for (double k : {0.5, 1.0, 10.0}) {
    SCOPED_TRACE(k);
    const StabilityMargins m = stability_margins(TestLoop{{k}, {1.0, 1.0, 0.0}}.tf());
    EXPECT_TRUE(m.closed_loop_stable);
    EXPECT_TRUE(m.gain_margins.empty());

    const double xs = (k + std::sqrt(k * k + 2.0 * k)) / 2.0;
    const double s_peak = std::sqrt(xs * (1.0 + xs) / ((k - xs) * (k - xs) + xs));
    EXPECT_NEAR(m.modulus_margin, 1.0 / s_peak, kNormTolerance / s_peak);
    // The contract fixes the peak value to 1e-10, hence its frequency only to ~sqrt(1e-10)
    // times a shape factor of order one: 1e-4 relative.
    EXPECT_NEAR(m.sensitivity_peak_frequency_rad_s, std::sqrt(xs), 1e-4 * std::sqrt(xs));

    const double alpha = 2.0 / std::sqrt(4.0 * k + 1.0);
    EXPECT_NEAR(m.disk_margin, alpha, kNormTolerance * alpha);
    EXPECT_NEAR(m.disk_gain_lower, (2.0 - alpha) / (2.0 + alpha), 1e-9);
    EXPECT_NEAR(m.disk_gain_upper, (2.0 + alpha) / (2.0 - alpha), 1e-9);
    EXPECT_NEAR(m.disk_phase_deg, 2.0 * std::atan(alpha / 2.0) * kDeg, 1e-8);

    const double wgc = std::sqrt((-1.0 + std::sqrt(1.0 + 4.0 * k * k)) / 2.0);
    ASSERT_EQ(m.phase_margins.size(), 1u);
    EXPECT_NEAR(m.phase_margins[0].frequency_rad_s, wgc, kFrequencyTolerance * wgc);
    EXPECT_NEAR(m.phase_margins[0].phase_deg, 90.0 - std::atan(wgc) * kDeg, kPhaseToleranceDeg);
  }
}

TEST(Margins, IntegratorLoopHasUnitModulusAndDiskMarginTwo) {
  // L = k/s: S = s/(s+k) rises to 1 as ω → ∞ (modulus margin 1, peak at infinity), and
  // S - 1/2 = (s-k)/(2(s+k)) is all-pass with gain 1/2: α = 2, gains [0, ∞), phase 90°.
  const double k = 3.0;
  const StabilityMargins m = stability_margins(TestLoop{{k}, {1.0, 0.0}}.tf());
  EXPECT_TRUE(m.closed_loop_stable);
  EXPECT_TRUE(m.gain_margins.empty());
  ASSERT_EQ(m.phase_margins.size(), 1u);
  EXPECT_NEAR(m.phase_margins[0].frequency_rad_s, k, kFrequencyTolerance * k);
  EXPECT_NEAR(m.phase_margins[0].phase_deg, 90.0, kPhaseToleranceDeg);
  EXPECT_NEAR(m.delay_margin_s, kPi / (2.0 * k), 1e-12);
  EXPECT_NEAR(m.modulus_margin, 1.0, kNormTolerance);
  EXPECT_EQ(m.sensitivity_peak_frequency_rad_s, std::numeric_limits<double>::max());
  EXPECT_NEAR(m.disk_margin, 2.0, 2.0 * kNormTolerance);
  EXPECT_NEAR(m.disk_gain_lower, 0.0, 1e-9);
  EXPECT_GT(m.disk_gain_upper, 1e9);  // (2+α)/(2-α) with α = 2(1 ± 1e-10), or +∞ at α ≥ 2
  EXPECT_NEAR(m.disk_phase_deg, 90.0, 1e-8);
}

// Magnetic bearing under PD control: the plant 1/(s² - a²) has the unstable pole +a of the
// negative stiffness, the controller K(1 + T_d s) a lead, and (τs + 1)² the amplifier and sensor
// lags. With x = ω²:
//   L(jω) = -K(1 + jT_dω)(1 - jτω)² / ((x + a²)(1 + τ²x)²),
//   Im = 0 at ω = 0 and at T_d(1 - τ²x) = 2τ, i.e. x_pc = (1 - 2τ/T_d)/τ², both with Re L < 0:
//   a lower gain margin a²/K at DC and an upper one 1/|L(jω_pc)|;
//   |L| = 1 where K²(1 + T_d²x) = (x + a²)²(1 + τ²x)², with PM = atan(T_dω) - 2·atan(τω).
struct BearingLoop {
  double a, k, td, tau;
  TestLoop loop() const {
    return {{k * td, k}, conv(conv({1.0, 0.0, -a * a}, {tau, 1.0}), {tau, 1.0})};
  }
  double magnitude(double w) const {
    const double x = w * w;
    return k * std::sqrt(1.0 + td * td * x) / ((x + a * a) * (1.0 + tau * tau * x));
  }
};

void check_bearing(const BearingLoop& b) {
  const TestLoop l = b.loop();
  const StabilityMargins m = stability_margins(l.tf());

  // Closed loop τ²s⁴ + 2τs³ + (1 - a²τ²)s² + (KT_d - 2a²τ)s + (K - a²): Hurwitz for a quartic
  // c4..c0 > 0 needs c3c2c1 > c1²c4 + c3²c0.
  const double c4 = b.tau * b.tau, c3 = 2.0 * b.tau, c2 = 1.0 - b.a * b.a * b.tau * b.tau,
               c1 = b.k * b.td - 2.0 * b.a * b.a * b.tau, c0 = b.k - b.a * b.a;
  const bool hurwitz =
      c4 > 0 && c3 > 0 && c2 > 0 && c1 > 0 && c0 > 0 && c3 * c2 * c1 > c1 * c1 * c4 + c3 * c3 * c0;
  ASSERT_TRUE(hurwitz) << "test data should be a stabilising controller";
  EXPECT_TRUE(m.closed_loop_stable);

  ASSERT_EQ(m.gain_margins.size(), 2u);
  EXPECT_EQ(m.gain_margins[0].frequency_rad_s, 0.0);
  const double lower = b.a * b.a / b.k;
  EXPECT_NEAR(m.gain_margins[0].gain, lower, kGainTolerance * lower);
  EXPECT_LT(m.gain_margins[0].gain_db, 0.0);
  const double wpc = std::sqrt((1.0 - 2.0 * b.tau / b.td) / (b.tau * b.tau));
  EXPECT_NEAR(m.gain_margins[1].frequency_rad_s, wpc, kFrequencyTolerance * wpc);
  EXPECT_NEAR(m.gain_margins[1].gain, 1.0 / b.magnitude(wpc), kGainTolerance / b.magnitude(wpc));

  // |L| falls monotonically through 1 once (the lead only flattens it); bracket [a/100, ωpc].
  const double wgc = bisect([&](double w) { return b.magnitude(w) - 1.0; }, 1e-2 * b.a, wpc);
  ASSERT_EQ(m.phase_margins.size(), 1u);
  EXPECT_NEAR(m.phase_margins[0].frequency_rad_s, wgc, kFrequencyTolerance * wgc);
  const double pm = (std::atan(b.td * wgc) - 2.0 * std::atan(b.tau * wgc)) * kDeg;
  EXPECT_NEAR(m.phase_margins[0].phase_deg, pm, kPhaseToleranceDeg);
  EXPECT_NEAR(m.delay_margin_s, pm / kDeg / wgc, 1e-11 * pm / kDeg / wgc);

  const double s_peak = sensitivity_peak(l, 1e-3 * b.a, 1e4 * b.a);
  EXPECT_NEAR(m.modulus_margin, 1.0 / s_peak, kNormTolerance / s_peak);
  const double d_peak = disk_peak(l, 1e-3 * b.a, 1e4 * b.a);
  EXPECT_NEAR(m.disk_margin, 1.0 / d_peak, kNormTolerance / d_peak);
  expect_disk_consistent(m);
  // The disk's gain range lies inside the classical one; here the worst point of |S - 1/2| is
  // DC, where L is real, so the lower ends coincide (to the norm tolerance).
  EXPECT_GE(m.disk_gain_lower, m.gain_margins[0].gain * (1.0 - kNormTolerance));
  EXPECT_LT(m.disk_gain_upper, m.gain_margins[1].gain);
  EXPECT_LT(m.disk_phase_deg, m.phase_margins[0].phase_deg);
}

TEST(Margins, MagneticBearingPdLoopHasLowerAndUpperGainMargins) {
  // Normalised (a = 1) and at bearing scale (a = 300 rad/s): s = a·ŝ maps one onto the other
  // with K/a², T_d·a, τ·a fixed, so both have the same margins at frequencies scaled by a,
  // while the polynomial coefficients of the second span ~1e-10..1e5.
  check_bearing({1.0, 2.0, 1.0, 0.05});
  check_bearing({300.0, 2.0 * 300.0 * 300.0, 1.0 / 300.0, 0.05 / 300.0});
}

TEST(Margins, BearingPdWithoutLagsHasOnlyTheDcGainMargin) {
  // L = K(1 + T_d s)/(s² - a²) = -K(1 + jT_dω)/(ω² + a²): real only at ω = 0 (L = -K/a²).
  // |L| = 1 ⇔ x² + (2a² - K²T_d²)x + a⁴ - K² = 0; PM = atan(T_d ω_gc).
  const double a = 50.0, k = 4.0 * a * a, td = 2.0 / a;
  const StabilityMargins m = stability_margins(TestLoop{{k * td, k}, {1.0, 0.0, -a * a}}.tf());
  EXPECT_TRUE(m.closed_loop_stable);  // s² + KT_d s + K - a², all coefficients positive
  ASSERT_EQ(m.gain_margins.size(), 1u);
  EXPECT_EQ(m.gain_margins[0].frequency_rad_s, 0.0);
  EXPECT_NEAR(m.gain_margins[0].gain, 0.25, kGainTolerance * 0.25);
  const double p = 2.0 * a * a - k * k * td * td, q = a * a * a * a - k * k;
  const double x = (-p + std::sqrt(p * p - 4.0 * q)) / 2.0;
  ASSERT_EQ(m.phase_margins.size(), 1u);
  EXPECT_NEAR(m.phase_margins[0].frequency_rad_s, std::sqrt(x), kFrequencyTolerance * std::sqrt(x));
  EXPECT_NEAR(m.phase_margins[0].phase_deg, std::atan(td * std::sqrt(x)) * kDeg,
              kPhaseToleranceDeg);
}

TEST(Margins, ResonantLoopReportsEveryCrossoverInOrder) {
  // k/(s(s+1)) times a lightly damped mode ω_r²/(s² + 2ζω_r s + ω_r²) with ζ = 1e-3:
  // |L(jω_r)| = k/(ω_r·sqrt(1 + ω_r²))/(2ζ) ≈ 2.5, so |L| crosses 1 once near 0.4 rad/s and
  // twice around ω_r. The phase, -90° - atan(ω) ≈ -174° just below the mode, drops by 180°
  // across it: one phase crossover (Re L < 0), and -360° only as ω → ∞. The number and places
  // of the crossovers are checked against sign changes on a dense grid and against direct
  // evaluation of L.
  const double k = 0.5, wr = 10.0, zeta = 1e-3;
  const TestLoop l{{k * wr * wr}, conv({1.0, 1.0, 0.0}, {1.0, 2.0 * zeta * wr, wr * wr})};
  const StabilityMargins m = stability_margins(l.tf());

  // Dense grid: 2e5 log points over [1e-2, 1e3] (relative spacing 1.2e-4, 8 times finer than
  // the mode's half-power band 2ζ = 2e-3), so no pair of crossovers shares a cell.
  const int n = 200001;
  int gain_changes = 0, phase_changes = 0;
  double prev_w = 1e-2;
  for (int i = 1; i < n; ++i) {
    const double w = 1e-2 * std::pow(1e5, static_cast<double>(i) / (n - 1));
    const Complex a = l(prev_w), b = l(w);
    if ((std::abs(a) - 1.0) * (std::abs(b) - 1.0) < 0.0) ++gain_changes;
    if (a.imag() * b.imag() < 0.0 && a.real() + b.real() < 0.0) ++phase_changes;
    prev_w = w;
  }
  ASSERT_EQ(gain_changes, 3);
  ASSERT_EQ(phase_changes, 1);
  EXPECT_EQ(m.phase_margins.size(), static_cast<std::size_t>(gain_changes));
  EXPECT_EQ(m.gain_margins.size(), static_cast<std::size_t>(phase_changes));
  for (std::size_t i = 0; i < m.phase_margins.size(); ++i) {
    const double w = m.phase_margins[i].frequency_rad_s;
    if (i > 0) {
      EXPECT_GT(w, m.phase_margins[i - 1].frequency_rad_s);
    }
    // |L| = 1 to rounding of the direct evaluation, which near the mode carries the factor 1/ζ:
    // 1e-12 allows ~4500 ε.
    EXPECT_NEAR(std::abs(l(w)), 1.0, 1e-12);
    EXPECT_NEAR(m.phase_margins[i].phase_deg, std::remainder(180.0 + std::arg(l(w)) * kDeg, 360.0),
                kPhaseToleranceDeg);
  }
  for (std::size_t i = 0; i < m.gain_margins.size(); ++i) {
    const double w = m.gain_margins[i].frequency_rad_s;
    if (i > 0) {
      EXPECT_GT(w, m.gain_margins[i - 1].frequency_rad_s);
    }
    const Complex v = l(w);
    EXPECT_LT(v.real(), 0.0);
    EXPECT_NEAR(v.imag() / std::abs(v), 0.0, 1e-12);  // real to rounding (see above)
    EXPECT_NEAR(m.gain_margins[i].gain, 1.0 / std::abs(v), 1e-11 / std::abs(v));
  }
}

TEST(Margins, BiproperLoopUsesTheFeedthrough) {
  // L = 0.5(s + 2)/(s + 1): |L| falls from 1 to 0.5, never 1 for ω > 0; no phase crossover.
  // S = (s + 1)/(1.5s + 2): |S|² = (1 + x)/(4 + 2.25x) rises to 1/1.5² as ω → ∞.
  const StabilityMargins m = stability_margins(TestLoop{{0.5, 1.0}, {1.0, 1.0}}.tf());
  EXPECT_TRUE(m.closed_loop_stable);
  EXPECT_TRUE(m.gain_margins.empty());
  EXPECT_TRUE(m.phase_margins.empty());
  EXPECT_EQ(m.delay_margin_s, kInf);
  EXPECT_NEAR(m.modulus_margin, 1.5, 1.5 * kNormTolerance);
}

TEST(Margins, CancelledUnstableFactorCountsAsUnstable) {
  // L = (s - 1)/((s - 1)(s + 3)): 1 + L = (s - 1)(s + 4)/((s - 1)(s + 3)); the closed loop keeps
  // the hidden mode at s = 1 (internal instability), whatever the reduced 1/(1 + L) suggests.
  const StabilityMargins m = stability_margins(TestLoop{{1.0, -1.0}, {1.0, 2.0, -3.0}}.tf());
  EXPECT_FALSE(m.closed_loop_stable);
  EXPECT_EQ(m.modulus_margin, 0.0);
}

TEST(Margins, StateSpaceLoopGivesTheSameMargins) {
  // k/(s(s+1)(s+2)) in a hand-written realization (companion form): the closed forms of the
  // first test.
  const double k = 2.0;
  Eigen::MatrixXd a(3, 3), b(3, 1), c(1, 3), d(1, 1);
  a << 0, 1, 0, 0, 0, 1, 0, -2, -3;
  b << 0, 0, 1;
  c << k, 0, 0;
  d << 0;
  const StabilityMargins m = stability_margins(StateSpace(a, b, c, d));
  EXPECT_TRUE(m.closed_loop_stable);
  ASSERT_EQ(m.gain_margins.size(), 1u);
  // The conversion to a transfer function rounds the coefficients (a few ε each); the margins
  // move by that times their condition, O(1) here: 1e-10 relative is ample.
  EXPECT_NEAR(m.gain_margins[0].frequency_rad_s, std::sqrt(2.0), 1e-10);
  EXPECT_NEAR(m.gain_margins[0].gain, 3.0, 3e-10);
  const double x = bisect([&](double v) { return v * (v + 1.0) * (v + 4.0) - k * k; }, 0.0, 10.0);
  ASSERT_EQ(m.phase_margins.size(), 1u);
  EXPECT_NEAR(m.phase_margins[0].frequency_rad_s, std::sqrt(x), 1e-10);
}

// Two routes that must agree: the polynomial crossovers of the transfer function and the zeros
// of Φ = L(s)L(-s) - 1 and Ψ = L(s) - L(-s) of its realization, on every loop of the tests above
// (the cancelled unstable factor aside: a minimal realization no longer has it, by design).
// Both polish on L itself to rounding; 1e-9 relative covers the realization's rounding times
// the crossovers' condition (the resonant loop's mode has ζ = 1e-3).
TEST(Margins, StateSpaceRouteAgreesWithTheTransferFunctionOnEveryTestLoop) {
  const std::vector<TestLoop> loops = {
      {{2.0}, {1.0, 3.0, 2.0, 0.0}},
      {{7.0}, {1.0, 3.0, 2.0, 0.0}},
      {{4.0}, {1.0, 3.0, 3.0, 1.0}},
      {{0.5}, {1.0, 1.0, 0.0, 0.0}},
      {{1.0}, {1.0, 0.0}},
      BearingLoop{1.0, 2.0, 1.0, 0.05}.loop(),
      BearingLoop{300.0, 2.0 * 300.0 * 300.0, 1.0 / 300.0, 0.05 / 300.0}.loop(),
      {{4.0 * 2500.0 * 2.0 / 50.0, 4.0 * 2500.0}, {1.0, 0.0, -2500.0}},
      {{0.5 * 100.0}, conv({1.0, 1.0, 0.0}, {1.0, 2.0 * 1e-3 * 10.0, 100.0})},
      {{0.5, 1.0}, {1.0, 1.0}}};
  constexpr double kAgreement = 1e-9;
  for (const TestLoop& l : loops) {
    SCOPED_TRACE(::testing::Message()
                 << "loop with " << l.den.size() - 1 << " poles, L(1j) = " << l(1.0));
    const StabilityMargins by_tf = stability_margins(l.tf());
    const StabilityMargins by_ss = stability_margins(to_state_space(l.tf()));
    EXPECT_EQ(by_ss.closed_loop_stable, by_tf.closed_loop_stable);
    ASSERT_EQ(by_ss.gain_margins.size(), by_tf.gain_margins.size());
    for (std::size_t i = 0; i < by_tf.gain_margins.size(); ++i) {
      const GainMargin& t = by_tf.gain_margins[i];
      const GainMargin& x = by_ss.gain_margins[i];
      EXPECT_NEAR(x.frequency_rad_s, t.frequency_rad_s, kAgreement * t.frequency_rad_s);
      EXPECT_NEAR(x.gain, t.gain, kAgreement * t.gain);
    }
    ASSERT_EQ(by_ss.phase_margins.size(), by_tf.phase_margins.size());
    for (std::size_t i = 0; i < by_tf.phase_margins.size(); ++i) {
      const PhaseMargin& t = by_tf.phase_margins[i];
      const PhaseMargin& x = by_ss.phase_margins[i];
      EXPECT_NEAR(x.frequency_rad_s, t.frequency_rad_s, kAgreement * t.frequency_rad_s);
      EXPECT_NEAR(x.phase_deg, t.phase_deg, 1e-7);
    }
    if (by_tf.closed_loop_stable) {
      EXPECT_NEAR(by_ss.modulus_margin, by_tf.modulus_margin, 1e-8 * by_tf.modulus_margin);
    }
  }
}

// A loop whose polynomials overflow: 60 lightly damped modes from 10 to 1e4 rad/s (the
// coefficients of its degree-120 denominator reach 1e400). The state-space route still finds
// every crossover: each one is checked against L(jω) summed mode by mode, and every sign change
// of |L| - 1 and of Im L (with Re L < 0) on a dense grid has a reported crossover inside it.
TEST(Margins, StateSpaceRouteHandlesAModalLoopOfOneHundredTwentyStates) {
  const int modes = 60;
  const int n = 2 * modes;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n), b(n, 1), c(1, n), d(1, 1);
  for (int k = 0; k < modes; ++k) {
    const double w = 10.0 * std::pow(1000.0, k / (modes - 1.0));
    const double zeta = 0.02 + 0.002 * (k % 7);
    a(2 * k, 2 * k + 1) = 1.0;
    a(2 * k + 1, 2 * k) = -w * w;
    a(2 * k + 1, 2 * k + 1) = -2.0 * zeta * w;
    b(2 * k, 0) = 0.0;
    b(2 * k + 1, 0) = (k % 2 == 0 ? 1.0 : -0.7) * w * w;
    c(0, 2 * k) = 0.05 * (1.0 + 0.1 * (k % 3));
    c(0, 2 * k + 1) = 0.0;
  }
  d << 0.0;
  const StateSpace loop(a, b, c, d);
  const StabilityMargins m = stability_margins(loop);
  // Mode by mode, in closed form: L(jω) = Σ c_k b_k / (ω_k² - ω² + 2jζ_k ω_k ω).
  const auto value = [&](double w) {
    Complex l = 0.0;
    for (int k = 0; k < modes; ++k) {
      const double wk2 = -a(2 * k + 1, 2 * k);
      l += c(0, 2 * k) * b(2 * k + 1, 0) / Complex(wk2 - w * w, -a(2 * k + 1, 2 * k + 1) * w);
    }
    return l;
  };
  for (const PhaseMargin& p : m.phase_margins) {
    EXPECT_NEAR(std::abs(value(p.frequency_rad_s)), 1.0, 1e-9) << p.frequency_rad_s;
  }
  for (const GainMargin& g : m.gain_margins) {
    const Complex l = value(g.frequency_rad_s);
    EXPECT_LT(l.real(), 0.0);
    EXPECT_LE(std::abs(l.imag()), 1e-9 * std::abs(l)) << g.frequency_rad_s;
  }
  // Grid: 40 000 log points over [1, 1e5] (relative spacing 2.9e-4, below a tenth of the
  // narrowest half-power width 2ζ = 0.04).
  const int points = 40000;
  int gain_brackets = 0, phase_brackets = 0;
  auto reported = [](const auto& list, double lo, double hi) {
    return std::any_of(list.begin(), list.end(), [&](const auto& x) {
      return x.frequency_rad_s >= lo && x.frequency_rad_s <= hi;
    });
  };
  Complex previous = value(1.0);
  for (int i = 1; i < points; ++i) {
    const double lo = std::pow(1e5, (i - 1.0) / (points - 1.0));
    const double hi = std::pow(1e5, i / (points - 1.0));
    const Complex next = value(hi);
    if ((std::abs(previous) - 1.0) * (std::abs(next) - 1.0) < 0.0) {
      ++gain_brackets;
      EXPECT_TRUE(reported(m.phase_margins, lo, hi)) << "|L| = 1 in [" << lo << ", " << hi << "]";
    }
    if (previous.imag() * next.imag() < 0.0 && previous.real() < 0.0 && next.real() < 0.0) {
      ++phase_brackets;
      EXPECT_TRUE(reported(m.gain_margins, lo, hi)) << "L < 0 in [" << lo << ", " << hi << "]";
    }
    previous = next;
  }
  EXPECT_GT(gain_brackets, 0);
  EXPECT_GT(phase_brackets, 0);
  EXPECT_EQ(static_cast<int>(m.phase_margins.size()), gain_brackets);
  EXPECT_EQ(static_cast<int>(m.gain_margins.size()), phase_brackets);
}

TEST(Margins, RejectsNonSisoAndImproperLoops) {
  const RationalFunction one{Polynomial::Constant(1.0), Polynomial({1.0, 1.0})};
  const TransferFunction mimo({{one, one}});
  EXPECT_THROW(stability_margins(mimo), std::invalid_argument);
  EXPECT_THROW(
      stability_margins(TransferFunction(Polynomial({1.0, 0.0, 1.0}), Polynomial({1.0, 1.0}))),
      std::invalid_argument);
  Eigen::MatrixXd a(1, 1), b(1, 2), c(1, 1), d(1, 2);
  a << -1;
  b << 1, 1;
  c << 1;
  d << 0, 0;
  EXPECT_THROW(stability_margins(StateSpace(a, b, c, d)), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::lti
