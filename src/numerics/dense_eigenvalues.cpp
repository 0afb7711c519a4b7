#include "ambra/numerics/dense_eigenvalues.hpp"

#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <vector>

#include "ambra/numerics/check.hpp"

// gfortran's calling convention: every argument by reference, INTEGER 32-bit, column-major
// arrays, a hidden length per CHARACTER argument appended at the end.
extern "C" {
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* wr, double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr,
            double* work, const int* lwork, int* info, std::size_t jobvl_len,
            std::size_t jobvr_len);
void dggev3_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
             double* b, const int* ldb, double* alphar, double* alphai, double* beta, double* vl,
             const int* ldvl, double* vr, const int* ldvr, double* work, const int* lwork,
             int* info, std::size_t jobvl_len, std::size_t jobvr_len);
void dgehrd_(const int* n, const int* ilo, const int* ihi, double* a, const int* lda, double* tau,
             double* work, const int* lwork, int* info);
void dorghr_(const int* n, const int* ilo, const int* ihi, double* a, const int* lda,
             const double* tau, double* work, const int* lwork, int* info);
}

namespace ambra::numerics {

namespace {

int lapack_size(Eigen::Index n) {
  AMBRA_DEMAND(n <= std::numeric_limits<int>::max() / 8);
  return static_cast<int>(n);
}

// LAPACK's workspace query (LWORK = -1) answers the optimal size in WORK(1).
int optimal_work(double answer, int minimum) { return std::max(minimum, static_cast<int>(answer)); }

}  // namespace

std::optional<Eigen::VectorXcd> dense_eigenvalues(const Eigen::MatrixXd& a) {
  AMBRA_DEMAND(a.rows() == a.cols());
  const int n = lapack_size(a.rows());
  if (n == 0) return Eigen::VectorXcd();
  if (!a.allFinite()) return std::nullopt;
  Eigen::MatrixXd work_a = a;
  Eigen::VectorXd wr(n), wi(n);
  double dummy = 0.0, query = 0.0;
  const int one = 1;
  int lwork = -1, info = 0;
  dgeev_("N", "N", &n, work_a.data(), &n, wr.data(), wi.data(), &dummy, &one, &dummy, &one, &query,
         &lwork, &info, 1, 1);
  AMBRA_DEMAND(info == 0);
  lwork = optimal_work(query, 3 * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgeev_("N", "N", &n, work_a.data(), &n, wr.data(), wi.data(), &dummy, &one, &dummy, &one,
         work.data(), &lwork, &info, 1, 1);
  if (info == 0) {
    Eigen::VectorXcd lambda(n);
    for (int k = 0; k < n; ++k) lambda(k) = {wr(k), wi(k)};
    return lambda;
  }
  // dhseqr ran out of sweeps (seen with Eigen's iteration on a gyroscopic machine model at one
  // speed and G scale, converging at neighbouring values): Eigen's real Schur iteration with
  // many more sweeps, then the different shifts of its complex one.
  Eigen::EigenSolver<Eigen::MatrixXd> real_solver;
  real_solver.setMaxIterations(2000 * Eigen::Index{n});
  real_solver.compute(a, /*computeEigenvectors=*/false);
  if (real_solver.info() == Eigen::Success) return real_solver.eigenvalues();
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> complex_solver;
  complex_solver.setMaxIterations(2000 * Eigen::Index{n});
  complex_solver.compute(a.cast<std::complex<double>>(), /*computeEigenvectors=*/false);
  if (complex_solver.info() != Eigen::Success) return std::nullopt;
  Eigen::VectorXcd lambda = complex_solver.eigenvalues();
  // The complex iteration does not pair conjugates exactly: a real matrix's eigenvalues are.
  for (std::complex<double>& z : lambda) {
    if (std::abs(z.imag()) <= 1e3 * std::numeric_limits<double>::epsilon() * std::abs(z)) {
      z.imag(0.0);
    }
  }
  return lambda;
}

std::optional<EigenDecomposition> dense_eigen_decomposition(const Eigen::MatrixXd& a) {
  AMBRA_DEMAND(a.rows() == a.cols());
  const int n = lapack_size(a.rows());
  EigenDecomposition result;
  if (n == 0) return result;
  if (!a.allFinite()) return std::nullopt;
  Eigen::MatrixXd work_a = a, vr(n, n);
  Eigen::VectorXd wr(n), wi(n);
  double dummy = 0.0, query = 0.0;
  const int one = 1;
  int lwork = -1, info = 0;
  dgeev_("N", "V", &n, work_a.data(), &n, wr.data(), wi.data(), &dummy, &one, vr.data(), &n, &query,
         &lwork, &info, 1, 1);
  AMBRA_DEMAND(info == 0);
  lwork = optimal_work(query, 4 * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgeev_("N", "V", &n, work_a.data(), &n, wr.data(), wi.data(), &dummy, &one, vr.data(), &n,
         work.data(), &lwork, &info, 1, 1);
  if (info != 0) return std::nullopt;
  result.values.resize(n);
  result.vectors.resize(n, n);
  // A complex pair is stored as two real columns: v_j = VR(:, j) + i VR(:, j+1), v_{j+1} = v̄_j.
  for (int j = 0; j < n; ++j) {
    result.values(j) = {wr(j), wi(j)};
    if (wi(j) != 0.0 && j + 1 < n) {
      result.values(j + 1) = {wr(j + 1), wi(j + 1)};
      for (int i = 0; i < n; ++i) {
        result.vectors(i, j) = {vr(i, j), vr(i, j + 1)};
        result.vectors(i, j + 1) = {vr(i, j), -vr(i, j + 1)};
      }
      ++j;
    } else {
      result.vectors.col(j) = vr.col(j).cast<std::complex<double>>();
    }
  }
  return result;
}

std::optional<GeneralizedEigenvalues> dense_generalized_eigenvalues(const Eigen::MatrixXd& a,
                                                                    const Eigen::MatrixXd& b) {
  AMBRA_DEMAND(a.rows() == a.cols() && b.rows() == a.rows() && b.cols() == a.cols());
  const int n = lapack_size(a.rows());
  GeneralizedEigenvalues result;
  if (n == 0) return result;
  if (!a.allFinite() || !b.allFinite()) return std::nullopt;
  Eigen::MatrixXd work_a = a, work_b = b;
  Eigen::VectorXd alphar(n), alphai(n);
  result.beta.resize(n);
  double dummy = 0.0, query = 0.0;
  const int one = 1;
  int lwork = -1, info = 0;
  dggev3_("N", "N", &n, work_a.data(), &n, work_b.data(), &n, alphar.data(), alphai.data(),
          result.beta.data(), &dummy, &one, &dummy, &one, &query, &lwork, &info, 1, 1);
  if (info != 0) return std::nullopt;
  lwork = optimal_work(query, 8 * n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dggev3_("N", "N", &n, work_a.data(), &n, work_b.data(), &n, alphar.data(), alphai.data(),
          result.beta.data(), &dummy, &one, &dummy, &one, work.data(), &lwork, &info, 1, 1);
  if (info != 0) return std::nullopt;
  result.alpha.resize(n);
  for (int k = 0; k < n; ++k) result.alpha(k) = {alphar(k), alphai(k)};
  return result;
}

HessenbergForm hessenberg_form(const Eigen::MatrixXd& a) {
  AMBRA_DEMAND(a.rows() == a.cols() && a.allFinite());
  const int n = lapack_size(a.rows());
  HessenbergForm result{a, Eigen::MatrixXd::Identity(n, n)};
  if (n <= 1) return result;
  const int ilo = 1, ihi = n;
  std::vector<double> tau(static_cast<std::size_t>(n - 1));
  double query = 0.0;
  int lwork = -1, info = 0;
  dgehrd_(&n, &ilo, &ihi, result.h.data(), &n, tau.data(), &query, &lwork, &info);
  AMBRA_DEMAND(info == 0);
  lwork = optimal_work(query, n);
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgehrd_(&n, &ilo, &ihi, result.h.data(), &n, tau.data(), work.data(), &lwork, &info);
  AMBRA_DEMAND(info == 0);
  // dgehrd leaves the reflectors below the subdiagonal; dorghr forms Q from a copy of them.
  result.q = result.h;
  lwork = -1;
  dorghr_(&n, &ilo, &ihi, result.q.data(), &n, tau.data(), &query, &lwork, &info);
  AMBRA_DEMAND(info == 0);
  lwork = optimal_work(query, n);
  work.resize(static_cast<std::size_t>(lwork));
  dorghr_(&n, &ilo, &ihi, result.q.data(), &n, tau.data(), work.data(), &lwork, &info);
  AMBRA_DEMAND(info == 0);
  for (int j = 0; j < n; ++j) {
    for (int i = j + 2; i < n; ++i) result.h(i, j) = 0.0;
  }
  return result;
}

}  // namespace ambra::numerics
