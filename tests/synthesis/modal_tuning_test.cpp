#include "ambra/synthesis/modal_tuning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <variant>

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/models/amb_loop.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::synthesis {
namespace {

// The modal equivalent of A4's controller gives each rigid mode the gain it had: the diagonal of
// B_b · coupling · C_S on (translation, tilt), closed form 2.72 and 0.1035 for the appendix's
// [[1, 0.36], [0.36, 1]], B_b rows (1, 1), (0.26, -0.27) and C_S columns (1, 1), (0.30, -0.31)
// (1e-12: a few products of numbers of order 1).
TEST(ModalTuning, ModalEquivalentReproducesTheRigidModeGains) {
  const models::AmbMachine m = testing::lantto_compressor();
  const ModalControllerParameters p = modal_equivalent(m);
  EXPECT_NEAR(p.translation.kp / 18300.0, 2.72, 1e-12);
  // Tilt: 0.26 (0.30 - 0.36·0.31) - 0.27 (0.36·0.30 - 0.31) = 0.103524.
  EXPECT_NEAR(p.tilt.kp / 18300.0, 0.103524, 1e-12);
  for (const ModalChannelParameters* c : {&p.translation, &p.tilt}) {
    EXPECT_DOUBLE_EQ(c->ti_s, 0.15);
    EXPECT_DOUBLE_EQ(c->td_s, 40.0 / 18300.0);
    EXPECT_DOUBLE_EQ(c->lowpass_rad_s, 3500.0);
    EXPECT_DOUBLE_EQ(c->lowpass_zeta, 1050.0 / (2.0 * 3500.0));
    // The neutral pair sits at the free bending frequency √(37.5e6/0.99) and cancels itself.
    EXPECT_NEAR(c->pair_zero_rad_s, std::sqrt(37.5e6 / 0.99), 1e-9);
    EXPECT_EQ(c->pair_zero_rad_s, c->pair_pole_rad_s);
  }
  const models::AmbMachine modal = with_modal_controller(m, p);
  EXPECT_EQ(modal.controller.channel_names, (std::vector<std::string>{"translation", "tilt"}));
  EXPECT_EQ(modal.controller.blocks.size(), 6u);  // PID, low-pass, pair on each channel
}

// The controller peak of A4's decentralized controller has a closed form: G_C = blockdiag(C c(s),
// C c(s)) with the scalar c = PID · low-pass and C = [[1, 0.36], [0.36, 1]], so σ̄(G_C) =
// σ̄(C)|c| = 1.36 |c|. Its maximum over the band on a dense grid of 200 001 log-spaced points
// must agree with the 200-per-decade scan plus golden section to 1e-6 (the grid's own error at
// the peak, of relative curvature ~1/ζ² per decade², is below 1e-7).
TEST(ModalTuning, ControllerPeakOfTheOriginalIsTheCouplingNormTimesTheChannelFilter) {
  const models::AmbMachine m = testing::lantto_compressor();
  const ModalTuningTargets t;
  const std::vector<ModalMargins> margins = modal_margins(m, t);
  auto c = [](double f_hz) {
    const std::complex<double> s(0.0, 2.0 * std::numbers::pi * f_hz);
    const std::complex<double> pid =
        18300.0 * (1.0 + 1.0 / (0.15 * s)) + 40.0 * s / (0.0002 * s + 1.0);
    return std::abs(pid * 3500.0 * 3500.0 / (s * s + 1050.0 * s + 3500.0 * 3500.0));
  };
  double best = 0.0, best_f = 0.0;
  const double a = std::log10(t.controller_band_min_hz), b = std::log10(t.controller_band_max_hz);
  for (int k = 0; k <= 200000; ++k) {
    const double f = std::pow(10.0, a + (b - a) * k / 200000.0);
    if (c(f) > best) {
      best = c(f);
      best_f = f;
    }
  }
  for (const ModalMargins& mm : margins) {
    EXPECT_NEAR(mm.controller_peak_a_per_m / (1.36 * best), 1.0, 1e-6);
    EXPECT_NEAR(mm.controller_peak_hz / best_f, 1.0, 1e-3);
  }
}

// A short search never ends worse than its start (it keeps the best point), and every number
// of the result is the redesign's own, recomputed: modal_margins() on result.redesign agrees.
TEST(ModalTuning, ShortSearchKeepsTheBestAndRecomputesItsMargins) {
  const models::AmbMachine m = testing::lantto_compressor();
  ModalTuningOptions options;
  options.max_evaluations = 40;
  options.restarts = 0;
  int calls = 0;
  options.progress = [&](int, double) { ++calls; };
  const ModalTuningResult r = tune_modal_controller(m, options);
  EXPECT_GE(r.score, r.start_score);
  EXPECT_LE(r.evaluations, 40);
  EXPECT_EQ(calls, r.evaluations);
  const std::vector<ModalMargins> again = modal_margins(r.redesign, options.targets);
  ASSERT_EQ(again.size(), r.redesign_margins.size());
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].gain_lower, r.redesign_margins[i].gain_lower);
    EXPECT_EQ(again[i].gain_upper, r.redesign_margins[i].gain_upper);
    EXPECT_EQ(again[i].penetration, r.redesign_margins[i].penetration);
    EXPECT_EQ(again[i].bending_phase_deg, r.redesign_margins[i].bending_phase_deg);
  }
  // The original is judged against the same uncertainty as the redesign (the targets'), not
  // its file's: the same certified interval as analyze_generalized_nyquist gives for it.
  models::AmbMachine judged = m;
  judged.uncertainty = options.targets.uncertainty;
  analysis::GeneralizedNyquistOptions gn;
  gn.compare_with_eigenvalues = false;
  const auto direct = analysis::analyze_generalized_nyquist(judged, 0.0, gn);
  EXPECT_EQ(direct.robust_gain.lower, r.original_margins[0].gain_lower);
}

// σ̄ of the machine's whole controller, by its state-space realization (lti::frequency_response)
// on 40 001 log-spaced points over the targets' controller band: an evaluation independent of
// the block path modal_margins() uses (its resolution: the next test).
double dense_controller_peak(const models::AmbMachine& machine, const ModalTuningTargets& t) {
  const lti::StateSpace k = models::controller_state_space(machine);
  const double a = std::log10(t.controller_band_min_hz), b = std::log10(t.controller_band_max_hz);
  std::vector<double> w(40001);
  for (std::size_t i = 0; i < w.size(); ++i) {
    w[i] = 2.0 * std::numbers::pi *
           std::pow(10.0, a + (b - a) * static_cast<double>(i) / static_cast<double>(w.size() - 1));
  }
  const lti::FrequencyResponse r = lti::frequency_response(k, w);
  EXPECT_TRUE(r.all_ok());
  double best = 0.0;
  for (const Eigen::MatrixXcd& g : r.values) {
    best = std::max(best, Eigen::JacobiSVD<Eigen::MatrixXcd>(g).singularValues()(0));
  }
  return best;
}

// The committed redesign (examples/lantto-compressor-redesign.toml, written by `ambra
// synthesize` with its defaults) meets every target of issue 8 under the paper's full
// uncertainty at both speeds, as docs/synthesis.md states: the certified interval contains
// [0.5, 1.5], the regions stay outside the performance circle, the bending phase tolerance
// exceeds the original's. Its price, also stated there: a controller peak several times the
// original's, checked here against the dense evaluation of both controllers (2e-4: twice the
// 1e-4 each peak carries, see the next test).
TEST(ModalTuning, CommittedRedesignMeetsTheTargets) {
  const models::AmbMachine original = testing::lantto_compressor();
  const models::AmbMachine redesign =
      io::read_amb_machine_file(std::string(AMBRA_SOURCE_DIR) +
                                "/examples/lantto-compressor-redesign.toml")
          .machine;
  const ModalTuningTargets targets;
  const std::vector<ModalMargins> a = modal_margins(original, targets);
  const std::vector<ModalMargins> b = modal_margins(redesign, targets);
  ASSERT_EQ(a.size(), 2u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(b[i].nominal_stable);
    EXPECT_LE(b[i].gain_lower, targets.uncertainty.gains.bearing_lower) << i;
    EXPECT_GE(b[i].gain_upper, targets.uncertainty.gains.bearing_upper) << i;
    EXPECT_LT(b[i].penetration, 0.0) << i;
    EXPECT_GT(b[i].bending_phase_deg, a[i].bending_phase_deg) << i;
    // The original misses the lower end at top speed and enters the circle at both.
    EXPECT_GT(a[i].penetration, 0.1) << i;
    const double ratio = b[i].controller_peak_a_per_m / a[i].controller_peak_a_per_m;
    EXPECT_GT(ratio, 1.0) << i;  // the redesign buys its margins with controller gain
  }
  const double dense_ratio =
      dense_controller_peak(redesign, targets) / dense_controller_peak(original, targets);
  EXPECT_NEAR(b[0].controller_peak_a_per_m / a[0].controller_peak_a_per_m / dense_ratio, 1.0, 2e-4);
  EXPECT_GT(a[1].gain_lower, targets.uncertainty.gains.bearing_lower);
}

// The controller peak by the block path (MachineLoop::controller, 200 points per decade and
// golden section) against the state-space realization of the whole redesigned controller
// (lti::frequency_response on 40 001 log-spaced points): the two agree to 1e-4, the dense
// grid's own resolution at a resonance of ζ ≈ 0.02 (relative curvature ~1/ζ² ≈ 2500 per unit
// ln f squared, spacing 1e-4 in ln f: error ≤ 2500·(1e-4)²/8 ≈ 3e-6, with margin for the peak
// being sharper than a single second-order term).
TEST(ModalTuning, ControllerPeakAgreesWithTheStateSpaceRealization) {
  const models::AmbMachine redesign =
      io::read_amb_machine_file(std::string(AMBRA_SOURCE_DIR) +
                                "/examples/lantto-compressor-redesign.toml")
          .machine;
  const ModalTuningTargets t;
  const ModalMargins m = modal_margins(redesign, t)[0];
  const double best = dense_controller_peak(redesign, t);
  EXPECT_NEAR(m.controller_peak_a_per_m / best, 1.0, 1e-4);
  EXPECT_GE(m.controller_peak_a_per_m, best * (1.0 - 1e-9));  // the refined peak is never lower
}

TEST(ModalTuning, RejectsAControllerItCannotStartFrom) {
  models::AmbMachine m = testing::lantto_compressor();
  m.controller.blocks.push_back({models::NotchBlock{6000.0, 0.05, 0.3}, {}});
  EXPECT_THROW(modal_equivalent(m), std::invalid_argument);
  ModalTuningOptions bad;
  bad.max_evaluations = 0;
  EXPECT_THROW(tune_modal_controller(testing::lantto_compressor(), bad), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::synthesis
