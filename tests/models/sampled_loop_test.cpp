#include "ambra/models/sampled_loop.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <vector>

#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/amb_loop.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::models {
namespace {

using cd = std::complex<double>;

Eigen::MatrixXd identity_gain(const AmbMachine& m) {
  return Eigen::MatrixXd::Identity(m.num_inputs(), m.num_inputs());
}

// The z-plane poles mapped to the s-plane, s = ln(z)/T.
std::vector<cd> equivalent_s_poles(const lti::StateSpace& discrete, double t) {
  std::vector<cd> s;
  for (const cd z : lti::poles(discrete)) s.push_back(std::log(z) / t);
  return s;
}

// The largest relative distance from a continuous closed-loop pole of the compressor to the
// nearest equivalent s-pole of its sampled loop, over the poles below 3000 rad/s in magnitude
// (the rigid-body modes, the integrators: |λ|T ≤ 0.03 at the coarser period below).
double largest_pole_shift(double t) {
  const AmbMachine m = testing::lantto_compressor();
  const double speed = rpm_to_rad_s(50000.0);
  SampledControl control;
  control.sample_period_s = t;
  const std::vector<cd> sampled =
      equivalent_s_poles(sampled_closed_loop_state_space(m, speed, control, identity_gain(m)), t);
  double worst = 0.0;
  for (const cd p : lti::poles(closed_loop_state_space(m, speed))) {
    if (std::abs(p) > 3000.0) continue;
    double nearest = std::numeric_limits<double>::infinity();
    for (const cd q : sampled) nearest = std::min(nearest, std::abs(q - p) / std::abs(p));
    worst = std::max(worst, nearest);
  }
  return worst;
}

// The continuous limit: as T → 0 the sampled loop's poles approach the continuous loop's, and
// to first order in T (the hold's half-sample lag and Tustin's warping shift each pole by
// O(|λ|T)): tenfold smaller T, about tenfold smaller shift (between 5× and 20×). The
// compressor at top speed, no delay.
TEST(SampledLoop, PolesApproachTheContinuousLoopAsTheSampleTimeVanishes) {
  const double coarse = largest_pole_shift(1e-5), fine = largest_pole_shift(1e-6);
  EXPECT_GT(coarse, 0.0);
  EXPECT_LT(coarse, 0.1);
  EXPECT_GT(coarse / fine, 5.0);
  EXPECT_LT(coarse / fine, 20.0);
}

// A delay of exactly one sample is a unit delay z⁻¹ on the controller's output: the sampled
// loop built with delay_s = T has the poles of the loop without delay whose controller is
// followed by a unit delay (a 2n_b-state shift register, built here by hand), to rounding
// (the two realizations differ by a permutation of states: 1e-9 relative).
TEST(SampledLoop, AOneSampleDelayIsAUnitDelayOnTheControllerOutput) {
  const AmbMachine m = testing::lantto_compressor();
  const double speed = rpm_to_rad_s(30000.0), t = 1e-4;
  SampledControl delayed;
  delayed.sample_period_s = t;
  delayed.delay_s = t;
  SampledControl prompt;
  prompt.sample_period_s = t;
  const int nb = m.num_inputs();
  const lti::StateSpace unit_delay(Eigen::MatrixXd::Zero(nb, nb), Eigen::MatrixXd::Identity(nb, nb),
                                   Eigen::MatrixXd::Identity(nb, nb),
                                   Eigen::MatrixXd::Zero(nb, nb));
  const lti::StateSpace by_hand =
      lti::feedback(sampled_plant_state_space(m, speed, prompt),
                    lti::series(sampled_controller_state_space(m, prompt), unit_delay),
                    lti::FeedbackSign::kNegative);
  std::vector<cd> a =
      lti::poles(sampled_closed_loop_state_space(m, speed, delayed, identity_gain(m)));
  std::vector<cd> b = lti::poles(by_hand);
  ASSERT_EQ(a.size(), b.size());
  for (const cd z : a) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const cd w : b) nearest = std::min(nearest, std::abs(z - w));
    EXPECT_LT(nearest, 1e-9 * std::max(1.0, std::abs(z))) << z;
  }
}

// The modified z-transform is continuous in the delay across a whole sample: τ = T and
// τ = T(1 + 1e-9) (one more held input, entering almost entirely within the period) have the
// same closed-loop poles, the latter with 2n_b more near z = 0 (the extra shift-register stage,
// which the loop barely sees). The compressor at 10 kHz, 50 000 1/min; 1e-6 relative: the
// 1e-9 change of the delay moves a pole by about 1e-9 × its phase sensitivity.
TEST(SampledLoop, PolesAreContinuousInTheDelayAcrossAWholeSample) {
  const AmbMachine m = testing::lantto_compressor();
  const double speed = rpm_to_rad_s(50000.0), t = 1e-4;
  SampledControl whole, beyond;
  whole.sample_period_s = beyond.sample_period_s = t;
  whole.delay_s = t;
  beyond.delay_s = t * (1.0 + 1e-9);
  const std::vector<cd> a =
      lti::poles(sampled_closed_loop_state_space(m, speed, whole, identity_gain(m)));
  const std::vector<cd> b =
      lti::poles(sampled_closed_loop_state_space(m, speed, beyond, identity_gain(m)));
  ASSERT_EQ(b.size(), a.size() + static_cast<std::size_t>(m.num_inputs()));
  for (const cd z : a) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const cd w : b) nearest = std::min(nearest, std::abs(z - w));
    EXPECT_LT(nearest, 1e-6 * std::max(std::abs(z), 1e-3)) << z;
  }
  const auto small = std::count_if(b.begin(), b.end(), [](cd z) { return std::abs(z) < 1e-3; });
  const auto small_before =
      std::count_if(a.begin(), a.end(), [](cd z) { return std::abs(z) < 1e-3; });
  EXPECT_EQ(small - small_before, m.num_inputs());
}

TEST(SampledLoop, BadSamplingIsRefused) {
  const AmbMachine m = testing::lantto_compressor();
  SampledControl c;
  c.sample_period_s = 0.0;
  EXPECT_THROW((void)sampled_controller_state_space(m, c), std::invalid_argument);
  c.sample_period_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)sampled_controller_state_space(m, c), std::invalid_argument);
  c.sample_period_s = 1e-4;
  c.delay_s = -1e-5;
  EXPECT_THROW((void)sampled_plant_state_space(m, 0.0, c), std::invalid_argument);
  c.delay_s = 0.0;
  c.prewarp_rad_s = 3.2e4;  // above π/T = 31 416 rad/s
  EXPECT_THROW((void)sampled_controller_state_space(m, c), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::models
