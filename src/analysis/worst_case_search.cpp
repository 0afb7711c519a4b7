#include "ambra/analysis/worst_case_search.hpp"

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
using internal::check_box;
using internal::sensor_planes;
using numerics::kInf;

}  // namespace

StabilityBoundary stability_boundary_along(const models::AmbMachine& machine, double speed_rad_s,
                                           const GainParameters& origin,
                                           const GainParameters& direction, double max_t,
                                           int steps) {
  if (!(max_t > 0.0) || steps < 1 || origin.size() != direction.size()) {
    throw std::invalid_argument(
        "stability_boundary_along: needs max_t > 0, steps ≥ 1 and matching sizes");
  }
  auto stable = [&](double t) {
    return closed_loop_abscissa(machine, speed_rad_s, origin + t * direction) < 0.0;
  };
  StabilityBoundary b;
  if (!stable(0.0)) return b;
  double prev = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const double t = max_t * k / steps;
    if (!stable(t)) {
      double lo = prev, hi = t;
      for (int it = 0; it < 60 && hi - lo > 1e-12 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (stable(mid) ? lo : hi) = mid;
      }
      b.stable = lo;
      b.unstable = hi;
      return b;
    }
    prev = t;
  }
  b.stable = max_t;
  b.unstable = kInf;
  return b;
}

WorstCase find_worst_case(const models::AmbMachine& machine, double speed_rad_s, const GainBox& box,
                          bool stop_at_instability) {
  check_box(box);
  const int nb = bearing_channels(machine), ns = sensor_planes(machine);
  const int np = nb + ns;
  Eigen::VectorXd lo(np), hi(np);
  lo.head(nb).setConstant(box.bearing_lower);
  hi.head(nb).setConstant(box.bearing_upper);
  lo.tail(ns).setConstant(box.sensor_lower);
  hi.tail(ns).setConstant(box.sensor_upper);
  std::vector<int> free;
  for (int i = 0; i < np; ++i) {
    if (hi(i) > lo(i)) free.push_back(i);
  }
  WorstCase w;
  w.abscissa = -kInf;
  bool done = false;
  auto consider = [&](const Eigen::VectorXd& p) {
    if (done) return w.abscissa;
    const double a = closed_loop_abscissa(machine, speed_rad_s, p);
    ++w.evaluations;
    if (a > w.abscissa) {
      w.abscissa = a;
      w.parameters = p;
    }
    if (stop_at_instability && a >= 0.0) done = true;
    return a;
  };
  std::vector<std::pair<double, Eigen::VectorXd>> candidates;
  auto record = [&](const Eigen::VectorXd& p) { candidates.emplace_back(consider(p), p); };
  record(0.5 * (lo + hi));
  const std::size_t nf = free.size();
  if (nf > 14) throw std::invalid_argument("find_worst_case: at most 14 free parameters");
  for (unsigned mask = 0; mask < (1u << nf) && !done; ++mask) {
    Eigen::VectorXd v = lo;
    for (std::size_t i = 0; i < nf; ++i) {
      if ((mask >> i) & 1u) v(free[i]) = hi(free[i]);
    }
    record(v);
    // Points along the edges leaving this vertex upwards.
    for (std::size_t i = 0; i < nf && !done; ++i) {
      if ((mask >> i) & 1u) continue;
      for (double t : {0.25, 0.5, 0.75}) {
        Eigen::VectorXd e = v;
        e(free[i]) = lo(free[i]) + t * (hi(free[i]) - lo(free[i]));
        record(e);
      }
    }
  }
  std::mt19937 gen(20261217);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 64 && !done && nf > 0; ++k) {
    Eigen::VectorXd p = lo;
    for (int i : free) p(i) = lo(i) + unit(gen) * (hi(i) - lo(i));
    record(p);
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t c = 0; c < std::min<std::size_t>(3, candidates.size()) && !done; ++c) {
    Eigen::VectorXd p = candidates[c].second;
    for (int round = 0; round < 2 && !done; ++round) {
      for (int i : free) {
        if (done) break;
        const numerics::GoldenMinimum g = numerics::golden_section_minimum(
            [&](double x) {
              Eigen::VectorXd q = p;
              q(i) = x;
              return -consider(q);
            },
            lo(i), hi(i), 1e-6 * (hi(i) - lo(i)), 24);
        if (-g.value >= consider(p)) p(i) = g.argument;
      }
    }
  }
  return w;
}

}  // namespace ambra::analysis
