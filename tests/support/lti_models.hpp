#pragma once

// Test-only LTI models: a system as an in-memory `ambra lti` model, and a damped oscillator with
// known poles, margins and peak.

#include <Eigen/Dense>
#include <utility>

#include "ambra/lti/state_space.hpp"
#include "ambra/lti/transfer_function.hpp"
#include "ambra/models/lti_model.hpp"

namespace ambra::testing {

inline models::LtiModel model_of(lti::StateSpace ss) {
  return {"test", "", "memory", {}, std::move(ss)};
}
inline models::LtiModel model_of(lti::TransferFunction tf) {
  return {"test", "", "memory", {}, std::move(tf)};
}

/// G(s) = 4/(s² + 0.4 s + 4): ω_n = 2 rad/s, ζ = 0.1.
inline lti::StateSpace oscillator() {
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2), d = Eigen::MatrixXd::Zero(1, 1);
  a << 0.0, 1.0, -4.0, -0.4;
  b << 0.0, 4.0;
  c << 1.0, 0.0;
  return lti::StateSpace(a, b, c, d);
}

}  // namespace ambra::testing
