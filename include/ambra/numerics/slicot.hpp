#pragma once
// The SLICOT 5.0 Fortran routines ambra calls (Debian libslicot-dev),
// declared with gfortran's calling convention (every argument by reference, INTEGER and LOGICAL
// 32-bit, column-major arrays, a hidden length per CHARACTER argument appended at the end).
// Eigen's default column-major storage is passed directly.

#include <cstddef>

extern "C" {

// H∞ (sub)optimal controller for a given γ (Glover–Doyle formulas), continuous time.
void sb10fd_(const int* n, const int* m, const int* np, const int* ncon, const int* nmeas,
             const double* gamma, double* a, const int* lda, double* b, const int* ldb, double* c,
             const int* ldc, double* d, const int* ldd, double* ak, const int* ldak, double* bk,
             const int* ldbk, double* ck, const int* ldck, double* dk, const int* lddk,
             double* rcond, const double* tol, int* iwork, double* dwork, const int* ldwork,
             int* bwork, int* info);

// Balance & Truncate model reduction of the ALPHA-stable part (the unstable part is kept).
void ab09md_(const char* dico, const char* job, const char* equil, const char* ordsel, const int* n,
             const int* m, const int* p, int* nr, const double* alpha, double* a, const int* lda,
             double* b, const int* ldb, double* c, const int* ldc, int* ns, double* hsv,
             const double* tol, int* iwork, double* dwork, const int* ldwork, int* iwarn, int* info,
             std::size_t dico_len, std::size_t job_len, std::size_t equil_len,
             std::size_t ordsel_len);
}
