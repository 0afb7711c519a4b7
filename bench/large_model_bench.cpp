// Large models (issue 19: "1 000-state models, in seconds"). The eigenvalues of one dense
// n×n matrix by LAPACK's dgeev (numerics::dense_eigenvalues, OpenBLAS when installed) against
// Eigen's EigenSolver as the baseline, in one run; and the whole `ambra lti` analysis (poles,
// zeros, H∞ norm, margins, closed loop) of a lightly damped modal loop with n states, whose
// 2n-dimensional Hamiltonian and crossover problems are where the time goes.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "ambra/analysis/lti_analysis.hpp"
#include "ambra/numerics/dense_eigenvalues.hpp"

namespace {

Eigen::MatrixXd random_matrix(int n) {
  std::mt19937 gen(19);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) x(i, j) = normal(gen);
  return x;
}

// n/2 modes ω_k log-uniform in [10, 1e5] rad/s with ζ_k in [0.005, 0.05], each coupled weakly to
// the next (a rotor-like loop: flexible modes seen by one sensor through one actuator).
ambra::models::LtiModel modal_loop(int n) {
  std::mt19937 gen(static_cast<unsigned>(n));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n), b(n, 1), c = Eigen::MatrixXd::Zero(1, n);
  for (int k = 0; k < n / 2; ++k) {
    const double w = std::pow(10.0, 1.0 + 4.0 * unit(gen)), zeta = 0.005 + 0.045 * unit(gen);
    a(2 * k, 2 * k + 1) = 1.0;
    a(2 * k + 1, 2 * k) = -w * w;
    a(2 * k + 1, 2 * k + 1) = -2.0 * zeta * w;
    if (k + 1 < n / 2) a(2 * k, 2 * k + 2) = unit(gen) - 0.5;
    c(0, 2 * k) = (2.0 * unit(gen) - 1.0) * 1e-3 * w * w;
  }
  for (int i = 0; i < n; ++i) b(i, 0) = 2.0 * unit(gen) - 1.0;
  return {"modal", "", "bench", {}, ambra::lti::StateSpace(a, b, c, Eigen::MatrixXd::Zero(1, 1))};
}

void BM_EigenvaluesEigen(benchmark::State& state) {
  const Eigen::MatrixXd a = random_matrix(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const Eigen::EigenSolver<Eigen::MatrixXd> e(a, /*computeEigenvectors=*/false);
    benchmark::DoNotOptimize(e.eigenvalues());
  }
}

void BM_EigenvaluesLapack(benchmark::State& state) {
  const Eigen::MatrixXd a = random_matrix(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto e = ambra::numerics::dense_eigenvalues(a);
    benchmark::DoNotOptimize(e);
  }
}

void BM_AnalyzeLtiModalLoop(benchmark::State& state) {
  const ambra::models::LtiModel model = modal_loop(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto r = ambra::analysis::analyze_lti(model);
    benchmark::DoNotOptimize(r);
  }
}

}  // namespace

BENCHMARK(BM_EigenvaluesEigen)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_EigenvaluesLapack)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_AnalyzeLtiModalLoop)
    ->Arg(200)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

BENCHMARK_MAIN();
