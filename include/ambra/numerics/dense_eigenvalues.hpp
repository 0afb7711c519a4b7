#pragma once
// Eigenvalues of dense real matrices and pencils by LAPACK (Debian's liblapack, OpenBLAS's
// when libopenblas-serial-dev is installed): dgeev's balanced multishift QR with aggressive early
// deflation and dggev3's multishift QZ are blocked, about ten times faster than Eigen's unblocked
// iterations at n = 2000, which is what makes the 2n-dimensional Hamiltonian and crossover problems
// of a 1000-state model take seconds.

#include <Eigen/Dense>
#include <optional>

namespace ambra::numerics {

/// Eigenvalues λ of a real square matrix A (n×n), by LAPACK dgeev (balancing with dgebal 'B',
/// Hessenberg reduction, Francis multishift QR; Anderson et al., LAPACK Users' Guide, 3rd ed.,
/// 1999, §2.3.4). Conjugate pairs are exact pairs. Where dgeev's iteration does not converge,
/// Eigen's real Schur iteration with 2000 sweeps per eigenvalue, then its complex one, whose
/// shifts differ. Empty when all three fail or A is not finite.
std::optional<Eigen::VectorXcd> dense_eigenvalues(const Eigen::MatrixXd& a);

/// Eigenvalues and right eigenvectors, A V = V diag(λ) (columns of V of unit 2-norm).
struct EigenDecomposition {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
};
/// By LAPACK dgeev with JOBVR = 'V'; empty when its QR iteration did not converge or A is not
/// finite (no fallback: callers use it to go faster, never as the only way to an answer).
std::optional<EigenDecomposition> dense_eigen_decomposition(const Eigen::MatrixXd& a);

/// The pairs (α_k, β_k) of the real pencil A − λB (both n×n): det(A − λB) = 0 at λ_k = α_k/β_k,
/// infinite eigenvalues with β_k = 0 (LAPACK dggev3: blocked Hessenberg-triangular reduction and
/// multishift QZ with aggressive early deflation, Kågström & Kressner 2006).
struct GeneralizedEigenvalues {
  Eigen::VectorXcd alpha;
  Eigen::VectorXd beta;  ///< ≥ 0
};

/// dggev3 on (A, B); empty when the QZ iteration did not converge or an entry is not finite.
std::optional<GeneralizedEigenvalues> dense_generalized_eigenvalues(const Eigen::MatrixXd& a,
                                                                    const Eigen::MatrixXd& b);

/// The upper Hessenberg form H = Qᵀ A Q (Q orthogonal), by LAPACK dgehrd and dorghr (blocked
/// Householder reduction; LAPACK Users' Guide §2.4.8).
struct HessenbergForm {
  Eigen::MatrixXd h;
  Eigen::MatrixXd q;
};
/// Requires a finite square A.
HessenbergForm hessenberg_form(const Eigen::MatrixXd& a);

}  // namespace ambra::numerics
