// Workload W1 of /work/shared/bench/workload.md (../shared/bench in a checkout beside shared/):
// the paper's fixed 20-angle eigenvalue regions of the compressor at 2 speeds × 2 000
// log-spaced frequencies (1 Hz – 2 kHz) with the real-axis cut of each boundary polygon; and the
// certified diagram (adaptive grid, sensor corners, structured regions over the bending band,
// margins) at the same two speeds. bench/w1_compare.sh runs it beside the numpy and Octave
// baselines on one core (see docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/analysis/region_sweep.hpp"
#include "ambra/io/machine_report.hpp"
#include "ambra/models/amb_machine.hpp"
#include "compressor.hpp"

namespace {

using namespace ambra;

using bench::compressor;
using bench::kSpeeds;

// numpy.logspace(0, log10(2000), 2000) in rad/s, as the baselines.
const std::vector<double>& w1_grid() {
  static const std::vector<double> g = bench::log_spaced_rad_s(2000);
  return g;
}

void run_w1(benchmark::State& state, bool exploit_isotropy) {
  analysis::RegionSweepOptions o;
  o.exploit_isotropy = exploit_isotropy;
  for (auto _ : state) {
    for (double speed : kSpeeds) {
      benchmark::DoNotOptimize(
          analysis::sweep_fixed_angle_regions(compressor(), speed, w1_grid(), o));
    }
  }
  state.SetItemsProcessed(state.iterations() * 2 * static_cast<long>(w1_grid().size()));
}

// ambra's W1: the isotropic split, two 2×2 closed-form eigenproblems per direction.
void BM_W1FixedAngleRegions(benchmark::State& state) { run_w1(state, true); }
BENCHMARK(BM_W1FixedAngleRegions)->Unit(benchmark::kMillisecond);

// The certified diagram the CLI computes with --structured, without the comparisons against
// closed-loop eigenvalues (exact k·I limits, sampled K_B) and without drawing polygons.
void BM_CertifiedDiagram(benchmark::State& state) {
  analysis::GeneralizedNyquistOptions o;
  o.structured = true;
  o.compare_with_eigenvalues = false;
  for (auto _ : state) {
    for (double speed : kSpeeds) {
      benchmark::DoNotOptimize(analysis::analyze_generalized_nyquist(compressor(), speed, o));
    }
  }
}
BENCHMARK(BM_CertifiedDiagram)->Unit(benchmark::kMillisecond);

// The same in the direct way: one 4×4 Hermitian eigenproblem per direction and frequency.
// Registered last: run before the certified diagram it left that one 30 % slower (heap state
// after ~10⁶ small allocations), which is not the diagram's cost.
void BM_W1FixedAngleRegions4x4Eigen(benchmark::State& state) { run_w1(state, false); }
BENCHMARK(BM_W1FixedAngleRegions4x4Eigen)->Unit(benchmark::kMillisecond);

}  // namespace

// --w1-json=FILE writes ambra's W1 answer (the real-axis cut of every region at both speeds) for
// the cross-check of bench/w1_compare.sh against the numpy baseline, then exits.
int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--w1-json=", 0) == 0) {
      nlohmann::json out = nlohmann::json::array();
      for (double speed : kSpeeds) {
        out.push_back(
            io::to_json(analysis::sweep_fixed_angle_regions(compressor(), speed, w1_grid())));
      }
      std::ofstream(arg.substr(10)) << out.dump() << "\n";
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
