#include "ambra/analysis/mimo_frequency.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/numerics/constants.hpp"
#include "support/random_matrix.hpp"

namespace ambra::analysis {
namespace {

using Complex = std::complex<double>;
using Matrices = std::vector<Eigen::MatrixXcd>;

using numerics::kPi;
constexpr Complex kJ(0.0, 1.0);

// Eigenvalues, singular values and Perron roots of the well-conditioned matrices below (entries
// of order one, condition numbers of the eigenvector bases below ~10) are backward stable to a
// few ε·‖L‖ ≈ 1e-15; 1e-12 leaves a margin of ~1000 for the condition numbers.
constexpr double kEigenTolerance = 1e-12;
// Sums of at most n ≤ 8 terms of order one and one division: rounding ≈ 8ε ≈ 2e-15; 1e-14.
constexpr double kSumTolerance = 1e-14;

std::vector<double> linear_grid(double lo, double hi, int count) {
  std::vector<double> w(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) w[k] = lo + (hi - lo) * k / (count - 1);
  return w;
}

// Largest row (or column) ratio of D L D⁻¹ against the point c_i = l_ii or 1 + l_ii, directly
// from the definition.
double largest_ratio(const Eigen::MatrixXcd& l, const Eigen::VectorXd& d, bool critical,
                     bool rows) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < l.rows(); ++i) {
    double radius = 0.0;
    for (Eigen::Index j = 0; j < l.cols(); ++j) {
      if (j == i) continue;
      radius += rows ? d(i) * std::abs(l(i, j)) / d(j) : d(j) * std::abs(l(j, i)) / d(i);
    }
    worst = std::max(worst, radius / std::abs(critical ? 1.0 + l(i, i) : l(i, i)));
  }
  return worst;
}

// ρ of a nonnegative matrix with positive off-diagonal entries by the power method on Z + I
// (primitive), bracketed by the Collatz–Wielandt bounds min_i and max_i (Zx)_i/x_i.
double power_perron_root(const Eigen::MatrixXd& z) {
  Eigen::VectorXd x = Eigen::VectorXd::Ones(z.rows());
  const Eigen::MatrixXd shifted = z + Eigen::MatrixXd::Identity(z.rows(), z.cols());
  for (int it = 0; it < 5000; ++it) x = (shifted * x).normalized();
  const Eigen::ArrayXd ratios = (z * x).array() / x.array();
  EXPECT_LT(ratios.maxCoeff() - ratios.minCoeff(), 1e-13 * ratios.maxCoeff());
  return 0.5 * (ratios.maxCoeff() + ratios.minCoeff());
}

Eigen::MatrixXd z_matrix(const Eigen::MatrixXcd& l, bool critical) {
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(l.rows(), l.cols());
  for (Eigen::Index i = 0; i < l.rows(); ++i) {
    for (Eigen::Index j = 0; j < l.cols(); ++j) {
      if (i != j) z(i, j) = std::abs(l(i, j)) / std::abs(critical ? 1.0 + l(i, i) : l(i, i));
    }
  }
  return z;
}

// ---- Assignment -----------------------------------------------------------------------------

TEST(MimoAssignment, MatchesBruteForceOverAllPermutations) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uniform_int_distribution<int> small(0, 3);  // many ties
  for (int n = 1; n <= 7; ++n) {
    for (int trial = 0; trial < 6; ++trial) {
      Eigen::MatrixXd cost(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) cost(i, j) = trial % 2 ? uniform(gen) : small(gen);
      std::vector<int> perm(static_cast<std::size_t>(n));
      std::iota(perm.begin(), perm.end(), 0);
      double best = std::numeric_limits<double>::infinity();
      do {
        double total = 0.0;
        for (int i = 0; i < n; ++i) total += cost(i, perm[i]);
        best = std::min(best, total);
      } while (std::next_permutation(perm.begin(), perm.end()));
      const std::vector<int> p = min_cost_assignment(cost);
      ASSERT_EQ(p.size(), static_cast<std::size_t>(n));
      std::vector<int> sorted = p;
      std::sort(sorted.begin(), sorted.end());
      for (int i = 0; i < n; ++i) EXPECT_EQ(sorted[i], i);
      double total = 0.0;
      for (int i = 0; i < n; ++i) total += cost(i, p[i]);
      // Both are sums of n ≤ 7 numbers in [0, 3]: equal to rounding.
      EXPECT_NEAR(total, best, kSumTolerance * 10.0) << "n = " << n << ", trial " << trial;
    }
  }
  EXPECT_TRUE(min_cost_assignment(Eigen::MatrixXd(0, 0)).empty());
  EXPECT_THROW(min_cost_assignment(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(2, 2);
  bad(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(min_cost_assignment(bad), std::invalid_argument);
}

// ---- Characteristic loci --------------------------------------------------------------------

// L(ω) = V(ω) diag(λ(ω)) V(ω)⁻¹ with a smooth, non-unitary V (columns 70-80° apart, condition
// number ~2): its eigenvalues are λ(ω), and its eigenvectors the columns of V.
struct Family {
  std::vector<double> omega;
  Matrices values;
  std::vector<std::vector<Complex>> truth;  // truth[b][k]
};

Eigen::MatrixXcd basis(double w) {
  Eigen::MatrixXcd v(3, 3);
  v << 1.0, 0.5 + 0.1 * w, 0.2 * kJ,  //
      0.1 * w * kJ, 0.9, 0.4,         //
      0.3, -0.2 + 0.05 * w, 1.0 + 0.1 * kJ;
  return v;
}

template <typename Eigenvalues>
Family make_family(const std::vector<double>& omega, Eigenvalues lambda) {
  Family f;
  f.omega = omega;
  f.truth.assign(3, std::vector<Complex>(omega.size()));
  for (std::size_t k = 0; k < omega.size(); ++k) {
    const Eigen::Vector3cd l = lambda(omega[k]);
    const Eigen::MatrixXcd v = basis(omega[k]);
    f.values.push_back(v * l.asDiagonal() * v.inverse());
    for (int b = 0; b < 3; ++b) f.truth[b][k] = l(b);
  }
  return f;
}

void expect_branches(const CharacteristicLoci& loci, const Family& f, double tolerance,
                     const std::string& what) {
  ASSERT_EQ(loci.branches.size(), f.truth.size()) << what;
  for (std::size_t b = 0; b < f.truth.size(); ++b) {
    for (std::size_t k = 0; k < f.omega.size(); ++k) {
      if (!loci.valid[k]) continue;
      EXPECT_LT(std::abs(loci.branches[b][k] - f.truth[b][k]), tolerance)
          << what << ": branch " << b << " at ω = " << f.omega[k];
    }
  }
}

// Branches numbered at the first frequency by ascending real part: the truth below is listed
// in that order at its first frequency.
TEST(MimoLoci, NearMissCrossingInRealPartIsNotSwapped) {
  // λ1 = ω + 0.05j and λ2 = 2 − ω − 0.05j pass each other at ω = 1 (0.1 apart); λ0 stays away.
  const Family f = make_family(linear_grid(0.0, 2.0, 41), [](double w) {
    return Eigen::Vector3cd(Complex(-3.0, 1.0 + w), w + 0.05 * kJ, 2.0 - w - 0.05 * kJ);
  });
  const CharacteristicLoci loci = track_characteristic_loci(f.omega, f.values);
  EXPECT_EQ(loci.size, 3);
  expect_branches(loci, f, kEigenTolerance, "tracked");
  // Ordering by real part, as a naive tracker would, swaps λ1 and λ2 past ω = 1: the test above
  // would catch that.
  const std::size_t k = 30;  // ω = 1.5
  std::vector<double> real_parts;
  for (int b = 0; b < 3; ++b) real_parts.push_back(f.truth[b][k].real());
  EXPECT_FALSE(std::is_sorted(real_parts.begin(), real_parts.end()));
}

TEST(MimoLoci, ExactCrossingIsFollowedThroughByPrediction) {
  const auto lambda = [](double w) {
    return Eigen::Vector3cd(w, Complex(1.0, 0.5) + 0.1 * w, 2.0 - w);
  };
  // The first grid has a point at the crossing itself (L = V diag(1, 1, ·) V⁻¹ there), the
  // second straddles it.
  for (const std::vector<double>& grid :
       {linear_grid(0.0, 2.0, 41), linear_grid(0.025, 1.975, 40)}) {
    const Family f = make_family(grid, lambda);
    // At the exact crossing the two eigenvalues of the (rounded) matrix are only as accurate as
    // the eigenvalues of a double eigenvalue with distinct eigenvectors: a few ε·κ(V).
    expect_branches(track_characteristic_loci(f.omega, f.values), f, kEigenTolerance, "default");
  }
  const Family f = make_family(linear_grid(0.025, 1.975, 40), lambda);
  // Without prediction, nearest eigenvalues bounce off the crossing (the old λ0 = 0.975 is
  // closest to the new λ2 = 0.975) ...
  LociTrackingOptions nearest;
  nearest.predict = false;
  nearest.eigenvector_weight = 0.0;
  const CharacteristicLoci bounced = track_characteristic_loci(f.omega, f.values, nearest);
  EXPECT_NEAR(bounced.branches[0].back().real(), f.truth[2].back().real(), kEigenTolerance);
  // ... unless the eigenvectors outweigh the eigenvalue distance: columns 0 and 2 of V are ~72°
  // apart (|cos| ≈ 0.31), so with step s = 0.05 a wrong match costs 2·w·s·0.69 ≈ 0.69 for w = 10
  // against the correct match's eigenvalue distance 2s = 0.1.
  LociTrackingOptions vectors;
  vectors.predict = false;
  vectors.eigenvector_weight = 10.0;
  expect_branches(track_characteristic_loci(f.omega, f.values, vectors), f, kEigenTolerance,
                  "eigenvectors");
}

TEST(MimoLoci, EigenvaluesAreInvariantUnderDiagonalScaling) {
  const Family f = make_family(linear_grid(0.0, 2.0, 41), [](double w) {
    return Eigen::Vector3cd(Complex(-3.0, 1.0 + w), w + 0.05 * kJ, 2.0 - w - 0.05 * kJ);
  });
  const Eigen::Vector3d d(1.0, 3.0, 0.5);
  Matrices scaled;
  for (const auto& l : f.values)
    scaled.push_back(d.asDiagonal() * l * d.cwiseInverse().asDiagonal());
  const CharacteristicLoci a = track_characteristic_loci(f.omega, f.values);
  const CharacteristicLoci b = track_characteristic_loci(f.omega, scaled);
  for (int branch = 0; branch < 3; ++branch) {
    for (std::size_t k = 0; k < f.omega.size(); ++k) {
      // Scaling by d spread 6 changes the eigenvalue condition by at most 6²: still 1e-12.
      EXPECT_LT(std::abs(a.branches[branch][k] - b.branches[branch][k]), kEigenTolerance);
    }
  }
}

TEST(MimoLoci, EmptyMatricesMarkInvalidFrequenciesAndTrackingContinues) {
  Family f = make_family(linear_grid(0.0, 2.0, 41), [](double w) {
    return Eigen::Vector3cd(Complex(-3.0, 1.0 + w), w + 0.05 * kJ, 2.0 - w - 0.05 * kJ);
  });
  for (std::size_t k : {0u, 10u, 11u, 25u}) f.values[k].resize(0, 0);
  const CharacteristicLoci loci = track_characteristic_loci(f.omega, f.values);
  for (std::size_t k = 0; k < f.omega.size(); ++k) {
    const bool expected = !(k == 0 || k == 10 || k == 11 || k == 25);
    EXPECT_EQ(loci.valid[k], expected) << k;
    for (int b = 0; b < 3; ++b) {
      EXPECT_TRUE(std::isfinite(loci.branches[b][k].real()) &&
                  std::isfinite(loci.branches[b][k].imag()));
      if (!expected) {
        EXPECT_EQ(loci.branches[b][k], Complex(0.0));
      }
    }
  }
  // Numbering starts at the first valid frequency, ω = 0.05, where the order is unchanged.
  expect_branches(loci, f, kEigenTolerance, "with gaps");

  const Matrices none(3);
  const CharacteristicLoci empty =
      track_characteristic_loci(std::vector<double>{1.0, 2.0, 3.0}, none);
  EXPECT_EQ(empty.size, 0);
  EXPECT_TRUE(empty.branches.empty());
  EXPECT_EQ(empty.valid, std::vector<bool>(3, false));
}

TEST(MimoLoci, RejectsInconsistentInput) {
  const std::vector<double> w{1.0, 2.0};
  const Matrices two(2, Eigen::MatrixXcd::Identity(2, 2));
  EXPECT_THROW(track_characteristic_loci(std::vector<double>{1.0}, two), std::invalid_argument);
  EXPECT_THROW(track_characteristic_loci(std::vector<double>{2.0, 1.0}, two),
               std::invalid_argument);
  EXPECT_THROW(track_characteristic_loci(std::vector<double>{1.0, 1.0}, two),
               std::invalid_argument);
  Matrices mixed = two;
  mixed[1] = Eigen::MatrixXcd::Identity(3, 3);
  EXPECT_THROW(track_characteristic_loci(w, mixed), std::invalid_argument);
  Matrices rectangular = two;
  rectangular[0] = Eigen::MatrixXcd::Zero(2, 3);
  EXPECT_THROW(track_characteristic_loci(w, rectangular), std::invalid_argument);
  LociTrackingOptions negative;
  negative.eigenvector_weight = -1.0;
  EXPECT_THROW(track_characteristic_loci(w, two, negative), std::invalid_argument);
  Matrices nan = two;
  nan[1](0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(track_characteristic_loci(w, nan), std::invalid_argument);
  try {
    track_characteristic_loci(w, mixed);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("values[1] is 3×3 but values[0] is 2×2"),
              std::string::npos)
        << e.what();
  }
}

// ---- Gershgorin bands -----------------------------------------------------------------------

TEST(MimoGershgorin, HandComputedDiscsAndRatios) {
  Eigen::MatrixXcd l(3, 3);
  l << 1.0 + kJ, 2.0, -kJ,  //
      0.5, -2.0, 3.0,       //
      1.0, 1.0, 4.0 * kJ;
  const GershgorinBands b = gershgorin_bands(l);
  EXPECT_EQ(b.centre, l.diagonal());
  const Eigen::Vector3d rows(3.0, 3.5, 2.0), columns(1.5, 3.0, 4.0);
  EXPECT_LT((b.row_radius - rows).norm(), kSumTolerance);
  EXPECT_LT((b.column_radius - columns).norm(), kSumTolerance);
  // Against the origin: |l_ii| = √2, 2, 4; against −1: |1 + l_ii| = √5, 1, √17.
  EXPECT_NEAR(b.row_ratio_origin, 3.0 / std::sqrt(2.0), kSumTolerance);
  EXPECT_NEAR(b.column_ratio_origin, 1.5, kSumTolerance);
  EXPECT_NEAR(b.row_ratio_critical, 3.5, kSumTolerance);
  EXPECT_NEAR(b.column_ratio_critical, 3.0, kSumTolerance);
}

TEST(MimoGershgorin, DiagonalLoopHasZeroBands) {
  const Eigen::Vector3cd diag(2.0 + kJ, -0.5, 3.0 * kJ);
  const GershgorinBands b = gershgorin_bands(Eigen::MatrixXcd(diag.asDiagonal()));
  EXPECT_EQ(b.row_radius, Eigen::Vector3d::Zero());
  EXPECT_EQ(b.column_radius, Eigen::Vector3d::Zero());
  EXPECT_EQ(b.row_ratio_origin, 0.0);
  EXPECT_EQ(b.row_ratio_critical, 0.0);
  EXPECT_EQ(b.column_ratio_critical, 0.0);
  // A centre on −1 makes the ratio against −1 unbounded.
  Eigen::MatrixXcd at_critical = diag.asDiagonal();
  at_critical(1, 1) = -1.0;
  EXPECT_TRUE(std::isinf(gershgorin_bands(at_critical).row_ratio_critical));
  EXPECT_EQ(gershgorin_bands(at_critical).row_ratio_origin, 0.0);
}

TEST(MimoGershgorin, ScaledBandsAreTheBandsOfTheScaledMatrix) {
  std::mt19937 gen(11);
  const Eigen::MatrixXcd l = testing::random_complex_matrix(gen, 4);
  const Eigen::Vector4d d(1.0, 0.2, 5.0, 1.7);
  const Eigen::MatrixXcd scaled = d.asDiagonal() * l * d.cwiseInverse().asDiagonal();
  const GershgorinBands a = gershgorin_bands(l, d);
  const GershgorinBands b = gershgorin_bands(scaled);
  EXPECT_LT((a.centre - b.centre).norm(), kSumTolerance * 10.0);
  // Entries up to 25× the unscaled ones: 1e-13 absolute on sums of three.
  EXPECT_LT((a.row_radius - b.row_radius).norm(), 1e-13);
  EXPECT_LT((a.column_radius - b.column_radius).norm(), 1e-13);
  EXPECT_EQ(gershgorin_bands(l, Eigen::Vector4d::Ones()).row_radius,
            gershgorin_bands(l).row_radius);
}

TEST(MimoGershgorin, CriticalRatioBelowOneIffEveryDiscExcludesMinusOne) {
  std::mt19937 gen(5);
  int excluded = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::MatrixXcd l = 0.3 * testing::random_complex_matrix(gen, 3);
    l.diagonal() *= 8.0;
    const GershgorinBands b = gershgorin_bands(l);
    bool rows_exclude = true, columns_exclude = true;
    for (int i = 0; i < 3; ++i) {
      const double distance = std::abs(Complex(-1.0) - l(i, i));
      rows_exclude = rows_exclude && distance > b.row_radius(i);
      columns_exclude = columns_exclude && distance > b.column_radius(i);
    }
    EXPECT_EQ(b.row_ratio_critical < 1.0, rows_exclude);
    EXPECT_EQ(b.column_ratio_critical < 1.0, columns_exclude);
    excluded += rows_exclude ? 1 : 0;
  }
  // Both outcomes occur, so the test distinguishes something.
  EXPECT_GT(excluded, 10);
  EXPECT_LT(excluded, 190);
}

TEST(MimoGershgorin, RejectsBadInput) {
  EXPECT_THROW(gershgorin_bands(Eigen::MatrixXcd(0, 0)), std::invalid_argument);
  EXPECT_THROW(gershgorin_bands(Eigen::MatrixXcd::Zero(2, 3)), std::invalid_argument);
  const Eigen::MatrixXcd l = Eigen::MatrixXcd::Identity(2, 2);
  EXPECT_THROW(gershgorin_bands(l, Eigen::Vector3d::Ones()), std::invalid_argument);
  EXPECT_THROW(gershgorin_bands(l, Eigen::Vector2d(1.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(gershgorin_bands(l, Eigen::Vector2d(1.0, -2.0)), std::invalid_argument);
}

// ---- Optimal dominance scaling --------------------------------------------------------------

TEST(MimoDominanceScaling, TwoByTwoHasPerronRootSqrtAbAndAgreesWithBruteForce) {
  const double a = 3.0, b = 0.12;
  // |l_ii| = 2 and 0.5: Z = [[0, a], [b, 0]] against the origin.
  Eigen::MatrixXcd l(2, 2);
  l << 2.0 * kJ, 2.0 * a * std::exp(0.3 * kJ), -0.5 * b, 0.5;
  const DominanceScaling s =
      optimal_dominance_scaling(l, DominanceReference::kOrigin, DominanceSide::kRows);
  EXPECT_EQ(s.status, DominanceScaling::Status::kPerronVector);
  EXPECT_NEAR(s.perron_root, std::sqrt(a * b), kEigenTolerance);
  EXPECT_NEAR(s.achieved_ratio, std::sqrt(a * b), kEigenTolerance);
  EXPECT_EQ(s.d(0), 1.0);
  EXPECT_NEAR(s.d(1), std::sqrt(a / b), kEigenTolerance * std::sqrt(a / b));

  // Brute force over t = d1/d0 on a log grid of 200001 points over [1e-3, 1e3]: the objective
  // max(a/t, b·t) is V-shaped in log t with slopes ±ρ, so the grid minimum exceeds ρ by at most
  // ρ·(half a grid step ≈ 3.5e-5); 1e-4 relative covers it.
  double best = std::numeric_limits<double>::infinity(), best_t = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const double t = std::pow(10.0, -3.0 + 6.0 * i / 200000.0);
    const double value = largest_ratio(l, Eigen::Vector2d(1.0, t), false, true);
    if (value < best) {
      best = value;
      best_t = t;
    }
  }
  EXPECT_GE(best, s.perron_root * (1.0 - 1e-14));  // ρ is a lower bound for every D
  EXPECT_NEAR(best / s.perron_root, 1.0, 1e-4);
  EXPECT_NEAR(best_t / s.d(1), 1.0, 1e-4);

  // Columns, against the origin, by hand: the column ratios are t·|l_10|/|l_00| = t·b/4 and
  // |l_01|/(t·|l_11|) = 4a/t, equal at t = 4·√(a/b), with the same root √(ab).
  const DominanceScaling c =
      optimal_dominance_scaling(l, DominanceReference::kOrigin, DominanceSide::kColumns);
  EXPECT_NEAR(c.perron_root, std::sqrt(a * b), kEigenTolerance);
  EXPECT_NEAR(c.d(1), 4.0 * std::sqrt(a / b), kEigenTolerance * 4.0 * std::sqrt(a / b));
  EXPECT_NEAR(largest_ratio(l, c.d, false, false), std::sqrt(a * b), kEigenTolerance);
}

TEST(MimoDominanceScaling, ExtremeRatiosNeitherOverflowNorUnderflow) {
  // Z = [[0, a], [b, 0]] with a·b near the ends of the double range: ρ = √(ab) exactly.
  for (const double a : {1e300, 1e-300}) {
    const double b = a * 4.0;
    Eigen::MatrixXcd l(2, 2);
    l << 1.0, a, b, 1.0;
    const DominanceScaling s =
        optimal_dominance_scaling(l, DominanceReference::kOrigin, DominanceSide::kRows);
    EXPECT_EQ(s.status, DominanceScaling::Status::kPerronVector);
    EXPECT_NEAR(s.perron_root / (2.0 * a), 1.0, kEigenTolerance);
    EXPECT_NEAR(s.achieved_ratio / (2.0 * a), 1.0, kEigenTolerance);
    EXPECT_NEAR(s.d(1), 0.5, kEigenTolerance);
  }
}

TEST(MimoDominanceScaling, CriticalPointUsesOnePlusTheDiagonal) {
  const double a = 0.4, b = 0.9;
  // |1 + l_ii| = 2 and 3.
  Eigen::MatrixXcd l(2, 2);
  l << 1.0, 2.0 * a * kJ, 3.0 * b, 2.0;
  const DominanceScaling s =
      optimal_dominance_scaling(l, DominanceReference::kCriticalPoint, DominanceSide::kRows);
  EXPECT_NEAR(s.perron_root, std::sqrt(a * b), kEigenTolerance);
  EXPECT_NEAR(s.d(1), std::sqrt(a / b), kEigenTolerance);
  // The unscaled rows give max(0.8/2, 2.7/3) = 0.9; the optimal D thins them to ρ = 0.6.
  const GershgorinBands scaled = gershgorin_bands(l, s.d);
  EXPECT_NEAR(scaled.row_ratio_critical, std::sqrt(a * b), kEigenTolerance);
  EXPECT_NEAR(gershgorin_bands(l).row_ratio_critical, 0.9, kSumTolerance);
}

TEST(MimoDominanceScaling, DenseMatrixAttainsThePerronRootInEveryRowAndColumn) {
  std::mt19937 gen(3);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::MatrixXcd l = testing::random_complex_matrix(gen, 4);
    l.diagonal() *= 3.0;
    for (const bool critical : {false, true}) {
      const DominanceReference ref =
          critical ? DominanceReference::kCriticalPoint : DominanceReference::kOrigin;
      const DominanceScaling rows = optimal_dominance_scaling(l, ref, DominanceSide::kRows);
      const DominanceScaling cols = optimal_dominance_scaling(l, ref, DominanceSide::kColumns);
      ASSERT_EQ(rows.status, DominanceScaling::Status::kPerronVector);
      ASSERT_EQ(cols.status, DominanceScaling::Status::kPerronVector);
      const double rho = power_perron_root(z_matrix(l, critical));
      EXPECT_NEAR(rows.perron_root / rho, 1.0, kEigenTolerance);
      EXPECT_NEAR(cols.perron_root / rho, 1.0, kEigenTolerance);
      EXPECT_NEAR(rows.achieved_ratio / rho, 1.0, kEigenTolerance);
      EXPECT_NEAR(cols.achieved_ratio / rho, 1.0, kEigenTolerance);
      // The certificate of optimality: every ratio of D L D⁻¹ equals ρ (no row can be thinned
      // without thickening another, since ρ ≤ the largest row sum of every D Z D⁻¹).
      const GershgorinBands rb = gershgorin_bands(l, rows.d);
      const GershgorinBands cb = gershgorin_bands(l, cols.d);
      for (int i = 0; i < 4; ++i) {
        const double c = std::abs(critical ? 1.0 + l(i, i) : l(i, i));
        EXPECT_NEAR(rb.row_radius(i) / c / rho, 1.0, kEigenTolerance);
        EXPECT_NEAR(cb.column_radius(i) / c / rho, 1.0, kEigenTolerance);
      }
      EXPECT_GT(rows.d.minCoeff(), 0.0);
      EXPECT_EQ(rows.d(0), 1.0);
      // No random D does better.
      std::uniform_real_distribution<double> log_d(-2.0, 2.0);
      for (int sample = 0; sample < 2000; ++sample) {
        Eigen::Vector4d d;
        for (int i = 0; i < 4; ++i) d(i) = std::pow(10.0, log_d(gen));
        EXPECT_GE(largest_ratio(l, d, critical, true), rho * (1.0 - 1e-13));
        EXPECT_GE(largest_ratio(l, d, critical, false), rho * (1.0 - 1e-13));
      }
    }
  }
}

TEST(MimoDominanceScaling, ThreeByThreeAgreesWithGridSearch) {
  std::mt19937 gen(17);
  Eigen::MatrixXcd l = testing::random_complex_matrix(gen, 3);
  l.diagonal() *= 2.0;
  const DominanceScaling s =
      optimal_dominance_scaling(l, DominanceReference::kOrigin, DominanceSide::kRows);
  // Two-stage grid over (log d1, log d2) with d0 = 1: 201² points over [-2, 2]², then 201² over
  // ±2 coarse cells around the best. The objective is Lipschitz in log d with constant ≤ 2ρ, so
  // the fine grid (step 2e-4) lands within ~4e-4·ρ of the minimum; 1e-3 relative.
  double best = std::numeric_limits<double>::infinity();
  double c1 = 0.0, c2 = 0.0;
  for (const double half_width : {2.0, 0.04}) {
    const double o1 = c1, o2 = c2;
    for (int i = 0; i <= 200; ++i) {
      for (int j = 0; j <= 200; ++j) {
        const double x1 = o1 - half_width + 2.0 * half_width * i / 200.0;
        const double x2 = o2 - half_width + 2.0 * half_width * j / 200.0;
        const double v =
            largest_ratio(l, Eigen::Vector3d(1.0, std::exp(x1), std::exp(x2)), false, true);
        if (v < best) {
          best = v;
          c1 = x1;
          c2 = x2;
        }
      }
    }
  }
  EXPECT_GE(best, s.perron_root * (1.0 - 1e-13));
  EXPECT_NEAR(best / s.perron_root, 1.0, 1e-3);
  EXPECT_NEAR(std::log(s.d(1)), c1, 0.05);
  EXPECT_NEAR(std::log(s.d(2)), c2, 0.05);
}

TEST(MimoDominanceScaling, DiagonalLoopNeedsNoScaling) {
  const Eigen::Vector3cd diag(2.0 + kJ, -0.5, 3.0 * kJ);
  const Eigen::MatrixXcd l = diag.asDiagonal();
  for (const auto ref : {DominanceReference::kOrigin, DominanceReference::kCriticalPoint}) {
    for (const auto side : {DominanceSide::kRows, DominanceSide::kColumns}) {
      const DominanceScaling s = optimal_dominance_scaling(l, ref, side);
      // Z = 0 is reducible; the perturbed Z is φ(J − I), whose Perron vector is all ones.
      EXPECT_EQ(s.status, DominanceScaling::Status::kPerturbed);
      EXPECT_EQ(s.perron_root, 0.0);
      EXPECT_EQ(s.achieved_ratio, 0.0);
      EXPECT_LT((s.d - Eigen::Vector3d::Ones()).norm(), kEigenTolerance);
    }
  }
  const DominanceScaling one = optimal_dominance_scaling(
      Eigen::MatrixXcd::Constant(1, 1, 2.0), DominanceReference::kOrigin, DominanceSide::kRows);
  EXPECT_EQ(one.status, DominanceScaling::Status::kPerronVector);
  EXPECT_EQ(one.perron_root, 0.0);
  EXPECT_EQ(one.d, Eigen::VectorXd::Ones(1));
}

TEST(MimoDominanceScaling, ReducibleZGivesTheInfimumAndABoundedApproximation) {
  // Upper triangular L: Z is strictly upper triangular, nilpotent, ρ(Z) = 0, not attained by
  // any finite D (the off-diagonal entries can be shrunk but never removed).
  Eigen::MatrixXcd l(3, 3);
  l << 2.0, 1.0, -0.5 * kJ,  //
      0.0, 1.0 + kJ, 3.0,    //
      0.0, 0.0, -4.0;
  const DominanceScalingOptions options;
  const DominanceScaling s =
      optimal_dominance_scaling(l, DominanceReference::kOrigin, DominanceSide::kRows, options);
  EXPECT_EQ(s.status, DominanceScaling::Status::kPerturbed);
  EXPECT_EQ(s.perron_root, 0.0);
  EXPECT_GT(s.d.minCoeff(), 0.0);
  EXPECT_NEAR(s.achieved_ratio, largest_ratio(l, s.d, false, true), kSumTolerance);
  // Z ≤ Z_φ entrywise, so the achieved ratio is at most ρ(Z_φ), computed here independently as
  // the largest root of det(λI − Z_φ) by bisection (every term of that 3×3 determinant is a
  // product of small numbers, so it is evaluated to a few ε relative and its root to ~1e-15; the
  // power method would crawl, the other eigenvalues being ρ(Z_φ) times the cube roots of one).
  // For this Z, ρ(Z_φ) ≈ (φ·max Z·z_01·z_12)^(1/3) ≈ 6e-4: the bands are thin indeed.
  Eigen::MatrixXd zp = z_matrix(l, false);
  const double shift = options.reducible_floor * zp.maxCoeff();
  zp += shift * (Eigen::MatrixXd::Ones(3, 3) - Eigen::MatrixXd::Identity(3, 3));
  const auto p = [&](double x) {
    return (x * Eigen::Matrix3d::Identity() - Eigen::Matrix3d(zp)).determinant();
  };
  double lo = 0.0, hi = zp.rowwise().sum().maxCoeff();
  ASSERT_LT(p(lo), 0.0);
  ASSERT_GT(p(hi), 0.0);
  for (int it = 0; it < 200; ++it) (p(0.5 * (lo + hi)) < 0.0 ? lo : hi) = 0.5 * (lo + hi);
  const double rho_p = hi;
  EXPECT_LE(s.achieved_ratio, rho_p * (1.0 + 1e-9));
  // And not much less: the Perron vector x of Z_φ falls steeply (x_2 ≪ x_1 ≪ x_0), so row 0,
  // whose perturbation terms φ'·x_j/x_0 are negligible, keeps almost all of ρ(Z_φ).
  EXPECT_GT(s.achieved_ratio, 0.5 * rho_p);
  EXPECT_LT(s.achieved_ratio, 1e-3);

  // Block triangular with an irreducible 2×2 block: ρ(Z) is the block's √(ab), exactly.
  Eigen::MatrixXcd m(3, 3);
  m << 1.0, 0.0, 0.7,  //
      0.0, 2.0, 0.0,   //
      0.05, 0.0, 1.0;
  m(1, 0) = 0.3;
  const DominanceScaling t =
      optimal_dominance_scaling(m, DominanceReference::kOrigin, DominanceSide::kRows);
  EXPECT_EQ(t.status, DominanceScaling::Status::kPerturbed);
  EXPECT_NEAR(t.perron_root, std::sqrt(0.7 * 0.05), kEigenTolerance);
  EXPECT_GE(t.achieved_ratio, t.perron_root * (1.0 - 1e-13));
  EXPECT_LT(t.achieved_ratio, t.perron_root * 1.01);
}

TEST(MimoDominanceScaling, CentreOnThePointIsUnbounded) {
  Eigen::MatrixXcd l(2, 2);
  l << -1.0, 0.3, 0.2, 0.0;
  const DominanceScaling origin =
      optimal_dominance_scaling(l, DominanceReference::kOrigin, DominanceSide::kRows);
  const DominanceScaling critical =
      optimal_dominance_scaling(l, DominanceReference::kCriticalPoint, DominanceSide::kColumns);
  for (const DominanceScaling& s : {origin, critical}) {
    EXPECT_EQ(s.status, DominanceScaling::Status::kUnbounded);
    EXPECT_TRUE(std::isinf(s.perron_root));
    EXPECT_TRUE(std::isinf(s.achieved_ratio));
    EXPECT_EQ(s.d, Eigen::Vector2d::Ones());
  }
  DominanceScalingOptions bad;
  bad.reducible_floor = 0.0;
  EXPECT_THROW(optimal_dominance_scaling(Eigen::MatrixXcd::Identity(2, 2),
                                         DominanceReference::kOrigin, DominanceSide::kRows, bad),
               std::invalid_argument);
  EXPECT_THROW(optimal_dominance_scaling(Eigen::MatrixXcd::Zero(2, 3), DominanceReference::kOrigin,
                                         DominanceSide::kRows),
               std::invalid_argument);
}

// ---- Principal gains and phases -------------------------------------------------------------

TEST(MimoPrincipal, NormalMatrixHasGainsAndPhasesOfItsEigenvalues) {
  std::mt19937 gen(23);
  const Eigen::MatrixXcd q = testing::random_unitary_matrix(gen, 4);
  const std::vector<Complex> lambda{std::polar(2.0, 0.3), std::polar(0.5, -2.0),
                                    std::polar(1.5, 3.0), std::polar(0.8, -0.7)};
  Eigen::Vector4cd diag;
  for (int i = 0; i < 4; ++i) diag(i) = lambda[i];
  const Eigen::MatrixXcd l = q * diag.asDiagonal() * q.adjoint();
  const PrincipalGainsPhases p = principal_gains_phases(l);
  std::vector<double> gains, phases;
  for (const Complex& z : lambda) {
    gains.push_back(std::abs(z));
    phases.push_back(std::arg(z));
  }
  std::sort(gains.rbegin(), gains.rend());
  std::sort(phases.begin(), phases.end());
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(p.gains(i), gains[i], kEigenTolerance);
    // The polar factor of L (σ_min = 0.5) is accurate to ~ε/σ_min: 1e-12 on its eigenvalues.
    EXPECT_NEAR(p.phases_rad(i), phases[i], kEigenTolerance);
  }
  const NormalityMeasures n = normality_measures(l);
  // The Schur form of a normal matrix is diagonal up to rounding, O(ε‖L‖_F): 1e-13 relative.
  EXPECT_LT(n.henrici_departure, 1e-13);
  EXPECT_LT(n.commutator, 1e-13);
}

TEST(MimoPrincipal, GeneralMatrixAgreesWithPolarDecompositionFromLhL) {
  std::mt19937 gen(29);
  const Eigen::MatrixXcd l =
      testing::random_complex_matrix(gen, 3) + 2.0 * Eigen::MatrixXcd::Identity(3, 3);
  // H = (LᴴL)^(1/2) by a Hermitian eigendecomposition, U = L H⁻¹: an independent polar factor.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eig(l.adjoint() * l);
  const Eigen::VectorXd sigma = eig.eigenvalues().cwiseSqrt();
  const Eigen::MatrixXcd h_inv =
      eig.eigenvectors() * sigma.cwiseInverse().asDiagonal() * eig.eigenvectors().adjoint();
  const Eigen::MatrixXcd u = l * h_inv;
  ASSERT_LT((u.adjoint() * u - Eigen::MatrixXcd::Identity(3, 3)).norm(), 1e-10);
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> ue(u);
  std::vector<double> phases;
  for (int i = 0; i < 3; ++i) phases.push_back(std::arg(ue.eigenvalues()(i)));
  std::sort(phases.begin(), phases.end());
  const PrincipalGainsPhases p = principal_gains_phases(l);
  const double cond = sigma.maxCoeff() / sigma.minCoeff();
  for (int i = 0; i < 3; ++i) {
    // Squaring L in LᴴL costs a factor κ(L) in relative accuracy of the small gains and of U:
    // 1e-12·κ² bounds both comfortably (κ ≈ 4 here).
    EXPECT_NEAR(p.gains(i), sigma(2 - i), 1e-12 * cond * cond * sigma.maxCoeff());
    EXPECT_NEAR(p.phases_rad(i), phases[i], 1e-12 * cond * cond);
  }
}

TEST(MimoPrincipal, UnwrappingFollowsPhasesPastPlusMinusPi) {
  std::mt19937 gen(31);
  const Eigen::MatrixXcd q = testing::random_unitary_matrix(gen, 3);
  const std::vector<double> grid = linear_grid(0.0, 3.0, 301);
  // Same rate: the true phases (sorted, spread 1.2 < 2π) are the unwrapped answer exactly.
  {
    std::vector<Eigen::VectorXd> phases;
    for (double w : grid) {
      const Eigen::Vector3cd d(std::polar(1.0, 3.0 * w - 0.2), std::polar(2.0, 3.0 * w + 1.0),
                               std::polar(0.5, 3.0 * w + 0.4));
      phases.push_back(principal_gains_phases(q * d.asDiagonal() * q.adjoint()).phases_rad);
    }
    const std::vector<Eigen::VectorXd> unwrapped = unwrap_principal_phases(phases);
    for (std::size_t k = 0; k < grid.size(); ++k) {
      const Eigen::Vector3d expected(3.0 * grid[k] - 0.2, 3.0 * grid[k] + 0.4, 3.0 * grid[k] + 1.0);
      // Phases of a unitary-diagonalizable matrix to ~1e-15, unwrapping adds exact 2π multiples
      // (rounded): 1e-12.
      EXPECT_LT((unwrapped[k] - expected).cwiseAbs().maxCoeff(), kEigenTolerance) << grid[k];
    }
  }
  // Opposite rates: θ2 crosses θ0 at ω = 0.175 and θ1 passes π at ω ≈ 0.71; the spread, up to
  // θ1 − θ2 = 4ω + 0.5 ≤ 5.3 on [0, 1.2], stays below 2π. The sets stay ascending, continuous,
  // and equal to the true phases modulo 2π.
  {
    const std::vector<double> grid2 = linear_grid(0.0, 1.2, 121);
    std::vector<Eigen::VectorXd> phases;
    std::vector<std::vector<double>> truth;
    for (double w : grid2) {
      const std::vector<double> t{3.0 * w - 0.2, 3.0 * w + 1.0, -w + 0.5};
      const Eigen::Vector3cd d(std::polar(1.0, t[0]), std::polar(2.0, t[1]), std::polar(0.5, t[2]));
      phases.push_back(principal_gains_phases(q * d.asDiagonal() * q.adjoint()).phases_rad);
      truth.push_back(t);
    }
    phases[50].resize(0);  // an invalid frequency is passed through
    const std::vector<Eigen::VectorXd> unwrapped = unwrap_principal_phases(phases);
    EXPECT_EQ(unwrapped[50].size(), 0);
    EXPECT_GT(unwrapped.back().maxCoeff(), kPi);  // past π, not wrapped back
    const Eigen::VectorXd* previous = nullptr;
    for (std::size_t k = 0; k < grid2.size(); ++k) {
      if (k == 50) continue;
      const Eigen::VectorXd& u = unwrapped[k];
      EXPECT_TRUE(std::is_sorted(u.begin(), u.end()));
      EXPECT_LT(u.maxCoeff() - u.minCoeff(), 2.0 * kPi);
      std::vector<double> wrapped_u, wrapped_t;
      for (int i = 0; i < 3; ++i) {
        wrapped_u.push_back(std::remainder(u(i), 2.0 * kPi));
        wrapped_t.push_back(std::remainder(truth[k][i], 2.0 * kPi));
      }
      std::sort(wrapped_u.begin(), wrapped_u.end());
      std::sort(wrapped_t.begin(), wrapped_t.end());
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(wrapped_u[i], wrapped_t[i], kEigenTolerance);
      // The fastest phase moves 3 rad/(rad/s) · 0.01 rad/s = 0.03 rad per step (0.06 across
      // the gap): any 2π slip would show.
      if (previous != nullptr) {
        EXPECT_LT((u - *previous).cwiseAbs().maxCoeff(), 0.061) << k;
      }
      previous = &u;
    }
  }
  std::vector<Eigen::VectorXd> mismatched{Eigen::Vector2d(0.0, 1.0), Eigen::Vector3d::Zero()};
  EXPECT_THROW(unwrap_principal_phases(mismatched), std::invalid_argument);
}

// ---- Normality ------------------------------------------------------------------------------

TEST(MimoNormality, JordanBlockHasClosedFormDeparture) {
  std::mt19937 gen(37);
  const Complex lambda(0.7, -0.4);
  for (const double c : {1.0, 0.01, 30.0}) {
    Eigen::MatrixXcd j(2, 2);
    j << lambda, c, 0.0, lambda;
    const double l2 = std::norm(lambda);
    // ‖J‖_F² = 2|λ|² + c², Σ|λ_i|² = 2|λ|²; JᴴJ − JJᴴ = c²·diag(−1, 1).
    const double departure = c / std::sqrt(2.0 * l2 + c * c);
    const double commutator = std::sqrt(2.0) * c * c / (2.0 * l2 + c * c);
    // Unitary similarity leaves both unchanged.
    const Eigen::MatrixXcd q = testing::random_unitary_matrix(gen, 2);
    for (const Eigen::MatrixXcd& m : {j, Eigen::MatrixXcd(q * j * q.adjoint())}) {
      const NormalityMeasures n = normality_measures(m);
      // The departure comes from the Schur form's off-diagonal, accurate to a few ε relative:
      // 1e-13 relative. The commutator is a difference of products of size ‖L‖_F², rounded at
      // ~ε‖L‖_F², so ~1e-16 absolute in the normalized measure (relative 1e-12 for c = 0.01):
      // 1e-15 absolute plus 1e-13 relative.
      EXPECT_NEAR(n.henrici_departure, departure, 1e-13 * departure) << c;
      EXPECT_NEAR(n.commutator, commutator, 1e-15 + 1e-13 * commutator) << c;
    }
    // Scale invariance, also where ‖L‖_F² would overflow.
    const NormalityMeasures huge = normality_measures(1e200 * j);
    EXPECT_NEAR(huge.henrici_departure, departure, 1e-13 * departure);
    EXPECT_NEAR(huge.commutator, commutator, 1e-15 + 1e-13 * commutator);
  }
  const NormalityMeasures zero = normality_measures(Eigen::MatrixXcd::Zero(3, 3));
  EXPECT_EQ(zero.henrici_departure, 0.0);
  EXPECT_EQ(zero.commutator, 0.0);
  EXPECT_THROW(normality_measures(Eigen::MatrixXcd(0, 0)), std::invalid_argument);
}

// ---- Sensitivities --------------------------------------------------------------------------

TEST(MimoSensitivity, SPlusTIsIdentityAndSMatchesTheInverse) {
  std::mt19937 gen(41);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::MatrixXcd l = testing::random_complex_matrix(gen, 3);
    const LoopSensitivities s = loop_sensitivities(l);
    ASSERT_EQ(s.status, LoopSensitivities::Status::kOk);
    const Eigen::MatrixXcd id = Eigen::MatrixXcd::Identity(3, 3);
    const Eigen::MatrixXcd inverse = (id + l).fullPivLu().inverse();
    const double kappa = (id + l).norm() * inverse.norm();
    // Both inverses are backward stable: they agree to ~ε·κ(I + L)·‖S‖; 1e-13 leaves ~100.
    EXPECT_LT((s.sensitivity - inverse).norm(), 1e-13 * kappa * inverse.norm());
    EXPECT_LT((s.sensitivity + s.complementary - id).norm(), 1e-13 * kappa);
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXcd>(inverse).singularValues();
    EXPECT_LT((s.sensitivity_singular_values - sv).norm(), 1e-13 * kappa * sv(0));
    const Eigen::VectorXd tv =
        Eigen::JacobiSVD<Eigen::MatrixXcd>(Eigen::MatrixXcd(l * inverse)).singularValues();
    EXPECT_LT((s.complementary_singular_values - tv).norm(), 1e-13 * kappa * tv(0));
    EXPECT_EQ(s.max_sensitivity, s.sensitivity_singular_values(0));
    EXPECT_EQ(s.max_complementary, s.complementary_singular_values(0));
    EXPECT_NEAR(s.min_return_difference * s.max_sensitivity, 1.0, kSumTolerance);
    EXPECT_EQ(s.channel_sensitivity, s.sensitivity.diagonal());
  }
}

TEST(MimoSensitivity, DiagonalLoopHasScalarChannelSensitivities) {
  const Eigen::Vector3cd diag(2.0 + kJ, -0.5, 3.0 * kJ);
  const LoopSensitivities s = loop_sensitivities(Eigen::MatrixXcd(diag.asDiagonal()));
  std::vector<double> magnitudes;
  for (int i = 0; i < 3; ++i) {
    const Complex expected = 1.0 / (1.0 + diag(i));
    // One division's rounding, a few ε relative.
    EXPECT_LT(std::abs(s.channel_sensitivity(i) - expected), kSumTolerance * std::abs(expected));
    EXPECT_LT(std::abs(s.complementary(i, i) - diag(i) * expected), kSumTolerance);
    magnitudes.push_back(std::abs(expected));
  }
  std::sort(magnitudes.rbegin(), magnitudes.rend());
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(s.sensitivity_singular_values(i), magnitudes[i], kSumTolerance);
}

TEST(MimoSensitivity, SingularReturnDifferenceIsAStatus) {
  Eigen::MatrixXcd l(2, 2);
  l << -1.0, 2.0, 0.0, 0.5;  // eigenvalue −1: I + L = [[0, 2], [0, 1.5]]
  const LoopSensitivities s = loop_sensitivities(l);
  EXPECT_EQ(s.status, LoopSensitivities::Status::kSingular);
  EXPECT_LT(s.min_return_difference, 1e-15);
  EXPECT_EQ(s.sensitivity.size(), 0);
  EXPECT_EQ(s.channel_sensitivity.size(), 0);
  EXPECT_EQ(loop_sensitivities(-Eigen::MatrixXcd::Identity(3, 3)).status,
            LoopSensitivities::Status::kSingular);
  EXPECT_THROW(loop_sensitivities(l, -1.0), std::invalid_argument);
}

// A diagonal loop of two scalar loops with known responses: l0 = 2/(jω(1 + 0.1jω)),
// l1 = 5/(1 + jω)².
Eigen::MatrixXcd two_loops(double w) {
  const Complex s(0.0, w);
  Eigen::MatrixXcd l = Eigen::MatrixXcd::Zero(2, 2);
  l(0, 0) = 2.0 / (s * (1.0 + 0.1 * s));
  l(1, 1) = 5.0 / ((1.0 + s) * (1.0 + s));
  l(0, 1) = 0.0;
  return l;
}

TEST(MimoSensitivity, GridPeaksMatchAScalarScan) {
  const std::vector<double> grid = linear_grid(0.1, 20.0, 400);
  Matrices values;
  for (double w : grid) values.push_back(two_loops(w));
  const MimoFrequencyAnalysis a = analyze_mimo_frequency(grid, values);
  double best_s = 0.0, best_s_w = 0.0, best_t = 0.0, best_t_w = 0.0;
  std::vector<double> best_ch(2, 0.0), best_ch_w(2, 0.0);
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const Eigen::MatrixXcd l = two_loops(grid[k]);
    double s_max = 0.0, t_max = 0.0;
    for (int i = 0; i < 2; ++i) {
      const double si = std::abs(1.0 / (1.0 + l(i, i)));
      s_max = std::max(s_max, si);
      t_max = std::max(t_max, std::abs(l(i, i) / (1.0 + l(i, i))));
      if (si > best_ch[i]) {
        best_ch[i] = si;
        best_ch_w[i] = grid[k];
      }
    }
    if (s_max > best_s) {
      best_s = s_max;
      best_s_w = grid[k];
    }
    if (t_max > best_t) {
      best_t = t_max;
      best_t_w = grid[k];
    }
  }
  EXPECT_EQ(a.sensitivity_peak.status, GridPeak::Status::kOk);
  EXPECT_NEAR(a.sensitivity_peak.value, best_s, kSumTolerance * best_s);
  EXPECT_EQ(a.sensitivity_peak.omega_rad_s, best_s_w);
  EXPECT_NEAR(a.complementary_peak.value, best_t, kSumTolerance * best_t);
  EXPECT_EQ(a.complementary_peak.omega_rad_s, best_t_w);
  ASSERT_EQ(a.channel_sensitivity_peaks.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(a.channel_sensitivity_peaks[i].value, best_ch[i], kSumTolerance * best_ch[i]);
    EXPECT_EQ(a.channel_sensitivity_peaks[i].omega_rad_s, best_ch_w[i]);
  }

  // A closed-loop pole on the grid makes every peak unbounded there.
  Matrices with_pole = values;
  with_pole[7] = -Eigen::MatrixXcd::Identity(2, 2);
  const MimoFrequencyAnalysis b = analyze_mimo_frequency(grid, with_pole);
  EXPECT_EQ(b.sensitivity_peak.status, GridPeak::Status::kUnbounded);
  EXPECT_EQ(b.sensitivity_peak.omega_rad_s, grid[7]);
  EXPECT_EQ(b.channel_sensitivity_peaks[1].status, GridPeak::Status::kUnbounded);
  const MimoFrequencyAnalysis none = analyze_mimo_frequency(std::vector<double>{1.0}, Matrices(1));
  EXPECT_EQ(none.sensitivity_peak.status, GridPeak::Status::kNoData);
  EXPECT_TRUE(none.channel_sensitivity_peaks.empty());
}

// ---- Sequence-level analysis ----------------------------------------------------------------

TEST(MimoAnalysis, PointsHoldTheSingleMatrixResults) {
  std::mt19937 gen(43);
  const std::vector<double> grid = linear_grid(1.0, 10.0, 12);
  Matrices values;
  for (double w : grid) {
    Eigen::MatrixXcd l = two_loops(w);
    l(0, 1) = 0.3 / (1.0 + Complex(0.0, w));
    l(1, 0) = Complex(0.1, -0.2);
    values.push_back(l);
  }
  values[4].resize(0, 0);                         // a pole of L on the axis
  values[6](0, 0) = 0.0;                          // a centre on the origin: unbounded ratio
  values[9] = -Eigen::MatrixXcd::Identity(2, 2);  // a closed-loop pole: singular
  MimoFrequencyOptions options;
  options.band_scaling = Eigen::Vector2d(1.0, 2.0);
  const MimoFrequencyAnalysis a = analyze_mimo_frequency(grid, values, options);
  EXPECT_EQ(a.size, 2);
  ASSERT_EQ(a.points.size(), grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const MimoFrequencyPoint& p = a.points[k];
    EXPECT_EQ(p.omega_rad_s, grid[k]);
    EXPECT_EQ(p.valid, k != 4);
    if (!p.valid) continue;
    const Eigen::MatrixXcd& l = values[k];
    EXPECT_EQ(p.bands.row_radius, gershgorin_bands(l).row_radius);
    ASSERT_TRUE(p.scaled_bands.has_value());
    EXPECT_EQ(p.scaled_bands->row_radius, gershgorin_bands(l, options.band_scaling).row_radius);
    EXPECT_EQ(
        p.rows_critical.d,
        optimal_dominance_scaling(l, DominanceReference::kCriticalPoint, DominanceSide::kRows).d);
    EXPECT_EQ(p.principal.gains, principal_gains_phases(l).gains);
    EXPECT_EQ(p.normality.commutator, normality_measures(l).commutator);
    EXPECT_EQ(p.sensitivities.status, loop_sensitivities(l).status);
  }
  EXPECT_EQ(a.points[9].sensitivities.status, LoopSensitivities::Status::kSingular);
  EXPECT_TRUE(std::isinf(a.points[6].bands.row_ratio_origin));
  EXPECT_EQ(a.points[6].rows_origin.status, DominanceScaling::Status::kUnbounded);

  MimoFrequencyOptions wrong;
  wrong.band_scaling = Eigen::Vector3d::Ones();
  EXPECT_THROW(analyze_mimo_frequency(grid, values, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::analysis
