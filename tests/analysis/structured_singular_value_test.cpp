#include "ambra/analysis/structured_singular_value.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "support/random_matrix.hpp"

namespace ambra::analysis {
namespace {

using cd = std::complex<double>;
using Kind = UncertaintyBlock::Kind;

// The upper-bound bisection stops at a relative gap of MuOptions::relative_tolerance = 1e-4
// between a certified and an uncertified β, so a bound that equals μ in exact arithmetic is
// within 1e-4 of it; 2e-4 allows the last bisection step's rounding on both sides.
constexpr double kBisectionTol = 2e-4;
// Lower bounds that are exact by construction (aligned rank-one or eigenvector Δ, bisected real
// eigenvalue) carry only eigensolver rounding: 1e-8 relative for these well-conditioned 3–6
// dimensional matrices.
constexpr double kExactTol = 1e-8;

BlockStructure scalars(Kind kind, int count) {
  return BlockStructure(static_cast<std::size_t>(count), UncertaintyBlock{kind, 1});
}

// Δ belongs to the structure: block-diagonal, real scalars real·I, complex scalars ·I.
void expect_in_structure(const Eigen::MatrixXcd& delta, const BlockStructure& structure) {
  Eigen::Index o = 0;
  const double scale = std::max(1.0, delta.cwiseAbs().maxCoeff());
  Eigen::MatrixXcd rest = delta;
  for (const UncertaintyBlock& b : structure) {
    const Eigen::MatrixXcd blk = delta.block(o, o, b.size, b.size);
    if (b.kind != Kind::kFullComplex) {
      const cd value = blk(0, 0);
      EXPECT_LT((blk - value * Eigen::MatrixXcd::Identity(b.size, b.size)).norm(), 1e-12 * scale);
      if (b.kind == Kind::kRepeatedReal) {
        EXPECT_LT(std::abs(value.imag()), 1e-12 * scale);
      }
    }
    rest.block(o, o, b.size, b.size).setZero();
    o += b.size;
  }
  EXPECT_LT(rest.norm(), 1e-14 * scale) << "Δ is not block diagonal";
}

// The lower bound's Δ makes I − MΔ singular with σ̄(Δ) = 1/lower; its (D, G) certify the upper.
void expect_certificates(const Eigen::MatrixXcd& m, const BlockStructure& structure,
                         const MuBounds& r) {
  ASSERT_GT(r.lower, 0.0);
  expect_in_structure(r.perturbation, structure);
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXcd>(r.perturbation).singularValues();
  EXPECT_NEAR(s(0), 1.0 / r.lower, 1e-10 / r.lower);
  // σ_min(I − MΔ) is rounding-level (‖MΔ‖ ≈ 1 here) when MΔ has the eigenvalue 1 exactly.
  EXPECT_LT(r.singularity, 1e-8);
  EXPECT_LE(r.lower, r.upper * (1.0 + 1e-12));
  const Eigen::MatrixXcd balanced =
      r.balance.asDiagonal() * m * r.balance.cwiseInverse().asDiagonal();
  EXPECT_LE(certified_mu_upper_bound(balanced, r.d_scaling, r.g_scaling), r.upper * (1.0 + 1e-12));
}

TEST(StructuredSingularValue, SingleFullBlockIsTheLargestSingularValue) {
  std::mt19937 gen(11);
  for (int n : {1, 3, 5}) {
    const Eigen::MatrixXcd m = testing::random_complex_matrix(gen, n);
    const BlockStructure one{{Kind::kFullComplex, n}};
    const MuBounds r = structured_singular_value(m, one);
    const double sigma = Eigen::JacobiSVD<Eigen::MatrixXcd>(m).singularValues()(0);
    EXPECT_NEAR(r.upper, sigma, kExactTol * sigma) << n;
    EXPECT_NEAR(r.lower, sigma, kExactTol * sigma) << n;
    expect_certificates(m, one, r);
  }
}

TEST(StructuredSingularValue, RepeatedComplexScalarIsTheSpectralRadius) {
  std::mt19937 gen(12);
  for (int n : {2, 4}) {
    const Eigen::MatrixXcd m = testing::random_complex_matrix(gen, n);
    const BlockStructure repeated{{Kind::kRepeatedComplex, n}};
    const MuBounds r = structured_singular_value(m, repeated);
    const double rho =
        Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(m).eigenvalues().cwiseAbs().maxCoeff();
    EXPECT_NEAR(r.lower, rho, kExactTol * rho) << n;
    EXPECT_GE(r.upper, rho * (1.0 - 1e-12));
    EXPECT_LE(r.upper, rho * (1.0 + kBisectionTol)) << n;
    expect_certificates(m, repeated, r);
  }
}

TEST(StructuredSingularValue, RankOneComplexScalarsIsTheSumOfProducts) {
  // M = u vᴴ: det(I − MΔ) = 1 − Σ δ_i v̄_i u_i, so μ = Σ|u_i||v_i| (aligned phases).
  std::mt19937 gen(13);
  const int n = 4;
  const Eigen::VectorXcd u = testing::random_complex_matrix(gen, n).col(0);
  const Eigen::VectorXcd v = testing::random_complex_matrix(gen, n).col(1);
  const Eigen::MatrixXcd m = u * v.adjoint();
  const BlockStructure structure = scalars(Kind::kRepeatedComplex, n);
  const MuBounds r = structured_singular_value(m, structure);
  const double mu = (u.cwiseAbs().array() * v.cwiseAbs().array()).sum();
  EXPECT_NEAR(r.lower, mu, kExactTol * mu);
  EXPECT_GE(r.upper, mu * (1.0 - 1e-12));
  EXPECT_LE(r.upper, mu * (1.0 + kBisectionTol));
  expect_certificates(m, structure, r);
}

// Real μ of a rank-one M = u vᴴ with real scalars (Chen, Fan, Nett, "Structured singular values
// and stability analysis of uncertain polynomials", 1994): with c_i = v̄_i u_i,
// μ = min over q ∈ ℝ of Σ|Re c_i + q Im c_i|, a convex piecewise-linear function of q whose
// minimum is at a breakpoint q = −Re c_i / Im c_i.
double rank_one_real_mu(const Eigen::VectorXcd& u, const Eigen::VectorXcd& v) {
  const Eigen::VectorXcd c = v.conjugate().cwiseProduct(u);
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < c.size(); ++k) {
    if (c(k).imag() == 0.0) continue;
    const double q = -c(k).real() / c(k).imag();
    double sum = 0.0;
    for (Eigen::Index i = 0; i < c.size(); ++i) sum += std::abs(c(i).real() + q * c(i).imag());
    best = std::min(best, sum);
  }
  return best;
}

TEST(StructuredSingularValue, RankOneRealScalarsMatchTheClosedForm) {
  std::mt19937 gen(14);
  for (int trial = 0; trial < 4; ++trial) {
    const int n = 3 + trial % 2;
    const Eigen::VectorXcd u = testing::random_complex_matrix(gen, n).col(0);
    const Eigen::VectorXcd v = testing::random_complex_matrix(gen, n).col(1);
    const Eigen::MatrixXcd m = u * v.adjoint();
    const BlockStructure structure = scalars(Kind::kRepeatedReal, n);
    const MuBounds r = structured_singular_value(m, structure);
    const double mu = rank_one_real_mu(u, v);
    // The mixed upper bound is exact for rank-one matrices (P. Young, "The rank one mixed μ
    // problem and Kharitonov-type analysis", Automatica 30(12), 1994); the lower bound's
    // optimum has at most one coordinate inside (−1, 1), which the sweep covers.
    EXPECT_NEAR(r.lower, mu, 1e-6 * mu) << trial;
    EXPECT_GE(r.upper, mu * (1.0 - 1e-9)) << trial;
    EXPECT_LE(r.upper, mu * (1.0 + kBisectionTol)) << trial;
    expect_certificates(m, structure, r);
    // Real μ is below complex μ = Σ|u_i||v_i| strictly for generic u, v.
    const double complex_mu = (u.cwiseAbs().array() * v.cwiseAbs().array()).sum();
    EXPECT_LT(r.upper, complex_mu);
  }
}

TEST(StructuredSingularValue, UpToThreeFullBlocksTheBoundsMeet) {
  // For at most three full blocks the D-scaling bound equals μ (Doyle 1982), so a lower bound
  // from the power iteration that reaches the upper shows both are μ. 2e-3 allows the power
  // iteration to stop near, not at, its fixed point.
  std::mt19937 gen(15);
  const std::vector<BlockStructure> structures = {
      {{Kind::kFullComplex, 2}, {Kind::kFullComplex, 2}},
      {{Kind::kFullComplex, 1}, {Kind::kFullComplex, 2}, {Kind::kFullComplex, 1}},
      {{Kind::kRepeatedComplex, 1}, {Kind::kFullComplex, 2}, {Kind::kRepeatedComplex, 1}},
  };
  for (const BlockStructure& structure : structures) {
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::MatrixXcd m = testing::random_complex_matrix(gen, 4);
      const MuBounds r = structured_singular_value(m, structure);
      EXPECT_NEAR(r.lower, r.upper, 2e-3 * r.upper) << trial;
      expect_certificates(m, structure, r);
    }
  }
}

TEST(StructuredSingularValue, RandomMixedStructuresHaveOrderedCertifiedBounds) {
  std::mt19937 gen(16);
  const std::vector<BlockStructure> structures = {
      scalars(Kind::kRepeatedReal, 4),
      {{Kind::kRepeatedReal, 2}, {Kind::kRepeatedReal, 2}},
      {{Kind::kRepeatedReal, 1}, {Kind::kRepeatedComplex, 1}, {Kind::kFullComplex, 2}},
      {{Kind::kRepeatedReal, 1},
       {Kind::kRepeatedReal, 1},
       {Kind::kRepeatedReal, 2},
       {Kind::kRepeatedReal, 2}},
  };
  for (const BlockStructure& structure : structures) {
    Eigen::Index n = 0;
    for (const UncertaintyBlock& b : structure) n += b.size;
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::MatrixXcd m = testing::random_complex_matrix(gen, static_cast<int>(n));
      const MuBounds mixed = structured_singular_value(m, structure);
      const MuBounds complex = structured_singular_value(m, complexified(structure));
      // Real uncertainty is a subset of complex: mixed μ ≤ complex μ, both bounds.
      EXPECT_LE(mixed.upper, complex.upper * (1.0 + kBisectionTol)) << trial;
      EXPECT_LE(mixed.lower, complex.upper * (1.0 + 1e-12)) << trial;
      if (mixed.lower > 0.0) expect_certificates(m, structure, mixed);
      expect_certificates(m, complexified(structure), complex);
      // Both upper bounds are the LMI's infimum to the bisection tolerance (the complex one
      // found first by BFGS on σ̄(DMD⁻¹) when every D block is scalar): one LMI 1e-3 below
      // them must fail.
      EXPECT_FALSE(certify_mu_below(m, structure, mixed.upper * (1.0 - 1e-3)).certified);
      EXPECT_FALSE(
          certify_mu_below(m, complexified(structure), complex.upper * (1.0 - 1e-3)).certified);
    }
  }
}

TEST(StructuredSingularValue, BoundsAreInvariantUnderCommutingScalings) {
  // μ(DMD⁻¹) = μ(M) for every D that commutes with the structure; the upper bound is an infimum
  // over such D, so it must not move by more than the bisection tolerance.
  std::mt19937 gen(17);
  const BlockStructure structure = {
      {Kind::kRepeatedReal, 1}, {Kind::kRepeatedReal, 2}, {Kind::kFullComplex, 1}};
  const Eigen::MatrixXcd m = testing::random_complex_matrix(gen, 4);
  Eigen::MatrixXcd d = Eigen::MatrixXcd::Identity(4, 4);
  d(0, 0) = 3.0;
  d.block(1, 1, 2, 2) =
      testing::random_complex_matrix(gen, 2) + 3.0 * Eigen::MatrixXcd::Identity(2, 2);
  d(3, 3) = 0.25;
  const Eigen::MatrixXcd scaled = d * m * d.inverse();
  const MuBounds a = structured_singular_value(m, structure);
  const MuBounds b = structured_singular_value(scaled, structure);
  EXPECT_NEAR(a.upper, b.upper, 2.0 * kBisectionTol * a.upper);
  EXPECT_LE(b.lower, a.upper * (1.0 + kBisectionTol));
  EXPECT_LE(a.lower, b.upper * (1.0 + kBisectionTol));
}

TEST(StructuredSingularValue, ZeroMatrixHasZeroMu) {
  const MuBounds r =
      structured_singular_value(Eigen::MatrixXcd::Zero(3, 3), scalars(Kind::kRepeatedReal, 3));
  EXPECT_EQ(r.lower, 0.0);
  EXPECT_EQ(r.upper, 0.0);
}

// A bisection cut short by the LMI budget says so, and its bound is still certified: it is not
// below the converged bound (which is the LMI's infimum to the tolerance), and the bracket it
// reports holds the converged bound.
TEST(StructuredSingularValue, SolveLimitIsAStatusAndTheBoundStaysCertified) {
  std::mt19937 gen(31);
  const BlockStructure structure = {{Kind::kRepeatedReal, 1},
                                    {Kind::kRepeatedReal, 1},
                                    {Kind::kRepeatedReal, 2},
                                    {Kind::kRepeatedReal, 2}};
  const Eigen::MatrixXcd m = testing::random_complex_matrix(gen, 6);
  const MuBounds converged = structured_singular_value(m, structure);
  EXPECT_EQ(converged.status, MuBounds::Status::kConverged);
  EXPECT_LE(converged.upper - converged.bisection_floor, 1e-4 * converged.upper * (1.0 + 1e-12));
  MuOptions budget;
  budget.max_lmi_solves = 2;
  const MuBounds cut = structured_singular_value(m, structure, budget);
  EXPECT_EQ(cut.status, MuBounds::Status::kSolveLimit);
  EXPECT_LE(cut.lmi_solves, 2);
  EXPECT_GE(cut.upper, converged.upper * (1.0 - kBisectionTol));
  EXPECT_LE(cut.bisection_floor, converged.upper * (1.0 + kBisectionTol));
  EXPECT_TRUE(certify_mu_below(m, structure, cut.upper * (1.0 + 1e-6)).certified);
}

TEST(StructuredSingularValue, OptionsAreValidated) {
  const Eigen::MatrixXcd m = Eigen::MatrixXcd::Identity(2, 2);
  for (const auto& change : std::vector<void (*)(MuOptions&)>{
           [](MuOptions& o) { o.relative_tolerance = 0.0; },
           [](MuOptions& o) { o.scaling_bound = 1.0; },
           [](MuOptions& o) { o.real_scaling_ratio = -1.0; },
           [](MuOptions& o) { o.max_lmi_solves = 0; },
           [](MuOptions& o) { o.sweep_points = 1'000'000; }}) {
    MuOptions o;
    change(o);
    EXPECT_THROW(o.validate(), std::invalid_argument);
    EXPECT_THROW(structured_singular_value(m, {{Kind::kFullComplex, 2}}, o),
                 std::invalid_argument);
  }
}

TEST(StructuredSingularValue, BadInputThrows) {
  const Eigen::MatrixXcd m = Eigen::MatrixXcd::Identity(3, 3);
  EXPECT_THROW(
      structured_singular_value(Eigen::MatrixXcd::Identity(3, 2), {{Kind::kFullComplex, 3}}),
      std::invalid_argument);
  EXPECT_THROW(structured_singular_value(m, {{Kind::kFullComplex, 2}}), std::invalid_argument);
  EXPECT_THROW(structured_singular_value(m, {}), std::invalid_argument);
  EXPECT_THROW(structured_singular_value(m, {{Kind::kFullComplex, 0}, {Kind::kFullComplex, 3}}),
               std::invalid_argument);
  Eigen::MatrixXcd nan = m;
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(structured_singular_value(nan, {{Kind::kFullComplex, 3}}), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::analysis
