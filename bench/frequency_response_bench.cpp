// Frequency response of a random stable 4x4 system with n states at 1000 frequencies:
// Laub's Hessenberg method (ambra's path) against a dense LU solve per frequency, in one run.
// Target (issue 2): ≥ 8x faster at n = 100 and ≥ 25x at n = 400.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "ambra/lti/frequency_grid.hpp"
#include "ambra/lti/frequency_response.hpp"

namespace {

using ambra::lti::StateSpace;

StateSpace random_stable(int n, int m, int p) {
  std::mt19937 gen(42);
  std::normal_distribution<double> normal;
  const auto random = [&](int r, int c) {
    Eigen::MatrixXd x(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) x(i, j) = normal(gen);
    return x;
  };
  Eigen::MatrixXd a = random(n, n) / std::sqrt(static_cast<double>(n));
  a.diagonal().array() -= 2.0;
  return StateSpace(a, random(n, m), random(p, n), random(p, m));
}

const std::vector<double>& grid() {
  static const std::vector<double> w = ambra::lti::log_grid(1e-2, 1e3, 1000);
  return w;
}

void BM_FrequencyResponseHessenberg(benchmark::State& state) {
  const StateSpace sys = random_stable(static_cast<int>(state.range(0)), 4, 4);
  for (auto _ : state) {
    auto r = ambra::lti::frequency_response(sys, grid());
    benchmark::DoNotOptimize(r);
  }
  state.counters["frequencies"] = static_cast<double>(grid().size());
}

void BM_FrequencyResponseDenseLu(benchmark::State& state) {
  const StateSpace sys = random_stable(static_cast<int>(state.range(0)), 4, 4);
  for (auto _ : state) {
    auto r = ambra::lti::frequency_response_dense(sys, grid());
    benchmark::DoNotOptimize(r);
  }
  state.counters["frequencies"] = static_cast<double>(grid().size());
}

}  // namespace

BENCHMARK(BM_FrequencyResponseHessenberg)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrequencyResponseDenseLu)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
