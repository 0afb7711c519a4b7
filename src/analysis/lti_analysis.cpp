#include "ambra/analysis/lti_analysis.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"

namespace ambra::analysis {

namespace {

using numerics::kInf;

double to_hz(double omega_rad_s) { return omega_rad_s / (2.0 * std::numbers::pi); }

Frequency make_frequency(double omega_rad_s) {
  // hinf_norm() reports a supremum approached as ω → ∞ with the largest double.
  if (omega_rad_s >= std::numeric_limits<double>::max()) return {kInf, kInf};
  return {omega_rad_s, to_hz(omega_rad_s)};
}

// G_ij(0) of one channel, exactly: common factors s^k of numerator and denominator cancel, and
// then n(0)/d(0). Empty when the channel keeps a pole at s = 0.
std::optional<double> channel_dc_gain(const lti::RationalFunction& g) {
  auto lowest_power = [](const lti::Polynomial& p) {
    int k = 0;
    while (k < p.degree() && p.coefficient_of_power(k) == 0.0) ++k;
    return k;
  };
  if (g.numerator.is_zero()) return 0.0;
  const int kn = lowest_power(g.numerator), kd = lowest_power(g.denominator);
  if (kn < kd) return std::nullopt;
  if (kn > kd) return 0.0;
  return g.numerator.coefficient_of_power(kn) / g.denominator.coefficient_of_power(kd);
}

// G(0) of a transfer function from its channels: entry by entry to rounding, where a state-space
// realization is accurate only relative to the largest channel (a 1e20 channel beside a 2/3
// one leaves the small one wrong in its first digit).
LtiAnalysis::DcGainStatus dc_gain_of_channels(const lti::TransferFunction& g,
                                              Eigen::MatrixXd* value) {
  value->resize(g.num_outputs(), g.num_inputs());
  for (int i = 0; i < g.num_outputs(); ++i) {
    for (int j = 0; j < g.num_inputs(); ++j) {
      const std::optional<double> v = channel_dc_gain(g.channel(i, j));
      if (!v || !std::isfinite(*v)) {
        value->resize(0, 0);
        return LtiAnalysis::DcGainStatus::kPoleAtOrigin;
      }
      (*value)(i, j) = *v;
    }
  }
  return LtiAnalysis::DcGainStatus::kOk;
}

}  // namespace

void LtiAnalysisOptions::validate() const {
  hinf.validate();
  numerics::require_in_open(zero_tolerance, 0.0, 1.0, "lti.zero_tolerance");
  numerics::require_in_open(realization_tolerance, 0.0, 1.0, "lti.realization_tolerance");
}

LtiAnalysis analyze_lti(const models::LtiModel& model, const LtiAnalysisOptions& options) {
  options.validate();
  LtiAnalysis result;
  result.name = model.name;
  result.description = model.description;
  result.source = model.source;
  result.overrides = model.overrides;

  const auto* tf = std::get_if<lti::TransferFunction>(&model.system);
  const lti::StateSpace ss = tf != nullptr ? lti::to_state_space(*tf, options.realization_tolerance)
                                           : std::get<lti::StateSpace>(model.system);
  if (tf != nullptr) {
    const double mismatch = lti::realization_mismatch(*tf, ss);
    if (!(mismatch <= lti::kMaxRealizationMismatch)) {
      throw std::invalid_argument(
          "analyze_lti: no state-space realization reproduces the transfer function in double "
          "precision (the realization of order " +
          std::to_string(ss.num_states()) + " is off by " + numerics::shortest_decimal(mismatch) +
          " relative): its coefficients span too many decades");
    }
  }
  result.form = tf != nullptr ? "transfer_function" : "state_space";
  result.order = ss.num_states();
  result.inputs = tf != nullptr ? tf->input_names() : ss.input_names();
  result.outputs = tf != nullptr ? tf->output_names() : ss.output_names();
  const std::vector<std::complex<double>> poles = lti::poles(ss);
  result.poles = make_roots(poles);
  result.transmission_zeros = make_roots(lti::transmission_zeros(ss, options.zero_tolerance));
  result.stability = lti::classify_poles(poles, lti::imaginary_axis_band(ss.a()));
  result.stable = result.stability == lti::StabilityVerdict::kStable;

  if (tf != nullptr) {
    result.dc_gain_status = dc_gain_of_channels(*tf, &result.dc_gain);
  } else {
    const lti::DcGain dc = lti::dc_gain(ss);
    result.dc_gain_status = dc.status == lti::DcGain::Status::kOk
                                ? LtiAnalysis::DcGainStatus::kOk
                                : LtiAnalysis::DcGainStatus::kPoleAtOrigin;
    if (dc.status == lti::DcGain::Status::kOk) result.dc_gain = dc.value;
  }

  // ‖G‖∞ is infinite for a pole on the axis, whatever side rounding puts it on.
  lti::HinfNorm hinf;
  if (result.stable) {
    hinf = lti::hinf_norm(ss, options.hinf);
  } else {
    hinf.status = lti::HinfNorm::Status::kUnstable;
  }
  result.hinf_status = hinf.status;
  result.hinf_iterations = hinf.iterations;
  if (hinf.status == lti::HinfNorm::Status::kUnstable) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    result.hinf_norm = kInf;
    result.hinf_peak = {nan, nan};
  } else {
    result.hinf_norm = hinf.value;
    result.hinf_peak = make_frequency(hinf.peak_frequency_rad_s);
  }

  if (!ss.is_siso()) {
    result.loop_status = LtiAnalysis::LoopStatus::kNotSiso;
  } else if (!options.compute_margins) {
    result.loop_status = LtiAnalysis::LoopStatus::kNotRequested;
  } else if (ss.d()(0, 0) == -1.0) {
    // 1 + L(s) → 0 as s → ∞: u = r - y has no solution, there is no closed loop to assess.
    result.loop_status = LtiAnalysis::LoopStatus::kNotWellPosed;
  } else {
    LoopMargins loop;
    loop.margins = tf != nullptr ? lti::stability_margins(*tf) : lti::stability_margins(ss);
    const lti::StateSpace unity = lti::StateSpace::Gain(Eigen::MatrixXd::Identity(1, 1));
    const lti::StateSpace closed = lti::feedback(ss, unity);
    const std::vector<std::complex<double>> closed_poles = lti::poles(closed);
    loop.closed_loop_poles = make_roots(closed_poles);
    loop.closed_loop_stability =
        lti::classify_poles(closed_poles, lti::imaginary_axis_band(closed.a()));
    loop.consistent = loop.closed_loop_stability == lti::StabilityVerdict::kMarginal ||
                      loop.margins.closed_loop_stable ==
                          (loop.closed_loop_stability == lti::StabilityVerdict::kStable);
    // The margins describe a stable closed loop only: say "not stable" where the eigenvalues
    // find a pole on the axis, whatever the rounding of d + n's roots.
    if (loop.closed_loop_stability != lti::StabilityVerdict::kStable) {
      loop.margins.closed_loop_stable = false;
    }
    loop.sensitivity_peak =
        loop.margins.modulus_margin > 0.0 ? 1.0 / loop.margins.modulus_margin : kInf;
    result.loop = std::move(loop);
  }
  return result;
}

}  // namespace ambra::analysis
