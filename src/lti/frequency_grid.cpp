#include "ambra/lti/frequency_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "ambra/numerics/argument_checks.hpp"

namespace ambra::lti {

namespace {

void check_range(const char* function, double omega_min, double omega_max, int n) {
  if (!std::isfinite(omega_min) || !std::isfinite(omega_max)) {
    throw std::invalid_argument(std::string(function) + ": the frequency bounds must be finite");
  }
  if (!(omega_min < omega_max)) {
    throw std::invalid_argument(std::string(function) + ": omega_min (" +
                                std::to_string(omega_min) + ") must be below omega_max (" +
                                std::to_string(omega_max) + ")");
  }
  if (n < 2) {
    throw std::invalid_argument(std::string(function) + ": needs at least 2 points, got " +
                                std::to_string(n));
  }
}

void check_positive(const char* function, double omega_min) {
  if (!(omega_min > 0.0)) {
    throw std::invalid_argument(std::string(function) +
                                ": a logarithmic grid needs omega_min > 0, got " +
                                std::to_string(omega_min));
  }
}

void check_finite(const char* function, const std::vector<std::complex<double>>& values,
                  const char* what) {
  for (const auto& v : values) {
    if (!std::isfinite(v.real()) || !std::isfinite(v.imag())) {
      throw std::invalid_argument(std::string(function) + ": a " + what + " is not finite");
    }
  }
}

}  // namespace

std::vector<double> log_grid(double omega_min, double omega_max, int n) {
  check_range("log_grid", omega_min, omega_max, n);
  check_positive("log_grid", omega_min);
  std::vector<double> w(static_cast<std::size_t>(n));
  // Interpolating the logarithms (rather than multiplying by a ratio repeatedly) keeps every
  // point within a few ulps of its exact value; the end points are set exactly.
  const double log_min = std::log(omega_min);
  const double log_span = std::log(omega_max) - log_min;
  for (int k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(n - 1);
    w[static_cast<std::size_t>(k)] = std::exp(log_min + t * log_span);
  }
  w.front() = omega_min;
  w.back() = omega_max;
  return w;
}

std::vector<double> linear_grid(double omega_min, double omega_max, int n) {
  check_range("linear_grid", omega_min, omega_max, n);
  std::vector<double> w(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(n - 1);
    w[static_cast<std::size_t>(k)] = omega_min + t * (omega_max - omega_min);
  }
  w.front() = omega_min;
  w.back() = omega_max;
  return w;
}

void PoleAwareGridOptions::validate() const {
  numerics::require_count(base_points, 2, 10'000'000, "pole_aware_grid.base_points");
  numerics::require_count(points_per_resonance, 0, 100'000, "pole_aware_grid.points_per_resonance");
  numerics::require_non_negative(damping_threshold, "pole_aware_grid.damping_threshold");
}

std::vector<double> pole_aware_grid(const std::vector<std::complex<double>>& poles,
                                    double omega_min, double omega_max,
                                    const PoleAwareGridOptions& options) {
  options.validate();
  check_range("pole_aware_grid", omega_min, omega_max, options.base_points);
  check_positive("pole_aware_grid", omega_min);
  check_finite("pole_aware_grid", poles, "pole");

  std::vector<double> w = log_grid(omega_min, omega_max, options.base_points);
  const int cluster = options.points_per_resonance;
  for (const auto& pole : poles) {
    const double omega_d = std::abs(pole.imag());
    const double omega_n = std::abs(pole);
    // A real pole has no resonance peak on the axis to resolve; conjugate partners give the same
    // cluster and are merged by the duplicate removal below.
    if (omega_d == 0.0 || omega_d < omega_min || omega_d > omega_max) continue;
    // |ζ| so that lightly damped unstable poles (an open-loop bearing) are refined too: |G(jω)|
    // has the same Lorentzian peak of half-width |Re λ| around ω_d either way.
    const double zeta = -pole.real() / omega_n;
    if (!(std::abs(zeta) < options.damping_threshold)) continue;
    const double half_width = std::abs(pole.real());
    w.push_back(omega_d);
    for (int k = 0; k < cluster; ++k) {
      const double theta = -std::numbers::pi / 2.0 + std::numbers::pi * static_cast<double>(k + 1) /
                                                         static_cast<double>(cluster + 1);
      const double omega = omega_d + half_width * std::tan(theta);
      if (omega >= omega_min && omega <= omega_max) w.push_back(omega);
    }
  }
  std::sort(w.begin(), w.end());
  // Repeated poles (x and y of an isotropic machine, a pole that is both open- and closed-loop,
  // conjugate partners) give clusters that agree to rounding, not bit for bit; points closer than
  // kMergeTolerance·ω are one point. That is far below the spacing of any cluster this grid
  // resolves (|ζ|·ω·π/(points_per_resonance + 1) ≈ 7e-8·ω at |ζ| = 1e-6 with 41 points), and it
  // keeps the grid strictly increasing, which a peak bracketed by its two neighbours needs.
  constexpr double kMergeTolerance = 1e-12;
  w.erase(std::unique(w.begin(), w.end(),
                      [](double a, double b) { return b - a <= kMergeTolerance * b; }),
          w.end());
  return w;
}

std::pair<double, double> default_frequency_range(const std::vector<std::complex<double>>& poles,
                                                  const std::vector<std::complex<double>>& zeros) {
  check_finite("default_frequency_range", poles, "pole");
  check_finite("default_frequency_range", zeros, "zero");
  double largest = 0.0;
  for (const auto* set : {&poles, &zeros}) {
    for (const auto& v : *set) largest = std::max(largest, std::abs(v));
  }
  // A pole or zero at the origin comes out of an eigenvalue solver as a tiny nonzero number of
  // the order of ε times the largest magnitude; counting it would stretch the range by ~15
  // decades. 1e3·ε·max is the rounding scale of a backward-stable eigenvalue computation.
  const double zero_level = 1e3 * std::numeric_limits<double>::epsilon() * largest;
  double smallest = std::numeric_limits<double>::infinity();
  for (const auto* set : {&poles, &zeros}) {
    for (const auto& v : *set) {
      const double r = std::abs(v);
      if (r > zero_level) smallest = std::min(smallest, r);
    }
  }
  if (largest == 0.0) return {1e-2, 1e2};
  return {smallest / 100.0, largest * 100.0};
}

}  // namespace ambra::lti
