#include "ambra/analysis/machine_frequency.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::analysis {
namespace {

using cd = std::complex<double>;

bool stable_with_gain(double k, double speed) {
  models::AmbMachine m = testing::lantto_compressor();
  for (models::RadialBearing& b : m.bearings) b.current_stiffness_n_per_a *= k;
  return lti::is_stable(models::closed_loop_state_space(m, speed));
}

// The gain factor where the closed loop's eigenvalues cross the axis, by bisection to 1e-9.
double stability_limit(double stable_k, double unstable_k, double speed) {
  for (int i = 0; i < 34; ++i) {
    const double mid = 0.5 * (stable_k + unstable_k);
    (stable_with_gain(mid, speed) ? stable_k : unstable_k) = mid;
  }
  return 0.5 * (stable_k + unstable_k);
}

// Scaling k_C of every bearing scales L0 (broken at the bearing input) by a common factor, so
// the closed loop loses stability exactly where a characteristic locus passes −1/k: the loci's
// gain margins must equal the eigenvalue bisection (two independent routes). The crossings are
// refined to 1e-12 in frequency and the bisection to 1e-9 in k; 1e-6 relative covers both.
TEST(MachineFrequency, LociGainMarginsEqualTheEigenvalueStabilityLimits) {
  for (double rpm : {0.0, 50000.0}) {
    const double speed = models::rpm_to_rad_s(rpm);
    const MachineLoci r = analyze_machine_loci(testing::lantto_compressor(), speed);
    const double lower = stability_limit(1.0, 0.1, speed);
    const double upper = stability_limit(1.0, 10.0, speed);
    EXPECT_NEAR(r.max_gain_margin_lower / lower, 1.0, 1e-6) << rpm;
    EXPECT_NEAR(r.min_gain_margin_upper / upper, 1.0, 1e-6) << rpm;
  }
}

TEST(MachineFrequency, StandstillMarginsOfTheCompressor) {
  const MachineLoci r = analyze_machine_loci(testing::lantto_compressor(), 0.0);
  // Recorded in docs/machine-model.md: the tilt loses static stability at a gain factor 0.450
  // (paper: "tolerated exactly 50 % drop"), the upper limit is 2.556, the rigid-body phase
  // margin 26.0°. These pin the transcription; the paper itself gives no phase margin.
  EXPECT_NEAR(r.max_gain_margin_lower, 0.450, 0.001);
  EXPECT_NEAR(r.min_gain_margin_upper, 2.556, 0.001);
  EXPECT_NEAR(r.min_phase_margin_deg, 26.0, 0.1);
  EXPECT_GT(r.mees_excludes_fraction, r.gershgorin_excludes_fraction - 1e-12);
}

TEST(MachineFrequency, SensitivityEqualsTheStateSpaceClosedLoop) {
  // S at the plant input from the block path against the state-space closed loop:
  // (I + P G)⁻¹ P is the closed loop from input disturbance to sensors, so
  // S_in = (I + G P)⁻¹ = I − G (I + P G)⁻¹ P. 1e-9 relative: the state-space path's accuracy
  // (1e-10 on L0) times the conditioning of I + L (σ̄(S) ≈ 2.4).
  const models::AmbMachine m = testing::lantto_compressor();
  const double speed = models::rpm_to_rad_s(30000.0);
  const MachineSensitivity r = analyze_machine_sensitivity(m, speed);
  const models::MachineLoop loop(m, speed);
  const lti::HessenbergRealization closed(models::closed_loop_state_space(m, speed));
  for (std::size_t k = 0; k < r.frequency_hz.size(); k += 37) {
    const cd s(0, 2 * std::numbers::pi * r.frequency_hz[k]);
    lti::ResponseStatus status;
    const Eigen::MatrixXcd cl = closed.evaluate(s, &status);
    ASSERT_EQ(status, lti::ResponseStatus::kOk);
    const Eigen::MatrixXcd s_in = Eigen::MatrixXcd::Identity(4, 4) - loop.controller(s) * cl;
    const auto& p = r.input.points[k].sensitivities;
    EXPECT_LT((p.sensitivity - s_in).norm() / s_in.norm(), 1e-9) << r.frequency_hz[k];
  }
  EXPECT_GT(r.input.sensitivity_peak.value, 1.0);  // Bode: the peak of an unstable plant's S > 1
}

TEST(MachineFrequency, WorstZoneFollowsTheChannelPeaks) {
  // A loop near its upper gain limit (k_C at 240 % of nominal; the limit is 2.556, where a locus
  // passes −1 at 286 Hz) raises the peaks;
  // each channel's zone is ISO 14839-3's (A/B 3, B/C 4, C/D 5) and the worst is their maximum.
  models::AmbMachine m = testing::lantto_compressor();
  for (models::RadialBearing& b : m.bearings) b.current_stiffness_n_per_a *= 2.4;
  const MachineSensitivity weak = analyze_machine_sensitivity(m, 0.0);
  const MachineSensitivity nominal = analyze_machine_sensitivity(testing::lantto_compressor(), 0.0);
  char worst = 'A';
  for (std::size_t i = 0; i < weak.input_channels.size(); ++i) {
    const auto& c = weak.input_channels[i];
    EXPECT_EQ(c.zone, c.peak < 3 ? 'A' : c.peak < 4 ? 'B' : c.peak < 5 ? 'C' : 'D');
    EXPECT_GT(c.peak, nominal.input_channels[i].peak);
    worst = std::max(worst, c.zone);
  }
  EXPECT_EQ(weak.worst_zone, worst);
  EXPECT_GT(weak.worst_zone, nominal.worst_zone);
  EXPECT_EQ(nominal.worst_zone, 'A');
}

TEST(MachineFrequency, GridResolvesTheBendingResonanceAtEverySpeed) {
  const models::AmbMachine m = testing::lantto_compressor();
  for (double rpm : {0.0, 25000.0, 50000.0}) {
    const double speed = models::rpm_to_rad_s(rpm);
    const std::vector<double> grid = machine_frequency_grid(m, speed, {});
    // Every lightly damped closed-loop pole has grid points within its half-power band
    // |ω − ω_d| < ζ ω_n.
    for (const cd& p : lti::poles(models::closed_loop_state_space(m, speed))) {
      const double zeta = -p.real() / std::abs(p);
      if (p.imag() <= 0 || zeta > 0.05 || std::abs(p) > 2 * std::numbers::pi * 2000) continue;
      const int inside = static_cast<int>(std::count_if(grid.begin(), grid.end(), [&](double w) {
        return std::abs(w - p.imag()) < zeta * std::abs(p);
      }));
      EXPECT_GE(inside, 3) << rpm << " rpm, pole " << p;
    }
  }
}

TEST(MachineFrequency, BadRangeThrows) {
  MachineFrequencyOptions o;
  o.min_frequency_hz = 10.0;
  o.max_frequency_hz = 1.0;
  EXPECT_THROW(analyze_machine_loci(testing::lantto_compressor(), 0.0, o), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::analysis
