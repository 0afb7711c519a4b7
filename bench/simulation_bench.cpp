// Time-domain simulation (issue 9).
//  - One second of simulated time of the compressor at 50 000 1/min with saturation active (an
//    unbalance of ISO grade G 250 drives the coils into the current and voltage limits), against
//    the same second with the linear actuator of eq. A1 (the baseline: same rotor, controller and
//    integrator, no magnetic circuit).
//  - The hammer test's gain sweep of 20 runs (0.5 ... 2.4, 0.5 s each) on all cores, against the
//    same sweep on one thread.
#include <benchmark/benchmark.h>

#include <vector>

#include "ambra/simulation/time_simulation.hpp"
#include "compressor.hpp"

namespace {

using namespace ambra;

// The bench machine: examples/lantto-compressor.toml's machine with its magnetics and touchdown.
const models::AmbMachine& machine() { return bench::compressor(); }

simulation::SimulationOptions saturated_second(simulation::ActuatorModel actuator) {
  simulation::SimulationOptions o;
  o.duration_s = 1.0;
  o.actuator = actuator;
  o.speed.start_rad_s = o.speed.end_rad_s = models::rpm_to_rad_s(50000.0);
  o.gravity_m_s2 = 9.81;
  o.use_touchdown = false;
  o.unbalance = simulation::iso1940_unbalance(machine(), 250.0, o.speed.start_rad_s);
  return o;
}

void one_second(benchmark::State& state, simulation::ActuatorModel actuator) {
  const simulation::SimulationOptions o = saturated_second(actuator);
  simulation::SimulationResult r;
  for (auto _ : state) {
    r = simulation::simulate(machine(), o);
    benchmark::DoNotOptimize(r);
  }
  state.counters["steps"] = static_cast<double>(r.accepted_steps + r.rejected_steps);
  state.counters["at_V_max"] = r.peaks.voltage_saturated_fraction;
  state.counters["at_I_max"] = r.peaks.current_limited_fraction;
}
void BM_OneSecondAt50000RpmSaturated(benchmark::State& state) {
  one_second(state, simulation::ActuatorModel::kNonlinear);
}
void BM_OneSecondAt50000RpmLinearBaseline(benchmark::State& state) {
  one_second(state, simulation::ActuatorModel::kLinear);
}
BENCHMARK(BM_OneSecondAt50000RpmSaturated)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OneSecondAt50000RpmLinearBaseline)->Unit(benchmark::kMillisecond);

void hammer_sweep(benchmark::State& state, unsigned threads) {
  const simulation::SimulationOptions o = simulation::hammer_test_options(0.0);
  const std::vector<double> gains = simulation::paper_gain_factors();
  for (auto _ : state) {
    benchmark::DoNotOptimize(simulation::simulate_gain_sweep(machine(), o, gains, threads));
  }
}
void BM_HammerSweep20RunsAllCores(benchmark::State& state) { hammer_sweep(state, 0); }
void BM_HammerSweep20RunsOneThread(benchmark::State& state) { hammer_sweep(state, 1); }
BENCHMARK(BM_HammerSweep20RunsAllCores)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_HammerSweep20RunsOneThread)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
