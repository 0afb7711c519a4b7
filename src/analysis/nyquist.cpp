#include "ambra/analysis/nyquist.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "ambra/lti/balancing.hpp"
#include "ambra/lti/frequency_grid.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/check.hpp"
#include "ambra/numerics/constants.hpp"

namespace ambra::analysis {

namespace {

using Complex = std::complex<double>;

using numerics::kHalfPi;
using numerics::kInf;
using numerics::kNaN;
using numerics::kPi;
using numerics::kTwoPi;

// The closing half circle starts at 10× the largest pole magnitude: there the Laurent series of
// det(I + L) about ∞ converges at least geometrically with ratio 1/10, so det being constant on
// the circle to kSettleTolerance bounds |det - det(∞)| below |det(∞)| everywhere outside it: no
// zero of det (closed-loop pole) lies beyond, and the arc at infinity adds no winding.
constexpr double kFirstRadiusFactor = 10.0;
constexpr double kSettleTolerance = 1e-2;
// A closed-loop pole at |s| ~ gain·|p| needs R beyond it; 12 decades cover loop gains up to
// ~1e11 relative to the open-loop dynamics. A det that has not settled by then is improper.
constexpr int kMaxRadiusDecades = 12;
// Points on the closing half circle before refinement (det is nearly constant there).
constexpr int kHalfCirclePoints = 17;
// Sparse log grid outside the dense range (towards the origin indentation and towards R):
// |det| varies there like a power of ω; 10 points per decade keep each step's magnitude ratio
// at 10^(k/10) for a pole of order k, and the refinement adds what the phase needs.
constexpr double kExtensionPointsPerDecade = 10.0;
// Without a pole at the origin the axis is continued down to this fraction of omega_min.
constexpr double kLowerExtensionDecades = 2.0;
// Base points of an indentation half circle per pole it encloses: det has a pole of order ≤ k
// there, whose phase turns by ≤ kπ over the half circle; 8 points per π give steps ~0.4 rad
// before refinement.
constexpr int kIndentationPointsPerPole = 8;
constexpr int kIndentationPointsMin = 9;
// Indentation radius: at least this multiple of the spread of its poles about the centre, so
// the contour keeps well clear of every pole it goes around, and at least kRadiusFloor times the
// largest pole magnitude, so that L is evaluated where its rounding error relative to its size
// (~ε‖A‖/distance) stays near 1e-7.
constexpr double kSpreadFactor = 4.0;
constexpr double kRadiusFloor = 1e-9;
// Poles given as a conjugate pair with real_system must match to this relative accuracy.
constexpr double kConjugateTolerance = 1e-8;
// The winding over a closed contour telescopes to an integer exactly; rounding of a sum of a
// few 1e5 angles leaves ~1e-10 at most.
constexpr double kIntegerTolerance = 1e-6;

// One evaluated point of the contour.
struct Sample {
  Complex s;
  Complex det = 0.0;            // det(I + L(s)); may overflow near high-order poles (plots only)
  double log_abs_det = 0.0;     // ln|det|, -∞ when exactly singular
  double arg_det = 0.0;         // arg det in (-π, π]
  double log_relative = -kInf;  // ln ρ(s), see NyquistOptions::det_zero_tolerance
  bool finite = false;          // L(s) was finite
};

Sample conjugate(Sample x) {
  x.s = std::conj(x.s);
  x.det = std::conj(x.det);
  x.arg_det = -x.arg_det;
  return x;
}

// arg(b/a) from the two phases: the principal value of their difference, in [-π, π].
double phase_step(const Sample& a, const Sample& b) {
  return std::remainder(b.arg_det - a.arg_det, kTwoPi);
}

// ρ of NyquistOptions::det_zero_tolerance: the characteristic locus λ_i (eigenvalue of L)
// nearest to -1, relative to its size. Not det(I + L) against a norm of L: near a pole L is huge
// in one direction only, and any such measure would call the well-conditioned I + L there nearly
// singular.
double relative_singularity(const Eigen::MatrixXcd& l) {
  if (l.rows() == 1) return std::abs(1.0 + l(0, 0)) / (1.0 + std::abs(l(0, 0)));
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> loci(l, /*computeEigenvectors=*/false);
  if (loci.info() != Eigen::Success) {
    // Hadamard's inequality and Weyl's majorant theorem bound ρ from below by
    // |det(I + L)| / Π_j (1 + ‖L e_j‖₂): conservative where the eigenvalues are not available.
    Eigen::MatrixXcd m = l;
    m.diagonal().array() += 1.0;
    double bound = std::abs(m.partialPivLu().determinant());
    for (Eigen::Index j = 0; j < l.cols(); ++j) bound /= 1.0 + l.col(j).norm();
    return bound;
  }
  double relative = 1.0;
  for (Eigen::Index i = 0; i < l.rows(); ++i) {
    const Complex lambda = loci.eigenvalues()(i);
    relative = std::min(relative, std::abs(1.0 + lambda) / (1.0 + std::abs(lambda)));
  }
  return relative;
}

// Evaluates det(I + L(s)) through an LU factorization: ln|det| and arg det come from the pivots
// separately, so neither overflows however large L is near a pole.
class DetEvaluator {
 public:
  DetEvaluator(const LoopFunction& loop, int max_evaluations)
      : loop_(loop), max_evaluations_(max_evaluations) {}

  Sample operator()(Complex s) {
    ++evaluations_;
    const Eigen::MatrixXcd l = loop_(s);
    Sample out;
    out.s = s;
    // An empty L(s) is a loop evaluated at one of its poles: no finite value, like an overflow.
    if (l.size() == 0) return out;
    if (l.rows() != l.cols()) {
      throw std::invalid_argument(
          "evaluate_nyquist_criterion: the loop must be square, but L(s) is " +
          std::to_string(l.rows()) + "×" + std::to_string(l.cols()));
    }
    if (size_ < 0) size_ = l.rows();
    if (l.rows() != size_) {
      throw std::invalid_argument("evaluate_nyquist_criterion: L(s) changed size from " +
                                  std::to_string(size_) + " to " + std::to_string(l.rows()));
    }
    if (!l.allFinite()) return out;
    out.finite = true;
    Eigen::MatrixXcd m = l;
    m.diagonal().array() += 1.0;
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(m);
    Complex phase = static_cast<double>(lu.permutationP().determinant());
    double log_abs = 0.0;
    for (Eigen::Index i = 0; i < size_; ++i) {
      const Complex u = lu.matrixLU()(i, i);
      const double r = std::abs(u);
      if (r == 0.0) {
        log_abs = -kInf;
        phase = 1.0;
        break;
      }
      log_abs += std::log(r);
      phase *= u / r;
    }
    out.log_abs_det = log_abs;
    out.arg_det = std::arg(phase);
    out.log_relative = log_abs == -kInf ? -kInf : std::log(relative_singularity(l));
    out.det = log_abs == -kInf ? Complex(0.0) : std::polar(std::exp(log_abs), out.arg_det);
    return out;
  }

  int evaluations() const { return evaluations_; }
  /// The size of L; -1 while every evaluation has been empty.
  Eigen::Index size() const { return size_; }
  bool budget_left() const { return evaluations_ < max_evaluations_; }

 private:
  const LoopFunction& loop_;
  int max_evaluations_;
  int evaluations_ = 0;
  Eigen::Index size_ = -1;
};

// A piece of the contour: a segment of the imaginary axis (parameter ω, s = jω) or an arc of the
// circle |s - jc| = r (parameter θ, s = jc + r e^{jθ}), with its base parameters in the order of
// traversal.
struct Piece {
  enum class Kind { kAxis, kCircle };
  Kind kind = Kind::kAxis;
  double center = 0.0;  // imaginary part of the circle's centre
  double radius = 0.0;
  std::vector<double> params;
};

Complex point_of(const Piece& piece, double t) {
  if (piece.kind == Piece::Kind::kAxis) return {0.0, t};
  // The ends θ = ±π/2 are the junctions with the axis: computed exactly as the axis pieces
  // compute them, so that consecutive pieces share the point bit for bit.
  if (t == kHalfPi) return {0.0, piece.center + piece.radius};
  if (t == -kHalfPi) return {0.0, piece.center - piece.radius};
  return {piece.radius * std::cos(t), piece.center + piece.radius * std::sin(t)};
}

double midpoint(const Piece& piece, double a, double b) {
  // Along the axis the dynamics live on a log scale: bisect geometrically on either side of 0.
  if (piece.kind == Piece::Kind::kAxis && a * b > 0.0) {
    return std::copysign(std::sqrt(std::abs(a)) * std::sqrt(std::abs(b)), a);
  }
  return 0.5 * (a + b);
}

std::vector<double> arc_params(double from, double to, int n) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    t[static_cast<std::size_t>(k)] =
        from + (to - from) * static_cast<double>(k) / static_cast<double>(n - 1);
  }
  t.front() = from;
  t.back() = to;
  return t;
}

// Traces pieces into one path, bisecting each step until arg det and |det| change little.
class Tracer {
 public:
  Tracer(DetEvaluator& eval, const NyquistOptions& options)
      : eval_(eval),
        max_phase_step_(options.max_phase_step_rad),
        max_log_ratio_(std::log(options.max_magnitude_ratio)),
        max_depth_(options.max_refinements) {}

  // Appends the piece to `path`; when `path` is not empty its last point is the piece's first.
  // `base` optionally holds the samples at the base parameters, already evaluated.
  void trace(const Piece& piece, std::vector<Sample>& path, const std::vector<Sample>* base) {
    AMBRA_DEMAND(piece.params.size() >= 2);
    AMBRA_DEMAND(base == nullptr || base->size() == piece.params.size());
    const auto sample_at = [&](std::size_t k) {
      return base != nullptr ? (*base)[k] : eval_(point_of(piece, piece.params[k]));
    };
    if (path.empty()) {
      path.push_back(sample_at(0));
    } else {
      AMBRA_DEMAND(path.back().s == point_of(piece, piece.params[0]));
    }
    for (std::size_t k = 1; k < piece.params.size(); ++k) {
      const Sample a = path.back();
      const Sample b = sample_at(k);
      refine(piece, piece.params[k - 1], a, piece.params[k], b, 0, path);
      path.push_back(b);
    }
  }

 private:
  bool needs_split(const Sample& a, const Sample& b) const {
    // Where L is not finite or det is exactly zero there is no phase to resolve; the step is
    // reported by the caller.
    if (!a.finite || !b.finite || a.log_abs_det == -kInf || b.log_abs_det == -kInf) return false;
    return std::abs(phase_step(a, b)) > max_phase_step_ ||
           std::abs(b.log_abs_det - a.log_abs_det) > max_log_ratio_;
  }

  void refine(const Piece& piece, double ta, const Sample& a, double tb, const Sample& b, int depth,
              std::vector<Sample>& path) {
    if (depth >= max_depth_ || !eval_.budget_left() || !needs_split(a, b)) return;
    const double tm = midpoint(piece, ta, tb);
    // At the rounding resolution of the parameter no point lies between: stop.
    if (!(std::min(ta, tb) < tm && tm < std::max(ta, tb))) return;
    const Complex sm = point_of(piece, tm);
    if (sm == a.s || sm == b.s) return;
    const Sample m = eval_(sm);
    refine(piece, ta, a, tm, m, depth + 1, path);
    path.push_back(m);
    refine(piece, tm, m, tb, b, depth + 1, path);
  }

  DetEvaluator& eval_;
  double max_phase_step_;
  double max_log_ratio_;
  int max_depth_;
};

// A half-circle indentation around the open-loop poles near jc.
struct Disk {
  double center = 0.0;
  double radius = 0.0;
  double lowest = 0.0, highest = 0.0;  // extreme imaginary parts of its poles
  std::vector<Complex> members;
};

bool inside(const Disk& d, Complex p) { return std::abs(p - Complex(0.0, d.center)) < d.radius; }

struct Classification {
  std::vector<Disk> disks;  // sorted by centre, disjoint
  int rhp_poles = 0;
  int axis_poles = 0;
  double largest = 0.0;  // max |p|
};

Classification classify_poles(std::span<const Complex> poles, const NyquistOptions& options) {
  Classification c;
  for (const Complex& p : poles) c.largest = std::max(c.largest, std::abs(p));
  const double origin_level = options.axis_pole_tolerance * c.largest;
  double smallest = kInf;
  for (const Complex& p : poles) {
    if (std::abs(p) > origin_level) smallest = std::min(smallest, std::abs(p));
  }
  if (smallest == kInf) smallest = 1.0;  // no nonzero pole: 1 rad/s sets the scale

  const auto set_radius = [&](Disk& d) {
    double spread = 0.0;
    for (const Complex& p : d.members) {
      spread = std::max(spread, std::abs(p - Complex(0.0, d.center)));
    }
    d.radius = std::max({options.indentation_radius_rel * std::max(std::abs(d.center), smallest),
                         kSpreadFactor * spread, kRadiusFloor * c.largest});
  };

  std::vector<Disk> disks;
  for (const Complex& p : poles) {
    const double r = std::abs(p);
    if (r <= origin_level || std::abs(p.real()) <= options.axis_pole_tolerance * r) {
      Disk d;
      d.center = r <= origin_level ? 0.0 : p.imag();
      d.lowest = d.highest = p.imag();
      d.members = {p};
      disks.push_back(std::move(d));
    }
  }
  for (Disk& d : disks) set_radius(d);
  // Merge indentations that overlap or nearly touch (a repeated pole scattered by rounding, a
  // conjugate pair near the origin): one half circle goes around the group. Merging grows the
  // radius, so repeat until the disks are apart by more than a radius.
  bool merged = true;
  while (merged) {
    merged = false;
    std::sort(disks.begin(), disks.end(),
              [](const Disk& a, const Disk& b) { return a.center < b.center; });
    for (std::size_t i = 0; i + 1 < disks.size(); ++i) {
      Disk& a = disks[i];
      const Disk& b = disks[i + 1];
      const double gap = (b.center - b.radius) - (a.center + a.radius);
      if (gap > std::max(a.radius, b.radius)) continue;
      a.lowest = std::min(a.lowest, b.lowest);
      a.highest = std::max(a.highest, b.highest);
      a.members.insert(a.members.end(), b.members.begin(), b.members.end());
      a.center = a.center == 0.0 && b.center == 0.0 ? 0.0 : 0.5 * (a.lowest + a.highest);
      set_radius(a);
      disks.erase(disks.begin() + static_cast<std::ptrdiff_t>(i) + 1);
      merged = true;
      break;
    }
  }
  // A real loop's contour is traced by halves, which must start on the real axis: a disk that
  // covers the origin is centred on it.
  if (options.real_system) {
    for (Disk& d : disks) {
      if (std::abs(d.center) < d.radius && d.center != 0.0) {
        d.center = 0.0;
        set_radius(d);
      }
    }
  }
  c.disks = std::move(disks);

  // P counts the right-half-plane poles the contour encloses: those inside an indentation are
  // excluded from it whatever the sign of their (tiny) real part.
  for (const Complex& p : poles) {
    const bool in_disk =
        std::any_of(c.disks.begin(), c.disks.end(), [&](const Disk& d) { return inside(d, p); });
    if (in_disk) {
      ++c.axis_poles;
    } else if (p.real() > 0.0) {
      ++c.rhp_poles;
    }
  }
  return c;
}

void validate(const LoopFunction& loop, std::span<const Complex> poles, const NyquistOptions& o) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("evaluate_nyquist_criterion: " + what);
  };
  if (!loop) fail("the loop function is empty");
  for (const Complex& p : poles) {
    if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) fail("a pole is not finite");
  }
  o.validate();
  if (o.real_system) {
    for (const Complex& p : poles) {
      const bool has_partner = std::any_of(poles.begin(), poles.end(), [&](const Complex& q) {
        return std::abs(q - std::conj(p)) <= kConjugateTolerance * std::abs(p);
      });
      if (!has_partner) fail("real_system is set but the poles are not closed under conjugation");
    }
  }
}

void append_log_grid(std::vector<double>& w, double from, double to) {
  if (!(from < to)) return;
  const int n = std::max(
      2, static_cast<int>(std::ceil(kExtensionPointsPerDecade * std::log10(to / from))) + 1);
  const std::vector<double> g = lti::log_grid(from, to, n);
  w.insert(w.end(), g.begin(), g.end());
}

NyquistResult finish(NyquistResult r) {
  r.closed_loop_stable = r.status == NyquistStatus::kOk && r.closed_loop_rhp_poles == 0;
  return r;
}

}  // namespace

void NyquistOptions::validate() const {
  const NyquistOptions& o = *this;
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("nyquist options: " + what);
  };
  const auto check_omega = [&](double w, const char* name) {
    if (!std::isfinite(w) || w < 0.0) {
      fail(std::string(name) + " must be finite and >= 0 (0: automatic), got " + std::to_string(w));
    }
  };
  check_omega(o.omega_min_rad_s, "omega_min_rad_s");
  check_omega(o.omega_max_rad_s, "omega_max_rad_s");
  if (o.base_points < 2 || o.base_points > 10'000'000) {
    fail("base_points must be in [2, 1e7], got " + std::to_string(o.base_points));
  }
  if (!(o.max_phase_step_rad > 0.0 && o.max_phase_step_rad < kPi)) {
    fail("max_phase_step_rad must lie in (0, pi), got " + std::to_string(o.max_phase_step_rad));
  }
  if (!(o.max_magnitude_ratio > 1.0) || !std::isfinite(o.max_magnitude_ratio)) {
    fail("max_magnitude_ratio must be finite and > 1, got " +
         std::to_string(o.max_magnitude_ratio));
  }
  if (o.max_refinements < 0 || o.max_refinements > 1000) {
    fail("max_refinements must be in [0, 1000], got " + std::to_string(o.max_refinements));
  }
  if (o.max_evaluations < 1 || o.max_evaluations > 100'000'000) {
    fail("max_evaluations must be in [1, 1e8], got " + std::to_string(o.max_evaluations));
  }
  if (!(o.axis_pole_tolerance >= 0.0 && o.axis_pole_tolerance < 1e-2)) {
    fail("axis_pole_tolerance must lie in [0, 1e-2), got " + std::to_string(o.axis_pole_tolerance));
  }
  if (!(o.indentation_radius_rel > 0.0 && o.indentation_radius_rel < 1e-2)) {
    fail("indentation_radius_rel must lie in (0, 1e-2), got " +
         std::to_string(o.indentation_radius_rel));
  }
  if (!(o.det_zero_tolerance >= 0.0 && o.det_zero_tolerance < 1.0)) {
    fail("det_zero_tolerance must lie in [0, 1), got " + std::to_string(o.det_zero_tolerance));
  }
}

NyquistResult evaluate_nyquist_criterion(const LoopFunction& loop,
                                         std::span<const std::complex<double>> open_loop_poles,
                                         const NyquistOptions& options) {
  validate(loop, open_loop_poles, options);
  const bool symmetric = options.real_system;
  const Classification cls = classify_poles(open_loop_poles, options);

  NyquistResult result;
  result.open_loop_rhp_poles = cls.rhp_poles;
  result.open_loop_axis_poles = cls.axis_poles;

  const std::vector<Complex> poles(open_loop_poles.begin(), open_loop_poles.end());
  auto [omega_lo, omega_hi] = lti::default_frequency_range(poles, {});
  if (options.omega_min_rad_s > 0.0) omega_lo = options.omega_min_rad_s;
  if (options.omega_max_rad_s > 0.0) omega_hi = options.omega_max_rad_s;
  if (!(omega_lo < omega_hi)) {
    throw std::invalid_argument("evaluate_nyquist_criterion: the frequency range [" +
                                std::to_string(omega_lo) + ", " + std::to_string(omega_hi) +
                                "] rad/s is empty");
  }

  DetEvaluator eval(loop, options.max_evaluations);
  Tracer tracer(eval, options);

  // ---- The closing half circle: grow R until det(I + L) is constant on it. ---------------
  const double theta_end = symmetric ? 0.0 : -kHalfPi;
  const int circle_points = symmetric ? (kHalfCirclePoints + 1) / 2 : kHalfCirclePoints;
  Piece circle{Piece::Kind::kCircle, 0.0, 0.0, arc_params(kHalfPi, theta_end, circle_points)};
  std::vector<Sample> circle_samples;
  bool settled = false;
  double radius = std::max(omega_hi, kFirstRadiusFactor * cls.largest);
  for (int decade = 0; decade <= kMaxRadiusDecades && !settled; ++decade) {
    if (decade > 0) radius *= 10.0;
    circle.radius = radius;
    circle_samples.clear();
    for (double t : circle.params) circle_samples.push_back(eval(point_of(circle, t)));
    const Sample& mid = circle_samples[circle_samples.size() / 2];
    bool all_finite = true;
    for (const Sample& x : circle_samples) {
      all_finite = all_finite && x.finite;
      if (x.finite && x.log_relative <= std::log(options.det_zero_tolerance)) {
        result.status = NyquistStatus::kNotWellPosed;
        result.contour_radius_rad_s = radius;
        result.evaluations = eval.evaluations();
        return finish(result);
      }
    }
    if (!all_finite) continue;
    settled = std::all_of(circle_samples.begin(), circle_samples.end(), [&](const Sample& x) {
      return std::abs(x.det - mid.det) <= kSettleTolerance * std::abs(mid.det);
    });
  }
  if (eval.size() < 0) {
    throw std::invalid_argument(
        "evaluate_nyquist_criterion: L(s) is empty (0×0) on the whole closing circle: the loop "
        "must be square and not empty");
  }
  result.contour_radius_rad_s = radius;
  if (!settled) {
    result.status = NyquistStatus::kNotResolved;
    result.evaluations = eval.evaluations();
    return finish(result);
  }

  // ---- Frequencies on the axis. ------------------------------------------------------------
  const Disk* origin = nullptr;
  for (const Disk& d : cls.disks) {
    if (d.center == 0.0) origin = &d;
  }
  lti::PoleAwareGridOptions grid_options;
  grid_options.base_points = options.base_points;
  std::vector<double> positive = lti::pole_aware_grid(poles, omega_lo, omega_hi, grid_options);
  append_log_grid(
      positive,
      origin != nullptr ? origin->radius : omega_lo * std::pow(10.0, -kLowerExtensionDecades),
      omega_lo);
  append_log_grid(positive, omega_hi, radius);
  std::vector<double> axis;
  for (double w : positive) {
    axis.push_back(w);
    if (!symmetric) axis.push_back(-w);
  }
  if (origin == nullptr) axis.push_back(0.0);
  const double axis_start = symmetric ? (origin != nullptr ? origin->radius : 0.0) : -radius;
  // Points inside an indentation or beyond R are not on the contour.
  std::erase_if(axis, [&](double w) {
    if (w <= axis_start || w >= radius) return true;
    return std::any_of(cls.disks.begin(), cls.disks.end(),
                       [&](const Disk& d) { return std::abs(w - d.center) <= d.radius; });
  });
  std::sort(axis.begin(), axis.end());
  axis.erase(std::unique(axis.begin(), axis.end()), axis.end());

  // ---- Pieces in the order traversed. ------------------------------------------------------
  std::vector<Piece> pieces;
  const auto indentation_points = [](const Disk& d, bool quarter) {
    const int poles_inside = static_cast<int>(d.members.size());
    const int n = std::max(kIndentationPointsMin, kIndentationPointsPerPole * poles_inside + 1);
    return quarter ? (n + 1) / 2 : n;
  };
  if (symmetric && origin != nullptr) {
    pieces.push_back(Piece{Piece::Kind::kCircle, 0.0, origin->radius,
                           arc_params(0.0, kHalfPi, indentation_points(*origin, true))});
  }
  double start = axis_start;
  auto next_axis = axis.begin();
  const auto add_axis_piece = [&](double end) {
    Piece p{Piece::Kind::kAxis, 0.0, 0.0, {start}};
    while (next_axis != axis.end() && *next_axis < end) p.params.push_back(*next_axis++);
    p.params.push_back(end);
    pieces.push_back(std::move(p));
  };
  for (const Disk& d : cls.disks) {
    if (symmetric && d.center <= 0.0) continue;  // the lower half is the mirror image
    add_axis_piece(d.center - d.radius);
    pieces.push_back(Piece{Piece::Kind::kCircle, d.center, d.radius,
                           arc_params(-kHalfPi, kHalfPi, indentation_points(d, false))});
    start = d.center + d.radius;
  }
  add_axis_piece(radius);

  // ---- Trace. --------------------------------------------------------------------------------
  std::vector<Sample> path;
  for (const Piece& p : pieces) tracer.trace(p, path, nullptr);
  const std::size_t top = path.size() - 1;  // index of jR
  tracer.trace(circle, path, &circle_samples);

  // The closed cycle, without repeating its first point.
  std::vector<Sample> cycle;
  if (symmetric) {
    // Upper half u_0 (real) .. u_top = jR .. u_M = R; the lower half mirrors it:
    // conj(u_top) .. conj(u_1), u_0 .. u_M, conj(u_{M-1}) .. conj(u_{top+1}).
    AMBRA_DEMAND(path.front().s.imag() == 0.0 && path.back().s.imag() == 0.0);
    for (std::size_t k = top; k >= 1; --k) cycle.push_back(conjugate(path[k]));
    cycle.insert(cycle.end(), path.begin(), path.end());
    for (std::size_t k = path.size() - 2; k > top; --k) cycle.push_back(conjugate(path[k]));
  } else {
    AMBRA_DEMAND(path.back().s == path.front().s);
    cycle.assign(path.begin(), path.end() - 1);
  }

  // ---- Winding and status. -------------------------------------------------------------------
  double total = 0.0;
  double min_log_relative = 0.0;  // ρ ≤ 1 always: |1 + λ| ≤ 1 + |λ|
  bool all_finite = true;
  int unresolved = 0;
  for (std::size_t k = 0; k < cycle.size(); ++k) {
    const Sample& a = cycle[k];
    const Sample& b = cycle[(k + 1) % cycle.size()];
    if (a.finite) min_log_relative = std::min(min_log_relative, a.log_relative);
    all_finite = all_finite && a.finite;
    if (!a.finite || !b.finite) {
      ++unresolved;
      continue;
    }
    const double step = phase_step(a, b);
    if (std::abs(step) > options.max_phase_step_rad || a.log_abs_det == -kInf ||
        b.log_abs_det == -kInf) {
      ++unresolved;
    }
    total += step;
  }
  const double winding = total / kTwoPi;
  if (all_finite) AMBRA_DEMAND(std::abs(winding - std::round(winding)) < kIntegerTolerance);

  result.winding_number_ccw = winding;
  result.encirclements_ccw = static_cast<int>(std::lround(winding));
  result.closed_loop_rhp_poles = result.open_loop_rhp_poles - result.encirclements_ccw;
  result.min_relative_det = std::exp(min_log_relative);
  result.unresolved_steps = unresolved;
  result.evaluations = eval.evaluations();
  if (result.min_relative_det <= options.det_zero_tolerance) {
    result.status = NyquistStatus::kClosedLoopPoleOnAxis;
  } else if (unresolved > 0 || result.closed_loop_rhp_poles < 0) {
    result.status = NyquistStatus::kNotResolved;
  }
  result.contour.reserve(cycle.size());
  result.omega_rad_s.reserve(cycle.size());
  result.det_values.reserve(cycle.size());
  for (const Sample& x : cycle) {
    result.contour.push_back(x.s);
    result.omega_rad_s.push_back(x.s.imag());
    result.det_values.push_back(x.finite ? x.det : Complex(kNaN, kNaN));
  }
  return finish(result);
}

NyquistResult evaluate_nyquist_criterion(const lti::StateSpace& loop,
                                         const NyquistOptions& options) {
  if (loop.num_inputs() != loop.num_outputs() || loop.num_inputs() == 0) {
    throw std::invalid_argument(
        "evaluate_nyquist_criterion: the loop must be square and not empty, but has " +
        std::to_string(loop.num_outputs()) + " outputs and " + std::to_string(loop.num_inputs()) +
        " inputs");
  }
  NyquistOptions o = options;
  o.real_system = true;
  const std::vector<Complex> poles = lti::poles(loop);
  // Balanced first (an exact diagonal similarity): HessenbergRealization calls a point within
  // 1e3·ε·‖A‖₁ of an eigenvalue a pole, and a companion-form realization of a rotor loop can
  // have ‖A‖₁ ~ 1e12 where its spectral radius is 1e4, which would swallow the indentations.
  Eigen::MatrixXd a = loop.a(), b = loop.b(), c = loop.c();
  lti::balance_states(a, b, c);
  const lti::HessenbergRealization realization(lti::StateSpace(a, b, c, loop.d()));
  const Eigen::Index m = loop.num_inputs();
  const LoopFunction function = [&](Complex s) -> Eigen::MatrixXcd {
    lti::ResponseStatus status;
    Eigen::MatrixXcd g = realization.evaluate(s, &status);
    // An eigenvalue on the contour would be a pole the indentations missed: no finite value.
    if (status != lti::ResponseStatus::kOk) return Eigen::MatrixXcd::Constant(m, m, kNaN);
    return g;
  };

  // I + D singular: the closed loop is improper, whatever the contour would show.
  if (relative_singularity(loop.d().cast<Complex>()) <= o.det_zero_tolerance) {
    validate(function, poles, o);
    NyquistResult r;
    const Classification cls = classify_poles(poles, o);
    r.status = NyquistStatus::kNotWellPosed;
    r.open_loop_rhp_poles = cls.rhp_poles;
    r.open_loop_axis_poles = cls.axis_poles;
    return finish(r);
  }
  return evaluate_nyquist_criterion(function, poles, o);
}

}  // namespace ambra::analysis
