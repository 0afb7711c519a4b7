#include "ambra/analysis/nyquist.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/lti/transfer_function.hpp"
#include "ambra/numerics/constants.hpp"
#include "support/coefficients.hpp"
#include "support/direct_response.hpp"
#include "support/random_matrix.hpp"

namespace ambra::analysis {
namespace {

using Complex = std::complex<double>;
using testing::Coefficients;

using numerics::kPi;

// The winding sums principal values of the phase steps around a closed contour, which telescope
// to an exact multiple of 2π: what is left is the rounding of a sum of ~1e4 angles, ~1e-12.
// 1e-9 leaves a factor ~1000 and still tells an integer from any unresolved fraction.
constexpr double kWindingIntegerTolerance = 1e-9;
// The reference closed-loop eigenvalues (QR iteration on the feedback A-matrix) carry a backward
// error ~ε·‖A_cl‖, i.e. ~1e-12 relative at most for these well-scaled loops: a pole counted as
// in the right half plane must be farther than that from the axis. Data of the fixed tests is
// asserted to clear 1e-6 relative; random seeds closer than that are skipped.
constexpr double kAxisClearance = 1e-6;

using testing::conv;
using testing::polyval;

Eigen::MatrixXcd scalar(Complex v) {
  Eigen::MatrixXcd m(1, 1);
  m(0, 0) = v;
  return m;
}

// Eigenvalues of the closed-loop A-matrix (I + L)⁻¹ by lti::feedback and lti::poles: the
// independent answer every test compares with.
struct ClosedLoopReference {
  int rhp_poles = 0;
  double clearance = 0.0;  // min |Re λ| / max(1, |λ|)
};

ClosedLoopReference closed_loop_reference(const lti::StateSpace& loop) {
  const int m = loop.num_inputs();
  const lti::StateSpace cl =
      lti::feedback(loop, lti::StateSpace::Gain(Eigen::MatrixXd::Identity(m, m)));
  ClosedLoopReference ref;
  ref.clearance = std::numeric_limits<double>::infinity();
  for (const Complex& p : lti::poles(cl)) {
    if (p.real() > 0.0) ++ref.rhp_poles;
    ref.clearance = std::min(ref.clearance, std::abs(p.real()) / std::max(1.0, std::abs(p)));
  }
  return ref;
}

// A SISO loop num(s)/den(s), evaluated directly (not through a realization) for the callback.
struct SisoLoop {
  Coefficients num, den;
  lti::TransferFunction tf() const {
    return lti::TransferFunction(lti::Polynomial(num), lti::Polynomial(den));
  }
  lti::StateSpace ss() const { return lti::to_state_space(tf()); }
  LoopFunction function() const {
    return [n = num, d = den](Complex s) { return scalar(polyval(n, s) / polyval(d, s)); };
  }
  std::vector<Complex> poles() const { return lti::Polynomial(den).roots(); }
};

struct Expected {
  int open_loop_rhp = 0;
  int open_loop_axis = 0;
  int closed_loop_rhp = 0;
};

void expect_counts(const NyquistResult& r, const Expected& e) {
  ASSERT_EQ(r.status, NyquistStatus::kOk) << "unresolved steps " << r.unresolved_steps;
  EXPECT_EQ(r.open_loop_rhp_poles, e.open_loop_rhp);
  EXPECT_EQ(r.open_loop_axis_poles, e.open_loop_axis);
  EXPECT_NEAR(r.winding_number_ccw, r.encirclements_ccw, kWindingIntegerTolerance);
  EXPECT_EQ(r.encirclements_ccw, e.open_loop_rhp - e.closed_loop_rhp);
  EXPECT_EQ(r.closed_loop_rhp_poles, e.closed_loop_rhp);
  EXPECT_EQ(r.closed_loop_stable, e.closed_loop_rhp == 0);
  EXPECT_EQ(r.unresolved_steps, 0);
}

// The three ways in: state space (Hessenberg evaluation, mirrored half contour), the direct
// callback over the full contour, and the callback with real_system.
void check_siso(const SisoLoop& l, const Expected& e, double clearance = kAxisClearance) {
  const ClosedLoopReference ref = closed_loop_reference(l.ss());
  ASSERT_GT(ref.clearance, clearance) << "test data: a closed-loop pole is near the axis";
  ASSERT_EQ(ref.rhp_poles, e.closed_loop_rhp) << "test data disagrees with the eigenvalues";
  {
    SCOPED_TRACE("state space");
    expect_counts(evaluate_nyquist_criterion(l.ss()), e);
  }
  const std::vector<Complex> poles = l.poles();
  {
    SCOPED_TRACE("callback, full contour");
    expect_counts(evaluate_nyquist_criterion(l.function(), poles), e);
  }
  {
    SCOPED_TRACE("callback, real system");
    NyquistOptions o;
    o.real_system = true;
    expect_counts(evaluate_nyquist_criterion(l.function(), poles, o), e);
  }
}

// ---- (a) stable plants, gain below and above the gain margin -------------------------------

TEST(NyquistSiso, StablePlantBelowAndAboveTheGainMargin) {
  // L = k/((s+1)(s+2)(s+3)): closed loop s³ + 6s² + 11s + 6 + k, Routh-stable for k < 60;
  // beyond, a complex pair crosses into the right half plane (N = -2).
  const Coefficients den = conv(conv({1.0, 1.0}, {1.0, 2.0}), {1.0, 3.0});
  for (double k : {1.0, 30.0, 58.0}) {
    SCOPED_TRACE(k);
    check_siso({{k}, den}, {0, 0, 0});
  }
  for (double k : {62.0, 100.0, 1e4}) {
    SCOPED_TRACE(k);
    check_siso({{k}, den}, {0, 0, 2});
  }
  // L = k/(s+1)³: GM 8.
  const Coefficients cube = conv(conv({1.0, 1.0}, {1.0, 1.0}), {1.0, 1.0});
  check_siso({{4.0}, cube}, {0, 0, 0});
  check_siso({{12.0}, cube}, {0, 0, 2});
  // Negative gain: 1 + L(0) = 1 - |k| < 0 for |k| > 1, a real closed-loop pole in the RHP.
  check_siso({{-0.5}, cube}, {0, 0, 0});
  check_siso({{-2.0}, cube}, {0, 0, 1});
}

TEST(NyquistSiso, HiddenUnstableModeCountsInBothPAndZ) {
  // A = diag(1, -3), B = [0; 1], C = [1 1]: L = 1/(s + 3), with the mode at +1 uncontrollable.
  // det(I + L) does not see it (N = 0) but P does, so Z = 1: the closed loop keeps the mode,
  // as its eigenvalues {1, -4} say.
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2);
  a << 1.0, 0.0, 0.0, -3.0;
  b << 0.0, 1.0;
  c << 1.0, 1.0;
  const lti::StateSpace loop(a, b, c, Eigen::MatrixXd::Zero(1, 1));
  ASSERT_EQ(closed_loop_reference(loop).rhp_poles, 1);
  const NyquistResult r = evaluate_nyquist_criterion(loop);
  expect_counts(r, {1, 0, 1});
  EXPECT_EQ(r.encirclements_ccw, 0);
}

TEST(NyquistSiso, BiproperLoopUsesTheFeedthrough) {
  // L = d(s - 1)/(s + 2): closed loop (1 + d)s + 2 - d, stable for -1 < d < 2.
  check_siso({{0.5, -0.5}, {1.0, 2.0}}, {0, 0, 0});
  check_siso({{3.0, -3.0}, {1.0, 2.0}}, {0, 0, 1});
}

// ---- (b) an unstable plant under PD control ------------------------------------------------

// Magnetic bearing, normalised and at bearing scale: P = 1/(s² - a²), C = K(1 + T_d s)/(τs + 1).
// Closed loop τs³ + s² + (KT_d - a²τ)s + (K - a²): Routh-stable iff K > a², KT_d > a²τ and
// T_d > τ. With a = 1, τ = 0.1, K = 2: T_d = 1 is stable (P = 1, N = 1); T_d = 0.08 < τ leaves
// a complex pair unstable (N = -1); K = 0.5 < a² leaves one real pole unstable (N = 0).
SisoLoop pd_bearing(double a, double k, double td, double tau) {
  return {{k * td, k}, conv({1.0, 0.0, -a * a}, {tau, 1.0})};
}

TEST(NyquistSiso, UnstablePlantWithPdControl) {
  check_siso(pd_bearing(1.0, 2.0, 1.0, 0.1), {1, 0, 0});
  check_siso(pd_bearing(1.0, 2.0, 0.08, 0.1), {1, 0, 2});
  check_siso(pd_bearing(1.0, 0.5, 1.0, 0.1), {1, 0, 1});
  // s = a·ŝ with a = 300 rad/s: the same loops at bearing scale.
  const double a = 300.0;
  check_siso(pd_bearing(a, 2.0 * a * a, 1.0 / a, 0.1 / a), {1, 0, 0});
  check_siso(pd_bearing(a, 2.0 * a * a, 0.08 / a, 0.1 / a), {1, 0, 2});
}

// ---- (c) integrators and undamped poles on the axis ----------------------------------------

TEST(NyquistIntegrators, PiPdControlOfUnstablePlant) {
  // L = K(T_i s + 1)(T_d s + 1)/(T_i s (s² - a²)(τs + 1)), a = 1, τ = 0.1, T_d = 1, T_i = 10:
  // K = 2 gives s⁴ + 10s³ + 19s² + 12s + 2, Routh-stable; K = 0.5 < a² gives
  // s⁴ + 10s³ + 4s² - 4.5s + 0.5, whose Routh column 1, 10, 4.45, -5.6, 0.5 changes sign twice.
  const auto loop = [](double k) {
    const double ti = 10.0, td = 1.0, tau = 0.1;
    const Coefficients num = conv({k * ti, k}, {td, 1.0});
    const Coefficients den = conv(conv({ti, 0.0}, {1.0, 0.0, -1.0}), {tau, 1.0});
    return SisoLoop{num, den};
  };
  check_siso(loop(2.0), {1, 1, 0});
  check_siso(loop(0.5), {1, 1, 2});
}

TEST(NyquistIntegrators, PureIntegrator) {
  // L = k/s: closed-loop pole -k. The only pole is at the origin (no scale: indentation 1e-6).
  check_siso({{2.0}, {1.0, 0.0}}, {0, 1, 0});
  check_siso({{-2.0}, {1.0, 0.0}}, {0, 1, 1});
}

TEST(NyquistIntegrators, DoubleIntegratorWithLead) {
  // L = k(Ts + 1)/(s²(τs + 1)): closed loop τs³ + s² + kTs + k, stable iff T > τ.
  check_siso({{1.0, 1.0}, {0.1, 1.0, 0.0, 0.0}}, {0, 2, 0});
  check_siso({{0.05, 1.0}, {0.1, 1.0, 0.0, 0.0}}, {0, 2, 2});
  // A pure double integrator with a lead at a different scale: k = 1e4, T = 1e-2, τ = 1e-3.
  check_siso({{1e4 * 1e-2, 1e4}, {1e-3, 1.0, 0.0, 0.0}}, {0, 2, 0});
}

TEST(NyquistIntegrators, UndampedResonanceOnTheAxis) {
  // L = k(s + z)/((s² + 1)(s + p)): closed loop s³ + ps² + (1 + k)s + p + kz, stable iff
  // p > z (a lead); poles ±j are indented.
  check_siso({{1.0, 0.5}, conv({1.0, 0.0, 1.0}, {1.0, 5.0})}, {0, 2, 0});
  check_siso({{1.0, 5.0}, conv({1.0, 0.0, 1.0}, {1.0, 0.5})}, {0, 2, 2});
  // With an integrator as well: L = k(s + z)²/(s(s² + 1)(s + p)²).
  const Coefficients den = conv(conv({1.0, 0.0, 1.0, 0.0}, {1.0, 5.0}), {1.0, 5.0});
  for (double k : {0.5, 2.0, 20.0, 200.0}) {
    SCOPED_TRACE(k);
    const SisoLoop l{conv({k, k * 0.5}, {1.0, 0.5}), den};
    const ClosedLoopReference ref = closed_loop_reference(l.ss());
    check_siso(l, {0, 3, ref.rhp_poles});
  }
}

TEST(NyquistIntegrators, RepeatedPolesOnTheAxis) {
  // Defective repeated poles come out of an eigenvalue solver scattered by ~ε^(1/k) relative:
  // the indentation must still go around all of them. Z is compared with the reference for a
  // range of gains (both verdicts occur).
  const Coefficients lead = conv({1.0, 0.5}, {1.0, 0.5});
  const Coefficients lag = conv({1.0, 5.0}, {1.0, 5.0});
  const Coefficients double_resonance = conv({1.0, 0.0, 1.0}, {1.0, 0.0, 1.0});
  const Coefficients triple_integrator = {1.0, 0.0, 0.0, 0.0};
  int stable = 0, unstable = 0;
  for (double k : {0.3, 3.0, 30.0, 300.0}) {
    SCOPED_TRACE(k);
    const SisoLoop resonance{conv({k}, lead), conv(double_resonance, lag)};
    const ClosedLoopReference r1 = closed_loop_reference(resonance.ss());
    check_siso(resonance, {0, 4, r1.rhp_poles});
    const SisoLoop integrator{conv({k}, conv(lead, {1.0, 0.5})),
                              conv(triple_integrator, conv(lag, {1.0, 5.0}))};
    const ClosedLoopReference r2 = closed_loop_reference(integrator.ss());
    check_siso(integrator, {0, 3, r2.rhp_poles});
    for (int z : {r1.rhp_poles, r2.rhp_poles}) (z == 0 ? stable : unstable)++;
  }
  EXPECT_GT(stable, 0);
  EXPECT_GT(unstable, 0);
}

// ---- (d) a rotor–bearing–controller loop with a lightly damped flexible mode ---------------

// Plant: rigid body 1/(s² - a²) (a = 300 rad/s, the negative stiffness) plus a flexible mode
// β/(s² + 2ζω_f s + ω_f²) at 1000 Hz with ζ = 0.003; controller: PID
// K(T_iT_d s² + T_i s + 1)/(T_i s) with a double roll-off 1/(τs + 1)², τ = 1e-4 s. Crossover
// near 1000 rad/s. At ω_f the mode adds a resonance circle of diameter ~19|β| to L (|C(jω_f)|
// ≈ 4.5e6 times the modal peak β/(2ζω_f²)): collocated (β > 0) it bulges away from -1,
// non-collocated (β < 0) it reaches around -1 for |β| beyond about 0.1.
struct RotorLoop {
  double beta;
  double a = 300.0, wf = 2.0 * kPi * 1000.0, zeta = 0.003;
  double k = 3.3e5, ti = 0.03, td = 3e-3, tau = 1e-4;

  // Block by block, as an application evaluates its loop: no realization needed.
  Complex operator()(Complex s) const {
    const Complex plant = 1.0 / (s * s - a * a) + beta / (s * s + 2.0 * zeta * wf * s + wf * wf);
    const Complex pid = k * (ti * td * s * s + ti * s + 1.0) / (ti * s);
    const Complex rolloff = 1.0 / ((tau * s + 1.0) * (tau * s + 1.0));
    return pid * rolloff * plant;
  }
  std::vector<Complex> poles() const {
    const double wd = wf * std::sqrt(1.0 - zeta * zeta);
    return {0.0, a, -a, Complex(-zeta * wf, wd), Complex(-zeta * wf, -wd), -1.0 / tau, -1.0 / tau};
  }
  lti::StateSpace ss() const {
    const lti::StateSpace controller = lti::to_state_space(
        lti::TransferFunction(lti::Polynomial({k * ti * td, k * ti, k}),
                              lti::Polynomial(conv({ti, 0.0}, {tau * tau, 2.0 * tau, 1.0}))));
    const lti::StateSpace rigid = lti::to_state_space(
        lti::TransferFunction(lti::Polynomial({1.0}), lti::Polynomial({1.0, 0.0, -a * a})));
    const lti::StateSpace mode = lti::to_state_space(lti::TransferFunction(
        lti::Polynomial({beta}), lti::Polynomial({1.0, 2.0 * zeta * wf, wf * wf})));
    return lti::series(controller, lti::parallel(rigid, mode));
  }
};

TEST(NyquistResonance, RotorLoopWithLightlyDampedModeStableAndUnstable) {
  for (double beta : {0.2, 0.05, -0.05, -0.2, -0.5}) {
    SCOPED_TRACE(beta);
    const RotorLoop rotor{beta};
    const ClosedLoopReference ref = closed_loop_reference(rotor.ss());
    ASSERT_GT(ref.clearance, kAxisClearance);
    // The collocated mode and the small non-collocated one leave the loop stable; the large
    // non-collocated ones destabilise the mode (a complex pair).
    ASSERT_EQ(ref.rhp_poles, beta > -0.1 ? 0 : 2) << "test data";
    const Expected e{1, 1, ref.rhp_poles};
    const LoopFunction f = [&](Complex s) { return scalar(rotor(s)); };
    const std::vector<Complex> poles = rotor.poles();
    const NyquistResult full = evaluate_nyquist_criterion(f, poles);
    expect_counts(full, e);
    NyquistOptions o;
    o.real_system = true;
    const NyquistResult half = evaluate_nyquist_criterion(f, poles, o);
    expect_counts(half, e);
    expect_counts(evaluate_nyquist_criterion(rotor.ss()), e);
    // The refinement is local: a few thousand evaluations, not a uniformly fine grid.
    EXPECT_LT(half.evaluations, 10000);
    EXPECT_LT(full.evaluations, 3 * half.evaluations);
  }
}

TEST(NyquistResonance, LightlyDampedUnstableOpenLoopMode) {
  // An open-loop mode with ζ = -0.003 at ω_n = 10 (P = 2), stabilised by velocity feedback:
  // L = k s/((s² - 2ζω_n s + ω_n²)(τs + 1)); closed loop τs³ + (1 - 2ζω_nτ)s² + (k - 2ζω_n +
  // ω_n²τ)s + ω_n², Routh-stable for k large enough, and unstable for k too small.
  const double wn = 10.0, zeta = 0.003, tau = 0.01;
  const Coefficients den = conv({1.0, -2.0 * zeta * wn, wn * wn}, {tau, 1.0});
  check_siso({{1.0, 0.0}, den}, {2, 0, 0});
  check_siso({{0.02, 0.0}, den}, {2, 0, 2});
}

// ---- (e) random MIMO loops -----------------------------------------------------------------

struct RandomCase {
  lti::StateSpace loop;
  ClosedLoopReference reference;
};

RandomCase random_loop(std::mt19937& gen, int m, int n) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Eigenvalues of a Gaussian matrix fill a disk of radius ~√n; a random shift to the left
  // makes open-loop stable and unstable loops both common.
  Eigen::MatrixXd a =
      testing::random_gaussian_matrix(gen, n, n) -
      1.6 * std::sqrt(static_cast<double>(n)) * unit(gen) * Eigen::MatrixXd::Identity(n, n);
  // A third of the seeds get integrators: zero columns of A put eigenvalues at s = 0.
  const double kind = unit(gen);
  if (kind < 1.0 / 3.0) a.col(0).setZero();
  if (kind < 1.0 / 6.0 && n > 1) a.col(1).setZero();
  const Eigen::MatrixXd b = testing::random_gaussian_matrix(gen, n, m);
  const double gain = std::pow(10.0, 2.0 * unit(gen) - 1.0);  // 0.1 .. 10
  const Eigen::MatrixXd c = gain * testing::random_gaussian_matrix(gen, m, n);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m, m);
  if (unit(gen) < 0.5) d = 0.3 * testing::random_gaussian_matrix(gen, m, m);
  lti::StateSpace loop(a, b, c, d);
  return {loop, closed_loop_reference(loop)};
}

void check_random_loops(int m, int n_min, int n_max, int seeds) {
  int checked = 0, unstable = 0, open_loop_unstable = 0, with_integrators = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937 gen(static_cast<unsigned>(1000 * m + seed));
    const int n = n_min + seed % (n_max - n_min + 1);
    const RandomCase rc = random_loop(gen, m, n);
    if (rc.reference.clearance < kAxisClearance) continue;
    SCOPED_TRACE(::testing::Message() << m << "x" << m << ", n = " << n << ", seed " << seed);
    const NyquistResult r = evaluate_nyquist_criterion(rc.loop);
    ASSERT_EQ(r.status, NyquistStatus::kOk);
    EXPECT_NEAR(r.winding_number_ccw, r.encirclements_ccw, kWindingIntegerTolerance);
    EXPECT_EQ(r.closed_loop_rhp_poles, rc.reference.rhp_poles);
    // The same through the callback over the full contour, evaluated by a dense solve, from a
    // base grid ten times coarser: the adaptive refinement alone must resolve the winding.
    const lti::StateSpace& loop = rc.loop;
    const LoopFunction f = [&](Complex s) { return testing::direct_response(loop, s); };
    const std::vector<Complex> poles = lti::poles(loop);
    NyquistOptions coarse;
    coarse.base_points = 200;
    const NyquistResult full = evaluate_nyquist_criterion(f, poles, coarse);
    ASSERT_EQ(full.status, NyquistStatus::kOk);
    EXPECT_EQ(full.closed_loop_rhp_poles, rc.reference.rhp_poles);
    EXPECT_EQ(full.open_loop_rhp_poles, r.open_loop_rhp_poles);
    ++checked;
    if (rc.reference.rhp_poles > 0) ++unstable;
    if (r.open_loop_rhp_poles > 0) ++open_loop_unstable;
    if (r.open_loop_axis_poles > 0) ++with_integrators;
  }
  // The seeds must exercise every branch: most are checked, both verdicts occur, unstable open
  // loops and integrators are common.
  EXPECT_GE(checked, seeds * 9 / 10);
  EXPECT_GE(unstable, seeds / 10);
  EXPECT_LE(unstable, checked - seeds / 10);
  EXPECT_GE(open_loop_unstable, seeds / 4);
  EXPECT_GE(with_integrators, seeds / 5);
}

TEST(NyquistMimo, Random2x2LoopsAgreeWithClosedLoopEigenvalues) {
  check_random_loops(2, 2, 8, 100);
}

TEST(NyquistMimo, Random4x4LoopsAgreeWithClosedLoopEigenvalues) {
  check_random_loops(4, 4, 10, 50);
}

// A loop in modal form: `modes` complex pairs with natural frequencies log-uniform over
// 1e-1..1e4 rad/s and |ζ| log-uniform over 1e-4..0.3 (one in ten unstable), plus a real pole
// and sometimes an integrator, with random input and output directions: the lightly damped,
// widely spread dynamics of a flexible rotor, which the pole-aware grid and the refinement
// must resolve.
RandomCase random_modal_loop(std::mt19937& gen, int m, int modes) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = 2 * modes + 2;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < modes; ++k) {
    const double wn = std::pow(10.0, -1.0 + 5.0 * unit(gen));
    double zeta = std::pow(10.0, -4.0 + 3.5 * unit(gen));
    if (unit(gen) < 0.1) zeta = -zeta;
    const double sigma = -zeta * wn, wd = wn * std::sqrt(1.0 - zeta * zeta);
    a.block(2 * k, 2 * k, 2, 2) << sigma, wd, -wd, sigma;
  }
  a(n - 2, n - 2) = -std::pow(10.0, -1.0 + 5.0 * unit(gen));
  a(n - 1, n - 1) = unit(gen) < 0.5 ? 0.0 : -std::pow(10.0, -1.0 + 5.0 * unit(gen));
  const Eigen::MatrixXd b = testing::random_gaussian_matrix(gen, n, m);
  const double gain = std::pow(10.0, 2.0 * unit(gen) - 1.0);
  const Eigen::MatrixXd c = gain * testing::random_gaussian_matrix(gen, m, n);
  lti::StateSpace loop(a, b, c, Eigen::MatrixXd::Zero(m, m));
  return {loop, closed_loop_reference(loop)};
}

TEST(NyquistMimo, RandomModalLoopsWithLightlyDampedModes) {
  int checked = 0, unstable = 0;
  const int seeds = 60;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937 gen(static_cast<unsigned>(5000 + seed));
    const int m = 1 + seed % 3;
    const RandomCase rc = random_modal_loop(gen, m, 2 + seed % 4);
    if (rc.reference.clearance < kAxisClearance) continue;
    SCOPED_TRACE(::testing::Message() << m << "x" << m << ", seed " << seed);
    const NyquistResult r = evaluate_nyquist_criterion(rc.loop);
    ASSERT_EQ(r.status, NyquistStatus::kOk);
    EXPECT_EQ(r.closed_loop_rhp_poles, rc.reference.rhp_poles);
    const lti::StateSpace& loop = rc.loop;
    const LoopFunction f = [&](Complex s) { return testing::direct_response(loop, s); };
    NyquistOptions coarse;
    coarse.base_points = 200;
    const NyquistResult full = evaluate_nyquist_criterion(f, lti::poles(loop), coarse);
    ASSERT_EQ(full.status, NyquistStatus::kOk);
    EXPECT_EQ(full.closed_loop_rhp_poles, rc.reference.rhp_poles);
    ++checked;
    if (rc.reference.rhp_poles > 0) ++unstable;
  }
  // Random (non-collocated) feedback destabilises lightly damped modes most of the time; some
  // closed loops stay stable all the same.
  EXPECT_GE(checked, seeds * 9 / 10);
  EXPECT_GE(unstable, seeds / 10);
  EXPECT_LE(unstable, checked - seeds / 20);
}

TEST(NyquistMimo, DetValuesAreDetOfIPlusLOnTheContour) {
  std::mt19937 gen(7);
  const RandomCase rc = random_loop(gen, 3, 6);
  const lti::StateSpace& loop = rc.loop;
  const LoopFunction f = [&](Complex s) { return testing::direct_response(loop, s); };
  const NyquistResult r = evaluate_nyquist_criterion(f, lti::poles(loop));
  ASSERT_EQ(r.status, NyquistStatus::kOk);
  ASSERT_EQ(r.contour.size(), r.det_values.size());
  ASSERT_EQ(r.contour.size(), r.omega_rad_s.size());
  // The contour starts at -jR, and the up-going axis part ends at jR.
  EXPECT_EQ(r.contour.front(), Complex(0.0, -r.contour_radius_rad_s));
  for (std::size_t k = 0; k < r.contour.size(); k += 97) {
    EXPECT_EQ(r.omega_rad_s[k], r.contour[k].imag());
    EXPECT_GE(r.contour[k].real(), 0.0);  // the contour never enters the left half plane
    const Eigen::MatrixXcd i_plus_l =
        Eigen::MatrixXcd::Identity(3, 3) + testing::direct_response(loop, r.contour[k]);
    const Complex det = i_plus_l.fullPivLu().determinant();
    // Two LU factorizations of the same matrix: their determinants differ by rounding times
    // the condition of I + L (moderate here, away from the closed-loop poles): 1e-9 relative.
    EXPECT_LE(std::abs(r.det_values[k] - det), 1e-9 * std::abs(det));
  }
  // With real_system the lower half is the mirror image of the upper half: the point i steps
  // after the real starting point u_0 (s = 0 or the rightmost point of the indentation at 0) is
  // the conjugate of the point i steps before it, det value included.
  NyquistOptions o;
  o.real_system = true;
  const NyquistResult h = evaluate_nyquist_criterion(f, lti::poles(loop), o);
  ASSERT_EQ(h.status, NyquistStatus::kOk);
  EXPECT_EQ(h.encirclements_ccw, r.encirclements_ccw);
  EXPECT_LT(h.evaluations, r.evaluations);
  const std::size_t n = h.contour.size();
  std::size_t start = n;
  for (std::size_t k = 0; k < n; ++k) {
    if (h.contour[k].imag() == 0.0 && (start == n || h.contour[k].real() < h.contour[start].real()))
      start = k;
  }
  ASSERT_LT(start, n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t mirror = (2 * start + n - k) % n;
    // The two real points (u_0 and R) are their own mirror images; det there is real only to
    // rounding.
    if (mirror == k) continue;
    EXPECT_EQ(h.contour[mirror], std::conj(h.contour[k]));
    EXPECT_EQ(h.det_values[mirror], std::conj(h.det_values[k]));
  }
}

TEST(NyquistContour, UserFrequencyRangeAndCoarseGridsGiveTheSameAnswer) {
  // The range only places the dense base grid; the contour and the refinement do the rest.
  const SisoLoop bearing = pd_bearing(300.0, 2.0 * 300.0 * 300.0, 1.0 / 300.0, 0.1 / 300.0);
  for (const auto& [lo, hi, points] : std::vector<std::tuple<double, double, int>>{
           {1.0, 1e4, 2000}, {100.0, 200.0, 2}, {0.0, 0.0, 2}, {1e-3, 1e8, 50}}) {
    SCOPED_TRACE(::testing::Message() << lo << " .. " << hi << ", " << points << " points");
    NyquistOptions o;
    o.omega_min_rad_s = lo;
    o.omega_max_rad_s = hi;
    o.base_points = points;
    expect_counts(evaluate_nyquist_criterion(bearing.ss(), o), {1, 0, 0});
    expect_counts(evaluate_nyquist_criterion(bearing.function(), bearing.poles(), o), {1, 0, 0});
  }
}

// ---- a complex (non-conjugate-symmetric) loop ----------------------------------------------

TEST(NyquistContour, ComplexLoopFunctionUsesTheFullContour) {
  // L = k/(s - p) with complex p = 1 + 3j (P = 1): closed-loop pole p - k, in the RHP iff k < 1.
  const Complex p(1.0, 3.0);
  for (double k : {2.0, 0.5}) {
    SCOPED_TRACE(k);
    const LoopFunction f = [&](Complex s) { return scalar(k / (s - p)); };
    const std::vector<Complex> poles{p};
    expect_counts(evaluate_nyquist_criterion(f, poles), {1, 0, k < 1.0 ? 1 : 0});
  }
  // L = k/(s - 2j): one axis pole with no conjugate; closed-loop pole 2j - k.
  const Complex q(0.0, 2.0);
  for (double k : {0.5, -0.5}) {
    SCOPED_TRACE(k);
    const LoopFunction f = [&](Complex s) { return scalar(k / (s - q)); };
    const std::vector<Complex> poles{q};
    expect_counts(evaluate_nyquist_criterion(f, poles), {0, 1, k < 0.0 ? 1 : 0});
  }
}

TEST(NyquistContour, HighGainClosedLoopPoleFarOutsideTheOpenLoopDynamics) {
  // L = k/(s + 1), |k| = 1e6: the closed-loop pole -1 - k lies 1e6 rad/s out, four decades
  // beyond the automatic range; the half circle must grow to enclose it.
  check_siso({{1e6}, {1.0, 1.0}}, {0, 0, 0});
  check_siso({{-1e6}, {1.0, 1.0}}, {0, 0, 1});
  const NyquistResult r = evaluate_nyquist_criterion(SisoLoop{{-1e6}, {1.0, 1.0}}.ss());
  EXPECT_GT(r.contour_radius_rad_s, 1e6);
}

TEST(NyquistContour, StaticLoopHasNoDynamics) {
  const LoopFunction f = [](Complex) { return scalar(0.5); };
  const NyquistResult r = evaluate_nyquist_criterion(f, {});
  expect_counts(r, {0, 0, 0});
  EXPECT_EQ(r.winding_number_ccw, 0.0);
}

// ---- (f) closed-loop poles on the axis -----------------------------------------------------

TEST(NyquistOnAxis, ClosedLoopPoleOnTheAxisIsReported) {
  // L = 8/(s+1)³: (s+1)³ + 8 = 0 at s = ±j√3 exactly (the gain margin is 8).
  const Coefficients cube = conv(conv({1.0, 1.0}, {1.0, 1.0}), {1.0, 1.0});
  const SisoLoop critical{{8.0}, cube};
  EXPECT_EQ(evaluate_nyquist_criterion(critical.ss()).status, NyquistStatus::kClosedLoopPoleOnAxis);
  const NyquistResult r = evaluate_nyquist_criterion(critical.function(), critical.poles());
  EXPECT_EQ(r.status, NyquistStatus::kClosedLoopPoleOnAxis);
  EXPECT_FALSE(r.closed_loop_stable);
  EXPECT_LE(r.min_relative_det, NyquistOptions{}.det_zero_tolerance);

  // L = -1/(s + 1): 1 + L = s/(s + 1), a closed-loop pole at s = 0.
  const SisoLoop origin{{-1.0}, {1.0, 1.0}};
  EXPECT_EQ(evaluate_nyquist_criterion(origin.ss()).status, NyquistStatus::kClosedLoopPoleOnAxis);
  EXPECT_EQ(evaluate_nyquist_criterion(origin.function(), origin.poles()).status,
            NyquistStatus::kClosedLoopPoleOnAxis);

  // L = k/s²: closed-loop poles ±j√k, next to the indented double pole at the origin.
  const SisoLoop double_integrator{{4.0}, {1.0, 0.0, 0.0}};
  EXPECT_EQ(evaluate_nyquist_criterion(double_integrator.ss()).status,
            NyquistStatus::kClosedLoopPoleOnAxis);
  EXPECT_EQ(
      evaluate_nyquist_criterion(double_integrator.function(), double_integrator.poles()).status,
      NyquistStatus::kClosedLoopPoleOnAxis);

  // MIMO: diag(8/(s+1)³, 1/(s+2)) has the pair ±j√3 in its first channel.
  const LoopFunction f = [&](Complex s) {
    Eigen::MatrixXcd l = Eigen::MatrixXcd::Zero(2, 2);
    l(0, 0) = 8.0 / polyval(cube, s);
    l(1, 1) = 1.0 / (s + 2.0);
    return l;
  };
  const std::vector<Complex> poles{-1.0, -1.0, -1.0, -2.0};
  EXPECT_EQ(evaluate_nyquist_criterion(f, poles).status, NyquistStatus::kClosedLoopPoleOnAxis);
}

TEST(NyquistOnAxis, ClosedLoopPolesJustOffTheAxisAreResolved) {
  // k = 8(1 ∓ 1e-6): the pair ±j√3 moves off the axis by ~5e-7 to the left or right, far above
  // det_zero_tolerance: the refinement resolves the side.
  // The reference eigenvalues of this 3-state loop are accurate to ~1e-15, so a clearance of
  // 1e-8 (the poles are 1.9e-7 off the axis, relative) still makes the reference count certain.
  const Coefficients cube = conv(conv({1.0, 1.0}, {1.0, 1.0}), {1.0, 1.0});
  check_siso({{8.0 * (1.0 - 1e-6)}, cube}, {0, 0, 0}, 1e-8);
  check_siso({{8.0 * (1.0 + 1e-6)}, cube}, {0, 0, 2}, 1e-8);
}

// ---- statuses and input checks -------------------------------------------------------------

TEST(NyquistStatus, NotWellPosedImproperAndMissingPoles) {
  // I + D = 0: the closed loop is improper.
  const lti::StateSpace minus_one(Eigen::MatrixXd::Constant(1, 1, -1.0),
                                  Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1),
                                  Eigen::MatrixXd::Constant(1, 1, -1.0));
  EXPECT_EQ(evaluate_nyquist_criterion(minus_one).status, NyquistStatus::kNotWellPosed);
  const LoopFunction minus_identity = [](Complex) { return scalar(-1.0); };
  EXPECT_EQ(evaluate_nyquist_criterion(minus_identity, {}).status, NyquistStatus::kNotWellPosed);

  // An improper loop: det(I + L) = 1 + s never settles.
  const LoopFunction improper = [](Complex s) { return scalar(s); };
  const NyquistResult r = evaluate_nyquist_criterion(improper, {});
  EXPECT_EQ(r.status, NyquistStatus::kNotResolved);
  EXPECT_FALSE(r.closed_loop_stable);

  // An evaluation budget too small for the refinement the rotor loop needs.
  const RotorLoop rotor{0.2};
  NyquistOptions tight;
  tight.max_evaluations = 500;
  const NyquistResult starved =
      evaluate_nyquist_criterion([&](Complex s) { return scalar(rotor(s)); }, rotor.poles(), tight);
  EXPECT_EQ(starved.status, NyquistStatus::kNotResolved);
  EXPECT_GT(starved.unresolved_steps, 0);

  // The integrator of k/(s(s + 1)) left out of the poles: the contour runs through s = 0.
  const SisoLoop integrating{{1.0}, {1.0, 1.0, 0.0}};
  const std::vector<Complex> partial{-1.0};
  EXPECT_EQ(evaluate_nyquist_criterion(integrating.function(), partial).status,
            NyquistStatus::kNotResolved);
  // L = 2/(s - 1) (P = 1, N = 1, stable closed loop) with its unstable pole given as stable:
  // Z = 0 - 1 < 0 cannot be.
  const SisoLoop unstable{{2.0}, {1.0, -1.0}};
  const std::vector<Complex> wrong{-1.0};
  EXPECT_EQ(evaluate_nyquist_criterion(unstable.function(), wrong).status,
            NyquistStatus::kNotResolved);
}

TEST(NyquistStatus, RejectsBadInput) {
  const std::vector<Complex> poles{-1.0};
  const LoopFunction ok = [](Complex s) { return scalar(1.0 / (s + 1.0)); };
  EXPECT_THROW(evaluate_nyquist_criterion(LoopFunction{}, poles), std::invalid_argument);
  const LoopFunction wide = [](Complex) { return Eigen::MatrixXcd::Zero(1, 2).eval(); };
  EXPECT_THROW(evaluate_nyquist_criterion(wide, poles), std::invalid_argument);
  const LoopFunction empty = [](Complex) { return Eigen::MatrixXcd(0, 0); };
  EXPECT_THROW(evaluate_nyquist_criterion(empty, poles), std::invalid_argument);
  int calls = 0;
  const LoopFunction changing = [&](Complex) {
    const Eigen::Index size = ++calls > 3 ? 2 : 1;
    return Eigen::MatrixXcd::Zero(size, size).eval();
  };
  EXPECT_THROW(evaluate_nyquist_criterion(changing, poles), std::invalid_argument);
  const std::vector<Complex> bad{Complex(std::nan(""), 0.0)};
  EXPECT_THROW(evaluate_nyquist_criterion(ok, bad), std::invalid_argument);
  NyquistOptions real;
  real.real_system = true;
  const std::vector<Complex> unpaired{Complex(-1.0, 1.0)};
  EXPECT_THROW(evaluate_nyquist_criterion(ok, unpaired, real), std::invalid_argument);

  const auto rejects = [&](auto change) {
    NyquistOptions o;
    change(o);
    EXPECT_THROW(evaluate_nyquist_criterion(ok, poles, o), std::invalid_argument);
  };
  rejects([](NyquistOptions& o) { o.base_points = 1; });
  rejects([](NyquistOptions& o) { o.max_phase_step_rad = 0.0; });
  rejects([](NyquistOptions& o) { o.max_phase_step_rad = 4.0; });
  rejects([](NyquistOptions& o) { o.max_magnitude_ratio = 1.0; });
  rejects([](NyquistOptions& o) { o.max_refinements = -1; });
  rejects([](NyquistOptions& o) { o.max_evaluations = 0; });
  rejects([](NyquistOptions& o) { o.indentation_radius_rel = 0.0; });
  rejects([](NyquistOptions& o) { o.axis_pole_tolerance = -1.0; });
  rejects([](NyquistOptions& o) { o.det_zero_tolerance = 1.0; });
  rejects([](NyquistOptions& o) { o.omega_min_rad_s = -1.0; });
  rejects([](NyquistOptions& o) {
    o.omega_min_rad_s = 10.0;
    o.omega_max_rad_s = 1.0;
  });

  const lti::StateSpace nonsquare(Eigen::MatrixXd::Constant(1, 1, -1.0),
                                  Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Ones(1, 1),
                                  Eigen::MatrixXd::Zero(1, 2));
  EXPECT_THROW(evaluate_nyquist_criterion(nonsquare), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::analysis
