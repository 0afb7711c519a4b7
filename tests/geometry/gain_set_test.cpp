#include "ambra/geometry/gain_set.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "ambra/numerics/constants.hpp"
#include "support/random_matrix.hpp"

namespace ambra::geometry {
namespace {

using Complex = std::complex<double>;

using numerics::kInf;
using numerics::kPi;
constexpr Complex kJ(0.0, 1.0);

// A brute-force value v = xᴴK⁻¹x/xᴴx of the gain matrices below (entries of order one,
// condition numbers below ~20) carries a rounding error of a few ε·κ·|v| ≈ 1e-14; the support
// values are sums of a few such terms. 1e-12 leaves a margin of ~100.
constexpr double kContainTolerance = 1e-12;
// Values the library computes in closed form or from a few eigenvalues (support at one angle,
// real intervals, scaled sets): a few ε relative.
constexpr double kExactTolerance = 1e-14;
// Report values found by the golden-section / bisection refinements (magnitude_range(),
// phase_limit_rad() of non-real sets): rounding of the refined extremum, well below 1e-12.
constexpr double kReportTolerance = 1e-12;

double degrees(double rad) { return rad * 180.0 / kPi; }
double radians(double deg) { return deg * kPi / 180.0; }

// Biased draw in [lo, hi]: each end with probability 1/3, else uniform. The extremes of every
// class below sit at ends of its parameter ranges, so a few thousand samples hit them exactly
// while the uniform third explores the interior.
double draw(std::mt19937& gen, double lo, double hi) {
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(gen);
  if (u < 1.0 / 3.0) return lo;
  if (u < 2.0 / 3.0) return hi;
  return lo + (hi - lo) * std::uniform_real_distribution<double>(0.0, 1.0)(gen);
}

double uniform(std::mt19937& gen, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(gen);
}

// A random direction in ℂⁿ (complex Gaussian: uniform on the unit sphere after normalization).
Eigen::VectorXcd random_vector(std::mt19937& gen, int n) {
  return testing::random_gaussian_matrix(gen, n, 1).cast<Complex>() +
         kJ * testing::random_gaussian_matrix(gen, n, 1).cast<Complex>();
}

// v = xᴴK⁻¹x/xᴴx by a linear solve (not the library's inverses).
Complex rayleigh_of_inverse(const Eigen::MatrixXcd& k, const Eigen::VectorXcd& x) {
  const Eigen::VectorXcd y = k.fullPivLu().solve(x);
  return x.dot(y) / x.squaredNorm();
}

// h_{W(M)}(θ) = λ_max((e^{-iθ}M + e^{iθ}Mᴴ)/2), with M = K⁻¹ from a linear solve and the
// eigenvalue from the general (non-Hermitian) complex eigensolver: a route independent of the
// library's.
double exact_support_of_inverse(const Eigen::MatrixXcd& k, double theta) {
  const Eigen::MatrixXcd m = k.fullPivLu().solve(Eigen::MatrixXcd::Identity(k.rows(), k.cols()));
  const Complex e = std::polar(1.0, -theta);
  const Eigen::MatrixXcd h = 0.5 * (e * m + std::conj(e) * m.adjoint());
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(h, false);
  return solver.eigenvalues().real().maxCoeff();
}

// Checks samples of V against the support function of an InverseGainSet at fixed angles:
// containment (no sample beyond h_V(θ)) and tightness (the largest sample close to h_V(θ)).
class SupportCheck {
 public:
  SupportCheck(const InverseGainSet& set, int angles) {
    for (int j = 0; j < angles; ++j) {
      // Off the library's own scan grid (0.37 of a step): the check angles are arbitrary.
      const double theta = 2.0 * kPi * (j + 0.37) / angles;
      theta_.push_back(theta);
      support_.push_back(set.support(theta));
      best_.push_back(-kInf);
      best_exact_.push_back(-kInf);
      radius_ = std::max(radius_, support_.back());
    }
  }
  // A sample point v ∈ V.
  void add(Complex v) {
    for (std::size_t j = 0; j < theta_.size(); ++j) {
      const double value = std::cos(theta_[j]) * v.real() + std::sin(theta_[j]) * v.imag();
      best_[j] = std::max(best_[j], value);
    }
  }
  // The exact support of W(K⁻¹) of one sample K at every check angle.
  void add_matrix(const Eigen::MatrixXcd& k) {
    for (std::size_t j = 0; j < theta_.size(); ++j) {
      best_exact_[j] = std::max(best_exact_[j], exact_support_of_inverse(k, theta_[j]));
    }
  }
  // max_j (sample max − h_V(θ_j)): ≤ 0 up to rounding iff every sample is inside.
  double excess() const { return largest(best_, +1.0); }
  double exact_excess() const { return largest(best_exact_, +1.0); }
  // max_j (h_V(θ_j) − sample max) / R, R = max |v|: how far the hull is beyond the samples.
  double deficit() const { return largest(best_, -1.0) / radius_; }
  double exact_deficit() const { return largest(best_exact_, -1.0) / radius_; }

 private:
  double largest(const std::vector<double>& best, double sign) const {
    double worst = -kInf;
    for (std::size_t j = 0; j < theta_.size(); ++j) {
      worst = std::max(worst, sign * (best[j] - support_[j]));
    }
    return worst;
  }
  std::vector<double> theta_, support_, best_, best_exact_;
  double radius_ = 0.0;
};

// Random samples of x for one K: a 2-dimensional x has |x_2|²/|x|² uniform on [0, 1], so the
// Rayleigh quotient of a 2×2 Hermitian matrix is uniform between its eigenvalues; with ≥ 1000
// draws at each extremal K (the biased draws hit each corner ≥ 1/81 of the time, 20000/81·8 ≈
// 2000), the best one is within 0.5 % of the larger eigenvalue with probability 1 − 0.995^2000
// > 0.9999, and the eigenvalue spread is at most 2R: a random-x deficit below 1 % of R.
constexpr double kRandomTightness = 1e-2;
constexpr int kDrawsPerMatrix = 8;

void add_samples(SupportCheck& check, std::mt19937& gen, const Eigen::MatrixXcd& k) {
  for (int i = 0; i < kDrawsPerMatrix; ++i) {
    check.add(rayleigh_of_inverse(k, random_vector(gen, static_cast<int>(k.rows()))));
  }
}

Eigen::MatrixXcd coupled_block(double a, double b, double p, double q) {
  Eigen::MatrixXcd k(2, 2);
  k << a, p, q, b;
  return k;
}

// A random allowed block of class 3: k11, k22 ∈ [c, d], |k12|, |k21| ≤ k·min(k11, k22).
Eigen::MatrixXcd random_coupled_block(std::mt19937& gen, double c, double d, double k) {
  const double a = draw(gen, c, d), b = draw(gen, c, d);
  const double l = k * std::min(a, b);
  return coupled_block(a, b, draw(gen, -l, l), draw(gen, -l, l));
}

// Support function of a disc, a real segment and the numerical range of a matrix: the convex
// regions W that the separation tests use.
std::function<double(double)> disc_support(Complex centre, double radius) {
  return [=](double theta) {
    return std::cos(theta) * centre.real() + std::sin(theta) * centre.imag() + radius;
  };
}

std::function<double(double)> segment_support(double lo, double hi) {
  return [=](double theta) { return std::max(std::cos(theta) * lo, std::cos(theta) * hi); };
}

std::function<double(double)> reference_numerical_range_support(const Eigen::MatrixXcd& l) {
  return [l](double theta) {
    const Complex e = std::polar(1.0, -theta);
    const Eigen::MatrixXcd h = 0.5 * (e * l + std::conj(e) * l.adjoint());
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(h, Eigen::EigenvaluesOnly)
        .eigenvalues()
        .maxCoeff();
  };
}

// ---- Class 1: real diagonal gains -------------------------------------------------------------

TEST(GainSetDiagonal, RealGainsGiveTheIntervalCD) {
  const double c = 0.5, d = 1.5;  // the paper's K_B magnitudes
  const InverseGainSet set = InverseGainSet::diagonal_real(c, d);
  for (int j = 0; j < 24; ++j) {
    const double theta = 2.0 * kPi * j / 24 - 1.0;
    EXPECT_NEAR(set.support(theta), std::max(std::cos(theta) / d, std::cos(theta) / c),
                kExactTolerance);
  }
  // Paper 000: "If the matrix K is diagonal, with real diagonal elements limited in the interval
  // [c, d], then φ(K) = [c, d]."
  const std::optional<RealInterval> phi = set.real_interval();
  ASSERT_TRUE(phi.has_value());
  EXPECT_NEAR(phi->lower, c, kExactTolerance);
  EXPECT_NEAR(phi->upper, d, kExactTolerance);
  EXPECT_EQ(set.phase_limit_rad(), 0.0);
  EXPECT_NEAR(set.magnitude_range().lower, c, kExactTolerance);
  EXPECT_NEAR(set.magnitude_range().upper, d, kExactTolerance);
  EXPECT_FALSE(set.contains_origin());

  // Brute force, 4 channels: b = xᴴx/xᴴK⁻¹x is the harmonic mean of the k_i weighted by |x_i|².
  std::mt19937 gen(1);
  SupportCheck check(set, 48);
  double b_min = kInf, b_max = -kInf;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::VectorXcd diagonal(4);
    for (int i = 0; i < 4; ++i) diagonal(i) = draw(gen, c, d);
    const Eigen::MatrixXcd k = diagonal.asDiagonal();
    const Complex v = rayleigh_of_inverse(k, random_vector(gen, 4));
    check.add(v);
    if (trial % 10 == 0) check.add_matrix(k);
    EXPECT_NEAR(v.imag(), 0.0, kContainTolerance);
    b_min = std::min(b_min, 1.0 / v.real());
    b_max = std::max(b_max, 1.0 / v.real());
  }
  EXPECT_LT(check.excess(), kContainTolerance);
  EXPECT_LT(check.exact_excess(), kContainTolerance);
  // All four k_i at one end (probability 1/81 per draw) gives that end exactly.
  EXPECT_LT(check.deficit(), kContainTolerance);
  EXPECT_LT(check.exact_deficit(), kContainTolerance);
  EXPECT_NEAR(b_min, c, kContainTolerance);
  EXPECT_NEAR(b_max, d, kContainTolerance);

  // A single gain: V = {1/c}.
  const InverseGainSet one = InverseGainSet::diagonal_real(2.0, 2.0);
  EXPECT_NEAR(one.support(0.3), std::cos(0.3) / 2.0, kExactTolerance);
  EXPECT_NEAR(one.real_interval()->lower, 2.0, kExactTolerance);
  EXPECT_NEAR(one.real_interval()->upper, 2.0, kExactTolerance);
  // The default is the nominal gain K = I.
  const InverseGainSet nominal;
  EXPECT_EQ(nominal.real_interval()->lower, 1.0);
  EXPECT_EQ(nominal.real_interval()->upper, 1.0);
}

// ---- Class 2: diagonal gains with phase errors ------------------------------------------------

TEST(GainSetPhase, SupportIsTheHullOfTheAnnularSector) {
  const double c = 0.5, d = 1.5, lag = radians(7.0), lead = radians(3.0);
  const InverseGainSet set = InverseGainSet::diagonal_with_phase(c, d, -lag, lead);
  // conv A from a fine sampling of A's boundary (arcs of 20001 points and the corners): a point
  // set inside A, so its support is a lower bound, short of the exact one by at most
  // (1/c)(1 − cos(Δα/2)) ≈ 2·(5e-7)²/2 on the arcs.
  std::vector<Complex> samples;
  const int arc_points = 20001;
  for (int i = 0; i < arc_points; ++i) {
    const double alpha = -lead + (lead + lag) * i / (arc_points - 1);  // arg(1/k) = −phase
    samples.push_back(std::polar(1.0 / c, alpha));
    samples.push_back(std::polar(1.0 / d, alpha));
  }
  for (int j = 0; j < 72; ++j) {
    const double theta = 2.0 * kPi * (j + 0.5) / 72;
    double sampled = -kInf;
    for (const Complex& v : samples) {
      sampled = std::max(sampled, std::cos(theta) * v.real() + std::sin(theta) * v.imag());
    }
    EXPECT_GE(set.support(theta), sampled - kExactTolerance) << theta;
    EXPECT_LT(set.support(theta) - sampled, 1e-12) << theta;
    // The support point is a point of conv A attaining the support.
    const Complex z = set.support_point(theta);
    EXPECT_NEAR(std::cos(theta) * z.real() + std::sin(theta) * z.imag(), set.support(theta),
                kExactTolerance);
  }
}

TEST(GainSetPhase, PhaseLimitIsTheLargestDiagonalPhaseButMagnitudesExceedD) {
  const double c = 0.5, d = 1.5, psi = radians(5.0);
  const InverseGainSet set = InverseGainSet::diagonal_with_phase(c, d, -psi, psi);
  // Paper 000: "the maximum phase of the elements of φ(K) equals the maximum phase of the
  // diagonal elements".
  EXPECT_NEAR(set.phase_limit_rad(), psi, kReportTolerance);
  EXPECT_FALSE(set.real_interval().has_value());
  // The chord between the inner corners (1/d)e^{∓jψ} is at distance cos ψ/d from the origin:
  // |b| reaches d/cos ψ, attained by K = diag(d e^{jψ}, d e^{−jψ}), x = (1, 1).
  const RealInterval magnitude = set.magnitude_range();
  EXPECT_NEAR(magnitude.lower, c, kReportTolerance);
  EXPECT_NEAR(magnitude.upper, d / std::cos(psi), kReportTolerance);
  Eigen::MatrixXcd chord = Eigen::MatrixXcd::Zero(2, 2);
  chord(0, 0) = std::polar(d, psi);
  chord(1, 1) = std::polar(d, -psi);
  const Complex b = 1.0 / rayleigh_of_inverse(chord, Eigen::Vector2cd(1.0, 1.0));
  EXPECT_NEAR(b.imag(), 0.0, kContainTolerance);
  EXPECT_NEAR(b.real(), d / std::cos(psi), kContainTolerance);
  EXPECT_GT(b.real(), d);

  // An asymmetric range: the phase limit is the larger of |lag|, |lead|; the chord spans the
  // full width, so the largest magnitude is d / cos(width / 2).
  const InverseGainSet lagging = InverseGainSet::diagonal_with_phase(c, d, radians(-5.0), 0.0);
  EXPECT_NEAR(lagging.phase_limit_rad(), radians(5.0), kReportTolerance);
  EXPECT_NEAR(lagging.magnitude_range().upper, d / std::cos(radians(2.5)), kReportTolerance);
  const InverseGainSet mixed =
      InverseGainSet::diagonal_with_phase(c, d, radians(-2.0), radians(6.0));
  EXPECT_NEAR(mixed.phase_limit_rad(), radians(6.0), kReportTolerance);

  // One phase value: a radial segment (real for phase 0).
  const InverseGainSet fixed = InverseGainSet::diagonal_with_phase(c, d, 0.0, 0.0);
  ASSERT_TRUE(fixed.real_interval().has_value());
  EXPECT_NEAR(fixed.real_interval()->upper, d, kExactTolerance);
  EXPECT_NEAR(InverseGainSet::diagonal_with_phase(c, d, psi, psi).phase_limit_rad(), psi,
              kReportTolerance);
}

TEST(GainSetPhase, BruteForceSamplesLieInsideAndReachTheBoundary) {
  const double c = 0.5, d = 1.5, lag = radians(6.0), lead = radians(4.0);
  const InverseGainSet set = InverseGainSet::diagonal_with_phase(c, d, -lag, lead);
  for (int n : {1, 2, 3}) {
    std::mt19937 gen(static_cast<unsigned>(10 + n));
    SupportCheck check(set, 48);
    double phase_max = 0.0, magnitude_max = 0.0;
    for (int trial = 0; trial < 20000; ++trial) {
      Eigen::VectorXcd diagonal(n);
      for (int i = 0; i < n; ++i) diagonal(i) = std::polar(draw(gen, c, d), draw(gen, -lag, lead));
      const Eigen::MatrixXcd k = diagonal.asDiagonal();
      const Complex v = rayleigh_of_inverse(k, random_vector(gen, n));
      check.add(v);
      if (trial % 10 == 0) check.add_matrix(k);
      phase_max = std::max(phase_max, std::abs(std::arg(1.0 / v)));
      magnitude_max = std::max(magnitude_max, std::abs(1.0 / v));
    }
    EXPECT_LT(check.excess(), kContainTolerance) << n;
    EXPECT_LT(check.exact_excess(), kContainTolerance) << n;
    // The phase limit is attained (all entries at the largest phase); never exceeded.
    EXPECT_LE(phase_max, set.phase_limit_rad() + kContainTolerance) << n;
    EXPECT_NEAR(phase_max, std::max(lag, lead), kContainTolerance) << n;
    EXPECT_LE(magnitude_max, set.magnitude_range().upper + kContainTolerance) << n;
    if (n == 1) {
      // V = A itself: the hull's chord region is not reached, |b| ≤ d.
      EXPECT_LE(magnitude_max, d + kContainTolerance);
      continue;
    }
    // n ≥ 2: V = conv A (Fenchel-Bunt). The exact support per K reaches the hull: at corners and
    // chords it needs entries at the ends of the ranges (hit exactly); on the outer arc one entry
    // with |k| = c and phase −θ. Of the 2000 K checked, ~2000·n/9 entries have |k| = c and a
    // uniform phase over the 10° width, so the nearest is ~0.17/(220 n) ≤ 8e-4 rad off, a deficit
    // (1/c)(1 − cos δ) ≤ 7e-7 = 3e-7·R: 1e-4 leaves a margin of 300.
    EXPECT_LT(check.exact_deficit(), 1e-4) << n;
    EXPECT_LT(check.deficit(), kRandomTightness) << n;
  }
}

// ---- Class 3: real 2×2 blocks with cross-coupling ---------------------------------------------

TEST(GainSetCoupledBlock, PhaseLimitIsArctanKAsThePaperStates) {
  for (const auto& [c, d] : {std::pair{0.5, 1.5}, std::pair{1.0, 1.0}, std::pair{0.9, 1.1}}) {
    for (double k : {0.0, 0.05, 0.15, 0.3, 0.6}) {
      const InverseGainSet set = InverseGainSet::real_coupled_block(c, d, k);
      EXPECT_NEAR(set.phase_limit_rad(), std::atan(k), kReportTolerance)
          << c << " " << d << " " << k;
    }
    // Without coupling the block is a real diagonal gain: φ = [c, d] as in class 1.
    const std::optional<RealInterval> uncoupled =
        InverseGainSet::real_coupled_block(c, d, 0.0).real_interval();
    ASSERT_TRUE(uncoupled.has_value());
    EXPECT_NEAR(uncoupled->lower, c, kExactTolerance);
    EXPECT_NEAR(uncoupled->upper, d, kExactTolerance);
  }
  // "15 % cross-connection means at maximum 8.5° phase": arctan(0.15) = 8.531°.
  EXPECT_NEAR(degrees(InverseGainSet::real_coupled_block(0.5, 1.5, 0.15).phase_limit_rad()), 8.53,
              5e-3);
  // Attained by a scaled rotation K = a[[1, k], [−k, 1]] (normal, eigenvalues a(1 ± jk),
  // eigenvectors (1, ±j)): b = a(1 ± jk) for x the eigenvector, |arg b| = arctan k.
  const double a = 0.8, k = 0.15;
  const Complex b =
      1.0 / rayleigh_of_inverse(coupled_block(a, a, a * k, -a * k), Eigen::Vector2cd(1.0, kJ));
  EXPECT_NEAR(std::abs(std::arg(b)), std::atan(k), kContainTolerance);
  EXPECT_NEAR(std::abs(b), a * std::hypot(1.0, k), kContainTolerance);
}

TEST(GainSetCoupledBlock, TheClaimNeedsKRelativeToTheSmallerDiagonalElement) {
  // tan of the largest phase of W(K⁻¹) for K = [[a, p], [q, b]] is |p − q|/√(4ab − (p + q)²),
  // largest at q = −p: |p|/√(ab). With |p| ≤ k·min(a, b) that is ≤ k, equal only for a = b.
  const double c = 0.5, d = 1.5, k = 0.15;
  // Unequal diagonal, largest allowed skew coupling: arctan(k·√(c/d)) < arctan k.
  const Eigen::MatrixXcd unequal = coupled_block(c, d, k * c, -k * c);
  EXPECT_NEAR(InverseGainSet::from_gain_matrices(std::vector{unequal}).phase_limit_rad(),
              std::atan(k * std::sqrt(c / d)), kReportTolerance);
  // Coupling relative to the larger diagonal element instead: arctan(k·√(d/c)) = 14.6° for the
  // paper's 15 % and [0.5, 1.5], well above the paper's 8.5°.
  const Eigen::MatrixXcd larger = coupled_block(c, d, k * d, -k * d);
  const double phase = InverseGainSet::from_gain_matrices(std::vector{larger}).phase_limit_rad();
  EXPECT_NEAR(phase, std::atan(k * std::sqrt(d / c)), kReportTolerance);
  EXPECT_NEAR(degrees(phase), 14.56, 5e-3);
  // A symmetric coupling (p = q) gives a real W(K⁻¹): no phase at all.
  EXPECT_EQ(InverseGainSet::from_gain_matrices(std::vector{coupled_block(c, c, k * c, k * c)})
                .phase_limit_rad(),
            0.0);
}

TEST(GainSetCoupledBlock, BruteForceSamplesLieInsideAndCornersAreTight) {
  for (const auto& [c, d, k] : {std::tuple{0.5, 1.5, 0.15}, std::tuple{0.8, 1.2, 0.4},
                                std::tuple{1.0, 1.0, 0.2}, std::tuple{0.3, 2.0, 0.7}}) {
    const InverseGainSet set = InverseGainSet::real_coupled_block(c, d, k);
    std::mt19937 gen(21);
    SupportCheck check(set, 48);
    double phase_max = 0.0, magnitude_min = kInf, magnitude_max = 0.0;
    for (int trial = 0; trial < 20000; ++trial) {
      const Eigen::MatrixXcd kk = random_coupled_block(gen, c, d, k);
      for (int i = 0; i < kDrawsPerMatrix; ++i) {
        const Complex v = rayleigh_of_inverse(kk, random_vector(gen, 2));
        check.add(v);
        phase_max = std::max(phase_max, std::abs(std::arg(v)));
        magnitude_min = std::min(magnitude_min, 1.0 / std::abs(v));
        magnitude_max = std::max(magnitude_max, 1.0 / std::abs(v));
      }
      if (trial % 4 == 0) check.add_matrix(kk);
    }
    EXPECT_LT(check.excess(), kContainTolerance) << c << " " << d << " " << k;
    EXPECT_LT(check.exact_excess(), kContainTolerance) << c << " " << d << " " << k;
    // The corners (hit exactly by the biased draws) attain the hull's support.
    EXPECT_LT(check.exact_deficit(), kContainTolerance) << c << " " << d << " " << k;
    EXPECT_LT(check.deficit(), kRandomTightness) << c << " " << d << " " << k;
    EXPECT_LE(phase_max, std::atan(k) + kContainTolerance);
    // The gain magnitudes: [c(1 − k), d(1 + k)], the eigenvalues of the symmetric corners
    // [[c, kc], [kc, c]] and [[d, kd], [kd, d]] (the header's proof). The samples stay inside and,
    // by the random-x argument of kRandomTightness (v within 1 % of the eigenvalue spread, which
    // is below |v|), come within 2 % of both ends.
    const RealInterval magnitude = set.magnitude_range();
    EXPECT_NEAR(magnitude.lower, c * (1.0 - k), kReportTolerance * d);
    EXPECT_NEAR(magnitude.upper, d * (1.0 + k), kReportTolerance * d);
    EXPECT_GE(magnitude_min, magnitude.lower - kContainTolerance);
    EXPECT_LE(magnitude_max, magnitude.upper + kContainTolerance);
    EXPECT_LT(magnitude_min, magnitude.lower * (1.0 + 2.0 * kRandomTightness));
    EXPECT_GT(magnitude_max, magnitude.upper * (1.0 - 2.0 * kRandomTightness));
  }
}

TEST(GainSetCoupledBlock, GridOverTheParameterBoxNeverExceedsTheCorners) {
  // The proof that six corners suffice, checked on a 9⁴ grid of (k11, k22, k12, k21) and on
  // 20000 uniform (not end-biased) draws, at 32 angles, with the exact support of each
  // W(K⁻¹); the grid holds the corners, so its maximum must equal h_V.
  const double c = 0.5, d = 1.5, k = 0.3;
  const InverseGainSet set = InverseGainSet::real_coupled_block(c, d, k);
  const int steps = 9;
  std::vector<Eigen::MatrixXcd> grid;
  for (int i = 0; i < steps; ++i) {
    for (int j = 0; j < steps; ++j) {
      const double a = c + (d - c) * i / (steps - 1), b = c + (d - c) * j / (steps - 1);
      const double l = k * std::min(a, b);
      for (int p = 0; p < steps; ++p) {
        for (int q = 0; q < steps; ++q) {
          grid.push_back(
              coupled_block(a, b, -l + 2.0 * l * p / (steps - 1), -l + 2.0 * l * q / (steps - 1)));
        }
      }
    }
  }
  std::mt19937 gen(22);
  for (int trial = 0; trial < 20000; ++trial) {
    const double a = uniform(gen, c, d), b = uniform(gen, c, d);
    const double l = k * std::min(a, b);
    grid.push_back(coupled_block(a, b, uniform(gen, -l, l), uniform(gen, -l, l)));
  }
  // The 2×2 inverses in closed form, then λ_max of the 2×2 Hermitian part in closed form.
  std::vector<Eigen::Matrix2cd> inverses;
  for (const Eigen::MatrixXcd& kk : grid) inverses.push_back(Eigen::Matrix2cd(kk).inverse());
  for (int j = 0; j < 32; ++j) {
    const double theta = 2.0 * kPi * (j + 0.21) / 32;
    const Complex e = std::polar(1.0, -theta);
    double best = -kInf;
    for (const Eigen::Matrix2cd& m : inverses) {
      const Eigen::Matrix2cd h = 0.5 * (e * m + std::conj(e) * m.adjoint());
      const double mean = 0.5 * (h(0, 0).real() + h(1, 1).real());
      const double half = 0.5 * (h(0, 0).real() - h(1, 1).real());
      best = std::max(best, mean + std::sqrt(half * half + std::norm(h(0, 1))));
    }
    EXPECT_LT(best - set.support(theta), kContainTolerance) << theta;
    EXPECT_GT(best - set.support(theta), -kContainTolerance) << theta;
  }
}

// ---- Class 4: block-diagonal compositions ------------------------------------------------------

TEST(GainSetComposition, BlockDiagonalIsTheHullOfTheBlocks) {
  const InverseGainSet coupled = InverseGainSet::real_coupled_block(0.5, 1.5, 0.15);
  const InverseGainSet phased = InverseGainSet::diagonal_with_phase(0.5, 1.5, radians(-5.0), 0.0);
  const std::vector<InverseGainSet> kb = {coupled, coupled};
  const InverseGainSet k_b = InverseGainSet::block_diagonal(kb);
  const std::vector<InverseGainSet> mixed_blocks = {coupled, phased};
  const InverseGainSet mixed = InverseGainSet::block_diagonal(mixed_blocks);
  for (int j = 0; j < 36; ++j) {
    const double theta = 2.0 * kPi * j / 36 + 0.1;
    EXPECT_EQ(k_b.support(theta), coupled.support(theta));
    EXPECT_EQ(mixed.support(theta), std::max(coupled.support(theta), phased.support(theta)));
  }
  // "K_B consists of two 2×2 blocks, so the previous reasoning holds for K_B."
  EXPECT_NEAR(k_b.phase_limit_rad(), std::atan(0.15), kReportTolerance);
  EXPECT_NEAR(mixed.phase_limit_rad(), std::atan(0.15), kReportTolerance);

  // Brute force on the paper's 4×4 K_B: couplings at (1,3), (3,1), (2,4), (4,2) (one-based),
  // each pair an independent class-3 block; and the mixed K = blockdiag(coupled, diagonal with
  // phase), 4×4.
  std::mt19937 gen(31);
  SupportCheck check_b(k_b, 48), check_mixed(mixed, 48);
  for (int trial = 0; trial < 10000; ++trial) {
    const Eigen::MatrixXcd first = random_coupled_block(gen, 0.5, 1.5, 0.15);
    const Eigen::MatrixXcd second = random_coupled_block(gen, 0.5, 1.5, 0.15);
    Eigen::MatrixXcd k = Eigen::MatrixXcd::Zero(4, 4);
    const int channel[2][2] = {{0, 2}, {1, 3}};
    for (int r = 0; r < 2; ++r) {
      for (int s = 0; s < 2; ++s) {
        k(channel[0][r], channel[0][s]) = first(r, s);
        k(channel[1][r], channel[1][s]) = second(r, s);
      }
    }
    check_b.add(rayleigh_of_inverse(k, random_vector(gen, 4)));
    if (trial % 10 == 0) check_b.add_matrix(k);
    Eigen::MatrixXcd m = Eigen::MatrixXcd::Zero(4, 4);
    m.topLeftCorner(2, 2) = first;
    for (int i = 2; i < 4; ++i)
      m(i, i) = std::polar(draw(gen, 0.5, 1.5), draw(gen, radians(-5.0), 0.0));
    check_mixed.add(rayleigh_of_inverse(m, random_vector(gen, 4)));
    if (trial % 10 == 0) check_mixed.add_matrix(m);
  }
  EXPECT_LT(check_b.excess(), kContainTolerance);
  EXPECT_LT(check_b.exact_excess(), kContainTolerance);
  EXPECT_LT(check_mixed.excess(), kContainTolerance);
  EXPECT_LT(check_mixed.exact_excess(), kContainTolerance);
  // One block at its corner suffices for the block-diagonal K to reach the hull (W of a block-
  // diagonal matrix contains each block's W); the phase block's outer arc needs its phase to
  // match the angle, as in class 2.
  EXPECT_LT(check_b.exact_deficit(), kContainTolerance);
  EXPECT_LT(check_mixed.exact_deficit(), 1e-4);

  EXPECT_THROW(InverseGainSet::block_diagonal(std::vector<InverseGainSet>{}),
               std::invalid_argument);
}

// ---- Class 5: a finite list of gain matrices --------------------------------------------------

TEST(GainSetMatrices, SupportIsTheLargestNumericalRangeSupport) {
  std::mt19937 gen(41);
  std::vector<Eigen::MatrixXcd> gains;
  for (int i = 0; i < 3; ++i) {
    Eigen::MatrixXcd k = Eigen::MatrixXcd::Identity(3, 3);
    k += 0.3 * (testing::random_gaussian_matrix(gen, 3, 3).cast<Complex>() +
                kJ * testing::random_gaussian_matrix(gen, 3, 3).cast<Complex>());
    gains.push_back(k);
  }
  const InverseGainSet set = InverseGainSet::from_gain_matrices(gains);
  for (int j = 0; j < 40; ++j) {
    const double theta = 2.0 * kPi * j / 40 + 0.05;
    double expected = -kInf;
    for (const Eigen::MatrixXcd& k : gains) {
      expected = std::max(expected, exact_support_of_inverse(k, theta));
    }
    EXPECT_NEAR(set.support(theta), expected, kContainTolerance) << theta;
    const Complex z = set.support_point(theta);
    EXPECT_NEAR(std::cos(theta) * z.real() + std::sin(theta) * z.imag(), set.support(theta),
                kContainTolerance);
  }
  // Random Rayleigh quotients of each K_i⁻¹ lie inside; the support points bound them tightly.
  SupportCheck check(set, 48);
  for (int trial = 0; trial < 20000; ++trial) {
    check.add(
        rayleigh_of_inverse(gains[static_cast<std::size_t>(trial % 3)], random_vector(gen, 3)));
  }
  for (const Complex& z : set.boundary(720)) check.add(z);
  EXPECT_LT(check.excess(), kContainTolerance);
  // The 720-point inscribed polygon is within ρ(1 − cos(π/720)) ≈ 1e-5·ρ of the hull, ρ the
  // largest radius of curvature of the boundary (≈ R here; 7e-6·R measured).
  EXPECT_LT(check.deficit(), 2e-5);
  EXPECT_FALSE(set.real_interval().has_value());

  // Hermitian gains: W(K⁻¹) = [1/λ_max(K), 1/λ_min(K)], φ = [min λ_min, max λ_max] over the list.
  std::vector<Eigen::MatrixXd> symmetric;
  double lo = kInf, hi = -kInf;
  for (int i = 0; i < 3; ++i) {
    const Eigen::MatrixXd r = testing::random_gaussian_matrix(gen, 3, 3);
    const Eigen::MatrixXd k = Eigen::MatrixXd::Identity(3, 3) + 0.1 * (r + r.transpose());
    const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(k).eigenvalues();
    lo = std::min(lo, eig(0));
    hi = std::max(hi, eig(2));
    symmetric.push_back(k);
  }
  const InverseGainSet real = InverseGainSet::from_gain_matrices(symmetric);
  ASSERT_TRUE(real.real_interval().has_value());
  EXPECT_NEAR(real.real_interval()->lower, lo, kExactTolerance * 10);
  EXPECT_NEAR(real.real_interval()->upper, hi, kExactTolerance * 10);
  EXPECT_EQ(real.phase_limit_rad(), 0.0);
}

TEST(GainSetMatrices, OriginInsideMakesTheGainSetUnbounded) {
  // K⁻¹ = [[1, −3], [0, 1]] has W(K⁻¹) = the disc |v − 1| ≤ 1.5, which holds 0 (xᴴK⁻¹x = 0 for
  // some x: that K maps the critical point anywhere).
  Eigen::MatrixXd k(2, 2);
  k << 1.0, 3.0, 0.0, 1.0;
  const InverseGainSet set = InverseGainSet::from_gain_matrices(std::vector{k});
  EXPECT_NEAR(set.support(kPi), -1.0 + 1.5, kExactTolerance);
  EXPECT_TRUE(set.contains_origin());
  EXPECT_EQ(set.phase_limit_rad(), kPi);
  EXPECT_EQ(set.magnitude_range().upper, kInf);
  EXPECT_NEAR(set.magnitude_range().lower, 1.0 / 2.5, kReportTolerance);
  EXPECT_THROW(set.gain_boundary(16), std::invalid_argument);
  // Negative real gains: φ = [−2, −1], arguments π.
  const InverseGainSet negative = InverseGainSet::from_gain_matrices(
      std::vector{Eigen::MatrixXd(-Eigen::Matrix2d::Identity()),
                  Eigen::MatrixXd(-2.0 * Eigen::Matrix2d::Identity())});
  EXPECT_EQ(negative.phase_limit_rad(), kPi);
  EXPECT_NEAR(negative.real_interval()->lower, -2.0, kExactTolerance);
  EXPECT_NEAR(negative.real_interval()->upper, -1.0, kExactTolerance);
  EXPECT_NEAR(negative.magnitude_range().lower, 1.0, kExactTolerance);
  EXPECT_NEAR(negative.magnitude_range().upper, 2.0, kExactTolerance);
}

TEST(GainSetMatrices, BadMatricesThrow) {
  using Matrices = std::vector<Eigen::MatrixXcd>;
  EXPECT_THROW(InverseGainSet::from_gain_matrices(Matrices{}), std::invalid_argument);
  EXPECT_THROW(InverseGainSet::from_gain_matrices(Matrices{Eigen::MatrixXcd(0, 0)}),
               std::invalid_argument);
  EXPECT_THROW(InverseGainSet::from_gain_matrices(Matrices{Eigen::MatrixXcd::Identity(2, 3)}),
               std::invalid_argument);
  EXPECT_THROW(InverseGainSet::from_gain_matrices(
                   Matrices{Eigen::MatrixXcd::Identity(2, 2), Eigen::MatrixXcd::Identity(3, 3)}),
               std::invalid_argument);
  Eigen::MatrixXcd singular = Eigen::MatrixXcd::Ones(2, 2);
  EXPECT_THROW(InverseGainSet::from_gain_matrices(Matrices{singular}), std::invalid_argument);
  Eigen::MatrixXcd nan = Eigen::MatrixXcd::Identity(2, 2);
  nan(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(InverseGainSet::from_gain_matrices(Matrices{nan}), std::invalid_argument);
}

// ---- Class 6: scaling ------------------------------------------------------------------------

TEST(GainSetScaling, ScaledGainsDivideTheInverseSet) {
  const double s = 2.5;
  const std::vector<InverseGainSet> sets = {
      InverseGainSet::diagonal_real(0.5, 1.5),
      InverseGainSet::diagonal_with_phase(0.5, 1.5, radians(-5.0), radians(5.0)),
      InverseGainSet::real_coupled_block(0.5, 1.5, 0.15)};
  for (const InverseGainSet& set : sets) {
    const InverseGainSet big = set.scaled(s);
    for (int j = 0; j < 24; ++j) {
      const double theta = 2.0 * kPi * j / 24 + 0.2;
      EXPECT_NEAR(big.support(theta), set.support(theta) / s, kExactTolerance);
    }
    EXPECT_NEAR(big.phase_limit_rad(), set.phase_limit_rad(), kReportTolerance);
    EXPECT_NEAR(big.magnitude_range().lower, s * set.magnitude_range().lower, s * kReportTolerance);
    EXPECT_NEAR(big.magnitude_range().upper, s * set.magnitude_range().upper, s * kReportTolerance);
  }
  EXPECT_NEAR(sets[0].scaled(s).real_interval()->lower, 0.5 * s, kExactTolerance);
  EXPECT_NEAR(sets[0].scaled(s).real_interval()->upper, 1.5 * s, kExactTolerance);

  // Brute force: samples of s·K for K of class 3 lie in V/s.
  const InverseGainSet big = sets[2].scaled(s);
  std::mt19937 gen(51);
  SupportCheck check(big, 48);
  for (int trial = 0; trial < 5000; ++trial) {
    const Eigen::MatrixXcd k = s * random_coupled_block(gen, 0.5, 1.5, 0.15);
    add_samples(check, gen, k);
  }
  EXPECT_LT(check.excess(), kContainTolerance);
  EXPECT_LT(check.deficit(), kRandomTightness);

  EXPECT_THROW(sets[0].scaled(0.0), std::invalid_argument);
  EXPECT_THROW(sets[0].scaled(-1.0), std::invalid_argument);
  EXPECT_THROW(sets[0].scaled(kInf), std::invalid_argument);
}

// ---- Boundary for plots ------------------------------------------------------------------------

TEST(GainSetBoundary, PointsAreSupportPointsInCounterClockwiseOrder) {
  const InverseGainSet set = InverseGainSet::block_diagonal(
      std::vector{InverseGainSet::real_coupled_block(0.5, 1.5, 0.15),
                  InverseGainSet::diagonal_with_phase(0.5, 1.5, radians(-5.0), radians(2.0))});
  const int points = 90;
  const std::vector<Complex> boundary = set.boundary(points);
  ASSERT_EQ(boundary.size(), 90u);
  for (int k = 0; k < points; ++k) {
    const double theta = 2.0 * kPi * k / points;
    const Complex z = boundary[static_cast<std::size_t>(k)];
    EXPECT_NEAR(std::cos(theta) * z.real() + std::sin(theta) * z.imag(), set.support(theta),
                kContainTolerance);
    // Counter-clockwise: consecutive points turn left (or coincide on a vertex).
    const Complex next = boundary[static_cast<std::size_t>((k + 1) % points)];
    const Complex after = boundary[static_cast<std::size_t>((k + 2) % points)];
    EXPECT_GE(std::imag(std::conj(next - z) * (after - next)), -kContainTolerance);
  }
  const std::vector<Complex> gains = set.gain_boundary(points);
  for (std::size_t k = 0; k < gains.size(); ++k) {
    EXPECT_NEAR(std::abs(gains[k] * boundary[k] - 1.0), 0.0, kExactTolerance);
  }
  // The paper's Figure 3: φ(K) of a real diagonal K drawn on the real axis.
  for (const Complex& b : InverseGainSet::diagonal_real(0.5, 1.5).gain_boundary(8)) {
    EXPECT_EQ(b.imag(), 0.0);
    EXPECT_TRUE(b.real() >= 0.5 - kExactTolerance && b.real() <= 1.5 + kExactTolerance);
  }
  EXPECT_THROW(set.boundary(2), std::invalid_argument);
  EXPECT_THROW(set.support(kInf), std::invalid_argument);
}

// ---- Sensor-gain corners -----------------------------------------------------------------------

TEST(GainSetCorners, PaperSensorGainsHaveFourCorners) {
  // K_S: diagonal, real in [0.9, 1.1], k11 = k33 and k22 = k44 (channels 0, 2 and 1, 3).
  const std::vector<RealInterval> ranges(4, RealInterval{0.9, 1.1});
  const std::vector<Eigen::MatrixXd> corners = corner_gain_matrices(ranges, {{0, 2}, {1, 3}});
  ASSERT_EQ(corners.size(), 4u);
  const double expected[4][2] = {{0.9, 0.9}, {1.1, 0.9}, {0.9, 1.1}, {1.1, 1.1}};
  for (std::size_t j = 0; j < 4; ++j) {
    const Eigen::MatrixXd& k = corners[j];
    ASSERT_EQ(k.rows(), 4);
    EXPECT_TRUE(k.isDiagonal());
    EXPECT_EQ(k(0, 0), expected[j][0]);
    EXPECT_EQ(k(2, 2), expected[j][0]);
    EXPECT_EQ(k(1, 1), expected[j][1]);
    EXPECT_EQ(k(3, 3), expected[j][1]);
  }
  // Without groups every channel is free; a point interval is no parameter.
  EXPECT_EQ(corner_gain_matrices(std::vector<RealInterval>(3, {0.9, 1.1}), {}).size(), 8u);
  const std::vector<RealInterval> with_fixed = {{0.9, 1.1}, {1.0, 1.0}, {0.5, 1.5}};
  const std::vector<Eigen::MatrixXd> fixed = corner_gain_matrices(with_fixed, {});
  ASSERT_EQ(fixed.size(), 4u);
  for (const Eigen::MatrixXd& k : fixed) EXPECT_EQ(k(1, 1), 1.0);
  EXPECT_EQ(fixed[1](0, 0), 1.1);
  EXPECT_EQ(fixed[2](2, 2), 1.5);

  // Why corners suffice for K_S: the Rayleigh quotient xᴴA K B x/xᴴx of the paper's region
  // φ(G_C K_S G_R G_B) is linear in the two free parameters, so its values over the box lie in
  // the hull of its corner values. Checked on random A, B, x and box samples at 36 angles.
  std::mt19937 gen(61);
  const Eigen::MatrixXcd a = testing::random_gaussian_matrix(gen, 4, 4).cast<Complex>() +
                             kJ * testing::random_gaussian_matrix(gen, 4, 4).cast<Complex>();
  const Eigen::MatrixXcd b = testing::random_gaussian_matrix(gen, 4, 4).cast<Complex>();
  const Eigen::VectorXcd x = random_vector(gen, 4);
  auto quotient = [&](const Eigen::VectorXd& diagonal) {
    return x.dot(a * diagonal.cast<Complex>().asDiagonal() * b * x) / x.squaredNorm();
  };
  std::vector<Complex> corner_values;
  for (const Eigen::MatrixXd& k : corners) corner_values.push_back(quotient(k.diagonal()));
  for (int trial = 0; trial < 2000; ++trial) {
    const double p = uniform(gen, 0.9, 1.1), q = uniform(gen, 0.9, 1.1);
    const Complex value = quotient(Eigen::Vector4d(p, q, p, q));
    for (int j = 0; j < 36; ++j) {
      const Complex e = std::polar(1.0, -2.0 * kPi * j / 36);
      double hull = -kInf;
      for (const Complex& corner : corner_values) hull = std::max(hull, (e * corner).real());
      EXPECT_LE((e * value).real(), hull + kContainTolerance);
    }
  }
}

TEST(GainSetCorners, BadGroupsThrow) {
  const std::vector<RealInterval> ranges(4, RealInterval{0.9, 1.1});
  EXPECT_THROW(corner_gain_matrices(std::vector<RealInterval>{}, {}), std::invalid_argument);
  EXPECT_THROW(corner_gain_matrices(ranges, {{0, 4}}), std::invalid_argument);
  EXPECT_THROW(corner_gain_matrices(ranges, {{0, -1}}), std::invalid_argument);
  EXPECT_THROW(corner_gain_matrices(ranges, {{0, 2}, {2, 3}}), std::invalid_argument);
  EXPECT_THROW(corner_gain_matrices(ranges, {{}}), std::invalid_argument);
  std::vector<RealInterval> unequal = ranges;
  unequal[2] = {0.9, 1.2};
  EXPECT_THROW(corner_gain_matrices(unequal, {{0, 2}}), std::invalid_argument);
  EXPECT_THROW(corner_gain_matrices(std::vector<RealInterval>{{1.1, 0.9}}, {}),
               std::invalid_argument);
  EXPECT_THROW(corner_gain_matrices(std::vector<RealInterval>{{0.9, kInf}}, {}),
               std::invalid_argument);
  EXPECT_THROW(corner_gain_matrices(std::vector<RealInterval>(17, {0.9, 1.1}), {}),
               std::invalid_argument);
}

// ---- Separation ------------------------------------------------------------------------------

TEST(GainSetSeparation, HandComputedSegmentsAndDiscs) {
  const InverseGainSet phi = InverseGainSet::diagonal_real(0.5, 1.5);  // V = [2/3, 2]
  // W = [−3, −1.5]: φ·W = [−4.5, −0.75] ∋ −1. W + V = [−7/3, 1/2] holds 0 on a segment: the
  // depth is 0 (a segment has no interior), reached at θ = π/2.
  EXPECT_NEAR(separation(segment_support(-3.0, -1.5), phi, 360), 0.0, kExactTolerance);
  // W = [−0.5, −0.25]: φ·W = [−0.75, −0.125] misses −1; W + V = [1/6, 7/4], distance 1/6 at θ = π.
  EXPECT_NEAR(separation(segment_support(-0.5, -0.25), phi, 360), -1.0 / 6.0, kExactTolerance);
  // W = the disc |a + 2| ≤ 0.5, nominal gain: −1 is 0.5 from the disc.
  EXPECT_NEAR(separation(disc_support(-2.0, 0.5), InverseGainSet(), 360), -0.5, kExactTolerance);
  // With φ = [0.5, 1.5]: −1 = b·a for b = 2/3, a = −1.5; W + V is the disc swept along
  // [−4/3, 0], depth 0.5.
  EXPECT_NEAR(separation(disc_support(-2.0, 0.5), phi, 360), 0.5, kExactTolerance);
  // The disc |a + 1 − 1.5j| ≤ 0.5 with the nominal gain: W + V is the disc |z − 1.5j| ≤ 0.5,
  // 1 from the origin, separated at θ = 3π/2. Three angles (0, 2π/3, 4π/3) miss it: the sampled
  // value is above the exact one, by less than the bound (R_W + R_V)·π/angles of the header.
  const auto off_axis = disc_support(Complex(-1.0, 1.5), 0.5);
  const double exact = separation(off_axis, InverseGainSet(), 360);
  EXPECT_NEAR(exact, -1.0, kExactTolerance);
  const double coarse = separation(off_axis, InverseGainSet(), 3);
  EXPECT_NEAR(coarse, 0.5 - 1.5 * std::sqrt(3.0) / 2.0, kExactTolerance);
  EXPECT_LE(coarse - exact, (std::abs(Complex(-1.0, 1.5)) + 0.5 + 1.0) * kPi / 3.0);
  EXPECT_THROW(separation(disc_support(-2.0, 0.5), phi, 0), std::invalid_argument);
  EXPECT_THROW(separation([](double) { return kInf; }, phi, 8), std::invalid_argument);
}

TEST(GainSetSeparation, EigenvaluesOfKL0LieInPhiTimesW) {
  // Equation 2: for an eigenpair K L0 x = λx, a = xᴴL0x/xᴴx ∈ W(L0) and v = xᴴK⁻¹x/xᴴx ∈ V with
  // a = λv, so W(L0) and λV meet: h_W(θ) + h_{−λV}(θ) ≥ 0 for every θ, with
  // h_{−λV}(θ) = |λ|·h_V(θ − arg(−λ)). Checked for the paper's K_B on random 4×4 loops.
  const InverseGainSet block = InverseGainSet::real_coupled_block(0.5, 1.5, 0.15);
  const InverseGainSet k_b = InverseGainSet::block_diagonal(std::vector{block, block});
  std::mt19937 gen(71);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::MatrixXcd l0 = testing::random_gaussian_matrix(gen, 4, 4).cast<Complex>() +
                                kJ * testing::random_gaussian_matrix(gen, 4, 4).cast<Complex>();
    Eigen::MatrixXcd k = Eigen::MatrixXcd::Zero(4, 4);
    k.topLeftCorner(2, 2) = random_coupled_block(gen, 0.5, 1.5, 0.15);
    k.bottomRightCorner(2, 2) = random_coupled_block(gen, 0.5, 1.5, 0.15);
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(k * l0);
    const auto h_w = reference_numerical_range_support(l0);
    for (int i = 0; i < 4; ++i) {
      const Complex lambda = solver.eigenvalues()(i);
      const Eigen::VectorXcd x = solver.eigenvectors().col(i);
      const Complex a = x.dot(l0 * x) / x.squaredNorm();
      const Complex v = rayleigh_of_inverse(k, x);
      EXPECT_LT(std::abs(a - lambda * v), 1e-10 * (1.0 + std::abs(a)));
      double worst = kInf;
      for (int j = 0; j < 72; ++j) {
        const double theta = 2.0 * kPi * j / 72;
        worst =
            std::min(worst, h_w(theta) + std::abs(lambda) * k_b.support(theta - std::arg(-lambda)));
      }
      EXPECT_GE(worst, -1e-10);
    }
  }
}

// ---- Scale search ------------------------------------------------------------------------------

TEST(GainSetScaleRange, HandComputedGainMargins) {
  const InverseGainSet phi = InverseGainSet::diagonal_real(0.5, 1.5);
  // W = [−3, −1.5]: −1 ∈ s·φ·W = [−4.5 s, −0.75 s] iff s ∈ [1/4.5, 1/0.75] = [2/9, 4/3].
  const auto segment = segment_support(-3.0, -1.5);
  const ScaleRange none = separation_scale_range(segment, phi, 360);
  EXPECT_EQ(none.status, ScaleRange::Status::kNotSeparated);
  const ScaleRange low = separation_scale_range(segment, phi, 360, 0.1);
  EXPECT_EQ(low.status, ScaleRange::Status::kInterval);
  EXPECT_EQ(low.lower, 0.0);
  EXPECT_NEAR(low.upper, 2.0 / 9.0, kExactTolerance);
  const ScaleRange high = separation_scale_range(segment, phi, 360, 2.0);
  EXPECT_EQ(high.status, ScaleRange::Status::kInterval);
  EXPECT_NEAR(high.lower, 4.0 / 3.0, kExactTolerance);
  EXPECT_EQ(high.upper, kInf);

  // W = [−0.5, −0.25]: −1 ∈ s·[−0.75, −0.125] iff s ∈ [4/3, 8]; s0 = 1 is below.
  const ScaleRange below = separation_scale_range(segment_support(-0.5, -0.25), phi, 360);
  EXPECT_EQ(below.status, ScaleRange::Status::kInterval);
  EXPECT_EQ(below.lower, 0.0);
  EXPECT_NEAR(below.upper, 4.0 / 3.0, kExactTolerance);

  // The disc |a + 2| ≤ 0.5, nominal gain: −1/s ∈ disc iff s ∈ [0.4, 2/3].
  const auto disc = disc_support(-2.0, 0.5);
  const ScaleRange above = separation_scale_range(disc, InverseGainSet(), 360);
  EXPECT_NEAR(above.lower, 2.0 / 3.0, kExactTolerance);
  EXPECT_EQ(above.upper, kInf);
  const ScaleRange small = separation_scale_range(disc, InverseGainSet(), 360, 0.2);
  EXPECT_EQ(small.lower, 0.0);
  EXPECT_NEAR(small.upper, 0.4, kExactTolerance);
  EXPECT_EQ(separation_scale_range(disc, InverseGainSet(), 360, 0.5).status,
            ScaleRange::Status::kNotSeparated);

  // A region in the right half-plane never meets −V/s: every s.
  const ScaleRange every = separation_scale_range(disc_support(2.0, 0.5), phi, 360);
  EXPECT_EQ(every.status, ScaleRange::Status::kInterval);
  EXPECT_EQ(every.lower, 0.0);
  EXPECT_EQ(every.upper, kInf);

  EXPECT_THROW(separation_scale_range(disc, phi, 0), std::invalid_argument);
  EXPECT_THROW(separation_scale_range(disc, phi, 8, 0.0), std::invalid_argument);
  EXPECT_THROW(separation_scale_range(disc, phi, 8, kInf), std::invalid_argument);
}

TEST(GainSetScaleRange, AgreesWithSeparationOfTheScaledSet) {
  // For random loops L0 and the coupled-block set, s inside the returned interval certifies
  // (separation of V/s negative), and s just outside it does not.
  const InverseGainSet set = InverseGainSet::real_coupled_block(0.5, 1.5, 0.15);
  std::mt19937 gen(81);
  int intervals = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::MatrixXcd l0 =
        Complex(-1.0, 0.3) * Eigen::MatrixXcd::Identity(2, 2) +
        0.4 * (testing::random_gaussian_matrix(gen, 2, 2).cast<Complex>() +
               kJ * testing::random_gaussian_matrix(gen, 2, 2).cast<Complex>());
    const auto h_w = reference_numerical_range_support(l0);
    const int angles = 180;
    for (double s0 : {0.05, 1.0, 20.0}) {
      const ScaleRange range = separation_scale_range(h_w, set, angles, s0);
      const bool certified = separation(h_w, set.scaled(s0), angles) < 0.0;
      EXPECT_EQ(range.status == ScaleRange::Status::kInterval, certified);
      if (range.status != ScaleRange::Status::kInterval) continue;
      ++intervals;
      const double lo = range.lower > 0.0 ? range.lower : 1e-3 * s0;
      const double hi = std::isfinite(range.upper) ? range.upper : 1e3 * s0;
      for (int i = 1; i < 10; ++i) {
        const double s = lo * std::pow(hi / lo, i / 10.0);
        EXPECT_LT(separation(h_w, set.scaled(s), angles), 0.0) << s;
      }
      if (range.lower > 0.0) {
        EXPECT_GE(separation(h_w, set.scaled(range.lower * (1.0 - 1e-9)), angles), -1e-12);
      }
      if (std::isfinite(range.upper)) {
        EXPECT_GE(separation(h_w, set.scaled(range.upper * (1.0 + 1e-9)), angles), -1e-12);
      }
    }
  }
  EXPECT_GT(intervals, 20);
}

// ---- Input checks ------------------------------------------------------------------------------

TEST(GainSetInput, BadParametersThrow) {
  EXPECT_THROW(InverseGainSet::diagonal_real(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(InverseGainSet::diagonal_real(1.5, 0.5), std::invalid_argument);
  EXPECT_THROW(InverseGainSet::diagonal_real(0.5, kInf), std::invalid_argument);
  EXPECT_THROW(InverseGainSet::diagonal_real(std::nan(""), 1.0), std::invalid_argument);
  EXPECT_THROW(InverseGainSet::diagonal_with_phase(0.5, 1.5, 0.1, -0.1), std::invalid_argument);
  EXPECT_THROW(InverseGainSet::diagonal_with_phase(0.5, 1.5, -kPi / 2.0, 0.0),
               std::invalid_argument);
  EXPECT_THROW(InverseGainSet::diagonal_with_phase(0.5, 1.5, 0.0, kPi / 2.0),
               std::invalid_argument);
  EXPECT_THROW(InverseGainSet::diagonal_with_phase(-0.5, 1.5, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(InverseGainSet::real_coupled_block(0.5, 1.5, 1.0), std::invalid_argument);
  EXPECT_THROW(InverseGainSet::real_coupled_block(0.5, 1.5, -0.1), std::invalid_argument);
  EXPECT_THROW(InverseGainSet::real_coupled_block(0.0, 1.5, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::geometry
