#include "ambra/analysis/mu_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/golden_section.hpp"
#include "ambra/numerics/real_eigenvalue_crossings.hpp"
#include "gain_box_arithmetic.hpp"

namespace ambra::analysis {

using cd = std::complex<double>;

namespace {

using internal::bearing_channels;
using internal::sensor_planes;
using numerics::kInf;

// Mixed lower bound across frequency, for a purely real structure: for every vertex Δ_v of the
// real blocks (up to the overall sign, which only negates eigenvalues) the eigenvalues of
// M(jω)Δ_v are followed along ω; where one crosses the real axis it is bisected to a real
// eigenvalue λ, and Δ_v/λ makes I − M(jω)Δ singular at that ω with σ̄ = 1/|λ|. A fixed-
// frequency lower bound cannot do this: the real crossing happens at one frequency only.
struct CrossingLowerBound {
  double value = 0.0;
  double frequency_hz = 0.0;
  Eigen::MatrixXcd perturbation;
};

CrossingLowerBound crossing_lower_bound(const UncertaintyLft& lft, double f_lo, double f_hi,
                                        int samples) {
  CrossingLowerBound best;
  const BlockStructure& structure = lft.structure();
  const std::size_t p = structure.size();
  if (p == 0 || p > 12 || !(f_hi > f_lo) || !(f_lo > 0.0)) return best;
  Eigen::Index n = 0;
  for (const UncertaintyBlock& b : structure) n += b.size;
  auto vertex = [&](unsigned pattern) {
    Eigen::MatrixXcd d = Eigen::MatrixXcd::Zero(n, n);
    Eigen::Index o = 0;
    for (std::size_t i = 0; i < p; ++i) {
      const double sign = (i > 0 && ((pattern >> (i - 1)) & 1u)) ? -1.0 : 1.0;
      d.block(o, o, structure[i].size, structure[i].size).setIdentity();
      d.block(o, o, structure[i].size, structure[i].size) *= sign;
      o += structure[i].size;
    }
    return d;
  };
  auto frequency = [&](int k) {
    return f_lo * std::pow(f_hi / f_lo, static_cast<double>(k) / samples);
  };
  for (unsigned pattern = 0; pattern < (1u << (p - 1)); ++pattern) {
    const Eigen::MatrixXcd delta = vertex(pattern);
    numerics::find_real_eigenvalue_crossings(
        [&](double f) -> Eigen::VectorXcd {
          const Eigen::MatrixXcd m = lft.evaluate(cd(0.0, 2.0 * std::numbers::pi * f));
          if (m.size() == 0) return {};
          return Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(m * delta, false).eigenvalues();
        },
        frequency, samples,
        [&](cd a, cd b) { return std::max(std::abs(a.real()), std::abs(b.real())) <= best.value; },
        [&](double f, double lambda) {
          if (std::abs(lambda) <= best.value) return;
          best.value = std::abs(lambda);
          best.frequency_hz = f;
          best.perturbation = delta / lambda;
        });
  }
  return best;
}

}  // namespace

void MuSweepOptions::validate() const {
  frequency.validate();
  mu.validate();
  numerics::require_in_open(grid_relative_tolerance, 0.0, 1.0, "mu_sweep.grid_relative_tolerance");
  numerics::require_count(lower_bound_points, 0, 10'000, "mu_sweep.lower_bound_points");
  numerics::require_count(peak_refinements, 0, 10'000, "mu_sweep.peak_refinements");
}

MuSweep sweep_structured_singular_value(const models::AmbMachine& machine, double speed_rad_s,
                                        const GainBox& box, const MuSweepOptions& options) {
  options.validate();
  const UncertaintyLft lft(machine, speed_rad_s, box);
  MuSweep out;
  out.mixed = options.mixed;
  out.centre_stable = closed_loop_abscissa(machine, speed_rad_s, lft.centre()) < 0.0;
  const BlockStructure structure = options.mixed ? lft.structure() : complexified(lft.structure());
  // machine_frequency_grid() is in rad/s (its clusters sit at the poles' |Im s|).
  std::vector<double> grid_hz;
  for (double w : machine_frequency_grid(lft.centre_machine(), speed_rad_s, options.frequency)) {
    grid_hz.push_back(w / (2.0 * std::numbers::pi));
  }
  MuBounds best_lower;
  auto evaluate = [&](double f_hz, double tolerance, bool lower) -> MuFrequencyPoint {
    MuFrequencyPoint pt{f_hz, 0.0, 0.0};
    const Eigen::MatrixXcd m = lft.evaluate(cd(0.0, 2.0 * std::numbers::pi * f_hz));
    if (m.size() == 0) {
      pt.upper = kInf;
      return pt;
    }
    MuOptions mu = options.mu;
    mu.relative_tolerance = tolerance;
    mu.compute_lower = lower;
    const MuBounds b = structured_singular_value(m, structure, mu);
    out.lmi_solves += b.lmi_solves;
    if (b.status == MuBounds::Status::kSolveLimit) ++out.solve_limited_bounds;
    pt.lower = b.lower;
    pt.upper = b.upper;
    if (b.lower > out.peak_lower) {
      out.peak_lower = b.lower;
      out.peak_lower_frequency_hz = f_hz;
      best_lower = b;
    }
    if (b.upper > out.peak_upper) {
      out.peak_upper = b.upper;
      out.peak_upper_frequency_hz = f_hz;
    }
    return pt;
  };
  // Pass 1, cheap: at every grid point the bound of the last certificate along the grid (the
  // scalings change slowly with frequency) or of the balanced norm, whichever is smaller.
  std::vector<Eigen::MatrixXcd> matrices;
  MuCertificate chain;
  for (double f : grid_hz) {
    MuFrequencyPoint pt{f, 0.0, kInf};
    matrices.push_back(lft.evaluate(cd(0.0, 2.0 * std::numbers::pi * f)));
    const Eigen::MatrixXcd& m = matrices.back();
    if (m.size() != 0) {
      const MuCertificate own = balanced_norm_certificate(m, structure);
      pt.upper = std::min(mu_upper_bound_with(m, own), mu_upper_bound_with(m, chain));
      if (mu_upper_bound_with(m, own) <= pt.upper) chain = own;
    }
    out.points.push_back(pt);
  }
  // Pass 2, branch and bound: the optimized bound at the points in decreasing order of their
  // cheap bound, until no cheap bound exceeds the best optimized one (those points cannot hold
  // the peak). Each optimized certificate continues the chain of its neighbours.
  std::vector<std::size_t> order(out.points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return out.points[a].upper > out.points[b].upper;
  });
  double best_refined = 0.0;
  std::vector<std::size_t> refined;
  for (std::size_t i : order) {
    if (!std::isfinite(out.points[i].upper)) continue;
    if (out.points[i].upper <= best_refined * (1.0 + options.grid_relative_tolerance)) break;
    MuOptions mu = options.mu;
    mu.relative_tolerance = options.grid_relative_tolerance;
    mu.compute_lower = false;
    const MuBounds b = structured_singular_value(matrices[i], structure, mu);
    out.lmi_solves += b.lmi_solves;
    if (b.status == MuBounds::Status::kSolveLimit) ++out.solve_limited_bounds;
    out.points[i].upper = std::min(out.points[i].upper, b.upper);
    best_refined = std::max(best_refined, out.points[i].upper);
    refined.push_back(i);
  }
  std::vector<std::size_t> maxima = refined;
  std::sort(maxima.begin(), maxima.end(), [&](std::size_t a, std::size_t b) {
    return out.points[a].upper > out.points[b].upper;
  });
  if (maxima.size() > static_cast<std::size_t>(options.lower_bound_points)) {
    maxima.resize(static_cast<std::size_t>(options.lower_bound_points));
  }
  for (std::size_t i : maxima) {
    const MuFrequencyPoint p =
        evaluate(out.points[i].frequency_hz, options.mu.relative_tolerance, true);
    out.points[i].lower = p.lower;
    out.points[i].upper = std::min(out.points[i].upper, p.upper);
  }
  if (!maxima.empty()) {
    const std::size_t k = maxima.front();
    const double lo = out.points[k > 0 ? k - 1 : k].frequency_hz;
    const double hi = out.points[std::min(k + 1, out.points.size() - 1)].frequency_hz;
    if (hi > lo) {
      const numerics::GoldenMinimum g = numerics::golden_section_minimum(
          [&](double f) { return -evaluate(f, options.mu.relative_tolerance, false).upper; }, lo,
          hi, 1e-9 * hi, options.peak_refinements);
      evaluate(g.argument, options.mu.relative_tolerance, true);
    }
  }
  if (options.mixed && !maxima.empty()) {
    const std::size_t k = maxima.front();
    const double lo = out.points[k >= 2 ? k - 2 : 0].frequency_hz;
    const double hi = out.points[std::min(k + 2, out.points.size() - 1)].frequency_hz;
    const CrossingLowerBound c = crossing_lower_bound(lft, lo, hi, 64);
    if (c.value > out.peak_lower) {
      out.peak_lower = c.value;
      out.peak_lower_frequency_hz = c.frequency_hz;
      best_lower.perturbation = c.perturbation;
      // The upper bound at the crossing itself: the grid and golden section straddle the cusp.
      out.points.push_back(evaluate(c.frequency_hz, options.mu.relative_tolerance, false));
      out.points.back().lower = c.value;
    }
  }
  std::sort(out.points.begin(), out.points.end(),
            [](const MuFrequencyPoint& a, const MuFrequencyPoint& b) {
              return a.frequency_hz < b.frequency_hz;
            });
  // The peak is the largest bound of all points (the refinement's included).
  for (const MuFrequencyPoint& p : out.points) {
    if (p.upper > out.peak_upper) {
      out.peak_upper = p.upper;
      out.peak_upper_frequency_hz = p.frequency_hz;
    }
  }
  out.margin = out.peak_upper > 0.0 ? 1.0 / out.peak_upper : kInf;
  if (options.mixed && best_lower.perturbation.size() != 0) {
    out.destabilizing = lft.parameters_of(best_lower.perturbation);
    const int nb = bearing_channels(machine), ns = sensor_planes(machine);
    const lti::StateSpace sys = models::closed_loop_state_space(
        machine_with_sensor_factors(machine, out.destabilizing.tail(ns)), speed_rad_s,
        Eigen::MatrixXd(out.destabilizing.head(nb).asDiagonal()));
    const cd target(0.0, 2.0 * std::numbers::pi * out.peak_lower_frequency_hz);
    double best = kInf;
    for (const cd& p : lti::poles(sys)) {
      if (std::abs(p - target) < best) {
        best = std::abs(p - target);
        out.destabilizing_pole = p;
      }
    }
  }
  return out;
}

}  // namespace ambra::analysis
