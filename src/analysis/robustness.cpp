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

namespace ambra::analysis {

using cd = std::complex<double>;

namespace {

using numerics::kInf;

double centre_of(double lo, double hi) { return 0.5 * (lo + hi); }
// Half-width relative to the centre: the factor is c(1 + w δ), |δ| ≤ 1.
double relative_weight(double lo, double hi) { return (hi - lo) / (hi + lo); }

void check_box(const GainBox& box) {
  const bool ok = std::isfinite(box.bearing_lower) && std::isfinite(box.bearing_upper) &&
                  std::isfinite(box.sensor_lower) && std::isfinite(box.sensor_upper) &&
                  box.bearing_lower > 0.0 && box.bearing_lower <= box.bearing_upper &&
                  box.sensor_lower > 0.0 && box.sensor_lower <= box.sensor_upper;
  if (!ok) {
    throw std::invalid_argument(
        "gain box: every factor range must be finite with 0 < lower ≤ upper (bearing [" +
        std::to_string(box.bearing_lower) + ", " + std::to_string(box.bearing_upper) +
        "], sensor [" + std::to_string(box.sensor_lower) + ", " + std::to_string(box.sensor_upper) +
        "])");
  }
}

int bearing_channels(const models::AmbMachine& m) { return 2 * m.rotor.num_bearings(); }
int sensor_planes(const models::AmbMachine& m) { return m.rotor.num_sensors(); }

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

std::vector<Eigen::VectorXd> sensor_factor_corners(const GainBox& box, int planes) {
  std::vector<Eigen::VectorXd> corners;
  if (box.sensor_lower == box.sensor_upper) {
    corners.push_back(Eigen::VectorXd::Constant(planes, box.sensor_lower));
    return corners;
  }
  for (unsigned mask = 0; mask < (1u << planes); ++mask) {
    Eigen::VectorXd c(planes);
    for (int j = 0; j < planes; ++j) {
      c(j) = ((mask >> j) & 1u) ? box.sensor_upper : box.sensor_lower;
    }
    corners.push_back(c);
  }
  return corners;
}

models::AmbMachine machine_with_sensor_factors(const models::AmbMachine& machine,
                                               const Eigen::VectorXd& sensor_factors) {
  const int planes = sensor_planes(machine);
  if (sensor_factors.size() != planes) {
    throw std::invalid_argument("machine_with_sensor_factors: " + std::to_string(planes) +
                                " sensor factors expected, got " +
                                std::to_string(sensor_factors.size()));
  }
  models::AmbMachine m = machine;
  for (int j = 0; j < planes; ++j) {
    m.sensor_gains[static_cast<std::size_t>(j)] *= sensor_factors(j);
    m.sensor_gains[static_cast<std::size_t>(j + planes)] *= sensor_factors(j);
  }
  return m;
}

double closed_loop_abscissa(const models::AmbMachine& machine, double speed_rad_s,
                            const GainParameters& parameters) {
  const int nb = bearing_channels(machine);
  const int ns = sensor_planes(machine);
  if (parameters.size() != nb + ns) {
    throw std::invalid_argument("closed_loop_abscissa: " + std::to_string(nb + ns) +
                                " parameters expected (bearing channels, then sensor planes)");
  }
  const Eigen::MatrixXd kb = parameters.head(nb).asDiagonal();
  const lti::StateSpace sys = models::closed_loop_state_space(
      machine_with_sensor_factors(machine, parameters.tail(ns)), speed_rad_s, kb);
  double top = -kInf;
  for (const cd& p : lti::poles(sys)) top = std::max(top, p.real());
  return top;
}

UncertaintyLft::UncertaintyLft(const models::AmbMachine& machine, double speed_rad_s,
                               const GainBox& box)
    : loop_(machine_with_sensor_factors(
                machine, Eigen::VectorXd::Constant(sensor_planes(machine),
                                                   centre_of(box.sensor_lower, box.sensor_upper))),
            speed_rad_s) {
  check_box(box);
  bearing_channels_ = bearing_channels(machine);
  sensor_planes_ = sensor_planes(machine);
  bearing_centre_ = centre_of(box.bearing_lower, box.bearing_upper);
  bearing_weight_ = relative_weight(box.bearing_lower, box.bearing_upper);
  sensor_centre_ = centre_of(box.sensor_lower, box.sensor_upper);
  sensor_weight_ = relative_weight(box.sensor_lower, box.sensor_upper);
  sensor_blocks_ = box.sensor_upper > box.sensor_lower;
  structure_.assign(static_cast<std::size_t>(bearing_channels_),
                    UncertaintyBlock{UncertaintyBlock::Kind::kRepeatedReal, 1});
  if (sensor_blocks_) {
    for (int j = 0; j < sensor_planes_; ++j) {
      structure_.push_back({UncertaintyBlock::Kind::kRepeatedReal, 2});
    }
  }
}

Eigen::MatrixXcd UncertaintyLft::evaluate(cd s, lti::ResponseStatus* status) const {
  lti::ResponseStatus st = lti::ResponseStatus::kOk;
  const Eigen::MatrixXcd p = loop_.plant(s, &st);
  if (status != nullptr) *status = st;
  if (p.size() == 0) return {};
  const Eigen::MatrixXcd g = loop_.controller(s, &st);
  if (status != nullptr) *status = st;
  if (g.size() == 0) return {};
  const Eigen::Index nu = bearing_channels_, ny = 2 * sensor_planes_;
  const Eigen::MatrixXcd l = bearing_centre_ * g * p;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(Eigen::MatrixXcd::Identity(nu, nu) + l);
  const Eigen::MatrixXcd si_l = lu.solve(l);
  const Eigen::MatrixXcd si = Eigen::MatrixXcd::Identity(nu, nu) - si_l;  // (I + L)⁻¹
  if (!si.allFinite()) {
    if (status != nullptr) *status = lti::ResponseStatus::kAtPole;
    return {};
  }
  if (!sensor_blocks_) return -bearing_weight_ * si_l;
  // Sensor channels plane by plane (x_j, y_j), so that each repeated block is contiguous.
  Eigen::MatrixXcd p_perm(ny, nu), g_perm(nu, ny);
  for (int j = 0; j < sensor_planes_; ++j) {
    for (int d = 0; d < 2; ++d) {
      const Eigen::Index from = j + d * sensor_planes_, to = 2 * j + d;
      p_perm.row(to) = p.row(from);
      g_perm.col(to) = g.col(from);
    }
  }
  Eigen::MatrixXcd m(nu + ny, nu + ny);
  m.topLeftCorner(nu, nu) = -bearing_weight_ * si_l;
  m.topRightCorner(nu, ny) = -sensor_weight_ * si * g_perm;
  m.bottomLeftCorner(ny, nu) = bearing_centre_ * bearing_weight_ * p_perm * si;
  m.bottomRightCorner(ny, ny) = -bearing_centre_ * sensor_weight_ * p_perm * si * g_perm;
  return m;
}

GainParameters UncertaintyLft::parameters_of(const Eigen::MatrixXcd& delta) const {
  GainParameters p = centre();
  for (int i = 0; i < bearing_channels_; ++i) {
    p(i) = bearing_centre_ * (1.0 + bearing_weight_ * delta(i, i).real());
  }
  if (sensor_blocks_) {
    for (int j = 0; j < sensor_planes_; ++j) {
      const Eigen::Index k = bearing_channels_ + 2 * j;
      p(bearing_channels_ + j) = sensor_centre_ * (1.0 + sensor_weight_ * delta(k, k).real());
    }
  }
  return p;
}

GainParameters UncertaintyLft::centre() const {
  GainParameters p(bearing_channels_ + sensor_planes_);
  p.head(bearing_channels_).setConstant(bearing_centre_);
  p.tail(sensor_planes_).setConstant(sensor_centre_);
  return p;
}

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
