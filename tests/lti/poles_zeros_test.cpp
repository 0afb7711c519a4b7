#include "ambra/lti/poles_zeros.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <sstream>
#include <string>
#include <vector>

#include "ambra/lti/transfer_function.hpp"

namespace ambra::lti {
namespace {

using Complex = std::complex<double>;
using Eigen::MatrixXd;

// Poles and zeros of the small, well-conditioned examples below come out of backward-stable
// orthogonal reductions and QZ: errors of a few hundred eps relative to the data norm (~10),
// amplified by root condition numbers of order 10. 1e-10 relative to max(1, |root|) leaves
// four orders of magnitude of room and still fails on any wrong or spurious root.
constexpr double kRootTolerance = 1e-10;

std::string describe(const std::vector<Complex>& roots) {
  std::ostringstream out;
  out << "{";
  for (const Complex& r : roots) out << " " << r;
  out << " }";
  return out.str();
}

// Each expected root is matched by a distinct computed one (order-independent).
void expect_roots(const std::vector<Complex>& actual, const std::vector<Complex>& expected,
                  double tolerance = kRootTolerance) {
  ASSERT_EQ(actual.size(), expected.size()) << "computed " << describe(actual);
  std::vector<bool> used(actual.size(), false);
  for (const Complex& e : expected) {
    std::size_t best = actual.size();
    for (std::size_t k = 0; k < actual.size(); ++k) {
      if (!used[k] &&
          (best == actual.size() || std::abs(actual[k] - e) < std::abs(actual[best] - e)))
        best = k;
    }
    used[best] = true;
    EXPECT_LE(std::abs(actual[best] - e), tolerance * std::max(1.0, std::abs(e)))
        << "expected " << e << ", computed " << describe(actual);
  }
}

// Controllable companion realization of num/den written out by hand: den = s^n + a1 s^(n-1)
// + ... + an (monic), num strictly proper with coefficients of s^(n-1) .. s^0.
StateSpace companion(const std::vector<double>& den_tail, const std::vector<double>& num,
                     double d = 0.0) {
  const auto n = static_cast<Eigen::Index>(den_tail.size());
  MatrixXd a = MatrixXd::Zero(n, n), b = MatrixXd::Zero(n, 1), c(1, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    a(0, k) = -den_tail[static_cast<std::size_t>(k)];
    if (k + 1 < n) a(k + 1, k) = 1.0;
    c(0, k) = num[static_cast<std::size_t>(k)];
  }
  b(0, 0) = 1.0;
  return StateSpace(a, b, c, MatrixXd::Constant(1, 1, d));
}

// Gilbert (partial-fraction) realization of
//   G(s) = [1/(s+1)  2/(s+3); 1/(s+1)  1/(s+1)] = R1/(s+1) + R3/(s+3),
// R1 = [1 0; 1 1] (rank 2), R3 = [0 2; 0 0] = [1; 0][0 2] (rank 1): minimal of order 3.
// det G = 1/(s+1)² - 2/((s+1)(s+3)) = (1 - s)/((s+1)²(s+3)): one transmission zero, s = 1.
StateSpace gilbert_example() {
  MatrixXd a = Eigen::Vector3d(-1.0, -1.0, -3.0).asDiagonal();
  MatrixXd b(3, 2), c(2, 3);
  b << 1, 0, 1, 1, 0, 2;
  c << 1, 0, 1, 0, 1, 0;
  return StateSpace(a, b, c, MatrixXd::Zero(2, 2));
}

TEST(PolesZeros, PolesAreTheEigenvaluesSortedByRealThenImaginaryPart) {
  // A = T J T^-1 with J = diag(-3, [-1 2; -2 -1], 0.5): eigenvalues -3, -1 ± 2j, 0.5.
  // T is unit upper triangular with integer entries, so T^-1 is exact.
  MatrixXd j = MatrixXd::Zero(4, 4);
  j(0, 0) = 0.5;
  j.block(1, 1, 2, 2) << -1, 2, -2, -1;
  j(3, 3) = -3.0;
  MatrixXd t(4, 4);
  t << 1, 2, 0, 1, 0, 1, 3, 0, 0, 0, 1, 2, 0, 0, 0, 1;
  const MatrixXd a = t * j * t.inverse();
  const StateSpace sys(a, MatrixXd::Ones(4, 1), MatrixXd::Ones(1, 4), MatrixXd::Zero(1, 1));
  const std::vector<Complex> p = poles(sys);
  const std::vector<Complex> expected{{-3, 0}, {-1, -2}, {-1, 2}, {0.5, 0}};
  ASSERT_EQ(p.size(), expected.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    // cond(T) ~ 30 and ‖A‖ ~ 10: eigenvalue errors of order 1e-14.
    EXPECT_LE(std::abs(p[k] - expected[k]), kRootTolerance) << describe(p);
  }
}

TEST(PolesZeros, StabilityAgainstTheMargin) {
  const StateSpace stable(Eigen::Vector2d(-1.0, -2.0).asDiagonal().toDenseMatrix(),
                          MatrixXd::Ones(2, 1), MatrixXd::Ones(1, 2), MatrixXd::Zero(1, 1));
  EXPECT_TRUE(is_stable(stable));
  EXPECT_TRUE(is_stable(stable, 0.5));
  EXPECT_FALSE(is_stable(stable, 1.0));  // -1 is not strictly below -1
  MatrixXd oscillator(2, 2);
  oscillator << 0, 1, -1, 0;  // poles ±j: on the axis, so not stable
  EXPECT_FALSE(is_stable(
      StateSpace(oscillator, MatrixXd::Ones(2, 1), MatrixXd::Ones(1, 2), MatrixXd::Zero(1, 1))));
  const StateSpace slightly_unstable(MatrixXd::Constant(1, 1, 0.1), MatrixXd::Ones(1, 1),
                                     MatrixXd::Ones(1, 1), MatrixXd::Zero(1, 1));
  EXPECT_FALSE(is_stable(slightly_unstable));
  EXPECT_TRUE(is_stable(slightly_unstable, -0.2));  // a negative margin admits Re p < 0.2
  EXPECT_TRUE(is_stable(StateSpace::Gain(MatrixXd::Ones(1, 1))));
  EXPECT_THROW(is_stable(stable, std::nan("")), std::invalid_argument);
}

TEST(PolesZeros, SisoZerosAreTheNumeratorRoots) {
  // (s - 1)(s + 3) / ((s + 1)(s + 2)(s + 4)) = (s² + 2s - 3) / (s³ + 7s² + 14s + 8).
  expect_roots(transmission_zeros(companion({7, 14, 8}, {1, 2, -3})), {{1, 0}, {-3, 0}});
  // (s² + 2s + 5) / ((s + 1)(s + 2)(s + 3)(s + 4)), relative degree 2: zeros -1 ± 2j.
  expect_roots(transmission_zeros(companion({10, 35, 50, 24}, {0, 1, 2, 5})), {{-1, 2}, {-1, -2}});
  // Biproper (s + 2)/(s + 1) = 1 + 1/(s + 1): the zero -2 = A - B D^-1 C.
  expect_roots(transmission_zeros(companion({1}, {1}, 1.0)), {{-2, 0}});
}

TEST(PolesZeros, ZerosAtInfinityOnlyGiveNoFiniteZeros) {
  // 1/(s + 1)³: relative degree 3, a triple zero at infinity and none finite.
  EXPECT_TRUE(transmission_zeros(companion({3, 3, 1}, {0, 0, 1})).empty());
  // 1/s⁴: a chain of integrators, A nilpotent.
  EXPECT_TRUE(transmission_zeros(companion({0, 0, 0, 0}, {0, 0, 0, 1})).empty());
  // 1e6/((s + 1e3)(s + 2e3)(s + 3e3)) = 1e6/(s³ + 6e3 s² + 11e6 s + 6e9): badly scaled.
  EXPECT_TRUE(transmission_zeros(companion({6e3, 11e6, 6e9}, {0, 0, 1e6})).empty());
}

TEST(PolesZeros, SquareMimoZeroFromTheDeterminant) {
  const StateSpace sys = gilbert_example();
  expect_roots(transmission_zeros(sys), {{1, 0}});

  // Independent check by the plain Rosenbrock pencil ([A B; C D], [I 0; 0 0]): CB = [1 2; 1 1]
  // is invertible, so every infinite zero is simple and QZ separates it cleanly (β at rounding
  // level, compared here with 1e-8·|α|, far from the one finite β of order 1).
  MatrixXd pa = MatrixXd::Zero(5, 5), pe = MatrixXd::Zero(5, 5);
  pa << sys.a(), sys.b(), sys.c(), sys.d();
  pe.topLeftCorner(3, 3).setIdentity();
  const Eigen::GeneralizedEigenSolver<MatrixXd> qz(pa, pe, false);
  std::vector<Complex> finite;
  for (Eigen::Index k = 0; k < 5; ++k) {
    if (std::abs(qz.betas()(k)) > 1e-8 * std::abs(qz.alphas()(k)))
      finite.push_back(qz.alphas()(k) / qz.betas()(k));
  }
  expect_roots(transmission_zeros(sys), finite);
}

TEST(PolesZeros, InvertibleFeedthroughGivesTheZerosOfABDInverseC) {
  // A = diag(-1, -2), B = C = I, D = [2 1; 1 1]: zeros = eig(A - D^-1) with D^-1 = [1 -1; -1 2],
  // A - D^-1 = [-2 1; 1 -4]: trace -6, determinant 7, so s = -3 ± √2.
  MatrixXd d(2, 2);
  d << 2, 1, 1, 1;
  const StateSpace sys(Eigen::Vector2d(-1.0, -2.0).asDiagonal().toDenseMatrix(),
                       MatrixXd::Identity(2, 2), MatrixXd::Identity(2, 2), d);
  expect_roots(transmission_zeros(sys), {{-3 - std::sqrt(2.0), 0}, {-3 + std::sqrt(2.0), 0}});
}

TEST(PolesZeros, NonSquareSystemWithASharedFactor) {
  // G = [(s-1)/((s+1)(s+2)); (s-1)/(s+3)] = [-2/(s+1) + 3/(s+2); 1 - 4/(s+3)]: the column
  // vanishes only at s = 1, where the rank drops from 1 to 0.
  MatrixXd c(2, 3), d(2, 1);
  c << -2, 3, 0, 0, 0, -4;
  d << 0, 1;
  const StateSpace tall(Eigen::Vector3d(-1.0, -2.0, -3.0).asDiagonal().toDenseMatrix(),
                        MatrixXd::Ones(3, 1), c, d);
  expect_roots(transmission_zeros(tall), {{1, 0}});
  // The dual (Aᵀ, Cᵀ, Bᵀ, Dᵀ), 1 output × 2 inputs, has the transposed system matrix.
  const StateSpace wide(tall.a().transpose(), tall.c().transpose(), tall.b().transpose(),
                        tall.d().transpose());
  expect_roots(transmission_zeros(wide), {{1, 0}});
}

TEST(PolesZeros, NonSquareSystemWithoutZeros) {
  // [1/(s+1); 1/(s+2)] never vanishes: no zeros.
  const StateSpace sys(Eigen::Vector2d(-1.0, -2.0).asDiagonal().toDenseMatrix(),
                       MatrixXd::Ones(2, 1), MatrixXd::Identity(2, 2), MatrixXd::Zero(2, 1));
  EXPECT_TRUE(transmission_zeros(sys).empty());
}

TEST(PolesZeros, RedundantOutputsLeaveTheZerosUnchanged) {
  // Appending an identically zero output or a copy of an output adds a row that is zero or a
  // copy of another row of the system matrix: its rank, at every s, does not change.
  const StateSpace sys = gilbert_example();
  MatrixXd c(4, 3), d = MatrixXd::Zero(4, 2);
  c << sys.c(), MatrixXd::Zero(1, 3), sys.c().row(0);
  const StateSpace redundant(sys.a(), sys.b(), c, d);
  expect_roots(transmission_zeros(redundant), {{1, 0}});
}

TEST(PolesZeros, DecouplingModesAreInvariantZeros) {
  // 1/(s+1) with an appended uncontrollable mode at -5: [A - sI  B] loses rank at s = -5.
  MatrixXd b(2, 1), c(1, 2);
  b << 1, 0;
  c << 1, 1;
  const MatrixXd a = Eigen::Vector2d(-1.0, -5.0).asDiagonal();
  expect_roots(transmission_zeros(StateSpace(a, b, c, MatrixXd::Zero(1, 1))), {{-5, 0}});
  // ... and with an unobservable mode at -7 instead.
  b << 1, 1;
  c << 1, 0;
  const MatrixXd a7 = Eigen::Vector2d(-1.0, -7.0).asDiagonal();
  expect_roots(transmission_zeros(StateSpace(a7, b, c, MatrixXd::Zero(1, 1))), {{-7, 0}});
  // A system with B = 0 and C = 0 loses rank at every eigenvalue of A.
  MatrixXd a2(2, 2);
  a2 << -1, 1, 0, -2;
  expect_roots(transmission_zeros(StateSpace(a2, MatrixXd::Zero(2, 1), MatrixXd::Zero(1, 2),
                                             MatrixXd::Zero(1, 1))),
               {{-1, 0}, {-2, 0}});
}

TEST(PolesZeros, SystemsWithoutInputsOrOutputsHaveTheirDecouplingModesAsZeros) {
  // No inputs: the system matrix is [A - sI; C], of normal rank n, which drops exactly at the
  // unobservable modes (-7 here); no outputs: [A - sI  B], dropping at the uncontrollable ones
  // (-5). The empty B or C (null data pointers) goes through the staircase's every branch.
  const MatrixXd a = Eigen::Vector3d(-1.0, -5.0, -7.0).asDiagonal();
  MatrixXd c(1, 3), b(3, 1);
  c << 1, 1, 0;
  b << 1, 0, 1;
  expect_roots(transmission_zeros(StateSpace(a, MatrixXd(3, 0), c, MatrixXd(1, 0))), {{-7, 0}});
  expect_roots(transmission_zeros(StateSpace(a, b, MatrixXd(0, 3), MatrixXd(0, 1))), {{-5, 0}});
  // Fully observable without inputs: no zeros.
  c << 1, 1, 1;
  EXPECT_TRUE(transmission_zeros(StateSpace(a, MatrixXd(3, 0), c, MatrixXd(1, 0))).empty());
}

TEST(PolesZeros, SquareSystemOfDeficientNormalRank) {
  // G = g(s) [1 1; 1 1] has normal rank 1, so its square Rosenbrock pencil is singular. With
  // g = (s - 2)/((s + 1)(s + 3)) (companion: A = [-4 -3; 1 0], b = e1, c = [1 -2]) the system
  // matrix [A-sI b b; c 0 0; c 0 0] has the rank of g's own plus one: it drops at s = 2 only.
  MatrixXd a(2, 2), b(2, 2), c(2, 2);
  a << -4, -3, 1, 0;
  b << 1, 1, 0, 0;
  c << 1, -2, 1, -2;
  expect_roots(transmission_zeros(StateSpace(a, b, c, MatrixXd::Zero(2, 2))), {{2, 0}});
  // 1/(s+1) [1 1; 1 1]: never loses rank below 1, no zeros.
  EXPECT_TRUE(transmission_zeros(StateSpace(MatrixXd::Constant(1, 1, -1.0), MatrixXd::Ones(1, 2),
                                            MatrixXd::Ones(2, 1), MatrixXd::Zero(2, 2)))
                  .empty());
}

TEST(PolesZeros, ZerosDoNotDependOnTheUnitsOfStatesInputsAndOutputs) {
  // The first example of SisoZerosAreTheNumeratorRoots in the coordinates x̃ = T x with
  // T = diag(1e4, 1, 1e-4), the input in μA (×1e-6) and the output in mm (×1e3): the system
  // matrix changes by nonsingular factors only, so the zeros stay 1 and -3. The entries now span
  // 1e-10 .. 1e8, which defeats rank decisions relative to the norm without balancing.
  const StateSpace base = companion({7, 14, 8}, {1, 2, -3});
  const Eigen::Vector3d t(1e4, 1.0, 1e-4);
  const MatrixXd a = t.asDiagonal() * base.a() * t.cwiseInverse().asDiagonal();
  const MatrixXd b = t.asDiagonal() * base.b() * 1e-6;
  const MatrixXd c = 1e3 * base.c() * t.cwiseInverse().asDiagonal();
  expect_roots(transmission_zeros(StateSpace(a, b, c, MatrixXd::Zero(1, 1))), {{1, 0}, {-3, 0}});
}

TEST(PolesZeros, StatesInVeryDifferentUnits) {
  // A = [-1 1; -2 -3], B = [0; 1], C = [1 1]: adj(sI - A) B = [1; s + 1], so
  // G = (s + 2)/(s² + 4s + 5): poles -2 ± j, zero -2, G(0) = 2/5. Here in the coordinates T x,
  // T = diag(1e6, 1e-3), where A has off-diagonal entries 1e9 and -2e-9 and looks singular to
  // working precision (σ_min/σ_max ~ 5e-18) unless it is balanced.
  MatrixXd a(2, 2), b(2, 1), c(1, 2);
  a << -1, 1e9, -2e-9, -3;
  b << 0, 1e-3;
  c << 1e-6, 1e3;
  const StateSpace sys(a, b, c, MatrixXd::Zero(1, 1));
  expect_roots(poles(sys), {{-2, 1}, {-2, -1}});
  expect_roots(transmission_zeros(sys), {{-2, 0}});
  const DcGain g0 = dc_gain(sys);
  ASSERT_EQ(g0.status, DcGain::Status::kOk);
  // A 2×2 solve of the balanced matrix (condition ~5): a few eps.
  EXPECT_NEAR(g0.value(0, 0), 0.4, 1e-14);
}

TEST(PolesZeros, RejectsBadTolerances) {
  const StateSpace sys = gilbert_example();
  EXPECT_THROW(transmission_zeros(sys, -1e-10), std::invalid_argument);
  EXPECT_THROW(transmission_zeros(sys, std::nan("")), std::invalid_argument);
  EXPECT_THROW(transmission_zeros(sys, 1.0), std::invalid_argument);
  EXPECT_TRUE(transmission_zeros(StateSpace::Gain(MatrixXd::Ones(2, 2))).empty());
}

TEST(PolesZeros, PolesOfATransferFunctionAreThoseOfItsMinimalRealization) {
  // (s + 3)/((s + 1)(s + 2)(s + 3)): the common factor is no pole.
  const TransferFunction g(Polynomial({1.0, 3.0}), Polynomial::FromRoots({-1.0, -2.0, -3.0}));
  expect_roots(poles(g), {{-1, 0}, {-2, 0}});
}

TEST(PolesZeros, DcGainOfAMimoSystem) {
  // G(0) = [1 2/3; 1 1] for the Gilbert example.
  const DcGain g0 = dc_gain(gilbert_example());
  ASSERT_EQ(g0.status, DcGain::Status::kOk);
  MatrixXd expected(2, 2);
  expected << 1, 2.0 / 3.0, 1, 1;
  // One 3×3 solve of a diagonal-dominant system: rounding of order 1e-16.
  EXPECT_LE((g0.value - expected).norm(), 1e-14);

  // With feedthrough: D - C A^-1 B = [2 1; 1 1] + diag(1, 1/2).
  MatrixXd d(2, 2);
  d << 2, 1, 1, 1;
  const DcGain g1 = dc_gain(StateSpace(Eigen::Vector2d(-1.0, -2.0).asDiagonal().toDenseMatrix(),
                                       MatrixXd::Identity(2, 2), MatrixXd::Identity(2, 2), d));
  ASSERT_EQ(g1.status, DcGain::Status::kOk);
  expected << 3, 1, 1, 1.5;
  EXPECT_LE((g1.value - expected).norm(), 1e-14);

  const DcGain k = dc_gain(StateSpace::Gain(MatrixXd::Constant(1, 2, 4.0)));
  ASSERT_EQ(k.status, DcGain::Status::kOk);
  EXPECT_EQ(k.value, MatrixXd::Constant(1, 2, 4.0));
}

TEST(PolesZeros, DcGainSeesOnlyPolesAtTheOriginThatTheChannelSees) {
  // 1/s: a true pole at the origin.
  const DcGain integrator = dc_gain(StateSpace(MatrixXd::Zero(1, 1), MatrixXd::Ones(1, 1),
                                               MatrixXd::Ones(1, 1), MatrixXd::Zero(1, 1)));
  EXPECT_EQ(integrator.status, DcGain::Status::kPoleAtOrigin);
  EXPECT_EQ(integrator.value.size(), 0);
  // 2/(s + 1) with an integrator that the input cannot reach, then one the output cannot see.
  const MatrixXd a = Eigen::Vector2d(-1.0, 0.0).asDiagonal();
  MatrixXd b(2, 1), c(1, 2);
  b << 2, 0;
  c << 1, 1;
  const DcGain uncontrollable = dc_gain(StateSpace(a, b, c, MatrixXd::Zero(1, 1)));
  ASSERT_EQ(uncontrollable.status, DcGain::Status::kOk);
  EXPECT_NEAR(uncontrollable.value(0, 0), 2.0, 1e-14);
  b << 2, 1;
  c << 1, 0;
  const DcGain unobservable = dc_gain(StateSpace(a, b, c, MatrixXd::Zero(1, 1)));
  ASSERT_EQ(unobservable.status, DcGain::Status::kOk);
  EXPECT_NEAR(unobservable.value(0, 0), 2.0, 1e-14);
}

}  // namespace
}  // namespace ambra::lti
