#include "ambra/models/controller_block.hpp"

#include <gtest/gtest.h>

#include <complex>

#include "ambra/lti/frequency_response.hpp"

namespace ambra::models {
namespace {

using cd = std::complex<double>;

// Each block's rational function and its state-space realization are checked against the
// defining formula at a few points; 1e-12 relative is rounding of low-order polynomials.
void expect_block(const ControllerBlockKind& block, auto formula) {
  const lti::RationalFunction f = block_transfer_function(block);
  const lti::HessenbergRealization ss(block_state_space(block));
  for (double w : {0.3, 7.0, 120.0, 3500.0, 9e4}) {
    const cd s(0.1 * w, w);
    const cd expected = formula(s);
    EXPECT_LT(std::abs(f.evaluate(s) - expected), 1e-12 * std::abs(expected)) << w;
    lti::ResponseStatus status;
    EXPECT_LT(std::abs(ss.evaluate(s, &status)(0, 0) - expected), 1e-10 * std::abs(expected)) << w;
  }
}

TEST(ControllerBlock, PidOfA4) {
  expect_block(PidBlock{18300.0, 0.15, 40.0, 0.0002}, [](cd s) {
    return 18300.0 * (1.0 + 1.0 / (0.15 * s)) + 40.0 * s / (0.0002 * s + 1.0);
  });
  expect_block(PidBlock{5.0, 0.0, 0.0, 0.0}, [](cd) { return cd(5.0); });
  expect_block(PidBlock{5.0, 0.0, 2.0, 0.01},
               [](cd s) { return 5.0 + 2.0 * s / (0.01 * s + 1.0); });
  expect_block(PidBlock{5.0, 0.5, 0.0, 0.0}, [](cd s) { return 5.0 * (1.0 + 1.0 / (0.5 * s)); });
}

TEST(ControllerBlock, FiltersAndGeneralBlocks) {
  expect_block(LowPass2Block{3500.0, 0.15},
               [](cd s) { return 3500.0 * 3500.0 / (s * s + 1050.0 * s + 3500.0 * 3500.0); });
  expect_block(LeadLagBlock{2.0, 100.0, 1000.0},
               [](cd s) { return 2.0 * (s / 100.0 + 1.0) / (s / 1000.0 + 1.0); });
  expect_block(NotchBlock{6000.0, 0.01, 0.3}, [](cd s) {
    return (s * s + 2 * 0.01 * 6000.0 * s + 36e6) / (s * s + 2 * 0.3 * 6000.0 * s + 36e6);
  });
  expect_block(
      TransferFunctionBlock{{lti::Polynomial({1.0, 2.0}), lti::Polynomial({1.0, 3.0, 5.0})}},
      [](cd s) { return (s + 2.0) / (s * s + 3.0 * s + 5.0); });
  Eigen::MatrixXd a(1, 1), b(1, 1), c(1, 1), d(1, 1);
  a << -4.0;
  b << 2.0;
  c << 3.0;
  d << 0.5;
  expect_block(StateSpaceBlock{lti::StateSpace(a, b, c, d)},
               [](cd s) { return 0.5 + 6.0 / (s + 4.0); });
}

TEST(ControllerBlock, ChannelSelection) {
  EXPECT_TRUE((ControllerBlock{LowPass2Block{1.0, 1.0}, {}}.applies_to(3)));
  EXPECT_TRUE((ControllerBlock{LowPass2Block{1.0, 1.0}, {0, 2}}.applies_to(2)));
  EXPECT_FALSE((ControllerBlock{LowPass2Block{1.0, 1.0}, {0, 2}}.applies_to(1)));
}

}  // namespace
}  // namespace ambra::models
