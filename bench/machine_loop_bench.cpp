// The compressor of paper 000: L0(jω) by the block path (the fast path of sweeps) against the
// state-space path (balanced Hessenberg), 2 speeds × 10 000 frequencies, and closed-loop poles
// at 200 speeds. Run: build/release/bench/machine_loop_bench (see docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <complex>
#include <string>
#include <vector>

#include "ambra/lti/frequency_grid.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/amb_loop.hpp"
#include "compressor.hpp"

namespace {

using namespace ambra;

using bench::compressor;
using bench::kSpeeds;

const std::vector<double>& grid() {
  static const std::vector<double> g =
      lti::log_grid(2 * 3.14159265 * 1.0, 2 * 3.14159265 * 2000.0, 10000);
  return g;
}

void BM_OpenLoopBlockPath(benchmark::State& state) {
  for (auto _ : state) {
    for (double speed : kSpeeds) {
      const models::MachineLoop loop(compressor(), speed);
      for (double w : grid()) {
        benchmark::DoNotOptimize(loop.open_loop({0.0, w}, models::LoopBreakPoint::kBearingInput));
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * 2 * static_cast<long>(grid().size()));
}
BENCHMARK(BM_OpenLoopBlockPath)->Unit(benchmark::kMillisecond);

void BM_OpenLoopStateSpacePath(benchmark::State& state) {
  for (auto _ : state) {
    for (double speed : kSpeeds) {
      const lti::StateSpace ss =
          models::open_loop_state_space(compressor(), speed, models::LoopBreakPoint::kBearingInput);
      benchmark::DoNotOptimize(lti::frequency_response(ss, grid()));
    }
  }
  state.SetItemsProcessed(state.iterations() * 2 * static_cast<long>(grid().size()));
}
BENCHMARK(BM_OpenLoopStateSpacePath)->Unit(benchmark::kMillisecond);

void BM_ClosedLoopPoles200Speeds(benchmark::State& state) {
  for (auto _ : state) {
    for (int i = 0; i < 200; ++i) {
      const double speed = models::rpm_to_rad_s(50000.0) * i / 199.0;
      benchmark::DoNotOptimize(lti::poles(models::closed_loop_state_space(compressor(), speed)));
    }
  }
}
BENCHMARK(BM_ClosedLoopPoles200Speeds)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
