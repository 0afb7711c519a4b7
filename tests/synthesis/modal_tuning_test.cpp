#include "ambra/synthesis/modal_tuning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "ambra/io/amb_machine_file.hpp"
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
  EXPECT_NEAR(p.translation_kp / 18300.0, 2.72, 1e-12);
  // Tilt: 0.26 (0.30 - 0.36·0.31) - 0.27 (0.36·0.30 - 0.31) = 0.103524.
  EXPECT_NEAR(p.tilt_kp / 18300.0, 0.103524, 1e-12);
  EXPECT_DOUBLE_EQ(p.translation_ti_s, 0.15);
  EXPECT_DOUBLE_EQ(p.translation_td_s, 40.0 / 18300.0);
  // The neutral pair sits at the free bending frequency √(37.5e6/0.99) and cancels itself.
  EXPECT_NEAR(p.pair_zero_rad_s, std::sqrt(37.5e6 / 0.99), 1e-9);
  EXPECT_EQ(p.pair_zero_rad_s, p.pair_pole_rad_s);
  const models::AmbMachine modal = with_modal_controller(m, p);
  EXPECT_EQ(modal.controller.channel_names, (std::vector<std::string>{"translation", "tilt"}));
  EXPECT_EQ(modal.controller.blocks.size(), 4u);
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

// The committed redesign (examples/lantto-compressor-redesign.toml, written by `ambra
// synthesize`) against the original under the same uncertainty, as docs/synthesis.md states it:
// less than half the penetration of the performance circle, 20° more bending phase tolerance,
// the upper end still above 1.5; the lower end improves at top speed (0.589 -> 0.557) and gives
// up a little at standstill (0.512 -> 0.524): neither reaches the 0.5 of the target.
TEST(ModalTuning, CommittedRedesignImprovesOnTheOriginal) {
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
    EXPECT_LT(b[i].penetration, 0.5 * a[i].penetration) << i;
    EXPECT_GT(b[i].bending_phase_deg, a[i].bending_phase_deg + 20.0) << i;
    EXPECT_LT(b[i].gain_lower, 0.56) << i;
    EXPECT_GT(b[i].gain_lower, targets.uncertainty.gain_lower) << "the target is not met yet";
    EXPECT_GT(b[i].gain_upper, targets.uncertainty.gain_upper) << i;
  }
  EXPECT_LT(b[1].gain_lower, a[1].gain_lower);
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
