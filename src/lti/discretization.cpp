#include "ambra/lti/discretization.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "ambra/numerics/argument_checks.hpp"

namespace ambra::lti {

StateSpace discretize_bilinear(const StateSpace& continuous, double sample_period_s) {
  numerics::require_positive(sample_period_s, "discretize_bilinear: sample_period_s");
  const double a = 0.5 * sample_period_s;
  const Eigen::Index n = continuous.num_states();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::FullPivLU<Eigen::MatrixXd> m(identity - a * continuous.a());
  if (n > 0 && !m.isInvertible()) {
    throw std::invalid_argument(
        "discretize_bilinear: I - (T/2) A is singular (a pole at s = 2/T); choose another "
        "sample period");
  }
  const Eigen::MatrixXd m_inv = n > 0 ? Eigen::MatrixXd(m.inverse()) : Eigen::MatrixXd(0, 0);
  return StateSpace(m_inv * (identity + a * continuous.a()),
                    sample_period_s * m_inv * continuous.b(), continuous.c() * m_inv,
                    continuous.d() + a * continuous.c() * m_inv * continuous.b(),
                    continuous.input_names(), continuous.output_names());
}

namespace {

// e^{Ah} and ∫₀^h e^{Aη} dη B from exp([A B; 0 0] h) (Van Loan 1978): its top-left block and
// its top-right block.
struct HeldStep {
  Eigen::MatrixXd transition;  // e^{Ah}
  Eigen::MatrixXd input;       // ∫₀^h e^{Aη} dη B
};

HeldStep held_step(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double h) {
  const Eigen::Index n = a.rows(), m = b.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = a * h;
  augmented.topRightCorner(n, m) = b * h;
  const Eigen::MatrixXd e = augmented.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
}

}  // namespace

StateSpace discretize_zoh(const StateSpace& continuous, double sample_period_s,
                          double input_delay_s) {
  numerics::require_positive(sample_period_s, "discretize_zoh: sample_period_s");
  numerics::require_in_closed(input_delay_s, 0.0, 1000.0 * sample_period_s,
                              "discretize_zoh: input_delay_s");
  const Eigen::MatrixXd& a = continuous.a();
  const Eigen::MatrixXd& b = continuous.b();
  const Eigen::Index n = continuous.num_states(), m = continuous.num_inputs(),
                     p = continuous.num_outputs();
  // τ = ℓT − mT: ℓ whole periods, the fraction m of the last one that the delay leaves.
  const double periods = input_delay_s / sample_period_s;
  const Eigen::Index whole = static_cast<Eigen::Index>(std::ceil(periods));
  const double fraction = static_cast<double>(whole) - periods;
  if (whole == 0) {
    const HeldStep step = held_step(a, b, sample_period_s);
    return StateSpace(step.transition, step.input, continuous.c(), continuous.d(),
                      continuous.input_names(), continuous.output_names());
  }
  const HeldStep late = held_step(a, b, fraction * sample_period_s);           // Γ₁, e^{AmT}
  const HeldStep early = held_step(a, b, (1.0 - fraction) * sample_period_s);  // before e^{AmT}
  const Eigen::MatrixXd gamma1 = late.input;
  const Eigen::MatrixXd gamma2 = late.transition * early.input;
  const Eigen::MatrixXd phi = late.transition * early.transition;
  // ξ_k = [x_k; u_{k−ℓ}; …; u_{k−1}].
  const Eigen::Index size = n + whole * m;
  Eigen::MatrixXd ad = Eigen::MatrixXd::Zero(size, size);
  Eigen::MatrixXd bd = Eigen::MatrixXd::Zero(size, m);
  Eigen::MatrixXd output = Eigen::MatrixXd::Zero(p, size);
  ad.topLeftCorner(n, n) = phi;
  ad.block(0, n, n, m) = gamma2;
  if (whole == 1) {
    bd.topRows(n) = gamma1;
  } else {
    ad.block(0, n + m, n, m) = gamma1;
  }
  for (Eigen::Index k = 0; k + 1 < whole; ++k) {
    ad.block(n + k * m, n + (k + 1) * m, m, m).setIdentity();
  }
  bd.bottomRows(m).setIdentity();
  output.leftCols(n) = continuous.c();
  output.block(0, n, p, m) = continuous.d();
  return StateSpace(ad, bd, output, Eigen::MatrixXd::Zero(p, m), continuous.input_names(),
                    continuous.output_names());
}

FrequencyResponse discrete_frequency_response(const StateSpace& discrete, double sample_period_s,
                                              std::span<const double> omega_rad_s) {
  numerics::require_positive(sample_period_s, "discrete_frequency_response: sample_period_s");
  const HessenbergRealization realization(discrete);
  FrequencyResponse r;
  r.omega_rad_s.assign(omega_rad_s.begin(), omega_rad_s.end());
  for (const double w : omega_rad_s) {
    ResponseStatus status = ResponseStatus::kOk;
    r.values.push_back(realization.evaluate(std::polar(1.0, w * sample_period_s), &status));
    r.status.push_back(status);
  }
  return r;
}

}  // namespace ambra::lti
