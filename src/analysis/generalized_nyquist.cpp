#include "ambra/analysis/generalized_nyquist.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "ambra/analysis/robustness.hpp"
#include "ambra/geometry/numerical_range.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/models/amb_loop.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/check.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/golden_section.hpp"

namespace ambra::analysis {

namespace {

using cd = std::complex<double>;
using numerics::kTwoPi;

// The machine at each corner of its sensor factors.
std::vector<models::AmbMachine> sensor_corners(const models::AmbMachine& m) {
  std::vector<models::AmbMachine> out;
  for (const Eigen::VectorXd& c :
       sensor_factor_corners(m.uncertainty.gains, m.rotor.num_sensors())) {
    out.push_back(machine_with_sensor_factors(m, c));
  }
  return out;
}

// The D-scaled support of the 2×2 halves M_k (sensor corners × whirl halves) of an isotropic
// two-bearing loop at one angle θ, as a function of t = ln d. With e = e^{−iθ} and D = diag(1, d),
// λ_max of the Hermitian part of e·D M D⁻¹ is mean + √(gap² + |b|²) with mean, gap from the
// diagonal (unchanged by D) and b = (e m₀₁/d + conj(e m₁₀) d)/2, so
//   h_k(t) = mean_k + √(G_k + A_k e^{−2t} + B_k e^{2t}),
//   A_k = |m₀₁|²/4, B_k = |m₁₀|²/4, G_k = gap_k² + Re(e² m₀₁ m₁₀)/2.
// The radicand is convex in t, so each h_k is unimodal, and their maximum φ(t) is quasiconvex (its
// sublevel sets are intersections of intervals): the minimum over t is found by golden section,
// after trying the one place where it is known in closed form (the own minimum of the component
// with the largest own minimum, when that component is the maximum there). Any t gives a valid
// outer bound, so an inexact minimum is only conservative, never unsafe.
class ScaledHalves {
 public:
  static constexpr std::size_t kMaxHalves = 16;

  ScaledHalves(const std::vector<Eigen::Matrix2cd>& halves, double t_lo, double t_hi)
      : halves_(halves), t_lo_(t_lo), t_hi_(t_hi) {
    AMBRA_DEMAND(halves.size() <= kMaxHalves);
    for (std::size_t k = 0; k < halves.size(); ++k) {
      a_[k] = 0.25 * std::norm(halves[k](0, 1));
      b_[k] = 0.25 * std::norm(halves[k](1, 0));
      // The own minimizers t_k = ln(A_k/B_k)/4 of the radicands do not depend on θ.
      const double t = a_[k] > 0.0 && b_[k] > 0.0 ? 0.25 * std::log(a_[k] / b_[k])
                       : a_[k] > 0.0              ? t_hi
                                                  : t_lo;
      own_[k].t = std::clamp(t, t_lo, t_hi);
      own_[k].down = std::exp(-2.0 * own_[k].t);
      own_[k].up = 1.0 / own_[k].down;
    }
  }

  // The support at θ (c = cos θ, s = sin θ): unscaled; or, when structured, the minimum over
  // the given ln d values, or over t ∈ [t_lo, t_hi] when none are given.
  double support(double c, double s, bool structured,
                 const std::vector<double>& log_scalings) const {
    Angle angle;
    const cd e2 = cd(c, -s) * cd(c, -s);
    for (std::size_t k = 0; k < halves_.size(); ++k) {
      const Eigen::Matrix2cd& m = halves_[k];
      const double a = c * m(0, 0).real() + s * m(0, 0).imag();
      const double d = c * m(1, 1).real() + s * m(1, 1).imag();
      angle.mean[k] = 0.5 * (a + d);
      angle.g[k] = 0.25 * (a - d) * (a - d) + 0.5 * (e2 * m(0, 1) * m(1, 0)).real();
    }
    const double unscaled = at(angle, 1.0, 1.0);
    if (!structured) return unscaled;
    double v = unscaled;
    if (!log_scalings.empty()) {
      for (double t : log_scalings)
        v = std::min(v, at(angle, std::exp(-2.0 * t), std::exp(2.0 * t)));
      return v;
    }
    return std::min(v, minimum(angle));
  }

 private:
  struct Angle {
    std::array<double, kMaxHalves> mean, g;
  };
  struct Scaling {
    double t = 0.0, down = 1.0, up = 1.0;  // t = ln d, e^{−2t}, e^{2t}
  };

  double component(const Angle& angle, std::size_t k, double down, double up) const {
    return angle.mean[k] + std::sqrt(std::max(0.0, angle.g[k] + a_[k] * down + b_[k] * up));
  }

  double at(const Angle& angle, double down, double up) const {
    double v = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < halves_.size(); ++k) v = std::max(v, component(angle, k, down, up));
    return v;
  }

  double at(const Angle& angle, double t) const {
    const double down = std::exp(-2.0 * t);
    return at(angle, down, 1.0 / down);
  }

  double minimum(const Angle& angle) const {
    double best_own = -std::numeric_limits<double>::infinity();
    std::size_t best_k = 0;
    for (std::size_t k = 0; k < halves_.size(); ++k) {
      const double own = component(angle, k, own_[k].down, own_[k].up);
      if (own > best_own) {
        best_own = own;
        best_k = k;
      }
    }
    const double best = at(angle, own_[best_k].down, own_[best_k].up);
    if (best <= best_own + 1e-14 * std::abs(best_own)) return best;
    // To 1e-6 in ln d: at a kink between two branches the value is then within |dφ/dt|·1e-6 of
    // the minimum (|dφ/dt| is at most the size of the region: 1e-6 relative, the tolerance of the
    // margins), at a smooth minimum far closer; and any value is a valid bound.
    const auto at_t = [&](double x) { return at(angle, x); };
    return std::min(best, numerics::golden_section_minimum(at_t, t_lo_, t_hi_, 1e-6, 200).value);
  }

  std::vector<Eigen::Matrix2cd> halves_;
  std::array<double, kMaxHalves> a_{}, b_{};
  std::array<Scaling, kMaxHalves> own_{};
  double t_lo_, t_hi_;
};

bool in_structured_band(const models::AmbMachine& machine, const GeneralizedNyquistOptions& o,
                        double omega) {
  const double hz = omega / kTwoPi;
  return o.structured && hz >= machine.uncertainty.structured_min_hz &&
         hz <= machine.uncertainty.structured_max_hz;
}

// Per frequency and angle θ_j = 2πj/angles, the support value of the (sensor-corner hull,
// D-scaled) regions. Rows of the general path are computed when added; rows of isotropic
// two-bearing loops are computed on demand, angle by angle, and kept: the certificates and the
// circle distances look at few angles of most frequencies. Not thread-safe (one per analysis).
class SupportTable {
 public:
  SupportTable(int angles, std::vector<double> log_scalings)
      : angles_(angles), log_scalings_(std::move(log_scalings)) {
    for (int j = 0; j < angles; ++j) {
      cos_.push_back(std::cos(kTwoPi * j / angles));
      sin_.push_back(std::sin(kTwoPi * j / angles));
    }
  }

  std::vector<double> omega;

  std::size_t size() const { return omega.size(); }
  bool structured(std::size_t f) const { return structured_[f]; }

  double h(std::size_t f, int j) const {
    Row& row = rows_[f];
    if (!row.full.empty()) {
      double& v = row.full[static_cast<std::size_t>(j)];
      if (std::isnan(v)) v = compute(f, j);
      return v;
    }
    for (int k = 0; k < row.count; ++k) {
      if (row.few[static_cast<std::size_t>(k)].first == j) {
        return row.few[static_cast<std::size_t>(k)].second;
      }
    }
    const double v = compute(f, j);
    if (row.count < Row::kFew) {
      row.few[static_cast<std::size_t>(row.count++)] = {j, v};
    } else {
      row.full.assign(static_cast<std::size_t>(angles_), std::numeric_limits<double>::quiet_NaN());
      for (const auto& [angle, value] : row.few) row.full[static_cast<std::size_t>(angle)] = value;
      row.full[static_cast<std::size_t>(j)] = v;
    }
    return v;
  }

  // The support at any angle where the row is computed on demand (isotropic two-bearing loops);
  // NaN for rows of the general path, which exist only at the grid angles.
  double support_at(std::size_t f, double theta) const {
    if (!halves_[f]) return std::numeric_limits<double>::quiet_NaN();
    return halves_[f]->support(std::cos(theta), std::sin(theta), structured_[f], log_scalings_);
  }

  int angles() const { return angles_; }

  std::vector<double> row(std::size_t f) const {
    std::vector<double> out(static_cast<std::size_t>(angles_));
    for (int j = 0; j < angles_; ++j) out[static_cast<std::size_t>(j)] = h(f, j);
    return out;
  }

  void add_row(double w, std::vector<double> row) {
    omega.push_back(w);
    rows_.emplace_back();
    rows_.back().full = std::move(row);
    halves_.emplace_back();
    structured_.push_back(false);
  }

  void add_halves(double w, ScaledHalves halves, bool structured) {
    omega.push_back(w);
    rows_.emplace_back();
    halves_.emplace_back(std::move(halves));
    structured_.push_back(structured);
  }

 private:
  // The values of one frequency: the first few angles asked for in a small inline list (most
  // frequencies never need more: one separating direction, a short climb), then a full row.
  // Filling a full row for every frequency cost more in fresh memory than in arithmetic.
  struct Row {
    static constexpr int kFew = 8;
    std::array<std::pair<int, double>, kFew> few{};
    int count = 0;
    std::vector<double> full;
  };

  double compute(std::size_t f, int j) const {
    return halves_[f]->support(cos_[static_cast<std::size_t>(j)], sin_[static_cast<std::size_t>(j)],
                               structured_[f], log_scalings_);
  }

  int angles_;
  std::vector<double> log_scalings_;
  std::vector<double> cos_, sin_;
  mutable std::vector<Row> rows_;
  std::vector<std::optional<ScaledHalves>> halves_;
  std::vector<bool> structured_;
};

// Fast path for isotropic two-bearing loops (the compressor): the 2×2 halves of every sensor
// corner, in closed form. Returns false (table untouched) when the loop is not of that kind.
bool build_isotropic_table(const models::AmbMachine& machine, double speed,
                           const std::vector<double>& omega, const GeneralizedNyquistOptions& o,
                           SupportTable& t) {
  // The corners differ from the nominal machine only in the sensor gains, i.e. in the rows of
  // the plant halves: one evaluation per frequency serves them all.
  const std::vector<Eigen::VectorXd> row_scales =
      sensor_factor_corners(machine.uncertainty.gains, machine.rotor.num_sensors());
  if (machine.rotor.num_bearings() != 2 || 2 * row_scales.size() > ScaledHalves::kMaxHalves) {
    return false;
  }
  const models::MachineLoop loop(machine, speed);
  if (!loop.is_isotropic()) return false;
  const double t_lo = std::log(o.scaling_min), t_hi = std::log(o.scaling_max);
  Eigen::MatrixXcd plus, minus, controller_block;
  std::vector<Eigen::Matrix2cd> halves;
  for (double w : omega) {
    lti::ResponseStatus status;
    loop.isotropic_plant_and_controller(cd(0, w), plus, minus, controller_block, &status);
    if (status != lti::ResponseStatus::kOk) continue;
    halves.clear();
    for (const Eigen::VectorXd& g : row_scales) {
      halves.emplace_back(controller_block.lazyProduct(g.asDiagonal() * plus));
      halves.emplace_back(controller_block.lazyProduct(g.asDiagonal() * minus));
    }
    t.add_halves(w, ScaledHalves(halves, t_lo, t_hi), in_structured_band(machine, o, w));
  }
  return true;
}

SupportTable build_table(const models::AmbMachine& machine, double speed,
                         const std::vector<double>& omega, const GeneralizedNyquistOptions& o) {
  std::vector<double> log_scalings;
  for (double d : o.scalings) log_scalings.push_back(std::log(d));
  SupportTable t(o.angles, log_scalings);
  if (build_isotropic_table(machine, speed, omega, o, t)) return t;
  std::vector<models::MachineLoop> loops;
  for (const models::AmbMachine& c : sensor_corners(machine)) loops.emplace_back(c, speed);
  std::vector<double> scalings = o.scalings;
  if (scalings.empty()) {  // the general path samples the range: 41 log-spaced values
    for (int i = 0; i <= 40; ++i) {
      scalings.push_back(o.scaling_min * std::pow(o.scaling_max / o.scaling_min, i / 40.0));
    }
  }
  const int nb = machine.rotor.num_bearings();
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
    const bool structured = in_structured_band(machine, o, w);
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
        for (const auto& l : scaled)
          hull = std::max(hull, geometry::numerical_range_support(l, theta));
        row[j] = std::min(row[j], hull);
      }
    }
    t.add_row(w, std::move(row));
  }
  return t;
}

class Certifier {
 public:
  Certifier(const SupportTable& t, int angles)
      : table_(t), angles_(angles), witness_(t.omega.size(), angles / 2) {}

  // Each frequency remembers the angle that separated last time; the search starts there and
  // moves outwards, and h_V is computed only at the angles looked at. The answer is the same as
  // scanning every angle: only the order changes.
  bool operator()(const geometry::InverseGainSet& v, double* where) {
    hv_.assign(static_cast<std::size_t>(angles_), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t f = 0; f < table_.omega.size(); ++f) {
      const std::size_t g = std::min(f + 1, table_.omega.size() - 1);
      const int start = witness_[f];
      bool separated = false;
      for (int step = 0; step < angles_ && !separated; ++step) {
        // start, start + 1, start − 1, start + 2, … (wrapped without integer division)
        const int offset = (step & 1) != 0 ? (step + 1) / 2 : -(step / 2);
        int j = start + offset;
        if (j >= angles_) j -= angles_;
        if (j < 0) j += angles_;
        double& hv = hv_[static_cast<std::size_t>(j)];
        if (std::isnan(hv)) hv = v.support(kTwoPi * j / angles_);
        if (std::max(table_.h(f, j), table_.h(g, j)) + hv < 0.0) {
          separated = true;
          witness_[f] = j;
        }
      }
      if (!separated && !refine(f, g, v)) {
        if (where != nullptr) *where = table_.omega[f] / kTwoPi;
        return false;
      }
    }
    return true;
  }

 private:
  // No grid angle separates: search between the grid angles around the best one, where the
  // separating arc, if there is one, may be narrower than the grid step. v(θ) = h_{hull}(θ) +
  // h_V(θ) is the support function of hull(W_f ∪ W_g) + V, whose sublevel sets below 0 are arcs,
  // so golden section finds a negative value where there is one (and any negative value found is
  // a certificate whatever the shape). To 1e-9 rad: the margins then move by far less than their
  // 1e-6 tolerance (docs/generalized-nyquist.md shows the convergence).
  bool refine(std::size_t f, std::size_t g, const geometry::InverseGainSet& v) {
    if (std::isnan(table_.support_at(f, 0.0))) return false;
    int best = 0;
    double best_value = std::numeric_limits<double>::infinity();
    for (int j = 0; j < angles_; ++j) {
      const double x = std::max(table_.h(f, j), table_.h(g, j)) + hv_[static_cast<std::size_t>(j)];
      if (x < best_value) {
        best_value = x;
        best = j;
      }
    }
    const double step = kTwoPi / angles_;
    auto value = [&](double theta) {
      return std::max(table_.support_at(f, theta), table_.support_at(g, theta)) + v.support(theta);
    };
    const double centre = best * step;
    return numerics::golden_section_minimum(value, centre - step, centre + step, 1e-9, 200, 0.0)
               .value < 0.0;
  }

  const SupportTable& table_;
  int angles_;
  std::vector<int> witness_;
  std::vector<double> hv_;
};

geometry::InverseGainSet bearing_set(const models::AmbMachine& m, double lower, double upper,
                                     std::string* name) {
  const auto& u = m.uncertainty;
  std::vector<geometry::InverseGainSet> blocks;
  if (u.cross_coupling > 0.0 && u.phase_rad > 0.0) {
    // Neither class contains the other, and a set that silently dropped one would certify
    // gains the machine does not have.
    throw std::invalid_argument(
        "uncertainty: phase_rad = " + std::to_string(u.phase_rad) +
        " with cross_coupling = " + std::to_string(u.cross_coupling) +
        ": the gain set takes a phase error or real cross-coupling, not both; set one to 0");
  }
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

// Geometric bisection on one end of the interval; `ok(x)` is monotone (true near 1). Stops at a
// relative bracket of 1e-7, below the 1e-6 the margins are reported to (6 significant digits).
template <typename F>
double bisect(double good, double bad, F ok) {
  while (std::abs(std::log(bad / good)) > 1e-7) {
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
  // Drop vertices that sit within 1e-5 of the region's size from the chord that replaces them:
  // far below what a plot or a reader resolves, and it keeps the JSON small. Every vertex dropped
  // since the last kept one is checked against the new chord, so the drawn polygon stays within
  // that distance of the exact one (Hausdorff) — a thin region's tip is not cut off.
  double size = 0.0;
  for (const cd& z : poly) size = std::max(size, std::abs(z - poly.front()));
  auto off_chord = [](cd z, cd from, cd to) {
    const cd chord = to - from;
    return std::abs(chord) > 0.0
               ? std::abs((std::conj(chord) * (z - from)).imag()) / std::abs(chord)
               : std::abs(z - from);
  };
  std::vector<cd> kept;
  std::vector<cd> dropped;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (poly.size() <= 3 || kept.empty() || i + 1 == poly.size()) {
      kept.push_back(poly[i]);
      dropped.clear();
      continue;
    }
    const cd prev = kept.back();
    const cd next = poly[i + 1];
    bool droppable = off_chord(poly[i], prev, next) <= 1e-5 * size;
    for (const cd& z : dropped) droppable = droppable && off_chord(z, prev, next) <= 1e-5 * size;
    if (droppable) {
      dropped.push_back(poly[i]);
    } else {
      kept.push_back(poly[i]);
      dropped.clear();
    }
  }
  return kept;
}

// The interval of factors around 1 where ok holds (monotone: true near 1), searched on
// [kGainSearchLowest, kGainSearchHighest]; an end still ok at its limit is reported as the limit
// with status kNotReached, never silently as if it were a boundary.
template <typename Lower, typename Upper>
GainInterval bracket_gain_interval(Lower lower_ok, Upper upper_ok) {
  GainInterval g;
  if (!upper_ok(1.0)) return g;
  g.upper_reached = !upper_ok(kGainSearchHighest);
  g.upper = g.upper_reached ? bisect(1.0, kGainSearchHighest, upper_ok) : kGainSearchHighest;
  g.lower_reached = !lower_ok(kGainSearchLowest);
  g.lower = g.lower_reached ? bisect(1.0, kGainSearchLowest, lower_ok) : kGainSearchLowest;
  g.status = g.lower_reached && g.upper_reached ? GainInterval::Status::kFound
                                                : GainInterval::Status::kNotReached;
  return g;
}

bool stable_with(const models::AmbMachine& m, double speed, const Eigen::MatrixXd& k) {
  return lti::is_stable(models::closed_loop_state_space(m, speed, k));
}

}  // namespace

GainInterval exact_common_gain_interval(const models::AmbMachine& machine, double speed_rad_s) {
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(machine.num_inputs(), machine.num_inputs());
  const auto ok = [&](double k) { return stable_with(machine, speed_rad_s, k * eye); };
  return bracket_gain_interval(ok, ok);
}

std::vector<double> figure4_frequencies_hz() {
  std::vector<double> f{5, 10, 20};
  for (int hz = 40; hz <= 200; hz += 20) f.push_back(hz);
  for (int hz = 250; hz <= 800; hz += 50) f.push_back(hz);
  for (int hz = 801; hz <= 1100; ++hz) f.push_back(hz);
  return f;
}

void GeneralizedNyquistOptions::validate() const {
  frequency.validate();
  numerics::require_count(angles, 8, 100'000, "generalized_nyquist.angles");
  for (const double d : scalings) numerics::require_positive(d, "generalized_nyquist.scalings");
  numerics::require_positive(scaling_min, "generalized_nyquist.scaling_min");
  numerics::require_positive(scaling_max, "generalized_nyquist.scaling_max");
  if (scaling_max < scaling_min) {
    numerics::reject_argument(
        "generalized_nyquist.scaling_max", scaling_max,
        "must be >= scaling_min = " + numerics::shortest_decimal(scaling_min));
  }
  for (const double k : performance_scales) {
    numerics::require_positive(k, "generalized_nyquist.performance_scales");
  }
  for (const double f : region_frequencies_hz) {
    numerics::require_positive(f, "generalized_nyquist.region_frequencies_hz");
  }
}

GeneralizedNyquistResult analyze_generalized_nyquist(const models::AmbMachine& machine,
                                                     double speed_rad_s,
                                                     const GeneralizedNyquistOptions& options) {
  options.validate();
  models::validate_machine(machine);
  GeneralizedNyquistResult r;
  r.machine = machine.name;
  r.speed_rpm = models::rad_s_to_rpm(speed_rad_s);
  r.structured = options.structured;
  const std::vector<cd> closed_poles =
      lti::poles(models::closed_loop_state_space(machine, speed_rad_s));
  r.nominal_stable = std::all_of(closed_poles.begin(), closed_poles.end(),
                                 [](cd p) { return p.real() < 0.0; });  // as lti::is_stable

  for (double d : options.scalings) {
    if (!(std::isfinite(d) && d > 0.0)) {
      throw std::invalid_argument("generalized Nyquist: D-scalings must be positive and finite");
    }
  }
  if (!(options.scaling_min > 0.0 && options.scaling_max >= options.scaling_min &&
        std::isfinite(options.scaling_max))) {
    throw std::invalid_argument(
        "generalized Nyquist: the D-scaling range needs 0 < scaling_min <= scaling_max");
  }
  MachineFrequencyOptions fo = options.frequency;
  fo.break_point = models::LoopBreakPoint::kBearingInput;
  const std::vector<double> omega = machine_frequency_grid(machine, speed_rad_s, fo, &closed_poles);
  const SupportTable table = build_table(machine, speed_rad_s, omega, options);
  for (double w : table.omega) r.frequency_hz.push_back(w / kTwoPi);
  const int a = options.angles;

  Certifier certified(table, a);
  r.nominal_certified = certified(bearing_set(machine, 1.0, 1.0, &r.gain_set), nullptr);
  if (r.nominal_certified) {
    double where = 0.0;
    const GainInterval one_sided = bracket_gain_interval(
        [&](double c) { return certified(bearing_set(machine, c, 1.0, nullptr), nullptr); },
        [&](double d) { return certified(bearing_set(machine, 1.0, d, nullptr), nullptr); });
    r.robust_gain.upper = one_sided.upper;
    r.robust_gain.upper_reached = one_sided.upper_reached;
    r.robust_gain.lower = one_sided.lower;
    r.robust_gain.lower_reached = one_sided.lower_reached;
    r.robust_gain.status = one_sided.status;
    const GainInterval& up = one_sided;
    const GainInterval& down = one_sided;
    if (up.upper_reached) {
      certified(bearing_set(machine, 1.0, r.robust_gain.upper * 1.001, nullptr), &where);
      r.robust_gain.upper_frequency_hz = where;
    }
    if (down.lower_reached) {
      certified(bearing_set(machine, r.robust_gain.lower / 1.001, 1.0, nullptr), &where);
      r.robust_gain.lower_frequency_hz = where;
    }
    // The hull of the two one-sided sets can be larger than their union: shrink both ends
    // together (in log scale) until the whole interval is certified.
    double shrink = 1.0;
    while (!certified(bearing_set(machine, std::pow(r.robust_gain.lower, shrink),
                                  std::pow(r.robust_gain.upper, shrink), nullptr),
                      nullptr) &&
           shrink > 1e-3) {
      shrink *= 0.99;
    }
    r.robust_gain.lower = std::pow(r.robust_gain.lower, shrink);
    r.robust_gain.upper = std::pow(r.robust_gain.upper, shrink);
    r.design_covered = r.robust_gain.lower <= machine.uncertainty.gains.bearing_lower &&
                       r.robust_gain.upper >= machine.uncertainty.gains.bearing_upper;
    const auto phase_certified = [&](double deg) {
      const double psi = deg * std::numbers::pi / 180.0;
      return certified(
          geometry::InverseGainSet::block_diagonal(std::vector<geometry::InverseGainSet>{
              geometry::InverseGainSet::diagonal_with_phase(1.0, 1.0, -psi, psi)}),
          nullptr);
    };
    constexpr double kPhaseLimitDeg = 89.0;
    r.robust_phase_reached = !phase_certified(kPhaseLimitDeg);
    r.robust_phase_deg =
        r.robust_phase_reached ? bisect(1e-6, kPhaseLimitDeg, phase_certified) : kPhaseLimitDeg;
  }

  // Exact answer for a common factor k on every channel: closed-loop eigenvalues.
  if (r.nominal_stable && options.compare_with_eigenvalues) {
    r.exact_gain = exact_common_gain_interval(machine, speed_rad_s);
  }
  const int n = machine.num_inputs();

  // The truth for independent gains, sampled: every K_B of the certified box must be stable.
  if (r.nominal_certified && options.compare_with_eigenvalues) {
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
    std::vector<double> cosines(a);
    for (int j = 0; j < a; ++j) cosines[j] = std::cos(kTwoPi * j / a);
    // Outside the structured band h is the support function of a convex set K (the hull of the
    // corner regions), and g(θ) = −cos θ − s·h(θ) = −h_{sK+1}(θ) has connected superlevel sets
    // {g ≥ c}, c > 0: the directions that separate the translated set sK + 1 from the origin by
    // c form one arc (an intersection of arcs shorter than π). So from an angle with g > 0 a
    // climb over the grid reaches the maximum over all angles. The D-scaled rows (a minimum of
    // support functions, not itself one) and g ≤ 0 are scanned in full.
    int witness = a / 2;  // the best angle of the previous frequency
    auto g = [&](std::size_t f, int j) {
      return -cosines[static_cast<std::size_t>(j)] - s * table.h(f, j);
    };
    // Per frequency the grid value (a lower bound of the distance; for skipped frequencies a
    // lower bound of that) and its angle, for the refinement below.
    std::vector<std::pair<double, int>> grid_value(table.omega.size());
    for (std::size_t f = 0; f < table.omega.size(); ++f) {
      double dist = g(f, witness);
      if (dist > 0.0 && !table.structured(f)) {
        for (int direction : {1, -1}) {
          for (int j = (witness + direction + a) % a;; j = (j + direction + a) % a) {
            const double v = g(f, j);
            if (!(v > dist)) break;
            dist = v;
            witness = j;
          }
        }
      } else {
        dist = std::max(dist, 0.0);
        if (dist < closest) {  // otherwise this frequency cannot come closer
          for (int j = 0; j < a; ++j) {
            const double v = g(f, j);
            if (v > dist) {
              dist = v;
              witness = j;
            }
          }
        }
      }
      grid_value[f] = {dist, witness};
      closest = std::min(closest, dist);
    }
    // Between the grid angles: the best direction of the closest frequencies, by golden section
    // on −g over the two neighbouring faces (any θ gives a valid lower bound of the distance, so
    // this only removes the grid's conservatism, ~(1 − cos(Δθ/2))·dist). Frequencies are taken
    // in order of their grid value until that exceeds the best refined distance.
    std::vector<std::size_t> order(table.omega.size());
    for (std::size_t f = 0; f < order.size(); ++f) order[f] = f;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return grid_value[x].first < grid_value[y].first;
    });
    closest = std::numeric_limits<double>::infinity();
    const double step = kTwoPi / a;
    for (std::size_t f : order) {
      if (grid_value[f].first >= closest) break;
      double dist = grid_value[f].first;
      if (!std::isnan(table.support_at(f, 0.0)) && dist > 0.0) {
        const double centre = grid_value[f].second * step;
        const auto minus_g = [&](double t) { return std::cos(t) + s * table.support_at(f, t); };
        dist = std::max(dist, -numerics::golden_section_minimum(minus_g, centre - step,
                                                                centre + step, 1e-9, 200)
                                   .value);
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
    drawing.angles = 360;  // 1° faces: finer than any plot
    const SupportTable regions = build_table(machine, speed_rad_s, region_omega, drawing);
    for (std::size_t f = 0; f < regions.omega.size(); ++f) {
      const double hz = regions.omega[f] / kTwoPi;
      r.regions.push_back({hz,
                           options.structured && hz >= machine.uncertainty.structured_min_hz &&
                               hz <= machine.uncertainty.structured_max_hz,
                           half_plane_polygon(regions.row(f))});
    }
  }
  return r;
}

}  // namespace ambra::analysis
