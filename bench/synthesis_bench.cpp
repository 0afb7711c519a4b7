// Controller synthesis (issue 8): what one step of each search costs, against the analysis it
// repeats.
//  - Table 3's CM, min ‖S‖∞ design as a whole, and its H∞ γ-iteration alone (each trial one
//    SB10FD plus ambra's stability and Hamiltonian-norm checks) against a single sub-optimal
//    synthesis at the γ the iteration ends with (the baseline: one trial).
//  - One objective evaluation of the compressor's modal tuning (certified diagram at both speeds
//    plus the D-scaled bending band) against the plain certified diagram at both speeds.
#include <benchmark/benchmark.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/io/levitation_bearing_file.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/models/levitation_bearing.hpp"
#include "ambra/synthesis/bearing_synthesis.hpp"
#include "ambra/synthesis/hinf_synthesis.hpp"
#include "ambra/synthesis/mixed_sensitivity.hpp"
#include "ambra/synthesis/modal_tuning.hpp"
#include "compressor.hpp"

namespace {

using namespace ambra;

const models::LevitationBearingParameters& mbc500() {
  static const models::LevitationBearingParameters b =
      io::read_levitation_bearing_file(std::string(AMBRA_SOURCE_DIR) + "/examples/mbc500.toml")
          .bearing;
  return b;
}

synthesis::BearingSynthesisOptions table3_cm_s() {
  synthesis::BearingSynthesisOptions o;
  o.configuration = synthesis::BearingConfiguration::kSelfSensing;
  o.target = synthesis::SynthesisTarget::kSensitivity;
  return o;
}

// The whole Table 3 design: γ-iterated synthesis, then the loop's norms and the measured
// Constraint 1 (61 ω_c candidates, ρ on 200 points per decade, golden-section refinement).
void BM_Table3Design(benchmark::State& state) {
  const synthesis::BearingSynthesisOptions o = table3_cm_s();
  for (auto _ : state) {
    benchmark::DoNotOptimize(synthesis::synthesize_bearing_controller(mbc500(), o).achieved);
  }
}
BENCHMARK(BM_Table3Design)->Unit(benchmark::kMillisecond);

// The generalized plant of that design: [S; εKS] on the CM plant normalized to |P(j p0)| = 1.
const synthesis::GeneralizedPlant& table3_plant() {
  static const synthesis::GeneralizedPlant g = [] {
    const lti::StateSpace p = models::self_sensing_plant(mbc500());
    const double p0 = models::unstable_pole_and_zero(mbc500()).p0_rad_s;
    const std::vector<double> w = {p0};
    const double scale = 1.0 / std::abs(lti::frequency_response(p, w).values[0](0, 0));
    const lti::StateSpace normalized(p.a(), p.b(), scale * p.c(), scale * p.d());
    return synthesis::mixed_sensitivity_plant(
        normalized, {lti::StateSpace::Gain(Eigen::MatrixXd::Identity(1, 1)),
                     lti::StateSpace::Gain(Eigen::MatrixXd::Constant(1, 1, 1e-5)), std::nullopt});
  }();
  return g;
}

void BM_HinfGammaIteration(benchmark::State& state) {
  int trials = 0;
  for (auto _ : state) {
    const synthesis::HinfSynthesisResult r = synthesis::synthesize_hinf(table3_plant(), {});
    trials = static_cast<int>(r.trials.size());
    benchmark::DoNotOptimize(r.gamma);
  }
  state.counters["gamma_trials"] = trials;
}
BENCHMARK(BM_HinfGammaIteration)->Unit(benchmark::kMillisecond);

// Baseline: one trial (SB10FD and ambra's checks) at the γ the iteration ends with.
void BM_HinfSingleGamma(benchmark::State& state) {
  synthesis::HinfSynthesisOptions o;
  o.gamma = synthesis::synthesize_hinf(table3_plant(), {}).gamma;
  o.gamma_iteration = false;
  for (auto _ : state) {
    benchmark::DoNotOptimize(synthesis::synthesize_hinf(table3_plant(), o).gamma);
  }
}
BENCHMARK(BM_HinfSingleGamma)->Unit(benchmark::kMillisecond);

void BM_ModalTuningEvaluation(benchmark::State& state) {
  const models::AmbMachine modal = synthesis::with_modal_controller(
      bench::compressor(), synthesis::modal_equivalent(bench::compressor()));
  const synthesis::ModalTuningTargets targets;
  for (auto _ : state) {
    benchmark::DoNotOptimize(synthesis::modal_margins(modal, targets));
  }
}
BENCHMARK(BM_ModalTuningEvaluation)->Unit(benchmark::kMillisecond);

// Baseline: the certified diagram (not structured) of the same controller at the same speeds.
void BM_ModalTuningDiagramOnly(benchmark::State& state) {
  models::AmbMachine modal = synthesis::with_modal_controller(
      bench::compressor(), synthesis::modal_equivalent(bench::compressor()));
  modal.uncertainty = synthesis::ModalTuningTargets{}.uncertainty;
  analysis::GeneralizedNyquistOptions o;
  o.performance_scales = {1.0};
  o.compare_with_eigenvalues = false;
  for (auto _ : state) {
    for (double speed : bench::kSpeeds) {
      benchmark::DoNotOptimize(analysis::analyze_generalized_nyquist(modal, speed, o));
    }
  }
}
BENCHMARK(BM_ModalTuningDiagramOnly)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
