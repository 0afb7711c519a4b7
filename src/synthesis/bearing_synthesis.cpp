#include "ambra/synthesis/bearing_synthesis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <vector>

#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/model_reduction.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/lti/transfer_function.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/golden_section.hpp"

namespace ambra::synthesis {

namespace {

using Eigen::MatrixXd;

using numerics::kInf;
// Constraint 1 is checked from ω_c up to this factor above it: by then |T| ω^k has reached its
// asymptote C A^{k-1} B for every loop ambra synthesizes (poles within 10⁴ p0).
constexpr double kTailDecades = 6.0;

double magnitude(const lti::HessenbergRealization& h, double omega) {
  lti::ResponseStatus status{};
  const Eigen::MatrixXcd v = h.evaluate({0.0, omega}, &status);
  if (status != lti::ResponseStatus::kOk) return kInf;
  return std::abs(v(0, 0));
}

std::vector<double> log_grid(double lo, double hi, int points_per_decade) {
  const int n =
      std::max(2, static_cast<int>(std::ceil(std::log10(hi / lo) * points_per_decade)) + 1);
  std::vector<double> w(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    w[static_cast<std::size_t>(i)] = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
  }
  return w;
}

// T(jω) = L/(1 + L) with L = P(jω)·C(jω) from the two factors: far above the bandwidth |T|
// falls like ω^-k, and a realization of T itself (or of L) then evaluates to rounding noise of
// order ε‖C‖‖B‖/ω instead (seen: a slope of 1 instead of 4 at 1e11 rad/s for the PM loop).
class LoopResponse {
 public:
  LoopResponse(const lti::StateSpace& plant, const lti::StateSpace& controller)
      : plant_(plant), controller_(controller) {}
  double complementary(double w) const {
    lti::ResponseStatus sp{}, sc{};
    const std::complex<double> l =
        plant_.evaluate({0.0, w}, &sp)(0, 0) * controller_.evaluate({0.0, w}, &sc)(0, 0);
    if (sp != lti::ResponseStatus::kOk || sc != lti::ResponseStatus::kOk) return kInf;
    return std::abs(l / (1.0 + l));
  }

 private:
  lti::HessenbergRealization plant_, controller_;
};

}  // namespace

void BearingSynthesisOptions::validate() const {
  if (!(std::isfinite(control_weight) && control_weight > 0.0)) {
    throw std::invalid_argument("control_weight (epsilon) must be finite and > 0, got " +
                                std::to_string(control_weight));
  }
  if (controller_order && *controller_order < 0) {
    throw std::invalid_argument("controller_order must be >= 0, got " +
                                std::to_string(*controller_order));
  }
  if (bandwidth_candidates < 2) throw std::invalid_argument("bandwidth_candidates must be >= 2");
  if (points_per_decade < 10) throw std::invalid_argument("points_per_decade must be >= 10");
  hinf.validate();
}

int relative_degree(const lti::StateSpace& siso) {
  if (!siso.is_siso()) throw std::invalid_argument("relative_degree: the system must be SISO");
  if (siso.d()(0, 0) != 0.0) return 0;
  const lti::StateSpace m = lti::minimal_realization(siso);
  const auto zeros = lti::transmission_zeros(m);
  return m.num_states() - static_cast<int>(zeros.size());
}

double constraint_level(const lti::StateSpace& plant, const lti::StateSpace& controller, double wc,
                        int k, int points_per_decade) {
  const LoopResponse loop(plant, controller);
  const auto weighted = [&](double w) { return loop.complementary(w) * std::pow(w / wc, k); };
  const std::vector<double> grid =
      log_grid(wc, wc * std::pow(10.0, kTailDecades), points_per_decade);
  std::size_t best = 0;
  double level = 0.0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const double v = weighted(grid[i]);
    if (v > level) {
      level = v;
      best = i;
    }
  }
  if (best > 0 && best + 1 < grid.size()) {
    const auto neg = [&](double log_w) { return -weighted(std::exp(log_w)); };
    const auto m = numerics::golden_section_minimum(neg, std::log(grid[best - 1]),
                                                    std::log(grid[best + 1]), 1e-10, 200);
    level = std::max(level, -m.value);
  }
  return level;
}

ConstraintSearch measure_constraint(
    const lti::StateSpace& plant, const lti::StateSpace& controller, double lo, double hi,
    int candidates, int points_per_decade,
    const std::function<double(const analysis::HighFrequencyConstraint&)>& bound_of) {
  ConstraintSearch search;
  const int k = relative_degree(plant) + relative_degree(controller);
  // |T| ω^k on one grid from lo to 10⁶·hi, and its suffix maximum: ρ(ω_c) for every candidate
  // in one pass; the chosen candidate is then refined by constraint_level().
  const std::vector<double> grid =
      log_grid(lo, hi * std::pow(10.0, kTailDecades), points_per_decade);
  const LoopResponse loop(plant, controller);
  std::vector<double> log_weighted(grid.size()), t_magnitude(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    t_magnitude[i] = loop.complementary(grid[i]);
    log_weighted[i] = std::log(t_magnitude[i]) + k * std::log(grid[i]);
  }
  std::vector<double> suffix(grid.size());
  double running = -kInf;
  for (std::size_t i = grid.size(); i-- > 0;) {
    running = std::max(running, log_weighted[i]);
    suffix[i] = running;
  }
  double t_bandwidth = 0.0;
  for (std::size_t i = grid.size(); i-- > 0;) {
    if (t_magnitude[i] >= 1.0 / std::sqrt(2.0)) {
      t_bandwidth = grid[i];
      break;
    }
  }
  // Coarse pass: ρ(ω_c) from the suffix maximum, the bound at every feasible candidate.
  const std::vector<double> wcs = log_grid(
      lo, hi, std::max(1, static_cast<int>(std::ceil((candidates - 1) / std::log10(hi / lo)))));
  double best_bound = -kInf;
  std::size_t best = wcs.size();
  for (std::size_t j = 0; j < wcs.size(); ++j) {
    const double wc = wcs[j];
    const auto it = std::lower_bound(grid.begin(), grid.end(), wc * (1.0 - 1e-12));
    if (it == grid.end()) continue;
    const double rho =
        std::exp(suffix[static_cast<std::size_t>(it - grid.begin())] - k * std::log(wc));
    if (!(rho > 0.0 && rho <= 1.0)) continue;
    try {
      const double b = bound_of({wc, rho, k});
      if (b > best_bound) {
        best_bound = b;
        best = j;
      }
    } catch (const std::invalid_argument&) {
      // Theorem 3 with k < 2: no bound from this constraint.
    }
  }
  if (best == wcs.size()) return search;
  // Fine pass: golden section on log ω_c between the neighbours of the best candidate, with ρ
  // refined by constraint_level(); an infeasible point scores -∞, and only values actually
  // attained at a feasible (ω_c, ρ) are kept, so the result stays a valid bound.
  double chosen_wc = 0.0, chosen_rho = 0.0, chosen_bound = -kInf;
  const auto score = [&](double log_wc) {
    const double wc = std::exp(log_wc);
    const double rho = constraint_level(plant, controller, wc, k, points_per_decade);
    if (!(rho > 0.0 && rho <= 1.0)) return kInf;
    double b = -kInf;
    try {
      b = bound_of({wc, rho, k});
    } catch (const std::invalid_argument&) {
      return kInf;
    }
    if (b > chosen_bound) {
      chosen_bound = b;
      chosen_wc = wc;
      chosen_rho = rho;
    }
    return -b;
  };
  score(std::log(wcs[best]));
  const double left = std::log(wcs[best > 0 ? best - 1 : best]);
  const double right = std::log(wcs[best + 1 < wcs.size() ? best + 1 : best]);
  if (right > left) numerics::golden_section_minimum(score, left, right, 1e-4, 40);
  if (chosen_bound == -kInf) return search;
  MeasuredConstraint m;
  m.constraint = {chosen_wc, chosen_rho, k};
  m.points_per_decade = points_per_decade;
  m.t_bandwidth_rad_s = t_bandwidth;
  search.measured = m;
  search.bound = chosen_bound;
  return search;
}

BearingSynthesisResult synthesize_bearing_controller(const models::LevitationBearingParameters& b,
                                                     const BearingSynthesisOptions& options) {
  b.validate();
  options.validate();
  BearingSynthesisResult r;
  r.options = options;
  const bool pm = options.configuration == BearingConfiguration::kPositionSensed;
  const bool sensitivity = options.target == SynthesisTarget::kSensitivity;
  const lti::StateSpace plant =
      pm ? models::position_sensed_plant(b) : models::self_sensing_plant(b);
  r.pole_zero = models::unstable_pole_and_zero(b);
  const double p0 = r.pole_zero.p0_rad_s, z0 = r.pole_zero.z0_rad_s;
  const double b_cm = analysis::self_sensing_bound(p0, z0);
  r.unconstrained_bound = pm ? 1.0 : b_cm;

  // S and T do not change when the plant is scaled by c and the controller by 1/c: synthesize
  // on the plant normalized to |P(j p0)| = 1, so that ε weighs the control on the scale of the
  // loop (the physical PM plant is ~1e-3 m/V there, the CM plant ~1 A/V).
  const lti::HessenbergRealization h(plant);
  const double scale = 1.0 / magnitude(h, p0);
  const lti::StateSpace normalized(plant.a(), plant.b(), scale * plant.c(), scale * plant.d());
  const lti::StateSpace one = lti::StateSpace::Gain(MatrixXd::Identity(1, 1));
  const lti::StateSpace eps =
      lti::StateSpace::Gain(MatrixXd::Constant(1, 1, options.control_weight));
  const MixedSensitivityWeights weights = sensitivity
                                              ? MixedSensitivityWeights{one, eps, std::nullopt}
                                              : MixedSensitivityWeights{std::nullopt, eps, one};
  r.hinf = synthesize_hinf(mixed_sensitivity_plant(normalized, weights), options.hinf);
  if (r.hinf.status != HinfSynthesisResult::Status::kOk) return r;

  lti::StateSpace kn = r.hinf.controller;
  if (options.controller_order && *options.controller_order < kn.num_states()) {
    const lti::BalancedTruncation t = lti::balanced_truncation(kn, *options.controller_order);
    r.hankel_singular_values = t.hankel_singular_values;
    kn = t.reduced;
  }
  r.controller =
      lti::StateSpace(kn.a(), kn.b(), scale * kn.c(), scale * kn.d(), {pm ? "x" : "I_c"}, {"V_c"});
  r.loop = loop_norms(plant, r.controller);
  r.achieved = sensitivity ? r.loop.sensitivity : r.loop.complementary;

  const auto bound_of = [&](const analysis::HighFrequencyConstraint& c) {
    if (pm) {
      return std::max(1.0, sensitivity ? analysis::theorem3_sensitivity_pm(p0, c)
                                       : analysis::theorem4_complementary_pm(p0, c));
    }
    return std::max(b_cm, sensitivity ? analysis::theorem5_sensitivity_cm(p0, z0, c)
                                      : analysis::theorem6_complementary_cm(p0, z0, c));
  };
  r.theorem =
      pm ? (sensitivity ? "Theorem 3" : "Theorem 4") : (sensitivity ? "Theorem 5" : "Theorem 6");
  if (r.loop.stable) {
    // Candidates up to 100 times the fastest closed-loop pole: a small ε gives bandwidths far
    // beyond p0, and Constraint 1 can only hold above the bandwidth.
    double fastest = p0;
    for (const auto& pole : lti::poles(complementary_of(plant, r.controller))) {
      fastest = std::max(fastest, std::abs(pole));
    }
    const ConstraintSearch search =
        measure_constraint(plant, r.controller, p0 / 100.0, std::max(1e4 * p0, 100.0 * fastest),
                           options.bandwidth_candidates, options.points_per_decade, bound_of);
    r.measured = search.measured;
    if (search.measured) r.constrained_bound = search.bound;
  }
  const double bound = std::max(r.unconstrained_bound, r.constrained_bound.value_or(0.0));
  // 1e-9: hinf_norm's relative accuracy 1e-10 with room for rounding in the two realizations.
  r.bound_respected = r.loop.stable && r.achieved >= bound * (1.0 - 1e-9);
  return r;
}

}  // namespace ambra::synthesis
