#include "ambra/analysis/machine_frequency.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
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

// The phase margins against brute force, without the loci's branch tracking: the eigenvalues of
// L0(jω) on 20 000 log-spaced frequencies over the analysis range, a crossover wherever the
// number of eigenvalues outside the unit circle changes, its phase from the eigenvalue nearest
// the circle on either side. The grid step (3.8e-4 in log ω) moves a crossover's phase by far
// less than the 0.05° allowed; every reported crossover is checked to lie on the circle (a fresh
// eigensolver at its frequency, 1e-9) with the margin 180° − |arg λ| it reports (1e-6 deg).
TEST(MachineFrequency, PhaseMarginsAgreeWithABruteForceSearch) {
  const models::AmbMachine machine = testing::lantto_compressor();
  for (double rpm : {0.0, 50000.0}) {
    const double speed = models::rpm_to_rad_s(rpm);
    const MachineLoci r = analyze_machine_loci(machine, speed);
    const models::MachineLoop loop(machine, speed);
    const auto eigenvalues = [&](double w) {
      return Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(
                 loop.open_loop(cd(0.0, w), models::LoopBreakPoint::kBearingInput), false)
          .eigenvalues();
    };
    ASSERT_FALSE(r.gain_crossovers.empty());
    for (const LocusCrossing& c : r.gain_crossovers) {
      const Eigen::VectorXcd l = eigenvalues(2.0 * std::numbers::pi * c.frequency_hz);
      Eigen::Index at = 0;
      (l.array().abs() - 1.0).abs().minCoeff(&at);
      EXPECT_NEAR(std::abs(l(at)), 1.0, 1e-9) << rpm << " 1/min, " << c.frequency_hz << " Hz";
      // The margin is signed by the side of −1 the locus passes; its size is 180° − |arg λ|.
      EXPECT_NEAR(std::abs(c.margin), 180.0 - std::abs(std::arg(l(at))) * 180.0 / std::numbers::pi,
                  1e-6);
    }
    MachineFrequencyOptions range;
    const int points = 20000;
    double brute = std::numeric_limits<double>::infinity();
    int crossings = 0;
    Eigen::VectorXcd previous;
    for (int k = 0; k < points; ++k) {
      const double hz =
          range.min_frequency_hz * std::pow(range.max_frequency_hz / range.min_frequency_hz,
                                            static_cast<double>(k) / (points - 1));
      const Eigen::VectorXcd l = eigenvalues(2.0 * std::numbers::pi * hz);
      if (k > 0 && (l.array().abs() > 1.0).count() != (previous.array().abs() > 1.0).count()) {
        ++crossings;
        for (const Eigen::VectorXcd* side : {static_cast<const Eigen::VectorXcd*>(&previous), &l}) {
          Eigen::Index at = 0;
          (side->array().abs() - 1.0).abs().minCoeff(&at);
          brute =
              std::min(brute, 180.0 - std::abs(std::arg((*side)(at))) * 180.0 / std::numbers::pi);
        }
      }
      previous = l;
    }
    EXPECT_GE(crossings, 1) << rpm;
    EXPECT_NEAR(r.min_phase_margin_deg, brute, 0.05) << rpm << " 1/min";
  }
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

// Reported peaks are peaks, not grid maxima: each of σ̄(S), σ̄(T) and |S_ii| at both break points
// against an independent dense evaluation (S = (I + L0)⁻¹ by Eigen's LU) on 4001 log-spaced
// points within ±2 % of the reported frequency. The reported value is attained (golden section to
// 1e-12 in log ω between its distinct grid neighbours), so the dense maximum may not exceed it
// beyond rounding, and the dense grid must come as close to it as its spacing allows (bounds
// below). At 50 000 1/min σ̄(S_out) is 2.80659, not the grid's 2.80611.
TEST(MachineFrequency, ReportedPeaksAgreeWithADenseEvaluation) {
  const models::AmbMachine machine = testing::lantto_compressor();
  for (double rpm : {0.0, 50000.0}) {
    const double speed = models::rpm_to_rad_s(rpm);
    const MachineSensitivity r = analyze_machine_sensitivity(machine, speed);
    const models::MachineLoop loop(machine, speed);
    const auto check = [&](const GridPeak& peak, models::LoopBreakPoint at, int channel) {
      ASSERT_EQ(peak.status, GridPeak::Status::kOk);
      double dense = 0.0;
      for (int k = 0; k <= 4000; ++k) {
        const double w = peak.omega_rad_s * std::pow(1.02, (k - 2000) / 2000.0);
        const Eigen::MatrixXcd l = loop.open_loop(cd(0.0, w), at);
        const Eigen::Index n = l.rows();
        const Eigen::MatrixXcd s = (Eigen::MatrixXcd::Identity(n, n) + l).partialPivLu().inverse();
        const double v =
            channel == -1 ? Eigen::JacobiSVD<Eigen::MatrixXcd>(s).singularValues()(0)
            : channel == -2
                ? Eigen::JacobiSVD<Eigen::MatrixXcd>(Eigen::MatrixXcd::Identity(n, n) - s)
                      .singularValues()(0)
                : std::abs(s(channel, channel));
        dense = std::max(dense, v);
      }
      // No point of ±2 % around the reported peak is higher than it: the golden section has
      // closed its bracket to rounding (1e-12 relative; the evaluations are the same arithmetic).
      // And the dense points come as close as their spacing allows: 1e-5 relative in ω puts the
      // nearest within 5e-6 of the peak, where a hump of relative half-width ≥ 1 % falls by at
      // most ½(5e-6/1e-2)² ≈ 1.3e-7 (bound 2e-7).
      EXPECT_LE(dense, peak.value * (1.0 + 1e-12)) << rpm << " channel " << channel;
      EXPECT_GE(dense, peak.value * (1.0 - 2e-7)) << rpm << " channel " << channel;
    };
    for (const auto& [a, at] : {std::pair{&r.input, models::LoopBreakPoint::kBearingInput},
                                std::pair{&r.output, models::LoopBreakPoint::kSensorOutput}}) {
      check(a->sensitivity_peak, at, -1);
      check(a->complementary_peak, at, -2);
      for (std::size_t i = 0; i < a->channel_sensitivity_peaks.size(); ++i) {
        check(a->channel_sensitivity_peaks[i], at, static_cast<int>(i));
      }
    }
    // The zones are judged on the refined peaks.
    for (std::size_t i = 0; i < r.input_channels.size(); ++i) {
      EXPECT_EQ(r.input_channels[i].peak, r.input.channel_sensitivity_peaks[i].value);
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
