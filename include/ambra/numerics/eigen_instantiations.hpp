#pragma once

// Explicit instantiation declarations of the Eigen decompositions ambra uses on dynamic-size
// real and complex matrices. Their definitions are compiled once, in
// src/numerics/eigen_instantiations_*.cpp; every other translation unit of ambra sees these
// declarations (through the precompiled header, see src/CMakeLists.txt) and so does not compile
// the same Schur, QZ, SVD and LU code again: about a fifth of an Eigen-heavy file's compile time
// (geometry/numerical_range.cpp alone: 38 s → 31 s at -O3, 80 s → 59 s under the sanitizers).
// Correctness never depends on it: a translation unit without this header simply instantiates
// what it uses itself.

#include <Eigen/Dense>

// X(decomposition, matrix) for each pair; the instantiation files pick their share.
#define AMBRA_EIGEN_SVDS(X)        \
  X(JacobiSVD, Eigen::MatrixXd)    \
  X(JacobiSVD, Eigen::MatrixXcd)

#define AMBRA_EIGEN_REAL_EIGENSOLVERS(X)        \
  X(EigenSolver, Eigen::MatrixXd)               \
  X(SelfAdjointEigenSolver, Eigen::MatrixXd)    \
  X(GeneralizedEigenSolver, Eigen::MatrixXd)    \
  X(RealQZ, Eigen::MatrixXd)                    \
  X(RealSchur, Eigen::MatrixXd)                 \
  X(HessenbergDecomposition, Eigen::MatrixXd)   \
  X(Tridiagonalization, Eigen::MatrixXd)

#define AMBRA_EIGEN_COMPLEX_EIGENSOLVERS(X)     \
  X(ComplexEigenSolver, Eigen::MatrixXcd)       \
  X(SelfAdjointEigenSolver, Eigen::MatrixXcd)   \
  X(ComplexSchur, Eigen::MatrixXcd)             \
  X(HessenbergDecomposition, Eigen::MatrixXcd)  \
  X(Tridiagonalization, Eigen::MatrixXcd)

#define AMBRA_EIGEN_FACTORIZATIONS(X)       \
  X(PartialPivLU, Eigen::MatrixXd)          \
  X(PartialPivLU, Eigen::MatrixXcd)         \
  X(FullPivLU, Eigen::MatrixXd)             \
  X(FullPivLU, Eigen::MatrixXcd)            \
  X(HouseholderQR, Eigen::MatrixXd)         \
  X(HouseholderQR, Eigen::MatrixXcd)        \
  X(ColPivHouseholderQR, Eigen::MatrixXd)   \
  X(ColPivHouseholderQR, Eigen::MatrixXcd)  \
  X(LLT, Eigen::MatrixXd)                   \
  X(LDLT, Eigen::MatrixXd)

#define AMBRA_EIGEN_DECLARE_INSTANTIATION(decomposition, matrix) \
  extern template class Eigen::decomposition<matrix>;

AMBRA_EIGEN_SVDS(AMBRA_EIGEN_DECLARE_INSTANTIATION)
AMBRA_EIGEN_REAL_EIGENSOLVERS(AMBRA_EIGEN_DECLARE_INSTANTIATION)
AMBRA_EIGEN_COMPLEX_EIGENSOLVERS(AMBRA_EIGEN_DECLARE_INSTANTIATION)
AMBRA_EIGEN_FACTORIZATIONS(AMBRA_EIGEN_DECLARE_INSTANTIATION)

#undef AMBRA_EIGEN_DECLARE_INSTANTIATION
