#include "ambra/numerics/semidefinite_program.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "support/random_matrix.hpp"

namespace ambra::numerics {
namespace {

// DSDP stops at a relative duality gap of 1e-8 by default; 1e-6 relative leaves room for the
// objective's scale and is far below what the structured singular value needs (it re-checks
// every answer itself).
constexpr double kSolverTol = 1e-6;

TEST(SemidefiniteProgram, LargestYBelowASymmetricMatrixIsItsSmallestEigenvalue) {
  // max y s.t. C − y I ⪰ 0  ⇒  y = λ_min(C), with off-diagonal entries in C to check DSDP's
  // packed storage.
  std::mt19937 gen(3);
  for (int n : {1, 2, 5}) {
    const Eigen::MatrixXd x = testing::random_gaussian_matrix(gen, n, n);
    const Eigen::MatrixXd c = x + x.transpose();
    SdpBlock block{c, {Eigen::MatrixXd::Identity(n, n)}};
    const SdpResult r = solve_semidefinite_program(Eigen::VectorXd::Ones(1), {block});
    ASSERT_TRUE(r.converged) << r.reason;
    const double lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c).eigenvalues()(0);
    EXPECT_NEAR(r.y(0), lambda, kSolverTol * std::max(1.0, std::abs(lambda))) << n;
  }
}

TEST(SemidefiniteProgram, TwoVariablesAndTwoBlocks) {
  // max y1 + y2 s.t. [[1, 0], [0, 1]] − y1 [[1, 0], [0, 0]] − y2 [[0, 0], [0, 1]] ⪰ 0 (y ≤ 1 each)
  // and 3 − y1 − y2 ⪰ 0 (a 1×1 block): the optimum is y1 + y2 = 2 at y = (1, 1).
  Eigen::MatrixXd e11 = Eigen::MatrixXd::Zero(2, 2), e22 = Eigen::MatrixXd::Zero(2, 2);
  e11(0, 0) = 1.0;
  e22(1, 1) = 1.0;
  const SdpBlock first{Eigen::MatrixXd::Identity(2, 2), {e11, e22}};
  const SdpBlock second{Eigen::MatrixXd::Constant(1, 1, 3.0),
                        {Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1)}};
  const SdpResult r = solve_semidefinite_program(Eigen::VectorXd::Ones(2), {first, second});
  ASSERT_TRUE(r.converged) << r.reason;
  EXPECT_NEAR(r.objective, 2.0, kSolverTol);
  EXPECT_NEAR(r.y(0), 1.0, 1e-4);  // the optimum is unique; interior points approach it slowly
  EXPECT_NEAR(r.y(1), 1.0, 1e-4);
}

TEST(SemidefiniteProgram, UnboundedObjectiveIsReported) {
  // max y s.t. 1 + y ⪰ 0: y → ∞.
  const SdpBlock block{Eigen::MatrixXd::Ones(1, 1), {-Eigen::MatrixXd::Ones(1, 1)}};
  const SdpResult r = solve_semidefinite_program(Eigen::VectorXd::Ones(1), {block});
  EXPECT_FALSE(r.converged) << r.reason;
  EXPECT_TRUE(r.unbounded) << r.reason;
}

TEST(SemidefiniteProgram, MismatchedSizesThrow) {
  const SdpBlock block{Eigen::MatrixXd::Identity(2, 2), {Eigen::MatrixXd::Identity(3, 3)}};
  EXPECT_THROW(solve_semidefinite_program(Eigen::VectorXd::Ones(1), {block}),
               std::invalid_argument);
  EXPECT_THROW(solve_semidefinite_program(Eigen::VectorXd(), {block}), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::numerics
