// Issue 6's benchmarks: the μ upper bound of the compressor's 4×4 bearing-input loop (K_B's four
// current-stiffness factors in [0.5, 1.5], an LFT of the loop at each frequency) over 1 000
// log-spaced frequencies (1 Hz – 2 kHz) at top speed — mixed μ (real scalars, D–G LMI) and
// complex μ (the same blocks complex, D scaling) — against the region method (the paper's 20-
// angle eigenvalue regions with their real-axis cut) on the same frequencies in the same run.
// Each μ point is the bisection of MuOptions (relative 1e-4) with DSDP; the LFT evaluation is
// included in every benchmark, so the ratios compare whole analyses.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "ambra/analysis/region_sweep.hpp"
#include "ambra/analysis/robustness.hpp"
#include "ambra/analysis/structured_singular_value.hpp"
#include "compressor.hpp"

namespace {

using namespace ambra;

const std::vector<double>& grid_rad_s() {
  static const std::vector<double> g = bench::log_spaced_rad_s(1000);
  return g;
}

void run_mu(benchmark::State& state, bool mixed) {
  const double speed = bench::kSpeeds[1];
  const analysis::UncertaintyLft lft(bench::compressor(), speed,
                                     analysis::GainBox{0.5, 1.5, 1.0, 1.0});
  const analysis::BlockStructure structure =
      mixed ? lft.structure() : analysis::complexified(lft.structure());
  analysis::MuOptions options;
  options.compute_lower = false;
  options.real_scaling_ratio = 3.0;  // as the machine sweeps
  double peak = 0.0;
  long solves = 0;
  for (auto _ : state) {
    for (double w : grid_rad_s()) {
      const analysis::MuBounds b =
          analysis::structured_singular_value(lft.evaluate({0.0, w}), structure, options);
      peak = std::max(peak, b.upper);
      solves += b.lmi_solves;
    }
    benchmark::DoNotOptimize(peak);
  }
  state.counters["peak_mu"] = peak;
  state.counters["lmi_per_frequency"] =
      static_cast<double>(solves) / (1000.0 * static_cast<double>(state.iterations()));
}

void BM_RegionMethod1000(benchmark::State& state) {
  for (auto _ : state) {
    const analysis::RegionSweep r =
        analysis::sweep_fixed_angle_regions(bench::compressor(), bench::kSpeeds[1], grid_rad_s());
    benchmark::DoNotOptimize(r);
  }
}

void BM_ComplexMuUpper1000(benchmark::State& state) { run_mu(state, false); }
void BM_MixedMuUpper1000(benchmark::State& state) { run_mu(state, true); }

BENCHMARK(BM_RegionMethod1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ComplexMuUpper1000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MixedMuUpper1000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
