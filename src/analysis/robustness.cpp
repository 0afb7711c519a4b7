#include "ambra/analysis/robustness.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "ambra/analysis/generalized_nyquist.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/golden_section.hpp"
#include "ambra/numerics/real_eigenvalue_crossings.hpp"
#include "gain_box_arithmetic.hpp"

namespace ambra::analysis {

using cd = std::complex<double>;

namespace {

using numerics::kInf;

using internal::bearing_channels;
using internal::centre_of;
using internal::check_box;
using internal::relative_weight;
using internal::sensor_planes;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The edge between good (ok) and bad (not ok) of a monotone ok, by bisection to a relative
// width; returns the last good point, so the answer is always one that passed.
double bisect_edge(double good, double bad, const std::function<bool(double)>& ok,
                   double relative_tolerance) {
  for (int it = 0; it < 200 && std::abs(bad - good) > relative_tolerance * std::abs(good); ++it) {
    const double mid = 0.5 * (good + bad);
    (ok(mid) ? good : bad) = mid;
  }
  return good;
}

// The three searches of a method: interval ends for independent bearing gains (sensors at 1)
// and the scaling margin of the full set.
struct MethodAnswer {
  double lower = 1.0, upper = 1.0, margin = 0.0;
};

MethodAnswer search_method(const std::function<bool(const GainBox&)>& certifies,
                           const GainBox& full, double tol) {
  MethodAnswer a;
  auto lower_box = [](double x) { return GainBox{x, 1.0, 1.0, 1.0}; };
  auto upper_box = [](double x) { return GainBox{1.0, x, 1.0, 1.0}; };
  if (!certifies(GainBox{})) return a;
  a.lower = certifies(lower_box(1e-3))
                ? 1e-3
                : bisect_edge(
                      1.0, 1e-3, [&](double x) { return certifies(lower_box(x)); }, tol);
  double top = 2.0;
  while (top < 1e3 && certifies(upper_box(top))) top *= 2.0;
  a.upper = top >= 1e3 ? top
                       : bisect_edge(
                             0.5 * top < 1.0 ? 1.0 : 0.5 * top, top,
                             [&](double x) { return certifies(upper_box(x)); }, tol);
  const double cb = centre_of(full.bearing_lower, full.bearing_upper);
  const double hb = 0.5 * (full.bearing_upper - full.bearing_lower);
  const double cs = centre_of(full.sensor_lower, full.sensor_upper);
  const double hs = 0.5 * (full.sensor_upper - full.sensor_lower);
  auto scaled = [&](double k) {
    return GainBox{cb - k * hb, cb + k * hb, cs - k * hs, cs + k * hs};
  };
  double k_max = kInf;
  if (hb > 0.0) k_max = std::min(k_max, cb / hb);
  if (hs > 0.0) k_max = std::min(k_max, cs / hs);
  if (!std::isfinite(k_max)) return a;  // a point set: no margin to scale
  const double k_top = k_max * (1.0 - 1e-9);
  if (!certifies(scaled(0.0))) return a;
  a.margin = certifies(scaled(k_top))
                 ? k_top
                 : bisect_edge(
                       0.0, k_top, [&](double k) { return certifies(scaled(k)); }, tol);
  return a;
}

// ---- Gershgorin bands -------------------------------------------------------------------------

struct Disc {
  cd centre;
  double radius = 0.0;
};

// Row and column discs of L0(jω) for one sensor corner at every grid frequency.
struct GershgorinBands {
  std::vector<std::vector<Disc>> rows, columns;  // [frequency][channel]
};

GershgorinBands bands_of(const models::AmbMachine& machine, double speed,
                         const std::vector<double>& omega) {
  const models::MachineLoop loop(machine, speed);
  GershgorinBands b;
  for (double w : omega) {
    lti::ResponseStatus status = lti::ResponseStatus::kOk;
    const Eigen::MatrixXcd l =
        loop.open_loop(cd(0.0, w), models::LoopBreakPoint::kBearingInput, &status);
    std::vector<Disc> rows, cols;
    if (l.size() != 0) {
      for (Eigen::Index i = 0; i < l.rows(); ++i) {
        rows.push_back({l(i, i), l.row(i).cwiseAbs().sum() - std::abs(l(i, i))});
        cols.push_back({l(i, i), l.col(i).cwiseAbs().sum() - std::abs(l(i, i))});
      }
    }
    b.rows.push_back(std::move(rows));
    b.columns.push_back(std::move(cols));
  }
  return b;
}

// Whether the segment [−1/a, −1/b] of the negative real axis (the points −1/k, k ∈ [a, b]) misses
// the convex hull of the discs. One disc: its distance to the segment. Several (sensor corners,
// the hull that contains every disc of the box because centres are affine and radii convex in
// K_S): a separating direction on a 720-angle grid — a miss on the grid only makes it stricter.
bool segment_misses_hull(const std::vector<Disc>& discs, double a, double b) {
  const double x0 = -1.0 / a, x1 = -1.0 / b;  // x0 ≤ x1 < 0
  if (discs.size() == 1) {
    const Disc& d = discs.front();
    const double x = std::clamp(d.centre.real(), x0, x1);
    return std::abs(d.centre - cd(x, 0.0)) > d.radius;
  }
  constexpr int kAngles = 720;
  for (int k = 0; k < kAngles; ++k) {
    const double theta = 2.0 * std::numbers::pi * k / kAngles;
    const cd dir = std::polar(1.0, -theta);
    double h = -kInf;
    for (const Disc& d : discs) h = std::max(h, (dir * d.centre).real() + d.radius);
    const double seg = std::min(x0 * dir.real(), x1 * dir.real());
    if (h < seg) return true;
  }
  return false;
}

class GershgorinCertifier {
 public:
  GershgorinCertifier(const models::AmbMachine& machine, double speed,
                      const std::vector<double>& omega)
      : machine_(machine), speed_(speed), omega_(omega) {}

  bool operator()(const GainBox& box) {
    const std::vector<Eigen::VectorXd> corners =
        sensor_factor_corners(box, sensor_planes(machine_));
    std::vector<const GershgorinBands*> bands;
    for (const Eigen::VectorXd& c : corners) bands.push_back(&bands_for(c));
    const int n = bearing_channels(machine_);
    for (std::size_t f = 0; f < omega_.size(); ++f) {
      auto side_ok = [&](bool rows) {
        for (int i = 0; i < n; ++i) {
          std::vector<Disc> discs;
          for (const GershgorinBands* b : bands) {
            const auto& at = rows ? b->rows[f] : b->columns[f];
            if (at.empty()) return false;  // a pole on the grid: no band there
            discs.push_back(at[static_cast<std::size_t>(i)]);
          }
          if (!segment_misses_hull(discs, box.bearing_lower, box.bearing_upper)) return false;
        }
        return true;
      };
      if (!side_ok(true) && !side_ok(false)) return false;
    }
    return true;
  }

 private:
  const GershgorinBands& bands_for(const Eigen::VectorXd& corner) {
    for (auto& [key, value] : cache_) {
      if ((key - corner).cwiseAbs().maxCoeff() == 0.0) return value;
    }
    cache_.emplace_back(corner,
                        bands_of(machine_with_sensor_factors(machine_, corner), speed_, omega_));
    return cache_.back().second;
  }

  const models::AmbMachine& machine_;
  double speed_;
  std::vector<double> omega_;
  std::deque<std::pair<Eigen::VectorXd, GershgorinBands>> cache_;  // stable references
};

// ---- μ ------------------------------------------------------------------------------------------

class MuCertifier {
 public:
  static constexpr std::size_t kRefinedMaxima = 3;
  static constexpr int kRefinedSamples = 256;

  MuCertifier(const models::AmbMachine& machine, double speed, const std::vector<double>& omega,
              bool mixed, const MuOptions& options)
      : machine_(machine),
        speed_(speed),
        omega_(omega),
        mixed_(mixed),
        options_(options),
        hints_(omega.size()) {}

  bool operator()(const GainBox& box) {
    const UncertaintyLft lft(machine_, speed_, box);
    if (closed_loop_abscissa(machine_, speed_, lft.centre()) >= 0.0) return false;
    if (box.bearing_lower == box.bearing_upper && box.sensor_lower == box.sensor_upper) {
      return true;  // a single member: the centre
    }
    // The box's vertices: an unstable one is a destabilizing Δ (μ ≥ 1 at its crossing), and
    // the frequencies of their least damped poles are where the cusp of real μ sits when the
    // box approaches the stability boundary; they are sampled densely below.
    std::vector<double> watch_rad_s;
    if (!vertices_stable(box, watch_rad_s)) return false;
    const BlockStructure structure = mixed_ ? lft.structure() : complexified(lft.structure());
    std::vector<double> values(omega_.size(), 0.0);
    for (std::size_t f = 0; f < omega_.size(); ++f) {
      lti::ResponseStatus status = lti::ResponseStatus::kOk;
      const Eigen::MatrixXcd m = lft.evaluate(cd(0.0, omega_[f]), &status);
      if (m.size() == 0) return false;
      // Hints: this frequency's certificate of the previous box, then the neighbour's of this
      // box (scalings change slowly along both), then one LMI.
      const MuCertificate* hint = &hints_[f];
      if (f > 0 && !(mu_upper_bound_with(m, hints_[f]) < 1.0) &&
          mu_upper_bound_with(m, hints_[f - 1]) < 1.0) {
        hint = &hints_[f - 1];
      }
      const MuCertificate c = certify_mu_below(m, structure, 1.0, hint, options_);
      if (!c.certified) return false;
      hints_[f] = c;
      values[f] = mu_upper_bound_with(m, c);
    }
    // Real μ has a cusp where an eigenvalue of MΔ turns real, sharper than any grid; around the
    // grid's highest bounds the frequency is sampled densely (each sample certified, its
    // neighbour's scalings tried first).
    std::vector<std::size_t> maxima;
    for (std::size_t f = 0; f < omega_.size(); ++f) {
      const bool left = f == 0 || values[f - 1] <= values[f];
      const bool right = f + 1 == omega_.size() || values[f + 1] <= values[f];
      if (left && right) maxima.push_back(f);
    }
    std::sort(maxima.begin(), maxima.end(),
              [&](std::size_t a, std::size_t b) { return values[a] > values[b]; });
    if (maxima.size() > kRefinedMaxima) maxima.resize(kRefinedMaxima);
    std::vector<std::pair<double, double>> windows;
    std::vector<std::size_t> starts;
    for (std::size_t k : maxima) {
      windows.emplace_back(omega_[k > 0 ? k - 1 : k], omega_[std::min(k + 1, omega_.size() - 1)]);
      starts.push_back(k > 0 ? k - 1 : k);
    }
    for (double w : watch_rad_s) {
      windows.emplace_back(w / kWatchWidth, w * kWatchWidth);
      const auto at = std::lower_bound(omega_.begin(), omega_.end(), w / kWatchWidth);
      starts.push_back(at == omega_.begin() ? 0
                                            : static_cast<std::size_t>(at - omega_.begin()) - 1);
    }
    for (std::size_t i = 0; i < windows.size(); ++i) {
      const auto [lo, hi] = windows[i];
      MuCertificate chain = hints_[starts[i]];
      for (int j = 1; j < kRefinedSamples && hi > lo; ++j) {
        const double w = lo * std::pow(hi / lo, static_cast<double>(j) / kRefinedSamples);
        const Eigen::MatrixXcd m = lft.evaluate(cd(0.0, w));
        if (m.size() == 0) return false;
        chain = certify_mu_below(m, structure, 1.0, &chain, options_);
        if (!chain.certified) return false;
      }
    }
    return true;
  }

 private:
  // ±3 % about a watched pole frequency: a closed-loop pole of a vertex with damping ζ lies
  // within ζ·ω of its crossing frequency on the boundary, and the boxes the bisection tries
  // next to the boundary have ζ well below 0.03.
  static constexpr double kWatchWidth = 1.03;
  static constexpr std::size_t kWatchedPoles = 3;

  bool vertices_stable(const GainBox& box, std::vector<double>& watch_rad_s) const {
    const int nb = bearing_channels(machine_);
    const int ns = sensor_planes(machine_);
    const int n = nb + ns;
    std::vector<cd> least_damped;
    for (unsigned pattern = 0; pattern < (1u << n); ++pattern) {
      GainParameters p(n);
      for (int i = 0; i < n; ++i) {
        const bool high = ((pattern >> i) & 1u) != 0;
        p(i) = i < nb ? (high ? box.bearing_upper : box.bearing_lower)
                      : (high ? box.sensor_upper : box.sensor_lower);
      }
      const Eigen::MatrixXd kb = p.head(nb).asDiagonal();
      const lti::StateSpace sys = models::closed_loop_state_space(
          machine_with_sensor_factors(machine_, p.tail(ns)), speed_, kb);
      cd worst(-kInf, 0.0);
      for (const cd& pole : lti::poles(sys)) {
        if (pole.real() >= 0.0) return false;
        if (pole.imag() > 0.0 && pole.real() > worst.real()) worst = pole;
      }
      if (std::isfinite(worst.real())) least_damped.push_back(worst);
    }
    std::sort(least_damped.begin(), least_damped.end(),
              [](const cd& a, const cd& b) { return a.real() > b.real(); });
    for (const cd& pole : least_damped) {
      if (watch_rad_s.size() == kWatchedPoles) break;
      const bool near_watched = std::any_of(watch_rad_s.begin(), watch_rad_s.end(), [&](double w) {
        return std::abs(pole.imag() - w) < (kWatchWidth - 1.0) * w;
      });
      if (!near_watched) watch_rad_s.push_back(pole.imag());
    }
    return true;
  }

  const models::AmbMachine& machine_;
  double speed_;
  std::vector<double> omega_;
  bool mixed_;
  MuOptions options_;
  std::vector<MuCertificate> hints_;
};

// ---- generalized Nyquist regions ----------------------------------------------------------------

bool regions_certify(const models::AmbMachine& machine, double speed, const GainBox& box,
                     bool structured, const MachineFrequencyOptions& frequency) {
  models::AmbMachine m = machine;
  m.uncertainty.cross_coupling = 0.0;
  m.uncertainty.phase_rad = 0.0;
  m.uncertainty.gains = box;
  GeneralizedNyquistOptions options;
  options.frequency = frequency;
  options.structured = structured;
  options.compare_with_eigenvalues = false;
  options.performance_scales.clear();
  const GeneralizedNyquistResult r = analyze_generalized_nyquist(m, speed, options);
  return r.nominal_stable && r.nominal_certified && r.robust_gain.lower <= box.bearing_lower &&
         r.robust_gain.upper >= box.bearing_upper;
}

}  // namespace

void RobustnessOptions::validate() const {
  frequency.validate();
  mu.validate();
  if (!(relative_tolerance >= 1e-12 && relative_tolerance < 1.0)) {
    numerics::reject_argument("robustness.relative_tolerance", relative_tolerance,
                              "must be in [1e-12, 1)");
  }
}

RobustnessComparison compare_robustness_methods(const models::AmbMachine& machine,
                                                double speed_rad_s,
                                                const RobustnessOptions& options) {
  options.validate();
  RobustnessComparison r;
  r.machine = machine.name;
  r.speed_rpm = models::rad_s_to_rpm(speed_rad_s);
  const models::GainUncertainty& u = machine.uncertainty;
  r.full_set = u.gains;
  check_box(r.full_set);
  const double tol = options.relative_tolerance;
  const std::vector<double> omega = machine_frequency_grid(machine, speed_rad_s, options.frequency);
  auto run = [&](const std::string& name, const std::string& description, bool certified,
                 const std::function<bool(const GainBox&)>& certifies) {
    const auto start = std::chrono::steady_clock::now();
    const MethodAnswer a = search_method(certifies, r.full_set, tol);
    r.methods.push_back(
        {name, description, a.lower, a.upper, a.margin, seconds_since(start), certified});
  };
  {
    GershgorinCertifier g(machine, speed_rad_s, omega);
    run("gershgorin", "Gershgorin bands (rows or columns per frequency) on the grid", true,
        [&](const GainBox& b) { return g(b); });
  }
  run("regions", "eigenvalue regions x gain sets (paper 000)", true, [&](const GainBox& b) {
    return regions_certify(machine, speed_rad_s, b, false, options.frequency);
  });
  run("structured_regions", "D-scaled regions in the structured band (paper 000 eq. 4)", true,
      [&](const GainBox& b) {
        return regions_certify(machine, speed_rad_s, b, true, options.frequency);
      });
  {
    MuCertifier c(machine, speed_rad_s, omega, false, options.mu);
    run("mu_complex", "complex mu (D scaling), gains treated as complex", true,
        [&](const GainBox& b) { return c(b); });
  }
  {
    MuCertifier c(machine, speed_rad_s, omega, true, options.mu);
    run("mu_mixed", "mixed mu (D-G scaling LMI), real gains", true,
        [&](const GainBox& b) { return c(b); });
  }
  run("worst_case_search", "worst case over the box by closed-loop eigenvalues (a search)", false,
      [&](const GainBox& b) {
        return find_worst_case(machine, speed_rad_s, b, true).abscissa < 0.0;
      });
  MuSweepOptions sweep;
  sweep.frequency = options.frequency;
  sweep.mu = options.mu;
  r.mu_mixed_full = sweep_structured_singular_value(machine, speed_rad_s, r.full_set, sweep);
  r.mu_lower_margin = r.mu_mixed_full.peak_lower > 0.0 ? 1.0 / r.mu_mixed_full.peak_lower : kInf;
  r.exact_full = find_worst_case(machine, speed_rad_s, r.full_set, false);
  return r;
}

}  // namespace ambra::analysis
