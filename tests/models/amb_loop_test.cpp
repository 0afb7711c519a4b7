#include "ambra/models/amb_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "ambra/lti/frequency_grid.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/constants.hpp"
#include "support/lantto_compressor.hpp"

namespace ambra::models {
namespace {

using cd = std::complex<double>;
using numerics::kPi;

// Distance from z to the nearest element of set.
double distance_to_set(cd z, const std::vector<cd>& set) {
  double best = std::numeric_limits<double>::infinity();
  for (const cd& p : set) best = std::min(best, std::abs(z - p));
  return best;
}

// Eigenvalues are computed by a backward-stable QR iteration on a balanced 32-state matrix whose
// norm is ~4e7; 1e-7 relative to |λ| is far above that rounding (~1e-9 for the smallest poles
// of interest) and far below any modelling effect tested here.
constexpr double kPoleRelTol = 1e-7;

void expect_pole(const std::vector<cd>& poles, cd expected, const char* what) {
  EXPECT_LE(distance_to_set(expected, poles), kPoleRelTol * std::max(1.0, std::abs(expected)))
      << what << ": expected pole " << expected;
}

TEST(AmbLoop, CurrentLoopPoleIsKiOverLdyn) {
  const AmbMachine m = testing::lantto_compressor();
  // A1: G_B1 = k_C k_I / (L_dyn s + k_I) has its pole at −k_I/L_dyn = −75/0.042 = −1785.714 rad/s,
  // one per bearing channel (4), decoupled from the rotor in the plant's A matrix.
  const std::vector<cd> p = lti::poles(plant_state_space(m, 0.0));
  const int count = static_cast<int>(std::count_if(p.begin(), p.end(), [](cd z) {
    return std::abs(z - cd(-75.0 / 0.042, 0.0)) < kPoleRelTol * 1785.0;
  }));
  EXPECT_EQ(count, 4);
}

TEST(AmbLoop, FreeBendingModeFromModalStiffnessAndMass) {
  AmbMachine m = testing::lantto_compressor();
  for (RadialBearing& b : m.bearings) b.negative_stiffness_n_per_m = 0.0;
  // Without negative stiffness and at standstill the modes decouple: the bending poles solve
  // M33 s² + D33 s + K33 = 0 (ω_n = √(37.5e6/0.99) = 6154.6 rad/s = 979.5 Hz, ζ = 35/(2√(K33
  // M33)) = 0.00287), the rigid modes are four double poles at 0 per direction.
  const double w = std::sqrt(37.5e6 / 0.99);
  const double zeta = 35.0 / (2.0 * std::sqrt(37.5e6 * 0.99));
  EXPECT_NEAR(w / (2 * kPi), 979.5, 0.05);
  EXPECT_NEAR(zeta, 0.00287, 5e-6);
  const std::vector<cd> p = lti::poles(plant_state_space(m, 0.0));
  expect_pole(p, cd(-zeta * w, w * std::sqrt(1 - zeta * zeta)), "bending");
  const int at_origin =
      static_cast<int>(std::count_if(p.begin(), p.end(), [](cd z) { return std::abs(z) < 1e-6; }));
  EXPECT_EQ(at_origin, 8);  // translation and tilt, x and y, each a double pole
}

TEST(AmbLoop, RigidBodyUnstablePolesFromNegativeStiffness) {
  AmbMachine m = testing::lantto_compressor();
  // Decouple the bending mode from the bearings (its B_b row to zero) so that the rigid block
  // solves exactly the 2×2 problem det(M_r s² − k_p B_r B_rᵀ) = 0 with
  // B_r = [[1, 1], [0.26, −0.27]]: s² are the eigenvalues of M_r⁻¹ k_p B_r B_rᵀ.
  m.rotor.bearing_input.row(2).setZero();
  const double kp = 1.3e6;
  const double a11 = kp * 2.0 / 40.7;
  const double a12 = kp * (0.26 - 0.27) / 40.7;
  const double a21 = kp * (0.26 - 0.27) / 1.22;
  const double a22 = kp * (0.26 * 0.26 + 0.27 * 0.27) / 1.22;
  const double tr = a11 + a22;
  const double disc = std::sqrt(0.25 * tr * tr - (a11 * a22 - a12 * a21));
  const double s_translation = std::sqrt(0.5 * tr - disc);  // ≈ √(2.6e6/40.7) = 252.7 rad/s
  const double s_tilt = std::sqrt(0.5 * tr + disc);         // ≈ √(1.3e6·0.1405/1.22) = 386.9
  EXPECT_NEAR(s_translation, 252.7, 0.2);
  EXPECT_NEAR(s_tilt, 386.9, 0.2);
  const std::vector<cd> p = lti::poles(plant_state_space(m, 0.0));
  for (double s : {s_translation, -s_translation, s_tilt, -s_tilt}) expect_pole(p, s, "rigid");

  // With the bending mode coupled back in (the full A3 model) the unstable poles move by the
  // small B_b k_p B_bᵀ coupling to bending: under 0.1 % here (252.81 and 387.01 rad/s).
  const std::vector<cd> full = lti::poles(plant_state_space(testing::lantto_compressor(), 0.0));
  EXPECT_LE(distance_to_set(s_translation, full), 1e-3 * s_translation);
  EXPECT_LE(distance_to_set(s_tilt, full), 1e-3 * s_tilt);
}

// One mode in x and y with the A2 coupling: with r = q_x + j q_y the equations become
// M s² + (D − jΩG) s + K − jΩD = 0 and its mirror with +j, whose roots are closed forms.
std::vector<cd> whirl_roots(double mass, double damping, double stiffness, double gyro,
                            double speed, bool circulatory) {
  std::vector<cd> roots;
  for (double sign : {-1.0, 1.0}) {
    const cd b = damping + sign * cd(0, 1) * speed * gyro;
    const cd c = stiffness + (circulatory ? sign * cd(0, 1) * speed * damping : cd(0));
    const cd root = std::sqrt(b * b - 4.0 * mass * c);
    roots.push_back((-b + root) / (2.0 * mass));
    roots.push_back((-b - root) / (2.0 * mass));
  }
  return roots;
}

TEST(AmbLoop, GyroscopicAndCirculatoryTermsMatchClosedFormWhirl) {
  AmbMachine m = testing::lantto_compressor();
  for (RadialBearing& b : m.bearings) b.negative_stiffness_n_per_m = 0.0;
  m.rotor.gyroscopic(1, 2) = m.rotor.gyroscopic(2, 1) = 0.0;  // decouple tilt from bending
  const double speed = rpm_to_rad_s(50000.0);
  for (bool circulatory : {true, false}) {
    m.rotor.circulatory_damping = circulatory;
    const std::vector<cd> p = lti::poles(plant_state_space(m, speed));
    for (const cd& r : whirl_roots(0.99, 35.0, 37.5e6, 0.145, speed, circulatory)) {
      expect_pole(p, r, "bending whirl");
    }
    // Free tilt (K = 0, D = 0): s = 0 and s = ±jΩ I_p/I_t, the nutation of a free rotor.
    for (const cd& r : whirl_roots(1.22, 0.0, 0.0, 0.055, speed, circulatory)) {
      if (std::abs(r) > 1.0) expect_pole(p, r, "tilt nutation");
    }
  }
}

// The block path evaluates small products; the state-space path solves a balanced 32-state
// Hessenberg system. Their difference is rounding of the state-space path, which grows as |L|
// rolls off (~|s|⁻⁵) relative to ε‖A‖: up to 2 kHz (past Figure 4's 1100 Hz and the bending
// mode) it stays below 1e-10 relative, the requirement. The grid includes the pole-aware
// clusters around the lightly damped bending poles (ζ ≈ 0.003).
TEST(AmbLoop, BlockAndStateSpaceEvaluationsAgree) {
  const AmbMachine m = testing::lantto_compressor();
  constexpr double kAgreement = 1e-10;
  for (double rpm : {0.0, 25000.0, 50000.0}) {
    const double speed = rpm_to_rad_s(rpm);
    const MachineLoop loop(m, speed);
    for (LoopBreakPoint at : {LoopBreakPoint::kBearingInput, LoopBreakPoint::kSensorOutput}) {
      const lti::StateSpace ss = open_loop_state_space(m, speed, at);
      const lti::HessenbergRealization hess(ss);
      const std::vector<double> grid =
          lti::pole_aware_grid(lti::poles(ss), 2 * kPi * 0.1, 2 * kPi * 2000.0);
      double worst = 0.0;
      for (double w : grid) {
        lti::ResponseStatus a_status, b_status;
        const Eigen::MatrixXcd a = loop.open_loop(cd(0, w), at, &a_status);
        const Eigen::MatrixXcd b = hess.evaluate(cd(0, w), &b_status);
        ASSERT_EQ(a_status, lti::ResponseStatus::kOk);
        ASSERT_EQ(b_status, lti::ResponseStatus::kOk);
        worst = std::max(worst, (a - b).norm() / b.norm());
      }
      EXPECT_LT(worst, kAgreement) << "speed " << rpm << " rpm";
    }
  }
}

// The compressor with paper 000's proposed translatory/rotary structure: T_S and the coupling
// from its rigid-body modes, a PID per modal channel (different gains, the same shape) after the
// common low-pass, and a complex pole–zero pair on the tilt channel.
AmbMachine modal_compressor() {
  AmbMachine m = testing::lantto_compressor();
  const ModalStructure modal = modal_structure(m.rotor, rigid_body_modes(m.rotor));
  m.controller.coupling = modal.coupling;
  m.controller.sensor_transform = modal.sensor_transform;
  m.controller.blocks = {{PidBlock{49800.0, 0.15, 109.0, 0.0002}, {0}},
                         {PidBlock{1890.0, 0.2, 4.1, 0.0002}, {1}},
                         {LowPass2Block{3500.0, 0.15}, {}},
                         {PoleZeroPairBlock{2.0 * kPi * 1000.0, 0.1, 2.0 * kPi * 900.0, 0.2}, {1}}};
  return m;
}

// Closed form of the modal structure: T_S inverts C_S's rigid-body columns and the coupling
// inverts B_b's rigid-body rows (translation and tilt are modes 0 and 1 of the compressor).
TEST(AmbLoop, ModalStructureInvertsTheRigidBodyColumnsAndRows) {
  const AmbMachine m = testing::lantto_compressor();
  ASSERT_EQ(rigid_body_modes(m.rotor), (std::vector<int>{0, 1}));
  const ModalStructure modal = modal_structure(m.rotor, {0, 1});
  const Eigen::MatrixXd cs = m.rotor.sensor_output.leftCols(2);
  const Eigen::MatrixXd bb = m.rotor.bearing_input.topRows(2);
  // 1e-14: a 2×2 inverse of entries of order 1.
  EXPECT_LT((modal.sensor_transform * cs - Eigen::MatrixXd::Identity(2, 2)).norm(), 1e-14);
  EXPECT_LT((bb * modal.coupling - Eigen::MatrixXd::Identity(2, 2)).norm(), 1e-14);
  EXPECT_THROW(modal_structure(m.rotor, {0}), MachineFieldError);
}

// The three evaluations of a modal controller (the block path, the isotropic halves and the
// state space) agree as they do for the decentralized one.
TEST(AmbLoop, ModalControllerEvaluationsAgree) {
  const AmbMachine m = modal_compressor();
  validate_machine(m);
  constexpr double kAgreement = 1e-10;  // as BlockAndStateSpaceEvaluationsAgree
  for (double rpm : {0.0, 50000.0}) {
    const double speed = rpm_to_rad_s(rpm);
    const MachineLoop loop(m, speed);
    const lti::StateSpace ss = open_loop_state_space(m, speed, LoopBreakPoint::kBearingInput);
    EXPECT_EQ(ss.num_states(),
              plant_state_space(m, speed).num_states() + controller_state_space(m).num_states());
    const lti::HessenbergRealization hess(ss);
    for (double hz : {1.0, 40.0, 250.0, 900.0, 979.0, 1500.0}) {
      const cd s(0, 2 * kPi * hz);
      const Eigen::MatrixXcd a = loop.open_loop(s, LoopBreakPoint::kBearingInput);
      lti::ResponseStatus status = lti::ResponseStatus::kAtPole;
      const Eigen::MatrixXcd b = hess.evaluate(s, &status);
      ASSERT_EQ(status, lti::ResponseStatus::kOk);
      EXPECT_LT((a - b).norm(), kAgreement * b.norm()) << rpm << " rpm, " << hz << " Hz";
      Eigen::MatrixXcd plus, minus;
      loop.isotropic_open_loop(s, LoopBreakPoint::kBearingInput, plus, minus, &status);
      ASSERT_EQ(status, lti::ResponseStatus::kOk);
      const Eigen::Index nb = m.rotor.num_bearings();
      // An isotropic loop is [[P, Q], [−Q, P]] and its forward half L₊ = P + iQ (the
      // U-transform of IsotropicHalvesAreTheWhirlBlocksOfTheFullLoop, written out).
      const Eigen::MatrixXcd expected_plus =
          a.topLeftCorner(nb, nb) + cd(0, 1) * a.topRightCorner(nb, nb);
      EXPECT_LT((plus - expected_plus).norm(), kAgreement * a.norm()) << rpm << " " << hz;
    }
  }
}

TEST(AmbLoop, IsotropicHalvesAreTheWhirlBlocksOfTheFullLoop) {
  // Uᴴ L0 U = blockdiag(L₊, L₋) with U = [[I, I], [iI, −iI]]/√2, computed independently here
  // from the 4×4 block path. Both paths solve systems with Z(s) (condition up to ~1e6 near the
  // rigid-body poles, norm ~4e7): 1e-10 relative to ‖L0‖ is far above their rounding and far
  // below any modelling difference.
  constexpr double kAgreement = 1e-10;
  const AmbMachine m = testing::lantto_compressor();
  const Eigen::Index nb = m.rotor.num_bearings();
  Eigen::MatrixXcd u(2 * nb, 2 * nb);
  const Eigen::MatrixXcd eye = Eigen::MatrixXcd::Identity(nb, nb);
  const cd i(0, 1);
  u << eye, eye, i * eye, -i * eye;
  u /= std::sqrt(2.0);
  for (double rpm : {0.0, 50000.0}) {
    const MachineLoop loop(m, rpm_to_rad_s(rpm));
    ASSERT_TRUE(loop.is_isotropic());
    for (LoopBreakPoint at : {LoopBreakPoint::kBearingInput, LoopBreakPoint::kSensorOutput}) {
      for (double hz : {1.0, 40.0, 61.0, 250.0, 979.0, 1500.0}) {
        const cd s(0, 2 * kPi * hz);
        const Eigen::MatrixXcd full = loop.open_loop(s, at);
        Eigen::MatrixXcd plus, minus;
        lti::ResponseStatus status = lti::ResponseStatus::kAtPole;
        loop.isotropic_open_loop(s, at, plus, minus, &status);
        ASSERT_EQ(status, lti::ResponseStatus::kOk);
        const Eigen::MatrixXcd split = u.adjoint() * full * u;
        Eigen::MatrixXcd expected = Eigen::MatrixXcd::Zero(2 * nb, 2 * nb);
        expected.topLeftCorner(nb, nb) = plus;
        expected.bottomRightCorner(nb, nb) = minus;
        EXPECT_LT((split - expected).norm(), kAgreement * full.norm()) << rpm << " " << hz;
      }
    }
  }
}

TEST(AmbLoop, UnequalSensorGainsBreakIsotropy) {
  AmbMachine m = testing::lantto_compressor();
  m.sensor_gains[0] = 1.05;  // x of plane A only
  const MachineLoop loop(m, 0.0);
  EXPECT_FALSE(loop.is_isotropic());
  Eigen::MatrixXcd plus, minus;
  EXPECT_THROW(loop.isotropic_open_loop(cd(0, 10.0), LoopBreakPoint::kBearingInput, plus, minus),
               std::logic_error);
}

TEST(AmbLoop, IsotropicHalvesReportTheControllerIntegratorPole) {
  // s = 0 is the PID's integrator pole: both halves empty, status kAtPole, as open_loop().
  const MachineLoop loop(testing::lantto_compressor(), 0.0);
  Eigen::MatrixXcd plus(2, 2), minus(2, 2);
  lti::ResponseStatus status = lti::ResponseStatus::kOk;
  loop.isotropic_open_loop(cd(0, 0), LoopBreakPoint::kBearingInput, plus, minus, &status);
  EXPECT_EQ(status, lti::ResponseStatus::kAtPole);
  EXPECT_EQ(plus.size(), 0);
  EXPECT_EQ(minus.size(), 0);
}

TEST(AmbLoop, ClosedLoopStateSpaceMatchesBlockFeedbackFormula) {
  const AmbMachine m = testing::lantto_compressor();
  const double speed = rpm_to_rad_s(50000.0);
  const MachineLoop loop(m, speed);
  const lti::HessenbergRealization closed(closed_loop_state_space(m, speed));
  // (I + P G_C)⁻¹ P: the disturbance at the current reference to the sensors. The same 1e-10
  // relative agreement as the open loop, over the band where the loop matters.
  for (double hz : {1.0, 50.0, 150.0, 540.0, 975.0, 1040.0, 1500.0}) {
    const cd s(0, 2 * kPi * hz);
    const Eigen::MatrixXcd p = loop.plant(s);
    const Eigen::MatrixXcd g = loop.controller(s);
    const Eigen::MatrixXcd expected =
        (Eigen::MatrixXcd::Identity(p.rows(), p.rows()) + p * g).partialPivLu().solve(p);
    lti::ResponseStatus status;
    const Eigen::MatrixXcd got = closed.evaluate(s, &status);
    EXPECT_LT((got - expected).norm() / expected.norm(), 1e-10) << hz << " Hz";
  }
}

TEST(AmbLoop, NominalLoopIsStableAtStandstillAndTopSpeed) {
  const AmbMachine m = testing::lantto_compressor();
  // Section 4: the suspension is stable, and the bending mode stable at zero and at maximum
  // speed. The open loop has the four rigid-body RHP poles (translation and tilt, x and y).
  for (double rpm : {0.0, 50000.0}) {
    const double speed = rpm_to_rad_s(rpm);
    const std::vector<cd> open = lti::poles(plant_state_space(m, speed));
    EXPECT_EQ(std::count_if(open.begin(), open.end(), [](cd z) { return z.real() > 0.0; }), 4);
    EXPECT_TRUE(lti::is_stable(closed_loop_state_space(m, speed))) << rpm << " rpm";
  }
}

TEST(AmbLoop, BearingGainMatrixEqualsScaledCurrentStiffness) {
  // K_B = k·I at the bearing input is the same machine with every k_C scaled by k: the closed-loop
  // poles must agree (sorted by |λ|, rounding of two different 32×32 matrices: 1e-7 relative).
  AmbMachine scaled = testing::lantto_compressor();
  for (RadialBearing& b : scaled.bearings) b.current_stiffness_n_per_a *= 1.7;
  const double speed = rpm_to_rad_s(50000.0);
  auto sorted = [](std::vector<cd> p) {
    std::sort(p.begin(), p.end(), [](cd a, cd b) {
      return std::abs(a) != std::abs(b) ? std::abs(a) < std::abs(b) : a.imag() < b.imag();
    });
    return p;
  };
  const std::vector<cd> a = sorted(lti::poles(closed_loop_state_space(scaled, speed)));
  const std::vector<cd> b = sorted(lti::poles(closed_loop_state_space(
      testing::lantto_compressor(), speed, 1.7 * Eigen::MatrixXd::Identity(4, 4))));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LE(distance_to_set(a[i], b), kPoleRelTol * std::max(1.0, std::abs(a[i])));
  }
}

TEST(AmbLoop, AtPoleStatusAtTheControllerIntegrator) {
  const MachineLoop loop(testing::lantto_compressor(), 0.0);
  lti::ResponseStatus status = lti::ResponseStatus::kOk;
  EXPECT_EQ(loop.open_loop(cd(0, 0), LoopBreakPoint::kBearingInput, &status).size(), 0);
  EXPECT_EQ(status, lti::ResponseStatus::kAtPole);
  EXPECT_EQ(loop.controller(cd(0, 0), &status).size(), 0);
  EXPECT_EQ(status, lti::ResponseStatus::kAtPole);
  EXPECT_GT(loop.plant(cd(0, 0), &status).size(), 0);  // the plant has no pole at 0 (k_p ≠ 0)
  EXPECT_EQ(status, lti::ResponseStatus::kOk);
}

TEST(AmbLoop, ChannelOrderAndCouplingOfTheController) {
  const MachineLoop loop(testing::lantto_compressor(), 0.0);
  // A4 at s = j·1 rad/s: G_C = blockdiag(C, C), C = [[1, 0.36], [0.36, 1]] G_C2, and x and y do
  // not couple in the controller.
  const cd s(0, 1);
  const cd pid = 18300.0 * (1.0 + 1.0 / (0.15 * s)) + 40.0 * s / (0.0002 * s + 1.0);
  const cd lowpass = 3500.0 * 3500.0 / (s * s + 1050.0 * s + 3500.0 * 3500.0);
  const Eigen::MatrixXcd g = loop.controller(s);
  ASSERT_EQ(g.rows(), 4);
  ASSERT_EQ(g.cols(), 4);
  const double coupling[2][2] = {{1.0, 0.36}, {0.36, 1.0}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const cd expected = (i / 2 == j / 2) ? coupling[i % 2][j % 2] * pid * lowpass : cd(0);
      EXPECT_LT(std::abs(g(i, j) - expected), 1e-12 * std::abs(pid)) << i << "," << j;
    }
  }
}

}  // namespace
}  // namespace ambra::models
