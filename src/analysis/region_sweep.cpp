#include "ambra/analysis/region_sweep.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ambra/models/amb_loop.hpp"
#include "ambra/numerics/argument_checks.hpp"

namespace ambra::analysis {

namespace {

using cd = std::complex<double>;

// One extreme eigenpair of the Hermitian part of e^{−iα}M: its eigenvalue and xᴴMx/xᴴx.
struct Face {
  double value;
  cd point;
};

// 2×2 closed form. H = [[a, b], [b̄, d]], λ = (a + d)/2 ± √(((a − d)/2)² + |b|²) (no overflow
// guard: loop entries are far below 1e150); of the two eigenvector formulas, (λ − d, b̄) and
// (b, λ − a), the one with the larger difference avoids cancellation. With e^{−iα} = c − i·s,
// Re(e^{−iα}m) = c·Re m + s·Im m.
void faces_2x2(const Eigen::MatrixXcd& m, cd rotation, Face& top, Face& bottom) {
  const cd m00 = m(0, 0), m01 = m(0, 1), m10 = m(1, 0), m11 = m(1, 1);
  const double c = rotation.real(), s = -rotation.imag();
  const double a = c * m00.real() + s * m00.imag();
  const double d = c * m11.real() + s * m11.imag();
  const cd b(0.5 * (c * (m01.real() + m10.real()) + s * (m01.imag() + m10.imag())),
             0.5 * (c * (m01.imag() - m10.imag()) - s * (m01.real() - m10.real())));
  const double mean = 0.5 * (a + d);
  const double half_gap = 0.5 * (a - d);
  const double radius = std::sqrt(half_gap * half_gap + std::norm(b));
  auto point = [&](double lambda, bool first_form) {
    cd x0 = 1.0, x1 = 0.0;
    if (radius > 0.0) {
      if (first_form) {
        x0 = lambda - d;
        x1 = std::conj(b);
      } else {
        x0 = b;
        x1 = lambda - a;
      }
    }
    const cd y0 = m00 * x0 + m01 * x1;
    const cd y1 = m10 * x0 + m11 * x1;
    return (std::conj(x0) * y0 + std::conj(x1) * y1) * (1.0 / (std::norm(x0) + std::norm(x1)));
  };
  top = {mean + radius, point(mean + radius, a >= d)};
  bottom = {mean - radius, point(mean - radius, a < d)};
}

void faces_general(const Eigen::MatrixXcd& m, cd rotation, Face& top, Face& bottom) {
  const Eigen::MatrixXcd h = 0.5 * (rotation * m + (rotation * m).adjoint());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eig(h);
  if (eig.info() != Eigen::Success) {
    throw std::runtime_error("sweep_fixed_angle_regions: Hermitian eigenvalue iteration failed");
  }
  const Eigen::Index n = m.rows();
  const Eigen::VectorXcd lo = eig.eigenvectors().col(0);
  const Eigen::VectorXcd hi = eig.eigenvectors().col(n - 1);
  top = {eig.eigenvalues()(n - 1), hi.dot(m * hi)};
  bottom = {eig.eigenvalues()(0), lo.dot(m * lo)};
}

void faces(const Eigen::MatrixXcd& m, cd rotation, Face& top, Face& bottom) {
  if (m.rows() == 2) {
    faces_2x2(m, rotation, top, bottom);
  } else {
    faces_general(m, rotation, top, bottom);
  }
}

// Crossings of the real axis by the closed polygon's edges (a convex polygon has at most two;
// an edge on the axis counts with both ends).
RealAxisCut cut_real_axis(const cd* points, int count) {
  RealAxisCut cut;
  for (int k = 0; k < count; ++k) {
    const cd p = points[k];
    const cd q = points[(k + 1) % count];
    if (p.imag() * q.imag() > 0.0) continue;
    double x;
    if (p.imag() == q.imag()) {  // both on the axis
      x = p.real();
    } else {
      x = p.real() + (q.real() - p.real()) * (p.imag() / (p.imag() - q.imag()));
    }
    if (!cut.meets) {
      cut = {true, x, x};
    } else {
      cut.lower = std::min(cut.lower, x);
      cut.upper = std::max(cut.upper, x);
    }
    if (p.imag() == q.imag()) cut.upper = std::max(cut.upper, q.real());
    if (p.imag() == q.imag()) cut.lower = std::min(cut.lower, q.real());
  }
  return cut;
}

}  // namespace

void RegionSweepOptions::validate() const {
  numerics::require_count(angles, 2, 100'000, "region_sweep.angles");
}

RegionSweep sweep_fixed_angle_regions(const models::AmbMachine& machine, double speed_rad_s,
                                      const std::vector<double>& omega,
                                      const RegionSweepOptions& options) {
  options.validate();
  const models::MachineLoop loop(machine, speed_rad_s);
  const int a = options.angles;
  RegionSweep r;
  r.speed_rpm = models::rad_s_to_rpm(speed_rad_s);
  r.angles = a;
  r.isotropic = options.exploit_isotropy && loop.is_isotropic();
  const std::size_t nf = omega.size();
  r.frequency_hz.resize(nf);
  r.support.resize(nf * 2 * static_cast<std::size_t>(a));
  r.boundary.resize(nf * 2 * static_cast<std::size_t>(a));
  r.real_axis.resize(nf);

  std::vector<cd> rotation(static_cast<std::size_t>(a));
  for (int j = 0; j < a; ++j) {
    const double alpha = std::numbers::pi * (-0.5 + static_cast<double>(j) / a);
    rotation[static_cast<std::size_t>(j)] = std::polar(1.0, -alpha);
  }
  Eigen::MatrixXcd plus, minus, full;
  for (std::size_t f = 0; f < nf; ++f) {
    const double w = omega[f];
    if (!(std::isfinite(w) && w > 0.0)) {
      throw std::invalid_argument(
          "sweep_fixed_angle_regions: frequencies must be positive and finite, got " +
          std::to_string(w) + " rad/s");
    }
    lti::ResponseStatus status = lti::ResponseStatus::kOk;
    if (r.isotropic) {
      loop.isotropic_open_loop(cd(0.0, w), models::LoopBreakPoint::kBearingInput, plus, minus,
                               &status);
    } else {
      full = loop.open_loop(cd(0.0, w), models::LoopBreakPoint::kBearingInput, &status);
    }
    if (status != lti::ResponseStatus::kOk) {
      throw std::invalid_argument("sweep_fixed_angle_regions: " + std::to_string(w) +
                                  " rad/s is a pole of the open loop");
    }
    r.frequency_hz[f] = w / (2.0 * std::numbers::pi);
    double* h = &r.support[f * 2 * static_cast<std::size_t>(a)];
    cd* z = &r.boundary[f * 2 * static_cast<std::size_t>(a)];
    for (int j = 0; j < a; ++j) {
      Face top, bottom;
      const cd e = rotation[static_cast<std::size_t>(j)];
      if (r.isotropic) {
        // eig(H) of L0 is the union of the halves' (U is unitary and commutes with the
        // rotation), so the extreme eigenpairs are those of the extreme half.
        Face top2, bottom2;
        faces(plus, e, top, bottom);
        faces(minus, e, top2, bottom2);
        if (top2.value > top.value) top = top2;
        if (bottom2.value < bottom.value) bottom = bottom2;
      } else {
        faces(full, e, top, bottom);
      }
      h[j] = top.value;
      z[j] = top.point;
      h[a + j] = -bottom.value;
      z[a + j] = bottom.point;
    }
    r.real_axis[f] = cut_real_axis(z, 2 * a);
  }
  return r;
}

}  // namespace ambra::analysis
