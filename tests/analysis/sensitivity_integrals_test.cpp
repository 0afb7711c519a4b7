#include "ambra/analysis/sensitivity_integrals.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ambra/analysis/limits.hpp"
#include "ambra/lti/hinf_norm.hpp"
#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/levitation_bearing.hpp"
#include "support/mbc500.hpp"
#include "support/observer_controller.hpp"

namespace ambra::analysis {
namespace {

using Complex = std::complex<double>;

using testing::mbc500;

struct Loop {
  lti::StateSpace l;
  lti::StateSpace s;
  lti::StateSpace t;
};

// L = P·C with an observer-based controller; S = (1 + L)^-1, T = L (1 + L)^-1.
Loop close(const lti::StateSpace& plant, const std::vector<Complex>& regulator,
           const std::vector<Complex>& observer) {
  const lti::StateSpace c = testing::observer_controller(plant, regulator, observer);
  const lti::StateSpace l = lti::series(c, plant);
  const lti::StateSpace one = lti::StateSpace::Gain(Eigen::MatrixXd::Identity(1, 1));
  return {l, lti::feedback(one, l), lti::feedback(l, one)};
}

const std::vector<Complex> kRegulator{{-400.0, 300.0}, {-400.0, -300.0}, {-1500.0, 0.0}};
const std::vector<Complex> kObserver{{-2000.0, 0.0}, {-2500.0, 0.0}, {-3000.0, 0.0}};

TEST(SensitivityIntegrals, PositionSensedLoopMeetsBodeAndEveryBound) {
  const auto pz = models::unstable_pole_and_zero(mbc500());
  const Loop loop = close(models::position_sensed_plant(mbc500()), kRegulator, kObserver);
  ASSERT_TRUE(lti::is_stable(loop.s));

  // Eq. 10: the issue asks for agreement to 1e-6; the quadrature is good to ~1e-9.
  const IntegralRelation bode = bode_integral_of_loop(loop.l);
  EXPECT_NEAR(bode.predicted, std::numbers::pi * pz.p0_rad_s, 1e-9 * bode.predicted);
  EXPECT_NEAR(bode.numerical, bode.predicted, 1e-6 * bode.predicted);
  // Poisson of T at p0: zero unless the controller put RHP zeros into L (then their Blaschke
  // terms); 1e-6 absolute on a quantity of order one.
  const IntegralRelation poisson_t = poisson_integral_of_complementary(loop.l, pz.p0_rad_s);
  EXPECT_NEAR(poisson_t.numerical, poisson_t.predicted, 1e-6);
  // Poisson-Jensen holds at any real point, here z0, which is no zero of the PM loop.
  const IntegralRelation poisson_s = poisson_integral_of_sensitivity(loop.l, pz.z0_rad_s);
  EXPECT_NEAR(poisson_s.numerical, poisson_s.predicted, 1e-6);

  const double s_peak = lti::hinf_norm(loop.s).value;
  const double t_peak = lti::hinf_norm(loop.t).value;
  const HighFrequencyConstraint c = measure_constraint(loop.l);
  EXPECT_EQ(c.relative_degree, 4);  // plant 3 + strictly proper observer controller 1
  EXPECT_GT(s_peak, 1.0);
  EXPECT_GT(t_peak, 1.0);
  EXPECT_GE(s_peak, theorem3_sensitivity_pm(pz.p0_rad_s, c));
  EXPECT_GE(t_peak, theorem4_complementary_pm(pz.p0_rad_s, c));
}

TEST(SensitivityIntegrals, SelfSensingLoopMeetsPoissonAndEveryBound) {
  const auto pz = models::unstable_pole_and_zero(mbc500());
  const Loop loop = close(models::self_sensing_plant(mbc500()), kRegulator, kObserver);
  ASSERT_TRUE(lti::is_stable(loop.s));
  const double b_cm = self_sensing_bound(pz.p0_rad_s, pz.z0_rad_s);

  // Poisson of S at z0 equals log B_CM plus the terms of any unstable controller poles.
  const IntegralRelation poisson_s = poisson_integral_of_sensitivity(loop.l, pz.z0_rad_s);
  EXPECT_GE(poisson_s.predicted, std::log(b_cm) - 1e-12);
  EXPECT_NEAR(poisson_s.numerical, poisson_s.predicted, 1e-6 * std::abs(poisson_s.predicted));
  const IntegralRelation poisson_t = poisson_integral_of_complementary(loop.l, pz.p0_rad_s);
  EXPECT_GE(poisson_t.predicted, std::log(b_cm) - 1e-12);
  EXPECT_NEAR(poisson_t.numerical, poisson_t.predicted, 1e-6 * std::abs(poisson_t.predicted));
  const IntegralRelation bode = bode_integral_of_loop(loop.l);
  EXPECT_NEAR(bode.numerical, bode.predicted, 1e-6 * bode.predicted);

  const double s_peak = lti::hinf_norm(loop.s).value;
  const double t_peak = lti::hinf_norm(loop.t).value;
  const HighFrequencyConstraint c = measure_constraint(loop.l);
  EXPECT_EQ(c.relative_degree, 2);  // plant 1 + controller 1
  EXPECT_GE(s_peak, b_cm);
  EXPECT_GE(t_peak, b_cm);
  EXPECT_GE(s_peak, theorem5_sensitivity_cm(pz.p0_rad_s, pz.z0_rad_s, c));
  EXPECT_GE(t_peak, theorem6_complementary_cm(pz.p0_rad_s, pz.z0_rad_s, c));
}

TEST(SensitivityIntegrals, RejectsLoopsOutsideTheTheorems) {
  // Relative degree 1: 1/(s - 1) has Bode integral π·1 - (π/2)·lim sL = π/2, not π·p.
  const lti::StateSpace l1(Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Ones(1, 1),
                           Eigen::MatrixXd::Constant(1, 1, 3.0), Eigen::MatrixXd::Zero(1, 1));
  EXPECT_THROW(bode_integral_of_loop(l1), std::invalid_argument);
  EXPECT_THROW(poisson_integral_of_sensitivity(l1, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::analysis
