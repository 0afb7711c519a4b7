// The rotor from its geometry (issue 20): building and reducing a 100-element rotor, against the
// dense generalized symmetric eigensolve Kφ = ω²Mφ of the same matrices (Eigen's, the step the
// free-free modes take) as the baseline in the same run; and the poles of the full
// finite-element model on passive supports over 51 speeds (≈ 400 degrees of freedom in the two
// planes), the Campbell diagram of `ambra rotor`. Targets of the issue: the reduction under
// 20 ms, the full Campbell under 2 s.
#include <benchmark/benchmark.h>

#include "ambra/analysis/supported_rotor.hpp"
#include "ambra/models/finite_element_rotor.hpp"

namespace {

using ambra::models::RotorGeometry;

// A stepped steel shaft of 1 m in 10 sections, two bearings and sensors, a disk; 10 mm
// elements: 100 elements, 101 nodes, 202 degrees of freedom per plane.
RotorGeometry hundred_element_rotor() {
  RotorGeometry g;
  g.materials = {{"steel", 211e9, 211e9 / 2.6, 7810.0}};
  for (int i = 0; i < 10; ++i) {
    ambra::models::ShaftSection s;
    s.length_m = 0.1;
    s.outer_diameter_left_m = s.outer_diameter_right_m = i % 3 == 0 ? 0.08 : 0.06;
    g.shaft.push_back(s);
  }
  g.disks = {{"impeller", 0.9, 5.0, 0.03, 0.02}};
  g.bearing_positions_m = {0.2, 0.8};
  g.sensor_positions_m = {0.2, 0.8};
  g.supports = {{"left", 0.2, 1e7, 0.0, 0.0, 1e7, 100.0, 0.0, 0.0, 100.0},
                {"right", 0.8, 1e7, 0.0, 0.0, 1e7, 100.0, 0.0, 0.0, 100.0}};
  g.max_element_length_m = 0.01;
  return g;
}

void BM_GeneralizedEigensolveBaseline(benchmark::State& state) {
  const ambra::models::FiniteElementRotor r =
      ambra::models::build_finite_element_rotor(hundred_element_rotor());
  for (auto _ : state) {
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> s(r.stiffness, r.mass);
    benchmark::DoNotOptimize(s.eigenvalues().data());
  }
  state.counters["dofs"] = r.num_dofs();
}
BENCHMARK(BM_GeneralizedEigensolveBaseline)->Unit(benchmark::kMillisecond);

void BM_BuildAndReduceHundredElements(benchmark::State& state) {
  const RotorGeometry g = hundred_element_rotor();
  ambra::models::ModalReductionOptions options;
  options.bending_modes = 4;
  options.damping_ratios = {0.005};
  for (auto _ : state) {
    const ambra::models::FiniteElementRotor r = ambra::models::build_finite_element_rotor(g);
    const ambra::models::ModalRotor m =
        ambra::models::reduce_to_modal_rotor(r, ambra::models::free_free_modes(r).value(), options);
    benchmark::DoNotOptimize(m.stiffness.data());
  }
}
BENCHMARK(BM_BuildAndReduceHundredElements)->Unit(benchmark::kMillisecond);

void BM_FullModelCampbell51Speeds(benchmark::State& state) {
  const ambra::models::FiniteElementRotor r =
      ambra::models::build_finite_element_rotor(hundred_element_rotor());
  for (auto _ : state) {
    for (int k = 0; k < 51; ++k) {
      const auto poles = ambra::models::supported_rotor_poles(r, 5000.0 * k / 50.0);
      benchmark::DoNotOptimize(poles->data());
    }
  }
  state.counters["states"] = 4 * r.num_dofs();
}
BENCHMARK(BM_FullModelCampbell51Speeds)->Unit(benchmark::kMillisecond)->Iterations(1);

// The same 51 speeds as `ambra rotor --campbell` computes them: shift-and-invert Arnoldi on the
// full model for every pole up to 5 kHz (the Campbell's default band), mode and whirl labels
// included (analysis::sweep_supported_rotor_campbell).
void BM_FullModelCampbell51SpeedsShiftInvert(benchmark::State& state) {
  const ambra::models::FiniteElementRotor r =
      ambra::models::build_finite_element_rotor(hundred_element_rotor());
  const ambra::models::FreeFreeModes modes = ambra::models::free_free_modes(r).value();
  ambra::analysis::CampbellOptions options;
  options.speeds = 51;
  options.max_speed_rad_s = 5000.0;
  options.max_frequency_hz = static_cast<double>(state.range(0));
  std::size_t listed = 0;
  for (auto _ : state) {
    const ambra::analysis::SupportedRotorEigenproblem problem(
        r, modes, ambra::models::ModalReductionOptions{});
    const ambra::analysis::CampbellResult c =
        ambra::analysis::sweep_supported_rotor_campbell(problem, options, "bench");
    listed = c.points.back().poles.size();
    benchmark::DoNotOptimize(c.points.data());
  }
  state.counters["states"] = 4 * r.num_dofs();
  state.counters["poles_at_top_speed"] = static_cast<double>(listed);
}
BENCHMARK(BM_FullModelCampbell51SpeedsShiftInvert)
    ->Arg(1000)
    ->Arg(5000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
