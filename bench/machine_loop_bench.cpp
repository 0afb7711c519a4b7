// The compressor of paper 000: L0(jω) by the block path (the fast path of sweeps) against the
// state-space path (balanced Hessenberg), 2 speeds × 10 000 frequencies, and closed-loop poles
// at 200 speeds. Run: build/release/bench/machine_loop_bench (see docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <complex>
#include <string>
#include <vector>

#include "ambra/io/overrides.hpp"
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

// A large modal rotor: the beam compressor with every free-free mode of its mesh kept, the full
// finite-element model of the truncation check, on meshes of 20, 10 and 6 mm (74, 130 and 216
// modes). Its plant at top speed on 200 frequencies by the block path (the isotropic halves,
// one complex LU of the modal size each) against the state-space path (one balanced Hessenberg
// reduction of the plant, 4n + 4 states, then O(n²) per frequency), the same response.
models::AmbMachine every_mode_rotor(long element_mm, long bending) {
  const std::vector<std::string> set{
      "rotor.mesh.max_element_length_m=" + std::to_string(static_cast<double>(element_mm) * 1e-3),
      "rotor.modes.bending=" + std::to_string(bending)};
  return io::read_amb_machine_file(std::string(AMBRA_SOURCE_DIR) + "/examples/beam-compressor.toml",
                                   io::parse_overrides(set))
      .machine;
}

const std::vector<double>& band_grid() {
  static const std::vector<double> g =
      lti::log_grid(2 * 3.14159265 * 1.0, 2 * 3.14159265 * 5000.0, 200);
  return g;
}

void BM_EveryModeRotorPlantBlockPath(benchmark::State& state) {
  const models::AmbMachine m = every_mode_rotor(state.range(0), state.range(1));
  const models::MachineLoop loop(m, kSpeeds[1]);
  for (auto _ : state) {
    for (double w : band_grid()) {
      Eigen::MatrixXcd plus, minus, controller;
      loop.isotropic_plant_and_controller({0.0, w}, plus, minus, controller);
      benchmark::DoNotOptimize(plus.data());
    }
  }
  state.counters["modes"] = m.rotor.num_modes();
}

void BM_EveryModeRotorPlantStateSpacePath(benchmark::State& state) {
  const models::AmbMachine m = every_mode_rotor(state.range(0), state.range(1));
  for (auto _ : state) {
    const lti::StateSpace ss = models::plant_state_space(m, kSpeeds[1]);
    benchmark::DoNotOptimize(lti::frequency_response(ss, band_grid()));
  }
  state.counters["modes"] = m.rotor.num_modes();
}

BENCHMARK(BM_EveryModeRotorPlantBlockPath)
    ->Args({20, 72})
    ->Args({10, 128})
    ->Args({6, 200})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EveryModeRotorPlantStateSpacePath)
    ->Args({20, 72})
    ->Args({10, 128})
    ->Args({6, 200})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
