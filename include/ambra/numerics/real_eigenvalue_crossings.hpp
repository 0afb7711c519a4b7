#pragma once

// Real eigenvalues of a matrix family A(s) along a real parameter s, found where the
// imaginary part of a followed eigenvalue changes sign. Shared by the mixed-μ lower bounds (one
// coordinate of Δ swept at a fixed frequency; the frequency swept at a fixed vertex of Δ).

#include <Eigen/Dense>
#include <complex>
#include <cstddef>
#include <limits>
#include <vector>

namespace ambra::numerics {

// Each eigenvalue of `previous` matched to its nearest unused one of `current` (same size).
inline Eigen::VectorXcd follow_eigenvalues(const Eigen::VectorXcd& previous,
                                           const Eigen::VectorXcd& current) {
  Eigen::VectorXcd out(previous.size());
  std::vector<bool> used(static_cast<std::size_t>(current.size()), false);
  for (Eigen::Index i = 0; i < previous.size(); ++i) {
    Eigen::Index pick = 0;
    double dist = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < current.size(); ++j) {
      const double dj = std::abs(current(j) - previous(i));
      if (!used[static_cast<std::size_t>(j)] && dj < dist) {
        dist = dj;
        pick = j;
      }
    }
    used[static_cast<std::size_t>(pick)] = true;
    out(i) = current(pick);
  }
  return out;
}

// Along s = grid(0), …, grid(points), with eigenvalues(s) the spectrum of A(s) (empty where A
// is undefined: the sweep stops), every sign change of a followed eigenvalue's imaginary part is
// bisected (60 halvings at most, to a relative width of 1e-15) and, where it ends on a real
// eigenvalue (|Im λ| ≤ 1e-8 |λ|; a jump between branches does not), reported as
// on_crossing(s, λ). skip(λ_before, λ_after) lets the caller pass over sign changes that cannot
// improve its answer.
template <class Eigenvalues, class Grid, class Skip, class OnCrossing>
void find_real_eigenvalue_crossings(const Eigenvalues& eigenvalues, const Grid& grid, int points,
                                    const Skip& skip, const OnCrossing& on_crossing) {
  using cd = std::complex<double>;
  auto nearest = [&](double s, cd z) -> cd {
    const Eigen::VectorXcd ev = eigenvalues(s);
    if (ev.size() == 0) return z;
    Eigen::Index k = 0;
    (ev.array() - z).abs().minCoeff(&k);
    return ev(k);
  };
  double s_prev = grid(0);
  Eigen::VectorXcd prev = eigenvalues(s_prev);
  for (int k = 1; k <= points && prev.size() != 0; ++k) {
    const double s = grid(k);
    const Eigen::VectorXcd raw = eigenvalues(s);
    if (raw.size() != prev.size()) return;
    const Eigen::VectorXcd cur = follow_eigenvalues(prev, raw);
    for (Eigen::Index i = 0; i < prev.size(); ++i) {
      const cd p = prev(i), q = cur(i);
      if ((p.imag() > 0.0) == (q.imag() > 0.0) && p.imag() != 0.0) continue;
      if (skip(p, q)) continue;
      double lo = s_prev, hi = s;
      cd z_lo = p, z = q;
      for (int it = 0; it < 60 && std::abs(hi - lo) > 1e-15 * std::max(1.0, std::abs(hi)); ++it) {
        const double mid = 0.5 * (lo + hi);
        z = nearest(mid, 0.5 * (z_lo + z));
        if ((z.imag() > 0.0) == (z_lo.imag() > 0.0)) {
          lo = mid;
          z_lo = z;
        } else {
          hi = mid;
        }
      }
      const double s_root = 0.5 * (lo + hi);
      const cd root = nearest(s_root, z);
      if (root.real() == 0.0 || std::abs(root.imag()) > 1e-8 * std::abs(root)) continue;
      on_crossing(s_root, root.real());
    }
    prev = cur;
    s_prev = s;
  }
}

}  // namespace ambra::numerics
