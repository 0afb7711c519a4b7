#include "ambra/models/controller_block.hpp"

#include <algorithm>

#include "ambra/numerics/check.hpp"
#include "ambra/numerics/overloaded.hpp"

namespace ambra::models {

namespace {

using lti::Polynomial;
using lti::RationalFunction;

using numerics::Overloaded;

RationalFunction pid_function(const PidBlock& b) {
  const Polynomial kp = Polynomial::Constant(b.proportional_gain);
  // Proportional and integral share the denominator T_i s; the filtered derivative adds
  // (T_f s + 1). Building the sum over the common denominator keeps the realization minimal.
  RationalFunction pi{kp, Polynomial::Constant(1.0)};
  if (b.integral_time_s > 0.0) {
    pi = {b.proportional_gain * Polynomial({b.integral_time_s, 1.0}),
          Polynomial({b.integral_time_s, 0.0})};
  }
  if (b.derivative_gain == 0.0) return pi;
  const Polynomial filter({b.derivative_filter_time_s, 1.0});
  const Polynomial derivative({b.derivative_gain, 0.0});
  return {pi.numerator * filter + derivative * pi.denominator, pi.denominator * filter};
}

}  // namespace

bool ControllerBlock::applies_to(int channel) const {
  return channels.empty() || std::find(channels.begin(), channels.end(), channel) != channels.end();
}

RationalFunction block_transfer_function(const ControllerBlockKind& block) {
  return std::visit(
      Overloaded{
          [](const PidBlock& b) { return pid_function(b); },
          [](const LowPass2Block& b) {
            const double w = b.natural_frequency_rad_s;
            return RationalFunction{Polynomial::Constant(w * w),
                                    Polynomial({1.0, 2.0 * b.damping_ratio * w, w * w})};
          },
          [](const LeadLagBlock& b) {
            return RationalFunction{b.gain * Polynomial({1.0 / b.zero_frequency_rad_s, 1.0}),
                                    Polynomial({1.0 / b.pole_frequency_rad_s, 1.0})};
          },
          [](const NotchBlock& b) {
            const double w = b.frequency_rad_s;
            return RationalFunction{Polynomial({1.0, 2.0 * b.zero_damping * w, w * w}),
                                    Polynomial({1.0, 2.0 * b.pole_damping * w, w * w})};
          },
          [](const PoleZeroPairBlock& b) {
            const double wz = b.zero_frequency_rad_s, wp = b.pole_frequency_rad_s;
            const double k = (wp * wp) / (wz * wz);
            return RationalFunction{Polynomial({k, k * 2.0 * b.zero_damping * wz, k * wz * wz}),
                                    Polynomial({1.0, 2.0 * b.pole_damping * wp, wp * wp})};
          },
          [](const TransferFunctionBlock& b) { return b.function; },
          [](const StateSpaceBlock& b) {
            return lti::to_transfer_function(b.system).channel(0, 0);
          },
      },
      block);
}

lti::StateSpace block_state_space(const ControllerBlockKind& block) {
  if (const auto* ss = std::get_if<StateSpaceBlock>(&block)) {
    AMBRA_DEMAND(ss->system.is_siso());
    return lti::StateSpace(ss->system.a(), ss->system.b(), ss->system.c(), ss->system.d(), {"u"},
                           {"y"});
  }
  const RationalFunction f = block_transfer_function(block);
  return lti::to_state_space(lti::TransferFunction(f.numerator, f.denominator, "u", "y"));
}

}  // namespace ambra::models
