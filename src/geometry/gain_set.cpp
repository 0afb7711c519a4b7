#include "ambra/geometry/gain_set.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/golden_section.hpp"

namespace ambra::geometry {

namespace {

using Complex = std::complex<double>;

using numerics::kInf;
using numerics::kPi;
using numerics::kTwoPi;
// Angles of the scan that starts every global extremum of h_V in the reports (a quarter
// degree). h_V is R-Lipschitz (R = max |v|), so the scan alone is within R·π/1440 ≈ 2e-3·R of
// the extremum; the golden-section refinement of the best scanned bracket then converges to
// rounding unless two distinct local extrema lie within one step of each other and differ by
// less than that bound.
constexpr int kReportScanAngles = 1440;
// Golden-section steps: each shrinks the bracket by 0.618, 60 take the scan's two steps
// (8.7e-3 rad) to 3e-15 rad. The value of a smooth extremum is then exact to rounding (its error
// is quadratic in the angle error); at a kink of h (where an edge of conv V is normal to e^{iθ})
// it is linear, ~R·3e-15.
constexpr int kGoldenSteps = 60;
// Bisection steps for the zeros of h_V (the tangents from the origin): the bracket of length π
// reaches one ulp after ~55 halvings; the loop also stops once the midpoint rounds to an end.
constexpr int kBisectionSteps = 200;
// A gain matrix with σ_min ≤ this·σ_max is singular to working precision: K⁻¹ would carry
// relative errors of order 1e-4 or worse.
constexpr double kSingularTolerance = 1e-12;
// 2^16 corner matrices is already more than any analysis of this kind evaluates.
constexpr int kMaxCornerParameters = 16;

// A value in an error message: 6 significant digits, readable for tiny and huge values alike.
std::string number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

void require_gain_range(double c, double d, const char* function) {
  if (!std::isfinite(c) || !std::isfinite(d) || !(c > 0.0) || !(c <= d)) {
    throw std::invalid_argument(std::string(function) +
                                ": the gain range [c, d] must satisfy 0 < c <= d < inf, but c = " +
                                number(c) + ", d = " + number(d));
  }
}

void require_angle(double theta, const char* function) {
  if (!std::isfinite(theta)) {
    throw std::invalid_argument(std::string(function) + ": the angle theta is not finite");
  }
}

void require_polygon_points(int points, const char* function) {
  if (points < 3) {
    throw std::invalid_argument(std::string(function) + ": needs at least 3 points, but got " +
                                std::to_string(points));
  }
}

// θ_k = 2πk/n with 2k/n formed first, so that the quarter angles π/2, π, 3π/2 are the nearest
// doubles to them (a real set then gets the support values at 0 and π without rounding).
double sample_angle(int k, int n) { return (2.0 * k / n) * kPi; }

// Support function and support point of the numerical range W(M) at angle θ: with
// H = (e^{-iθ}M + e^{iθ}Mᴴ)/2, Re(e^{-iθ} xᴴMx) = xᴴHx for unit x, maximal (= λ_max(H)) at
// the top eigenvector (paper 000, Figure 3's tangent lines).
Eigen::MatrixXcd rotated_hermitian_part(const Eigen::MatrixXcd& m, bool hermitian, double theta) {
  if (hermitian) return std::cos(theta) * m;  // exactly real for a real set
  const Complex e = std::polar(1.0, -theta);
  return 0.5 * (e * m + std::conj(e) * m.adjoint());
}

double matrix_support(const Eigen::MatrixXcd& m, bool hermitian, double theta, double c, double s) {
  if (m.rows() == 2) {
    // λ_max of the 2×2 [[a, b], [b̄, d]] in closed form, (a + d)/2 + √(((a − d)/2)² + |b|²),
    // with e^{−iθ} = c − i·s (a Hermitian M: cos θ·M).
    double a, d;
    Complex b;
    if (hermitian) {
      a = c * m(0, 0).real();
      d = c * m(1, 1).real();
      b = c * m(0, 1);
    } else {
      const Complex e(c, -s);
      a = (e * m(0, 0)).real();
      d = (e * m(1, 1)).real();
      b = 0.5 * (e * m(0, 1) + std::conj(e * m(1, 0)));
    }
    const double gap = 0.5 * (a - d);
    return 0.5 * (a + d) + std::sqrt(gap * gap + std::norm(b));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> solver(
      rotated_hermitian_part(m, hermitian, theta), Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error("InverseGainSet: the Hermitian eigenvalue iteration did not converge");
  }
  return solver.eigenvalues()(solver.eigenvalues().size() - 1);
}

Complex matrix_support_point(const Eigen::MatrixXcd& m, bool hermitian, double theta) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> solver(
      rotated_hermitian_part(m, hermitian, theta), Eigen::ComputeEigenvectors);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error("InverseGainSet: the Hermitian eigenvalue iteration did not converge");
  }
  const Eigen::VectorXcd x = solver.eigenvectors().col(solver.eigenvectors().cols() - 1);
  const Complex v = x.dot(m * x) / x.squaredNorm();  // dot() conjugates its left operand
  return hermitian ? Complex(v.real(), 0.0) : v;
}

struct Extremum {
  double value = 0.0;
  double angle = 0.0;
};

// min_θ f(θ) over the circle: a scan of kReportScanAngles angles, then golden-section search
// in the two steps around the best one.
template <class F>
Extremum circle_minimum(const F& f) {
  Extremum best{kInf, 0.0};
  for (int k = 0; k < kReportScanAngles; ++k) {
    const double theta = sample_angle(k, kReportScanAngles);
    const double value = f(theta);
    if (value < best.value) best = {value, theta};
  }
  const double step = kTwoPi / kReportScanAngles;
  const numerics::GoldenMinimum g =
      numerics::golden_section_minimum(f, best.angle - step, best.angle + step, 0.0, kGoldenSteps);
  return g.value < best.value ? Extremum{g.value, g.argument} : best;
}

// The zero of f in [lo, hi] where f(lo) and f(hi) have opposite signs (f(lo) < 0 iff
// negative_at_lo), by bisection to rounding; f is continuous (a support function).
template <class F>
double bisect_zero(const F& f, double lo, double hi, bool negative_at_lo) {
  for (int step = 0; step < kBisectionSteps; ++step) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if ((f(mid) < 0.0) == negative_at_lo) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

// ---- Construction ----------------------------------------------------------------------------

InverseGainSet::InverseGainSet() : points_{Complex(1.0, 0.0)} {}

InverseGainSet InverseGainSet::diagonal_real(double c, double d) {
  require_gain_range(c, d, "InverseGainSet::diagonal_real");
  InverseGainSet set;
  set.points_ = {Complex(1.0 / d, 0.0)};
  if (c < d) set.points_.emplace_back(1.0 / c, 0.0);
  return set;
}

InverseGainSet InverseGainSet::diagonal_with_phase(double c, double d, double phase_min_rad,
                                                   double phase_max_rad) {
  const char* f = "InverseGainSet::diagonal_with_phase";
  require_gain_range(c, d, f);
  if (!(phase_min_rad > -kPi / 2.0) || !(phase_min_rad <= phase_max_rad) ||
      !(phase_max_rad < kPi / 2.0)) {
    throw std::invalid_argument(std::string(f) +
                                ": the phase range must satisfy -pi/2 < phase_min_rad <= "
                                "phase_max_rad < pi/2, but it is [" +
                                number(phase_min_rad) + ", " + number(phase_max_rad) + "] rad");
  }
  if (phase_min_rad == phase_max_rad) {
    // One phase: V is the radial segment between the corners (real when the phase is 0).
    InverseGainSet set = diagonal_real(c, d);
    if (phase_min_rad != 0.0) {
      for (Complex& p : set.points_) p = std::polar(p.real(), -phase_min_rad);
    }
    return set;
  }
  InverseGainSet set;
  // 1/k = (1/|k|)e^{−jφ}: the outer arc (|k| = c) spans −φ_max..−φ_min; the inner arc lies inside
  // the hull of the outer arc and the two inner corners, so those three generate conv A.
  set.points_ = {std::polar(1.0 / d, -phase_max_rad), std::polar(1.0 / d, -phase_min_rad)};
  set.arcs_ = {Arc{1.0 / c, -phase_max_rad, -phase_min_rad}};
  return set;
}

// Why six corners give conv V exactly. Fix θ. For K = [[a, p], [q, b]] (a, b ∈ [c, d],
// |p|, |q| ≤ L = k·min(a, b), Δ = ab − pq ≥ (1 − k²)ab > 0), W(K⁻¹) is the ellipse with centre
// (a + b)/(2Δ) and semi-axes ½√((a − b)² + (p + q)²)/Δ (real), |p − q|/(2Δ) (imaginary), so
//
//   h(θ) = N/D,  N = (a + b)cos θ + √(((a − b)² + (p + q)²)cos²θ + (p − q)²sin²θ),  D = 2Δ.
//
// (i) For fixed a, b, p, N is convex in q (affine plus the norm of an affine map) and D is affine
// and positive, so {q : N − tD ≤ 0} is convex for every level t: h is quasi-convex in q and
// maximal at q = ±L; likewise in p. (−p, −q) gives the same h, leaving two branches: symmetric
// (p = q = L) and skew (p = −q = L). (ii) h is symmetric in a ↔ b: take a ≤ b, L = k·a. Each
// branch is homogeneous of degree −1 in (a, b), so a positive maximum over {c ≤ a ≤ b ≤ d} lies
// where the ray cannot shrink (a = c) and a nonpositive one where it cannot grow (b = d). On
// a = c, L is fixed, N is convex in b and D affine in b: quasi-convex, maximal at b ∈ {c, d}.
// On b = d, for levels t ≤ 0: the skew branch has D = 2(ad + k²a²) convex in a, so N − tD is
// convex; the symmetric branch is h = cos θ/λ_max(K) (cos θ ≤ 0 there), maximal where the
// convex λ_max(K) of the affine K(a) is, at a ∈ {c, d}. So the maximum over the blocks is at
// (a, b) ∈ {(c, c), (c, d), (d, d)} on one of the two branches.
InverseGainSet InverseGainSet::real_coupled_block(double c, double d, double k) {
  const char* f = "InverseGainSet::real_coupled_block";
  require_gain_range(c, d, f);
  if (!(k >= 0.0) || !(k < 1.0)) {
    throw std::invalid_argument(std::string(f) +
                                ": the cross-coupling ratio k must satisfy 0 <= k < 1 (so that "
                                "every block is invertible), but k = " +
                                number(k));
  }
  // The corners of the proof above: (k11, k22) with k11 ≤ k22 (the set is symmetric in the
  // swap), couplings (L, L) and (L, −L), L = k·k11 (the pair (−L, ∓L) has the same W).
  std::vector<std::pair<double, double>> diagonals = {{c, c}};
  if (c < d) {
    diagonals.emplace_back(c, d);
    diagonals.emplace_back(d, d);
  }
  std::vector<double> signs = {1.0};
  if (k > 0.0) signs.push_back(-1.0);
  InverseGainSet set;
  set.points_.clear();
  for (const auto& [a, b] : diagonals) {
    const double l = k * a;
    for (double sign : signs) {
      const double p = l, q = sign * l;  // k12, k21
      const double det = a * b - p * q;  // ≥ (1 − k²)·a·b > 0
      Eigen::MatrixXcd inverse(2, 2);
      inverse << b / det, -p / det, -q / det, a / det;
      set.inverses_.push_back(Inverse{inverse, sign > 0.0});
    }
  }
  return set;
}

InverseGainSet InverseGainSet::block_diagonal(std::span<const InverseGainSet> blocks) {
  if (blocks.empty()) {
    throw std::invalid_argument("InverseGainSet::block_diagonal: needs at least one block");
  }
  InverseGainSet set;
  set.points_.clear();
  for (const InverseGainSet& block : blocks) {
    set.points_.insert(set.points_.end(), block.points_.begin(), block.points_.end());
    set.arcs_.insert(set.arcs_.end(), block.arcs_.begin(), block.arcs_.end());
    set.inverses_.insert(set.inverses_.end(), block.inverses_.begin(), block.inverses_.end());
  }
  return set;
}

InverseGainSet InverseGainSet::from_gain_matrices(std::span<const Eigen::MatrixXcd> gains) {
  const std::string f = "InverseGainSet::from_gain_matrices";
  if (gains.empty()) throw std::invalid_argument(f + ": needs at least one gain matrix");
  InverseGainSet set;
  set.points_.clear();
  const Eigen::Index n = gains[0].rows();
  for (std::size_t i = 0; i < gains.size(); ++i) {
    const Eigen::MatrixXcd& k = gains[i];
    const std::string where = f + ": gains[" + std::to_string(i) + "]";
    if (k.size() == 0) throw std::invalid_argument(where + " is empty (0×0)");
    if (k.rows() != k.cols()) {
      throw std::invalid_argument(where + " must be square (n×n), but is " +
                                  std::to_string(k.rows()) + "×" + std::to_string(k.cols()));
    }
    if (k.rows() != n) {
      throw std::invalid_argument(where + " is " + std::to_string(k.rows()) + "×" +
                                  std::to_string(k.rows()) + " but gains[0] is " +
                                  std::to_string(n) + "×" + std::to_string(n));
    }
    if (!k.allFinite()) throw std::invalid_argument(where + " has a non-finite entry");
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXcd>(k).singularValues();
    if (!(sv(sv.size() - 1) > kSingularTolerance * sv(0))) {
      throw std::invalid_argument(where +
                                  " is singular to working precision (sigma_min/sigma_max = " +
                                  number(sv(0) > 0.0 ? sv(sv.size() - 1) / sv(0) : 0.0) + ")");
    }
    Inverse inverse{k.fullPivLu().inverse(), k == k.adjoint()};
    // The inverse of a Hermitian matrix is Hermitian: remove the rounding that would make W(K⁻¹)
    // a thin ellipse instead of a real interval.
    if (inverse.hermitian) {
      inverse.matrix = (0.5 * (inverse.matrix + inverse.matrix.adjoint())).eval();
    }
    set.inverses_.push_back(std::move(inverse));
  }
  return set;
}

InverseGainSet InverseGainSet::from_gain_matrices(std::span<const Eigen::MatrixXd> gains) {
  std::vector<Eigen::MatrixXcd> complex_gains;
  complex_gains.reserve(gains.size());
  for (const Eigen::MatrixXd& k : gains) complex_gains.emplace_back(k.cast<Complex>());
  return from_gain_matrices(std::span<const Eigen::MatrixXcd>(complex_gains));
}

InverseGainSet InverseGainSet::scaled(double s) const {
  if (!std::isfinite(s) || !(s > 0.0)) {
    throw std::invalid_argument(
        "InverseGainSet::scaled: the scale factor s must be positive and "
        "finite, but s = " +
        number(s));
  }
  InverseGainSet set = *this;
  for (Complex& p : set.points_) p /= s;
  for (Arc& arc : set.arcs_) arc.radius /= s;
  for (Inverse& inverse : set.inverses_) inverse.matrix /= s;
  return set;
}

// ---- Support function ------------------------------------------------------------------------

double InverseGainSet::support(double theta) const {
  require_angle(theta, "InverseGainSet::support");
  const double c = std::cos(theta), s = std::sin(theta);
  double h = -kInf;
  // Re(e^{-iθ} p) = cos θ·Re p + sin θ·Im p.
  for (const Complex& p : points_) h = std::max(h, c * p.real() + s * p.imag());
  for (const Arc& arc : arcs_) {
    // The arc's own points win when e^{iθ} points into it; otherwise its nearer end, at the
    // angular distance |δ| − half < π.
    const double mid = 0.5 * (arc.lower_rad + arc.upper_rad);
    const double half = 0.5 * (arc.upper_rad - arc.lower_rad);
    const double delta = std::abs(std::remainder(theta - mid, kTwoPi));
    h = std::max(h, delta <= half ? arc.radius : arc.radius * std::cos(delta - half));
  }
  for (const Inverse& inverse : inverses_) {
    h = std::max(h, matrix_support(inverse.matrix, inverse.hermitian, theta, c, s));
  }
  return h;
}

Complex InverseGainSet::support_point(double theta) const {
  require_angle(theta, "InverseGainSet::support_point");
  const double c = std::cos(theta), s = std::sin(theta);
  double h = -kInf;
  Complex best;
  auto consider = [&](const Complex& v) {
    const double value = c * v.real() + s * v.imag();
    if (value > h) {
      h = value;
      best = v;
    }
  };
  for (const Complex& p : points_) consider(p);
  for (const Arc& arc : arcs_) {
    const double mid = 0.5 * (arc.lower_rad + arc.upper_rad);
    const double half = 0.5 * (arc.upper_rad - arc.lower_rad);
    const double delta = std::remainder(theta - mid, kTwoPi);
    if (std::abs(delta) <= half) {
      consider(std::polar(arc.radius, mid + delta));
    } else {
      consider(std::polar(arc.radius, delta > 0.0 ? arc.upper_rad : arc.lower_rad));
    }
  }
  for (const Inverse& inverse : inverses_) {
    consider(matrix_support_point(inverse.matrix, inverse.hermitian, theta));
  }
  return best;
}

std::vector<Complex> InverseGainSet::boundary(int points) const {
  require_polygon_points(points, "InverseGainSet::boundary");
  std::vector<Complex> out;
  out.reserve(static_cast<std::size_t>(points));
  for (int k = 0; k < points; ++k) out.push_back(support_point(sample_angle(k, points)));
  return out;
}

std::vector<Complex> InverseGainSet::gain_boundary(int points) const {
  require_polygon_points(points, "InverseGainSet::gain_boundary");
  if (contains_origin()) {
    throw std::invalid_argument(
        "InverseGainSet::gain_boundary: the inverse gain set contains the origin, so the gain "
        "set is unbounded");
  }
  std::vector<Complex> out = boundary(points);
  for (Complex& v : out) v = 1.0 / v;
  return out;
}

// ---- Reports ---------------------------------------------------------------------------------

bool InverseGainSet::is_real() const {
  if (!arcs_.empty()) return false;
  for (const Complex& p : points_) {
    if (p.imag() != 0.0) return false;
  }
  for (const Inverse& inverse : inverses_) {
    if (!inverse.hermitian) return false;
  }
  return true;
}

RealInterval InverseGainSet::real_extent() const {
  RealInterval extent{kInf, -kInf};
  for (const Complex& p : points_) {
    extent.lower = std::min(extent.lower, p.real());
    extent.upper = std::max(extent.upper, p.real());
  }
  for (const Inverse& inverse : inverses_) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> solver(inverse.matrix,
                                                                 Eigen::EigenvaluesOnly);
    if (solver.info() != Eigen::Success) {
      throw std::runtime_error(
          "InverseGainSet: the Hermitian eigenvalue iteration did not converge");
    }
    extent.lower = std::min(extent.lower, solver.eigenvalues()(0));
    extent.upper = std::max(extent.upper, solver.eigenvalues()(solver.eigenvalues().size() - 1));
  }
  return extent;
}

double InverseGainSet::min_support() const {
  return circle_minimum([this](double theta) { return support(theta); }).value;
}

bool InverseGainSet::contains_origin() const {
  if (is_real()) {
    const RealInterval e = real_extent();
    return e.lower <= 0.0 && e.upper >= 0.0;
  }
  // dist(0, C) = −min_θ h_C(θ) when 0 ∉ C; min_θ h_C ≥ 0 when 0 ∈ C.
  return min_support() >= 0.0;
}

double InverseGainSet::phase_limit_rad() const {
  if (is_real()) {
    const RealInterval e = real_extent();
    return e.lower > 0.0 ? 0.0 : kPi;
  }
  auto h = [this](double theta) { return support(theta); };
  const Extremum lowest = circle_minimum(h);
  if (lowest.value >= 0.0) return kPi;
  // {θ : h(θ) < 0} is the open arc (θ_a, θ_b) of normals of the lines through the origin that
  // leave C strictly on one side; it contains θ*, and h(θ* ± π) ≥ −h(θ*) > 0. Its ends are the
  // normals of the two tangents from the origin: C's arguments span [θ_b + π/2 − 2π, θ_a − π/2].
  const double t = lowest.angle;
  const double theta_a = bisect_zero(h, t - kPi, t, /*negative_at_lo=*/false);
  const double theta_b = bisect_zero(h, t, t + kPi, /*negative_at_lo=*/true);
  const double width = std::max(0.0, kPi - (theta_b - theta_a));
  const double first = std::remainder(theta_b + kPi / 2.0, kTwoPi);  // in [−π, π]
  const double last = first + width;
  if (last > kPi) return kPi;  // the arguments cross the negative real axis
  return std::max(std::abs(first), std::abs(last));
}

RealInterval InverseGainSet::magnitude_range() const {
  if (is_real()) {
    const RealInterval e = real_extent();
    const double largest = std::max(std::abs(e.lower), std::abs(e.upper));
    if (e.lower <= 0.0 && e.upper >= 0.0) return {1.0 / largest, kInf};
    return {1.0 / largest, 1.0 / std::min(std::abs(e.lower), std::abs(e.upper))};
  }
  auto h = [this](double theta) { return support(theta); };
  // max |v| = max_θ h(θ); the generators with a known modulus give it exactly where they win.
  double largest = -circle_minimum([&h](double theta) { return -h(theta); }).value;
  for (const Complex& p : points_) largest = std::max(largest, std::abs(p));
  for (const Arc& arc : arcs_) largest = std::max(largest, arc.radius);
  const double lowest = circle_minimum(h).value;
  return {1.0 / largest, lowest < 0.0 ? 1.0 / (-lowest) : kInf};
}

std::optional<RealInterval> InverseGainSet::real_interval() const {
  if (!is_real()) return std::nullopt;
  const RealInterval e = real_extent();
  if (e.lower <= 0.0 && e.upper >= 0.0) return std::nullopt;
  return RealInterval{1.0 / e.upper, 1.0 / e.lower};
}

// ---- Separation ------------------------------------------------------------------------------

namespace {

void require_angles(int angles, const char* function) {
  if (angles < 1) {
    throw std::invalid_argument(std::string(function) + ": needs at least 1 angle, but got " +
                                std::to_string(angles));
  }
}

double region_value(const std::function<double(double)>& region_support, double theta,
                    const char* function) {
  const double a = region_support(theta);
  if (!std::isfinite(a)) {
    throw std::invalid_argument(
        std::string(function) +
        ": region_support returned a non-finite value at theta = " + number(theta));
  }
  return a;
}

}  // namespace

double separation(const std::function<double(double)>& region_support, const InverseGainSet& v,
                  int angles) {
  const char* f = "separation";
  require_angles(angles, f);
  double lowest = kInf;
  for (int k = 0; k < angles; ++k) {
    const double theta = sample_angle(k, angles);
    lowest = std::min(lowest, region_value(region_support, theta, f) + v.support(theta));
  }
  return lowest;
}

ScaleRange separation_scale_range(const std::function<double(double)>& region_support,
                                  const InverseGainSet& v, int angles, double s0) {
  const char* f = "separation_scale_range";
  require_angles(angles, f);
  if (!std::isfinite(s0) || !(s0 > 0.0)) {
    throw std::invalid_argument(
        std::string(f) +
        ": the reference factor s0 must be positive and finite, but s0 = " + number(s0));
  }
  // The certified set is (0, highest) ∪ (lowest, ∞), each angle adding one open interval.
  double lowest = kInf, highest = 0.0;
  bool every = false;
  for (int k = 0; k < angles; ++k) {
    const double theta = sample_angle(k, angles);
    const double a = region_value(region_support, theta, f);
    const double b = v.support(theta);
    if (a < 0.0) {
      if (b <= 0.0) {
        every = true;
      } else {
        lowest = std::min(lowest, b / -a);
      }
    } else if (b < 0.0) {
      if (a == 0.0) {
        every = true;
      } else {
        highest = std::max(highest, -b / a);
      }
    }
  }
  if (every || lowest < highest) return {ScaleRange::Status::kInterval, 0.0, kInf};
  if (s0 < highest) return {ScaleRange::Status::kInterval, 0.0, highest};
  if (s0 > lowest) return {ScaleRange::Status::kInterval, lowest, kInf};
  return {ScaleRange::Status::kNotSeparated, 0.0, 0.0};
}

// ---- Corner matrices -------------------------------------------------------------------------

std::vector<Eigen::MatrixXd> corner_gain_matrices(
    std::span<const RealInterval> channel_ranges,
    const std::vector<std::vector<int>>& shared_groups) {
  const std::string f = "corner_gain_matrices";
  const int n = static_cast<int>(channel_ranges.size());
  if (n == 0) throw std::invalid_argument(f + ": channel_ranges is empty");
  for (int i = 0; i < n; ++i) {
    const RealInterval& r = channel_ranges[static_cast<std::size_t>(i)];
    if (!std::isfinite(r.lower) || !std::isfinite(r.upper) || !(r.lower <= r.upper)) {
      throw std::invalid_argument(f + ": channel_ranges[" + std::to_string(i) +
                                  "] must be a finite interval with lower <= upper, but is [" +
                                  number(r.lower) + ", " + number(r.upper) + "]");
    }
  }
  std::vector<int> owner(static_cast<std::size_t>(n), -1);
  for (std::size_t g = 0; g < shared_groups.size(); ++g) {
    const std::vector<int>& group = shared_groups[g];
    const std::string where = f + ": shared_groups[" + std::to_string(g) + "]";
    if (group.empty()) throw std::invalid_argument(where + " is empty");
    for (int channel : group) {
      if (channel < 0 || channel >= n) {
        throw std::invalid_argument(where + " names channel " + std::to_string(channel) +
                                    ", but there are " + std::to_string(n) + " channels");
      }
      int& o = owner[static_cast<std::size_t>(channel)];
      if (o != -1) {
        throw std::invalid_argument(where + " names channel " + std::to_string(channel) +
                                    ", which is already in shared_groups[" + std::to_string(o) +
                                    "]");
      }
      o = static_cast<int>(g);
      const RealInterval& first = channel_ranges[static_cast<std::size_t>(group[0])];
      const RealInterval& r = channel_ranges[static_cast<std::size_t>(channel)];
      if (r.lower != first.lower || r.upper != first.upper) {
        throw std::invalid_argument(where + ": channels " + std::to_string(group[0]) + " and " +
                                    std::to_string(channel) +
                                    " share one value but have different intervals");
      }
    }
  }
  // The free parameters, each a list of channels, ordered by their smallest channel.
  std::vector<std::vector<int>> parameters;
  std::vector<bool> group_done(shared_groups.size(), false);
  for (int i = 0; i < n; ++i) {
    const RealInterval& r = channel_ranges[static_cast<std::size_t>(i)];
    const int o = owner[static_cast<std::size_t>(i)];
    if (o == -1) {
      if (r.lower < r.upper) parameters.push_back({i});
    } else if (!group_done[static_cast<std::size_t>(o)]) {
      group_done[static_cast<std::size_t>(o)] = true;
      if (r.lower < r.upper) parameters.push_back(shared_groups[static_cast<std::size_t>(o)]);
    }
  }
  if (parameters.size() > static_cast<std::size_t>(kMaxCornerParameters)) {
    throw std::invalid_argument(f + ": " + std::to_string(parameters.size()) +
                                " free parameters would give more than 2^" +
                                std::to_string(kMaxCornerParameters) + " corners");
  }
  Eigen::VectorXd base(n);
  for (int i = 0; i < n; ++i) base(i) = channel_ranges[static_cast<std::size_t>(i)].lower;
  const std::size_t count = std::size_t{1} << parameters.size();
  std::vector<Eigen::MatrixXd> corners;
  corners.reserve(count);
  for (std::size_t j = 0; j < count; ++j) {
    Eigen::VectorXd diagonal = base;
    for (std::size_t t = 0; t < parameters.size(); ++t) {
      if ((j >> t) & 1U) {
        for (int channel : parameters[t]) {
          diagonal(channel) = channel_ranges[static_cast<std::size_t>(channel)].upper;
        }
      }
    }
    corners.emplace_back(diagonal.asDiagonal());
  }
  return corners;
}

}  // namespace ambra::geometry
