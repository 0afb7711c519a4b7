#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "ambra/io/lti_file.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/margins.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/lti/transfer_function.hpp"
#include "support/direct_response.hpp"

namespace ambra::lti {
namespace {

using Complex = std::complex<double>;
using Eigen::MatrixXd;

// Points where responses are compared: on the imaginary axis, off it on both sides, near and far
// from the poles of the examples (all of which lie in [-4, -1] unless stated).
const std::vector<Complex> kComparisonPoints{
    {0.0, 0.5}, {1.0, 2.0}, {-0.3, 0.1}, {0.0, 10.0}, {-2.5, -3.0}};

// Responses of the small examples: a realization from orthogonal transformations of
// well-scaled data reproduces G(s) to a few hundred eps relative to |G| plus the size of the
// terms that cancel in it; 1e-11 relative to max(‖G‖, 1e-3·‖D‖...) is met with a margin of ~100
// and fails for any wrong coefficient or missing mode.
constexpr double kResponseTolerance = 1e-11;

using testing::direct_response;

Complex evaluate(const std::vector<double>& descending, Complex s) {
  Complex acc = 0.0;
  for (double c : descending) acc = acc * s + c;
  return acc;
}

void expect_response(const StateSpace& sys,
                     const std::function<Eigen::MatrixXcd(Complex)>& expected,
                     double tolerance = kResponseTolerance) {
  for (const Complex& s : kComparisonPoints) {
    const Eigen::MatrixXcd want = expected(s);
    const Eigen::MatrixXcd got = direct_response(sys, s);
    ASSERT_EQ(got.rows(), want.rows());
    ASSERT_EQ(got.cols(), want.cols());
    EXPECT_LE((got - want).norm(), tolerance * std::max(1.0, want.norm())) << "at s = " << s;
  }
}

// Coefficients agree after both sides are normalized to a monic denominator, each relative to
// its own size. Round trips pass through eigenvalues and FromRoots: a coefficient comes out with
// an error of a few eps times the matching coefficient of prod(s + |λ_i|), which exceeds the
// coefficient itself by at most ~100 in these examples (lightly damped pairs): 1e-11 leaves a
// margin of ~100 and still catches any wrong coefficient. A coefficient that should be zero is
// held to 1e-11 of the largest one.
constexpr double kCoefficientTolerance = 1e-11;

void expect_coefficients(const Polynomial& got, double got_lead, const std::vector<double>& want,
                         double want_lead, const char* what) {
  ASSERT_EQ(got.degree(), static_cast<int>(want.size()) - 1) << what;
  double largest = 0.0;
  for (double v : want) largest = std::max(largest, std::abs(v / want_lead));
  for (std::size_t k = 0; k < want.size(); ++k) {
    const double w = want[k] / want_lead;
    EXPECT_NEAR(got.coefficients()[k] / got_lead, w,
                kCoefficientTolerance * (w != 0.0 ? std::abs(w) : largest))
        << what << " coefficient " << k;
  }
}

void expect_channel(const RationalFunction& got, const std::vector<double>& num,
                    const std::vector<double>& den) {
  const double got_lead = got.denominator.leading_coefficient();
  expect_coefficients(got.denominator, got_lead, den, den.front(), "denominator");
  expect_coefficients(got.numerator, got_lead, num, den.front(), "numerator");
}

RationalFunction ratio(std::vector<double> num, std::vector<double> den) {
  return RationalFunction{Polynomial(std::move(num)), Polynomial(std::move(den))};
}

TEST(Realization, SisoRealizationReproducesTheTransferFunction) {
  // (2s² - 3s + 5)/(s³ + 4s² + 6s + 4), den = (s + 2)(s² + 2s + 2), coprime (numerator roots
  // 0.75 ± 1.39j): minimal order 3.
  const std::vector<double> num{2, -3, 5}, den{1, 4, 6, 4};
  const StateSpace sys = to_state_space(TransferFunction(Polynomial(num), Polynomial(den)));
  EXPECT_EQ(sys.num_states(), 3);
  expect_response(sys, [&](Complex s) {
    return Eigen::MatrixXcd::Constant(1, 1, evaluate(num, s) / evaluate(den, s));
  });
}

TEST(Realization, MismatchSeparatesRoundingFromDroppedDynamics) {
  // A good realization: within the response tolerance above. The MBC500 position plant with its
  // s³ coefficient 1e-150 (roots -6e152 and ±296 rad/s): the staircase keeps no state, so the
  // realization is 0 and off by exactly 1 relative. A realization of another system (one mode
  // of (s + 2)(s² + 2s + 2) left out): off by order one.
  const std::vector<double> num{2, -3, 5}, den{1, 4, 6, 4};
  const TransferFunction g{Polynomial(num), Polynomial(den)};
  EXPECT_LT(realization_mismatch(g, to_state_space(g)), kResponseTolerance);
  const TransferFunction spread(Polynomial({19012.1739130}),
                                Polynomial({1e-150, 597.826086957, 0.0, -52283478.2609}));
  const StateSpace lost = to_state_space(spread);
  EXPECT_EQ(lost.num_states(), 0);
  EXPECT_DOUBLE_EQ(realization_mismatch(spread, lost), 1.0);
  EXPECT_GT(realization_mismatch(spread, lost), kMaxRealizationMismatch);
  const TransferFunction other(Polynomial({2.0, -3.0, 5.0}), Polynomial({1.0, 2.0, 2.0}));
  EXPECT_GT(realization_mismatch(g, to_state_space(other)), 0.1);
}

TEST(Realization, BiproperChannelKeepsItsDirectTerm) {
  // (3s² + s + 2)/(2s² + s + 8): D = 3/2, order 2.
  const std::vector<double> num{3, 1, 2}, den{2, 1, 8};
  const StateSpace sys = to_state_space(TransferFunction(Polynomial(num), Polynomial(den)));
  EXPECT_EQ(sys.num_states(), 2);
  EXPECT_DOUBLE_EQ(sys.d()(0, 0), 1.5);
  expect_response(sys, [&](Complex s) {
    return Eigen::MatrixXcd::Constant(1, 1, evaluate(num, s) / evaluate(den, s));
  });
}

// G = [1/((s+1)(s+2))  1/(s+3); 1/(s+1)  (s+4)/(s+3)]. Minors: the entries, and
// det G = (s+4)/((s+1)(s+2)(s+3)) - 1/((s+1)(s+3)) = 2/((s+1)(s+2)(s+3)); their least common
// denominator (s+1)(s+2)(s+3) gives McMillan degree 3.
TransferFunction mimo_example() {
  return TransferFunction(
      {{ratio({1}, {1, 3, 2}), ratio({1}, {1, 3})}, {ratio({1}, {1, 1}), ratio({1, 4}, {1, 3})}},
      {"current_x", "current_y"}, {"position_x", "position_y"});
}

Eigen::MatrixXcd mimo_example_response(Complex s) {
  Eigen::MatrixXcd g(2, 2);
  g << 1.0 / ((s + 1.0) * (s + 2.0)), 1.0 / (s + 3.0), 1.0 / (s + 1.0), (s + 4.0) / (s + 3.0);
  return g;
}

TEST(Realization, MimoRealizationHasTheMcMillanDegree) {
  const StateSpace sys = to_state_space(mimo_example());
  EXPECT_EQ(sys.num_states(), 3);
  EXPECT_EQ(sys.input_names(), (std::vector<std::string>{"current_x", "current_y"}));
  EXPECT_EQ(sys.output_names(), (std::vector<std::string>{"position_x", "position_y"}));
  expect_response(sys, mimo_example_response);
}

TEST(Realization, ColumnChannelsShareTheirLeastCommonDenominator) {
  // [1/((s+1)(s+2)); 1/((s+1)(s+3))]: least common denominator (s+1)(s+2)(s+3), order 3 (a
  // product of the denominators would have 4 states, one of them a duplicate of s = -1).
  const TransferFunction g({{ratio({1}, {1, 3, 2})}, {ratio({1}, {1, 4, 3})}});
  const StateSpace sys = to_state_space(g);
  EXPECT_EQ(sys.num_states(), 3);
  expect_response(sys, [](Complex s) {
    Eigen::MatrixXcd v(2, 1);
    v << 1.0 / ((s + 1.0) * (s + 2.0)), 1.0 / ((s + 1.0) * (s + 3.0));
    return v;
  });
}

TEST(Realization, RankOneMimoReducesToItsMcMillanDegree) {
  // [1/(s+1) 2/(s+1); 1/(s+2) 2/(s+2)] = [1/(s+1); 1/(s+2)] [1 2]: McMillan degree 2, while
  // each column on its own needs both poles (4 states before the staircase).
  const TransferFunction g(
      {{ratio({1}, {1, 1}), ratio({2}, {1, 1})}, {ratio({1}, {1, 2}), ratio({2}, {1, 2})}});
  const StateSpace sys = to_state_space(g);
  EXPECT_EQ(sys.num_states(), 2);
  expect_response(sys, [](Complex s) {
    Eigen::MatrixXcd v(2, 2);
    v << 1.0 / (s + 1.0), 2.0 / (s + 1.0), 1.0 / (s + 2.0), 2.0 / (s + 2.0);
    return v;
  });
}

TEST(Realization, ZeroAndConstantChannels) {
  // [0  2; 1/(s+1)  0]: one state, D = [0 2; 0 0].
  const TransferFunction g(
      {{RationalFunction{}, ratio({2}, {1})}, {ratio({1}, {1, 1}), RationalFunction{}}});
  const StateSpace sys = to_state_space(g);
  EXPECT_EQ(sys.num_states(), 1);
  MatrixXd d(2, 2);
  d << 0, 2, 0, 0;
  EXPECT_EQ(sys.d(), d);
  expect_response(sys, [](Complex s) {
    Eigen::MatrixXcd v(2, 2);
    v << 0.0, 2.0, 1.0 / (s + 1.0), 0.0;
    return v;
  });
  const TransferFunction back = to_transfer_function(sys);
  EXPECT_TRUE(back.channel(0, 0).numerator.is_zero());
  EXPECT_TRUE(back.channel(1, 1).numerator.is_zero());
  expect_channel(back.channel(0, 1), {2}, {1});
  expect_channel(back.channel(1, 0), {1}, {1, 1});
}

TEST(Realization, ImproperTransferFunctionIsRejected) {
  // (s² + 1)/(s + 1) has no state-space realization.
  const TransferFunction g(Polynomial({1, 0, 1}), Polynomial({1, 1}), "u", "y");
  EXPECT_THROW(to_state_space(g), std::invalid_argument);
  try {
    (void)to_state_space(g);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("improper"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'u'"), std::string::npos) << e.what();
  }
}

TEST(Realization, RejectsBadTolerances) {
  const StateSpace sys = to_state_space(mimo_example());
  EXPECT_THROW(to_state_space(mimo_example(), -1.0), std::invalid_argument);
  EXPECT_THROW(minimal_realization(sys, std::nan("")), std::invalid_argument);
  EXPECT_THROW(to_transfer_function(sys, 2.0), std::invalid_argument);
}

TEST(Realization, TransferFunctionOfAKnownStateSpace) {
  // Gilbert realization of [1/(s+1) 2/(s+3); 1/(s+1) 1/(s+1)]: each channel of the 3-state
  // system sees a single mode, the others must cancel.
  MatrixXd a = Eigen::Vector3d(-1.0, -1.0, -3.0).asDiagonal();
  MatrixXd b(3, 2), c(2, 3);
  b << 1, 0, 1, 1, 0, 2;
  c << 1, 0, 1, 0, 1, 0;
  const StateSpace sys(a, b, c, MatrixXd::Zero(2, 2), {"i1", "i2"}, {"x", "y"});
  const TransferFunction g = to_transfer_function(sys);
  EXPECT_EQ(g.input_names(), (std::vector<std::string>{"i1", "i2"}));
  EXPECT_EQ(g.output_names(), (std::vector<std::string>{"x", "y"}));
  expect_channel(g.channel(0, 0), {1}, {1, 1});
  expect_channel(g.channel(0, 1), {2}, {1, 3});
  expect_channel(g.channel(1, 0), {1}, {1, 1});
  expect_channel(g.channel(1, 1), {1}, {1, 1});
}

TEST(Realization, RelativeDegreeAndFeedthroughAreExact) {
  // Companion form of (s + 2)/(s + 1)³ = (s + 2)/(s³ + 3s² + 3s + 1): relative degree 2.
  MatrixXd a(3, 3), b = MatrixXd::Zero(3, 1), c(1, 3);
  a << -3, -3, -1, 1, 0, 0, 0, 1, 0;
  b(0, 0) = 1.0;
  c << 0, 1, 2;
  expect_channel(to_transfer_function(StateSpace(a, b, c, MatrixXd::Zero(1, 1))).channel(0, 0),
                 {1, 2}, {1, 3, 3, 1});
  // 1/(s + 1)³: relative degree 3, constant numerator.
  c << 0, 0, 1;
  expect_channel(to_transfer_function(StateSpace(a, b, c, MatrixXd::Zero(1, 1))).channel(0, 0), {1},
                 {1, 3, 3, 1});
  // 1 + 1/(s + 1) = (s + 2)/(s + 1).
  const StateSpace biproper(MatrixXd::Constant(1, 1, -1.0), MatrixXd::Ones(1, 1),
                            MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1));
  expect_channel(to_transfer_function(biproper).channel(0, 0), {1, 2}, {1, 1});
  // A static gain.
  expect_channel(
      to_transfer_function(StateSpace::Gain(MatrixXd::Constant(1, 1, -3.0))).channel(0, 0), {-3},
      {1});
}

TEST(Realization, RoundTripRecoversTheCoefficients) {
  const std::vector<double> num{2, -3, 5}, den{1, 4, 6, 4};
  const TransferFunction siso =
      to_transfer_function(to_state_space(TransferFunction(Polynomial(num), Polynomial(den))));
  expect_channel(siso.channel(0, 0), num, den);

  const TransferFunction mimo = to_transfer_function(to_state_space(mimo_example()));
  EXPECT_EQ(mimo.input_names(), mimo_example().input_names());
  EXPECT_EQ(mimo.output_names(), mimo_example().output_names());
  expect_channel(mimo.channel(0, 0), {1}, {1, 3, 2});
  expect_channel(mimo.channel(0, 1), {1}, {1, 3});
  expect_channel(mimo.channel(1, 0), {1}, {1, 1});
  expect_channel(mimo.channel(1, 1), {1, 4}, {1, 3});
}

TEST(Realization, BadlyScaledTransferFunctionKeepsItsOrder) {
  // An AMB-like loop: 1e12 (s + 3e3) / ((s + 1e3)(s + 5e3)(s² + 200 s + 1e8)), poles from 1e3
  // to 1e4 rad/s and coefficients from 1 to 5e14. Its companion realization has entries over 15
  // decades; an unbalanced rank decision would discard the unit subdiagonal.
  const Polynomial num = Polynomial::FromRoots({-3e3}, 1e12);
  const Polynomial den = Polynomial::FromRoots({Complex(-1e3, 0), Complex(-5e3, 0),
                                                Complex(-100, std::sqrt(1e8 - 1e4)),
                                                Complex(-100, -std::sqrt(1e8 - 1e4))});
  const StateSpace sys = to_state_space(TransferFunction(num, den));
  EXPECT_EQ(sys.num_states(), 4);
  const std::vector<Complex> points{{0, 1e3}, {0, 9.9e3}, {-50, 1e4}, {2e3, 0}};
  for (const Complex& s : points) {
    const Complex want = num.evaluate(s) / den.evaluate(s);
    // Near the lightly damped pair (|s - p| ~ 50 against |p| = 1e4) the response is sensitive
    // to the realization's rounding by ~|p|/|s - p| = 200 times more: 1e-9 relative.
    EXPECT_LE(std::abs(direct_response(sys, s)(0, 0) - want), 1e-9 * std::abs(want))
        << "at s = " << s;
  }
  expect_channel(to_transfer_function(sys).channel(0, 0), num.coefficients(), den.coefficients());
  const std::vector<Complex> zeros = transmission_zeros(sys);
  ASSERT_EQ(zeros.size(), 1u);
  // A simple, well-separated zero: relative accuracy near eps times the realization's condition.
  EXPECT_LE(std::abs(zeros[0] - Complex(-3e3, 0)), 1e-9 * 3e3);
}

TEST(Realization, StatesInVeryDifferentUnits) {
  // A = [-1 1; -2 -3], B = [0; 1], C = [1 1]: adj(sI - A) B = [1; s + 1], so
  // G = (s + 2)/(s² + 4s + 5), minimal. In the coordinates T x with T = diag(1e6, 1e-3) (say a
  // position in μm and a current in kA) A has off-diagonal entries 1e9 and -2e-9: relative to
  // ‖A‖, the coupling that makes the system controllable and observable is below any rank
  // tolerance until A is balanced.
  MatrixXd a(2, 2), b(2, 1), c(1, 2);
  a << -1, 1e9, -2e-9, -3;
  b << 0, 1e-3;
  c << 1e-6, 1e3;
  const StateSpace sys(a, b, c, MatrixXd::Zero(1, 1));
  EXPECT_EQ(minimal_realization(sys).num_states(), 2);
  expect_channel(to_transfer_function(sys).channel(0, 0), {1, 2}, {1, 4, 5});
  const std::vector<Complex> p = poles(sys);
  ASSERT_EQ(p.size(), 2u);
  // Eigenvalues of the balanced 2×2 matrix: a few eps of ‖A_balanced‖ ~ 3.
  EXPECT_LE(std::abs(p[0] - Complex(-2, -1)), 1e-12);
  EXPECT_LE(std::abs(p[1] - Complex(-2, 1)), 1e-12);
}

// A 2×2 system of known minimal order 2 (modes -1, -2) with three hidden modes appended: -5
// uncontrollable, -7 unobservable, -9 both; then mixed by a unit lower triangular T with
// integer entries (exact inverse), so that no hidden mode is visible as a zero row or column.
StateSpace hidden_modes_example() {
  MatrixXd a = Eigen::Matrix<double, 5, 1>(-1, -2, -5, -7, -9).asDiagonal();
  a(0, 1) = 0.5;  // a non-normal minimal part
  MatrixXd b(5, 2), c(2, 5);
  b << 1, 0, 0.5, 1, 0, 0, 2, -1, 0, 0;
  c << 1, 1, 3, 0, 0, 0, 2, -1, 0, 0;
  MatrixXd t = MatrixXd::Identity(5, 5);
  t(1, 0) = 1;
  t(2, 1) = -2;
  t(3, 0) = 1;
  t(3, 2) = 1;
  t(4, 3) = 2;
  t(4, 1) = 1;
  const MatrixXd t_inv = t.inverse();
  return StateSpace(t * a * t_inv, t * b, c * t_inv, MatrixXd::Zero(2, 2), {"u_a", "u_b"},
                    {"y_a", "y_b"});
}

TEST(Realization, MinimalRealizationRemovesUncontrollableAndUnobservableModes) {
  const StateSpace sys = hidden_modes_example();
  const StateSpace minimal = minimal_realization(sys);
  EXPECT_EQ(minimal.num_states(), 2);
  EXPECT_EQ(minimal.input_names(), sys.input_names());
  EXPECT_EQ(minimal.output_names(), sys.output_names());
  // The transfer function is that of the visible part: A = [-1 0.5; 0 -2], B = [1 0; 0.5 1],
  // C = [1 1; 0 2], evaluated here from those matrices directly.
  MatrixXd a(2, 2), b(2, 2), c(2, 2);
  a << -1, 0.5, 0, -2;
  b << 1, 0, 0.5, 1;
  c << 1, 1, 0, 2;
  const StateSpace visible(a, b, c, MatrixXd::Zero(2, 2));
  expect_response(minimal, [&](Complex s) { return direct_response(visible, s); });
  // The remaining modes are the visible ones.
  const std::vector<Complex> p = poles(minimal);
  ASSERT_EQ(p.size(), 2u);
  // Eigenvalues of a 2×2 non-normal block after orthogonal reductions: 1e-12 absolute.
  EXPECT_NEAR(p[0].real(), -2.0, 1e-12);
  EXPECT_NEAR(p[1].real(), -1.0, 1e-12);
}

TEST(Realization, MinimalSystemIsReturnedAsGiven) {
  MatrixXd a(2, 2), b(2, 1), c(1, 2);
  a << -1, 0.5, 0, -2;
  b << 1, 1;
  c << 1, 1;
  const StateSpace sys(a, b, c, MatrixXd::Zero(1, 1), {"u"}, {"y"}, {"position", "velocity"});
  const StateSpace minimal = minimal_realization(sys);
  EXPECT_EQ(minimal.a(), a);
  EXPECT_EQ(minimal.b(), b);
  EXPECT_EQ(minimal.c(), c);
  EXPECT_EQ(minimal.state_names(), sys.state_names());
}

TEST(Realization, TransferFunctionOfANonMinimalSystemCancelsTheHiddenModes) {
  // Channel (1,1) of the visible part: [1 1] (sI - A)^-1 [1; 0.5] with A = [-1 0.5; 0 -2]:
  // (sI - A)^-1 = [1/(s+1)  0.5/((s+1)(s+2)); 0  1/(s+2)], so
  //   g11 = 1/(s+1) + 0.25/((s+1)(s+2)) + 0.5/(s+2) = (1.5 s + 2.75)/((s+1)(s+2)).
  const TransferFunction g = to_transfer_function(hidden_modes_example());
  expect_channel(g.channel(0, 0), {1.5, 2.75}, {1, 3, 2});
  // g22 = [0 2] (sI - A)^-1 [0; 1] = 2/(s+2).
  expect_channel(g.channel(1, 1), {2}, {1, 2});
}

TEST(Realization, CancellationToleranceDecidesNearCommonRoots) {
  // 1/(s+1) + 1e-11/(s+2): a zero at -2 + 1e-11 (to first order) next to the pole -2. The
  // default relative 1e-8 cancels the pair; a zero tolerance keeps it, since 1e-11 is well above
  // the rounding floor (~1e3·eps·2 = 4e-13) of the root comparison.
  const MatrixXd a = Eigen::Vector2d(-1.0, -2.0).asDiagonal();
  MatrixXd b(2, 1), c(1, 2);
  b << 1, 1;
  c << 1, 1e-11;
  const StateSpace sys(a, b, c, MatrixXd::Zero(1, 1));
  const RationalFunction cancelled = to_transfer_function(sys).channel(0, 0);
  EXPECT_EQ(cancelled.denominator.degree(), 1);
  EXPECT_EQ(cancelled.numerator.degree(), 0);
  const RationalFunction kept = to_transfer_function(sys, 0.0).channel(0, 0);
  EXPECT_EQ(kept.denominator.degree(), 2);
  EXPECT_EQ(kept.numerator.degree(), 1);
  for (const Complex& s : kComparisonPoints) {
    const Complex want = 1.0 / (s + 1.0) + 1e-11 / (s + 2.0);
    // Dropping the 1e-11 residue changes G by at most 1e-11/|s + 2| relative to |G| ~ 1.
    EXPECT_LE(std::abs(cancelled.evaluate(s) - want), 1e-10 * std::abs(want)) << s;
    EXPECT_LE(std::abs(kept.evaluate(s) - want), kResponseTolerance * std::abs(want)) << s;
  }
}

}  // namespace
// A series loop spanning fifteen decades (the H∞ Table 3 PM design, tests/data): the minimal
// realization keeps what the loop shows. The controller's zeros cancel the plant's stable
// complex pair exactly (SB10FD's central controller inverts it), so 4 of 6 states remain;
// dc_gain() and the margins agree with a dense evaluation of L.
TEST(Realization, MultiScaleSeriesLoopKeepsItsStates) {
  const models::LtiModel model =
      io::read_lti_file(std::string(AMBRA_SOURCE_DIR) + "/tests/data/mbc500_hinf_pm_loop.toml");
  const StateSpace& l = std::get<StateSpace>(model.system);
  EXPECT_EQ(minimal_realization(l).num_states(), 4);
  const std::vector<double> zero{0.0};
  // The Hessenberg path balances [A B; C 0] first; the dense path's LU of this unbalanced A
  // reports it singular (kAtPole) at every frequency, which is why the file is kept as it is.
  const FrequencyResponse f = frequency_response(l, zero);
  ASSERT_TRUE(f.all_ok());
  const std::complex<double> l0 = f.values[0](0, 0);
  const DcGain dc = dc_gain(l);
  ASSERT_EQ(dc.status, DcGain::Status::kOk);
  // 1e-9: two evaluations of one rational function (G(0) by an SVD solve of the minimal A).
  EXPECT_NEAR(dc.value(0, 0), l0.real(), 1e-9 * std::abs(l0));
  EXPECT_LT(l0.real(), -1.9);
  const StabilityMargins m = stability_margins(l);
  EXPECT_TRUE(m.closed_loop_stable);
  EXPECT_FALSE(m.phase_margins.empty());
}

}  // namespace ambra::lti
