#include "ambra/analysis/generalized_nyquist.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "ambra/analysis/root.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/amb_loop.hpp"

namespace ambra::analysis {

namespace {

using cd = std::complex<double>;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// λ_max of the 2×2 Hermitian part of e^{−iθ}M: (a + d)/2 + √(((a − d)/2)² + |b|²).
double support_2x2(const Eigen::Matrix2cd& m, double theta) {
  const cd e = std::polar(1.0, -theta);
  const double a = (e * m(0, 0)).real();
  const double d = (e * m(1, 1)).real();
  const cd b = 0.5 * (e * m(0, 1) + std::conj(e * m(1, 0)));
  return 0.5 * (a + d) + std::hypot(0.5 * (a - d), std::abs(b));
}

// [[P, Q], [−Q, P]] to rounding relative to the matrix norm.
bool is_isotropic_4x4(const Eigen::MatrixXcd& a) {
  if (a.rows() != 4 || a.cols() != 4) return false;
  const double tol = 1e-12 * std::max(a.norm(), 1e-300);
  return (a.topLeftCorner(2, 2) - a.bottomRightCorner(2, 2)).norm() <= tol &&
         (a.topRightCorner(2, 2) + a.bottomLeftCorner(2, 2)).norm() <= tol;
}

// Per frequency and angle, the support value of the (sensor-corner hull, D-scaled) regions.
struct SupportTable {
  std::vector<double> omega;
  std::vector<std::vector<double>> h;  // h[f][j] at θ_j = 2πj/angles
};

std::vector<models::AmbMachine> sensor_corners(const models::AmbMachine& m) {
  const int ns = m.rotor.num_sensors();
  std::vector<models::AmbMachine> out;
  for (int mask = 0; mask < (1 << ns); ++mask) {
    models::AmbMachine c = m;
    for (int j = 0; j < ns; ++j) {
      const double g = (mask >> j) & 1 ? m.uncertainty.sensor_upper : m.uncertainty.sensor_lower;
      c.sensor_gains[j] = m.sensor_gains[j] * g;            // x of plane j
      c.sensor_gains[ns + j] = m.sensor_gains[ns + j] * g;  // y of plane j: k11 = k33, k22 = k44
    }
    out.push_back(std::move(c));
  }
  return out;
}

SupportTable build_table(const models::AmbMachine& machine, double speed,
                         const std::vector<double>& omega, const GeneralizedNyquistOptions& o,
                         const std::vector<double>& scalings) {
  std::vector<models::MachineLoop> loops;
  for (const models::AmbMachine& c : sensor_corners(machine)) loops.emplace_back(c, speed);
  const int nb = machine.rotor.num_bearings();
  SupportTable t;
  for (double w : omega) {
    std::vector<Eigen::MatrixXcd> corner_loops;
    bool ok = true;
    for (const auto& loop : loops) {
      lti::ResponseStatus status;
      corner_loops.push_back(
          loop.open_loop(cd(0, w), models::LoopBreakPoint::kBearingInput, &status));
      ok = ok && status == lti::ResponseStatus::kOk;
    }
    if (!ok) continue;
    const double hz = w / kTwoPi;
    const bool structured = o.structured && hz >= machine.uncertainty.structured_min_hz &&
                            hz <= machine.uncertainty.structured_max_hz;
    std::vector<double> row(o.angles, std::numeric_limits<double>::infinity());
    const std::vector<double> unscaled{1.0};
    for (double d : structured ? scalings : unscaled) {
      // D = diag(1, d, …, 1, d, …): bearing j of each direction gets d^(j>0); commutes with
      // K_B, whose couplings are x–y within one bearing.
      Eigen::VectorXd dv = Eigen::VectorXd::Ones(2 * nb);
      for (int j = 1; j < nb; ++j) dv(j) = dv(nb + j) = d;
      std::vector<Eigen::MatrixXcd> scaled;
      for (const auto& l : corner_loops) {
        scaled.push_back(dv.asDiagonal() * l * dv.cwiseInverse().asDiagonal());
      }
      for (int j = 0; j < o.angles; ++j) {
        const double theta = kTwoPi * j / o.angles;
        double hull = -std::numeric_limits<double>::infinity();
        for (const auto& l : scaled) hull = std::max(hull, numerical_range_support(l, theta));
        row[j] = std::min(row[j], hull);
      }
    }
    t.omega.push_back(w);
    t.h.push_back(std::move(row));
  }
  return t;
}

// −1 outside φ·W at every frequency: a separating angle for the hull of each pair of
// neighbouring grid regions, W(ω_k) ∪ W(ω_{k+1}). Testing the grid points alone is not enough
// when −V is thin (a real segment): a region that passes the negative real axis between two
// grid points, above it at one and below at the next, would never be seen to touch it. The
// hull of neighbours covers the sweep as far as the region moves convexly between samples,
// which the pole-aware grid makes so; otherwise the first failing frequency goes to *where.
bool certified(const SupportTable& t, const geometry::InverseGainSet& v, int angles,
               double* where) {
  std::vector<double> hv(angles);
  for (int j = 0; j < angles; ++j) hv[j] = v.support(kTwoPi * j / angles);
  for (std::size_t f = 0; f < t.omega.size(); ++f) {
    const std::size_t g = std::min(f + 1, t.omega.size() - 1);
    bool separated = false;
    for (int j = 0; j < angles && !separated; ++j) {
      separated = std::max(t.h[f][j], t.h[g][j]) + hv[j] < 0.0;
    }
    if (!separated) {
      if (where != nullptr) *where = t.omega[f] / kTwoPi;
      return false;
    }
  }
  return true;
}

geometry::InverseGainSet bearing_set(const models::AmbMachine& m, double lower, double upper,
                                     std::string* name) {
  const auto& u = m.uncertainty;
  std::vector<geometry::InverseGainSet> blocks;
  if (u.cross_coupling > 0.0) {
    if (name)
      *name = "real 2x2 blocks per bearing, cross-coupling " + std::to_string(u.cross_coupling);
    blocks.push_back(geometry::InverseGainSet::real_coupled_block(lower, upper, u.cross_coupling));
  } else if (u.phase_rad > 0.0) {
    if (name) *name = "diagonal with phase error";
    blocks.push_back(
        geometry::InverseGainSet::diagonal_with_phase(lower, upper, -u.phase_rad, u.phase_rad));
  } else {
    if (name) *name = "diagonal real";
    blocks.push_back(geometry::InverseGainSet::diagonal_real(lower, upper));
  }
  return geometry::InverseGainSet::block_diagonal(blocks);
}

// Bisection on one end of the interval; `ok(x)` is monotone (true near 1).
template <typename F>
double bisect(double good, double bad, F ok) {
  for (int i = 0; i < 40; ++i) {
    const double mid = std::sqrt(good * bad);
    (ok(mid) ? good : bad) = mid;
  }
  return good;
}

// The polygon {z : cos θ_j x + sin θ_j y ≤ h_j}: a bounding box clipped by every half-plane
// (Sutherland–Hodgman against one convex edge at a time).
std::vector<cd> half_plane_polygon(const std::vector<double>& h) {
  const int a = static_cast<int>(h.size());
  auto support_at = [&](double theta) {
    const int j = static_cast<int>(std::lround(theta / kTwoPi * a)) % a;
    return h[j];
  };
  const double xmax = support_at(0.0), ymax = support_at(0.25 * kTwoPi);
  const double xmin = -support_at(0.5 * kTwoPi), ymin = -support_at(0.75 * kTwoPi);
  std::vector<cd> poly{{xmin, ymin}, {xmax, ymin}, {xmax, ymax}, {xmin, ymax}};
  for (int j = 0; j < a && !poly.empty(); ++j) {
    const cd e = std::polar(1.0, -kTwoPi * j / a);
    auto value = [&](cd z) { return (e * z).real() - h[j]; };
    std::vector<cd> next;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const cd p = poly[i], q = poly[(i + 1) % poly.size()];
      const double vp = value(p), vq = value(q);
      if (vp <= 0.0) next.push_back(p);
      if ((vp < 0.0) != (vq < 0.0) && vp != vq) next.push_back(p + (q - p) * (vp / (vp - vq)));
    }
    poly = std::move(next);
  }
  // Drop vertices that sit within 1e-5 of the region's size from the chord of their
  // neighbours: far below what a plot or a reader resolves, and it keeps the JSON small.
  double size = 0.0;
  for (const cd& z : poly) size = std::max(size, std::abs(z - poly.front()));
  std::vector<cd> kept;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const cd prev = kept.empty() ? poly.back() : kept.back();
    const cd next = poly[(i + 1) % poly.size()];
    const cd chord = next - prev;
    const double off =
        std::abs(chord) > 0.0
            ? std::abs((std::conj(chord) * (poly[i] - prev)).imag()) / std::abs(chord)
            : std::abs(poly[i] - prev);
    if (off > 1e-5 * size || poly.size() <= 3) kept.push_back(poly[i]);
  }
  return kept;
}

bool stable_with(const models::AmbMachine& m, double speed, const Eigen::MatrixXd& k) {
  return lti::is_stable(models::closed_loop_state_space(m, speed, k));
}

}  // namespace

std::vector<double> figure4_frequencies_hz() {
  std::vector<double> f{5, 10, 20};
  for (int hz = 40; hz <= 200; hz += 20) f.push_back(hz);
  for (int hz = 250; hz <= 800; hz += 50) f.push_back(hz);
  for (int hz = 801; hz <= 1100; ++hz) f.push_back(hz);
  return f;
}

double numerical_range_support(const Eigen::MatrixXcd& a, double theta) {
  if (is_isotropic_4x4(a)) {
    const Eigen::Matrix2cd p = a.topLeftCorner(2, 2);
    const Eigen::Matrix2cd q = a.topRightCorner(2, 2);
    const cd i(0, 1);
    return std::max(support_2x2(p + i * q, theta), support_2x2(p - i * q, theta));
  }
  const cd e = std::polar(1.0, -theta);
  const Eigen::MatrixXcd h = 0.5 * (e * a + (e * a).adjoint());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(h, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

GeneralizedNyquistResult analyze_generalized_nyquist(const models::AmbMachine& machine,
                                                     double speed_rad_s,
                                                     const GeneralizedNyquistOptions& options) {
  if (options.angles < 8) throw std::invalid_argument("generalized Nyquist: at least 8 angles");
  models::validate_machine(machine);
  GeneralizedNyquistResult r;
  r.machine = machine.name;
  r.speed_rpm = models::rad_s_to_rpm(speed_rad_s);
  r.structured = options.structured;
  r.nominal_stable = lti::is_stable(models::closed_loop_state_space(machine, speed_rad_s));

  std::vector<double> scalings = options.scalings;
  if (scalings.empty()) {
    for (int i = 0; i <= 40; ++i) scalings.push_back(std::pow(10.0, -1.0 + 2.0 * i / 40));
  }
  MachineFrequencyOptions fo = options.frequency;
  fo.break_point = models::LoopBreakPoint::kBearingInput;
  const std::vector<double> omega = machine_frequency_grid(machine, speed_rad_s, fo);
  const SupportTable table = build_table(machine, speed_rad_s, omega, options, scalings);
  for (double w : table.omega) r.frequency_hz.push_back(w / kTwoPi);
  const int a = options.angles;

  r.nominal_certified = certified(table, bearing_set(machine, 1.0, 1.0, &r.gain_set), a, nullptr);
  if (r.nominal_certified) {
    double where = 0.0;
    r.robust_gain.upper = bisect(1.0, 50.0, [&](double d) {
      return certified(table, bearing_set(machine, 1.0, d, nullptr), a, nullptr);
    });
    certified(table, bearing_set(machine, 1.0, r.robust_gain.upper * 1.001, nullptr), a, &where);
    r.robust_gain.upper_frequency_hz = where;
    r.robust_gain.lower = bisect(1.0, 0.01, [&](double c) {
      return certified(table, bearing_set(machine, c, 1.0, nullptr), a, nullptr);
    });
    certified(table, bearing_set(machine, r.robust_gain.lower / 1.001, 1.0, nullptr), a, &where);
    r.robust_gain.lower_frequency_hz = where;
    // The hull of the two one-sided sets can be larger than their union: shrink both ends
    // together (in log scale) until the whole interval is certified.
    double shrink = 1.0;
    while (!certified(table,
                      bearing_set(machine, std::pow(r.robust_gain.lower, shrink),
                                  std::pow(r.robust_gain.upper, shrink), nullptr),
                      a, nullptr) &&
           shrink > 1e-3) {
      shrink *= 0.99;
    }
    r.robust_gain.lower = std::pow(r.robust_gain.lower, shrink);
    r.robust_gain.upper = std::pow(r.robust_gain.upper, shrink);
    r.design_covered = r.robust_gain.lower <= machine.uncertainty.gain_lower &&
                       r.robust_gain.upper >= machine.uncertainty.gain_upper;
    r.robust_phase_deg = bisect(1e-6, 89.0, [&](double deg) {
      const double psi = deg * std::numbers::pi / 180.0;
      return certified(
          table,
          geometry::InverseGainSet::block_diagonal(std::vector<geometry::InverseGainSet>{
              geometry::InverseGainSet::diagonal_with_phase(1.0, 1.0, -psi, psi)}),
          a, nullptr);
    });
  }

  // Exact answer for a common factor k on every channel: closed-loop eigenvalues.
  const int n = machine.num_inputs();
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
  if (r.nominal_stable) {
    r.exact_gain.upper =
        bisect(1.0, 50.0, [&](double k) { return stable_with(machine, speed_rad_s, k * eye); });
    r.exact_gain.lower =
        bisect(1.0, 0.01, [&](double k) { return stable_with(machine, speed_rad_s, k * eye); });
  }

  // The truth for independent gains, sampled: every K_B of the certified box must be stable.
  if (r.nominal_certified) {
    std::mt19937 rng(20261213);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int nb = machine.rotor.num_bearings();
    const double k = machine.uncertainty.cross_coupling;
    auto sample = [&](bool vertex) {
      Eigen::MatrixXd kb = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i) {
        const double t = vertex ? (unit(rng) < 0.5 ? 0.0 : 1.0) : unit(rng);
        kb(i, i) = r.robust_gain.lower * std::pow(r.robust_gain.upper / r.robust_gain.lower, t);
      }
      for (int j = 0; j < nb; ++j) {  // x–y coupling within bearing j
        const double bound = k * std::min(kb(j, j), kb(nb + j, nb + j));
        kb(j, nb + j) = bound * (2.0 * unit(rng) - 1.0);
        kb(nb + j, j) = bound * (2.0 * unit(rng) - 1.0);
      }
      ++r.sampled_gain_matrices;
      if (!stable_with(machine, speed_rad_s, kb)) ++r.sampled_unstable;
    };
    for (int i = 0; i < 64; ++i) sample(true);
    for (int i = 0; i < 192; ++i) sample(false);
  }

  // Performance circle: dist(−1, s·W) ≥ max_θ [Re(e^{−iθ}(−1)) − s·h_W(θ)] per frequency.
  for (double s : options.performance_scales) {
    PerformancePenetration p;
    p.scale = s;
    double closest = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < table.omega.size(); ++f) {
      double dist = 0.0;
      for (int j = 0; j < a; ++j) {
        const double theta = kTwoPi * j / a;
        dist = std::max(dist, -std::cos(theta) - s * table.h[f][j]);
      }
      if (dist < closest) {
        closest = dist;
        p.frequency_hz = table.omega[f] / kTwoPi;
      }
    }
    p.depth = machine.uncertainty.performance_radius - closest;
    r.performance.push_back(p);
  }

  if (!options.region_frequencies_hz.empty()) {
    std::vector<double> region_omega;
    for (double hz : options.region_frequencies_hz) region_omega.push_back(kTwoPi * hz);
    GeneralizedNyquistOptions drawing = options;
    drawing.angles = std::min(options.angles, 360);  // 1° faces: finer than any plot
    const SupportTable regions = build_table(machine, speed_rad_s, region_omega, drawing, scalings);
    for (std::size_t f = 0; f < regions.omega.size(); ++f) {
      const double hz = regions.omega[f] / kTwoPi;
      r.regions.push_back({hz,
                           options.structured && hz >= machine.uncertainty.structured_min_hz &&
                               hz <= machine.uncertainty.structured_max_hz,
                           half_plane_polygon(regions.h[f])});
    }
  }
  return r;
}

nlohmann::json to_json(const GeneralizedNyquistResult& r) {
  nlohmann::json perf = nlohmann::json::array();
  for (const auto& p : r.performance) {
    perf.push_back({{"scale", json_number(p.scale)},
                    {"penetration", json_number(p.depth)},
                    {"frequency_hz", json_number(p.frequency_hz)}});
  }
  return {
      {"machine", r.machine},
      {"speed_rpm", json_number(r.speed_rpm)},
      {"nominal_stable", r.nominal_stable},
      {"nominal_certified", r.nominal_certified},
      {"structured", r.structured},
      {"gain_set", r.gain_set},
      {"robust_gain",
       {{"lower", json_number(r.robust_gain.lower)},
        {"upper", json_number(r.robust_gain.upper)},
        {"lower_frequency_hz", json_number(r.robust_gain.lower_frequency_hz)},
        {"upper_frequency_hz", json_number(r.robust_gain.upper_frequency_hz)}}},
      {"exact_gain",
       {{"lower", json_number(r.exact_gain.lower)}, {"upper", json_number(r.exact_gain.upper)}}},
      {"robust_phase_deg", json_number(r.robust_phase_deg)},
      {"design_covered", r.design_covered},
      {"sampled_gain_matrices", r.sampled_gain_matrices},
      {"sampled_unstable", r.sampled_unstable},
      {"performance", perf},
      {"regions", [&] {
         nlohmann::json regions = nlohmann::json::array();
         for (const RegionPolygon& p : r.regions) {
           nlohmann::json vertices = nlohmann::json::array();
           for (const cd& z : p.vertices) {
             vertices.push_back({json_number(z.real()), json_number(z.imag())});
           }
           regions.push_back({{"frequency_hz", json_number(p.frequency_hz)},
                              {"structured", p.structured},
                              {"vertices", vertices}});
         }
         return regions;
       }()}};
}

}  // namespace ambra::analysis
