#include "ambra/analysis/mimo_frequency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/check.hpp"
#include "ambra/numerics/constants.hpp"

namespace ambra::analysis {

namespace {

using Complex = std::complex<double>;

using numerics::kInf;
using numerics::kTwoPi;
// Power steps polishing a Perron vector (see perron()). The Perron vector is their fixed point,
// so they cannot spoil an accurate one; a poor one improves by max |λ + ρ|/(2ρ) over the other
// eigenvalues λ per step (0 for a 2-cycle, cos(π/n) for an n-cycle, far less for dense Z). 100
// steps cost 100 products by an n×n matrix.
constexpr int kPerronPolishSteps = 100;

std::string shape(const Eigen::MatrixXcd& m) {
  return std::to_string(m.rows()) + "×" + std::to_string(m.cols());
}

void require_loop_matrix(const Eigen::MatrixXcd& l, const char* function) {
  if (l.size() == 0) throw std::invalid_argument(std::string(function) + ": L is empty (0×0)");
  if (l.rows() != l.cols()) {
    throw std::invalid_argument(std::string(function) + ": L must be square (n×n), but is " +
                                shape(l));
  }
  if (!l.allFinite()) {
    throw std::invalid_argument(std::string(function) + ": L has a non-finite entry");
  }
}

void require_scaling(const Eigen::VectorXd& d, Eigen::Index n, const char* function) {
  if (d.size() != n) {
    throw std::invalid_argument(std::string(function) + ": the scaling d has " +
                                std::to_string(d.size()) + " entries, but L is " +
                                std::to_string(n) + "×" + std::to_string(n));
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(d(i) > 0.0) || !std::isfinite(d(i))) {
      throw std::invalid_argument(std::string(function) + ": the scaling d must be positive and " +
                                  "finite, but d[" + std::to_string(i) +
                                  "] = " + std::to_string(d(i)));
    }
  }
}

// Validates a frequency sequence; returns n (0 when every matrix is empty).
int require_sequence(std::span<const double> omega, std::span<const Eigen::MatrixXcd> values,
                     const char* function) {
  const std::string f(function);
  if (omega.size() != values.size()) {
    throw std::invalid_argument(f + ": omega_rad_s has " + std::to_string(omega.size()) +
                                " entries but values has " + std::to_string(values.size()));
  }
  for (std::size_t k = 0; k < omega.size(); ++k) {
    if (!std::isfinite(omega[k])) {
      throw std::invalid_argument(f + ": omega_rad_s[" + std::to_string(k) + "] is not finite");
    }
    if (k > 0 && !(omega[k] > omega[k - 1])) {
      throw std::invalid_argument(f + ": omega_rad_s must be strictly increasing, but [" +
                                  std::to_string(k) + "] = " + std::to_string(omega[k]) +
                                  " follows " + std::to_string(omega[k - 1]));
    }
  }
  Eigen::Index n = 0;
  std::size_t first = 0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const Eigen::MatrixXcd& m = values[k];
    if (m.size() == 0) continue;
    const std::string where = f + ": values[" + std::to_string(k) + "]";
    if (m.rows() != m.cols()) {
      throw std::invalid_argument(where + " must be square (n×n), but is " + shape(m));
    }
    if (n == 0) {
      n = m.rows();
      first = k;
    } else if (m.rows() != n) {
      throw std::invalid_argument(where + " is " + shape(m) + " but values[" +
                                  std::to_string(first) + "] is " + shape(values[first]));
    }
    if (!m.allFinite()) {
      throw std::invalid_argument(where +
                                  " has a non-finite entry (mark a pole with an empty matrix)");
    }
  }
  return static_cast<int>(n);
}

// ---- Characteristic loci --------------------------------------------------------------------

struct Eigenpairs {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;  // unit columns
};

Eigenpairs eigenpairs(const Eigen::MatrixXcd& l, const char* function) {
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(l, /*computeEigenvectors=*/true);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error(std::string(function) + ": the eigenvalue iteration did not converge");
  }
  Eigenpairs e{solver.eigenvalues(), solver.eigenvectors()};
  // |v_oldᴴ u_new| is a cosine only for unit vectors.
  e.vectors.colwise().normalize();
  return e;
}

// ---- Dominance scaling ----------------------------------------------------------------------

struct Perron {
  double root = 0.0;
  Eigen::VectorXd vector;  // right Perron vector, max-norm 1
  bool positive = false;   // every entry > 0 and finite
};

// Perron root and right Perron vector of an irreducible nonnegative Z (n ≥ 2). The eigenvector
// of the eigenvalue of largest real part is the Perron vector up to a complex factor and
// rounding. Power steps with Z + ρI (primitive for irreducible Z, same Perron vector, the other
// eigenvalues inside |λ| < 2ρ) then remove the rounding's negative entries, because Z + ρI maps
// nonnegative vectors to nonnegative ones and fills the zeros of an irreducible pattern within
// n - 1 steps, and they polish the vector where the eigensolver's is inaccurate (a nearly
// defective Z), since products of nonnegative numbers keep their relative accuracy. The
// Collatz-Wielandt bounds min_i and max_i of (Zx)_i/x_i then bracket ρ.
Perron perron(const Eigen::MatrixXd& unscaled, const char* function) {
  const Eigen::Index n = unscaled.rows();
  // ρ(αZ) = αρ(Z) with the same vector: working at max z_ij = 1 keeps entries near 1e±300 from
  // overflowing or underflowing in the products below.
  const double scale = unscaled.maxCoeff();
  AMBRA_DEMAND(scale > 0.0);
  const Eigen::MatrixXd z = unscaled / scale;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(z, /*computeEigenvectors=*/true);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error(std::string(function) + ": the eigenvalue iteration did not converge");
  }
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < n; ++i) {
    if (solver.eigenvalues()(i).real() > solver.eigenvalues()(best).real()) best = i;
  }
  Perron p;
  p.root = std::max(0.0, solver.eigenvalues()(best).real());
  Eigen::VectorXcd v = solver.eigenvectors().col(best);
  Eigen::Index largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  v /= v(largest);
  p.vector = v.real().cwiseMax(0.0);
  if (!(p.vector.maxCoeff() > 0.0)) p.vector.setOnes();
  const Eigen::MatrixXd shifted = z + p.root * Eigen::MatrixXd::Identity(n, n);
  for (int step = 0; step < kPerronPolishSteps; ++step) {
    p.vector = shifted * p.vector;
    const double norm = p.vector.maxCoeff();
    if (!(norm > 0.0) || !std::isfinite(norm)) {
      p.root *= scale;
      return p;
    }
    p.vector /= norm;
  }
  p.positive = p.vector.allFinite() && p.vector.minCoeff() > 0.0;
  if (p.positive) {
    const Eigen::ArrayXd ratios = (z * p.vector).array() / p.vector.array();
    p.root = std::clamp(p.root, ratios.minCoeff(), ratios.maxCoeff());
  }
  p.root *= scale;
  return p;
}

// Strongly connected components of the directed graph with an edge i → j where z_ij > 0, from
// the transitive closure (n is small): component[i] is the smallest index in i's component.
std::vector<Eigen::Index> strong_components(const Eigen::MatrixXd& z) {
  const Eigen::Index n = z.rows();
  std::vector<std::vector<char>> reach(static_cast<std::size_t>(n),
                                       std::vector<char>(static_cast<std::size_t>(n), 0));
  const auto at = [&](Eigen::Index i, Eigen::Index j) -> char& {
    return reach[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) at(i, j) = (i == j || z(i, j) > 0.0) ? 1 : 0;
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!at(i, k)) continue;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (at(k, j)) at(i, j) = 1;
      }
    }
  }
  std::vector<Eigen::Index> component(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Index c = i;
    for (Eigen::Index j = 0; j < i; ++j) {
      if (at(i, j) && at(j, i)) {
        c = j;
        break;
      }
    }
    component[static_cast<std::size_t>(i)] = c;
  }
  return component;
}

// ρ(Z) of a reducible nonnegative Z: the largest Perron root of its irreducible diagonal blocks
// (the strongly connected components; a single node without a self-loop contributes 0). Taking
// the eigenvalues of the whole matrix instead would be inaccurate: a reducible Z is often
// nilpotent or defective, whose eigenvalues rounding moves by ε^(1/n).
double reducible_spectral_radius(const Eigen::MatrixXd& z,
                                 const std::vector<Eigen::Index>& component, const char* function) {
  const Eigen::Index n = z.rows();
  double rho = 0.0;
  for (Eigen::Index c = 0; c < n; ++c) {
    std::vector<Eigen::Index> members;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (component[static_cast<std::size_t>(i)] == c) members.push_back(i);
    }
    if (members.size() < 2) continue;
    const auto m = static_cast<Eigen::Index>(members.size());
    Eigen::MatrixXd block(m, m);
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = 0; j < m; ++j) {
        block(i, j) = z(members[static_cast<std::size_t>(i)], members[static_cast<std::size_t>(j)]);
      }
    }
    rho = std::max(rho, perron(block, function).root);
  }
  return rho;
}

// Largest row ratio max_i Σ_j d_i z_ij / d_j of D Z D⁻¹.
double largest_row_ratio(const Eigen::MatrixXd& z, const Eigen::VectorXd& d) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < z.rows(); ++i) {
    double sum = 0.0;
    for (Eigen::Index j = 0; j < z.cols(); ++j) sum += d(i) * z(i, j) / d(j);
    worst = std::max(worst, sum);
  }
  return worst;
}

DominanceScaling row_dominance_scaling(const Eigen::MatrixXcd& l, DominanceReference reference,
                                       double floor, const char* function) {
  const Eigen::Index n = l.rows();
  DominanceScaling result;
  result.d = Eigen::VectorXd::Ones(n);
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double c = std::abs(reference == DominanceReference::kOrigin ? l(i, i) : 1.0 + l(i, i));
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j != i) z(i, j) = std::abs(l(i, j)) / c;
    }
    // A disc centred on the point contains it for any D; so does a Z overflowing to +∞.
    if (!(c > 0.0) || !z.row(i).allFinite()) {
      result.status = DominanceScaling::Status::kUnbounded;
      result.perron_root = kInf;
      result.achieved_ratio = kInf;
      return result;
    }
  }
  if (n == 1) return result;  // no off-diagonal entries: ratio 0 with d = 1

  const std::vector<Eigen::Index> component = strong_components(z);
  const bool irreducible =
      std::all_of(component.begin(), component.end(), [](Eigen::Index c) { return c == 0; });
  bool attained = false;
  if (irreducible) {
    const Perron p = perron(z, function);
    result.perron_root = p.root;
    if (p.positive) {
      attained = true;
      result.status = DominanceScaling::Status::kPerronVector;
      result.d = p.vector.cwiseInverse();
    }
  } else {
    result.perron_root = reducible_spectral_radius(z, component, function);
  }
  if (!attained) {
    // The Perron vector of a reducible Z may have zero entries (no finite D attains ρ); that of
    // a positive matrix is positive, and Z ≤ Z_φ entrywise bounds the achieved ratio by ρ(Z_φ).
    // An irreducible Z lands here only when its Perron vector under- or overflows.
    double shift = floor * z.maxCoeff();
    if (!(shift > 0.0)) shift = floor;  // Z = 0 (diagonal L), or the product underflowed
    Eigen::MatrixXd zp = z;
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        if (i != j) zp(i, j) += shift;
      }
    }
    const Perron p = perron(zp, function);
    AMBRA_DEMAND(p.positive);
    result.status = DominanceScaling::Status::kPerturbed;
    result.d = p.vector.cwiseInverse();
  }
  result.d /= result.d(0);
  result.achieved_ratio = largest_row_ratio(z, result.d);
  return result;
}

// ---- Principal phases -----------------------------------------------------------------------

// The continuation of ascending phases `next` (in (−π, π]) closest to `previous` (ascending,
// unwrapped): over the n cyclic shifts, each with the wrapped-around part lifted by 2π so the
// set stays ascending, and over the multiples of 2π near the mean offset.
Eigen::VectorXd continue_phases(const Eigen::VectorXd& previous, const Eigen::VectorXd& next) {
  const Eigen::Index n = next.size();
  Eigen::VectorXd best = next;
  double best_cost = kInf;
  Eigen::VectorXd candidate(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index source = (i + r) % n;
      candidate(i) = next(source) + (i + r >= n ? kTwoPi : 0.0);
    }
    const double mean_offset = (previous - candidate).mean();
    const double m0 = std::round(mean_offset / kTwoPi);
    for (double m = m0 - 1.0; m <= m0 + 1.0; m += 1.0) {
      const double cost = (candidate.array() + m * kTwoPi - previous.array()).abs().sum();
      if (cost < best_cost) {
        best_cost = cost;
        best = candidate.array() + m * kTwoPi;
      }
    }
  }
  return best;
}

}  // namespace

// ---- Assignment -----------------------------------------------------------------------------

std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost) {
  if (cost.rows() != cost.cols()) {
    throw std::invalid_argument("min_cost_assignment: the cost matrix must be square, but is " +
                                std::to_string(cost.rows()) + "×" + std::to_string(cost.cols()));
  }
  if (!cost.allFinite()) {
    throw std::invalid_argument("min_cost_assignment: the cost matrix has a non-finite entry");
  }
  const auto n = static_cast<std::size_t>(cost.rows());
  // Shortest augmenting paths with dual potentials u (rows) and v (columns), 1-based with
  // column 0 as the virtual start; p[j] is the row matched to column j.
  std::vector<double> u(n + 1, 0.0), v(n + 1, 0.0);
  std::vector<std::size_t> p(n + 1, 0), way(n + 1, 0);
  for (std::size_t i = 1; i <= n; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(n + 1, kInf);
    std::vector<char> used(n + 1, 0);
    do {
      used[j0] = 1;
      const std::size_t i0 = p[j0];
      double delta = kInf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double reduced =
            cost(static_cast<Eigen::Index>(i0 - 1), static_cast<Eigen::Index>(j - 1)) - u[i0] -
            v[j];
        if (reduced < minv[j]) {
          minv[j] = reduced;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      AMBRA_DEMAND(j1 != 0);
      for (std::size_t j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> assignment(n, -1);
  for (std::size_t j = 1; j <= n; ++j) assignment[p[j] - 1] = static_cast<int>(j - 1);
  return assignment;
}

// ---- Characteristic loci --------------------------------------------------------------------

void LociTrackingOptions::validate() const {
  numerics::require_non_negative(eigenvector_weight, "loci.eigenvector_weight");
}

void DominanceScalingOptions::validate() const {
  numerics::require_in_open(reducible_floor, 0.0, 1.0, "dominance.reducible_floor");
}

void MimoFrequencyOptions::validate() const {
  loci.validate();
  dominance.validate();
  for (Eigen::Index i = 0; i < band_scaling.size(); ++i) {
    numerics::require_positive(band_scaling(i),
                               "mimo_frequency.band_scaling[" + std::to_string(i) + "]");
  }
  numerics::require_positive(singular_tolerance, "mimo_frequency.singular_tolerance");
}

CharacteristicLoci track_characteristic_loci(std::span<const double> omega_rad_s,
                                             std::span<const Eigen::MatrixXcd> values,
                                             const LociTrackingOptions& options) {
  constexpr const char* kFunction = "track_characteristic_loci";
  const int n = require_sequence(omega_rad_s, values, kFunction);
  options.validate();
  const std::size_t count = omega_rad_s.size();
  const auto nn = static_cast<Eigen::Index>(n);
  CharacteristicLoci loci;
  loci.size = n;
  loci.omega_rad_s.assign(omega_rad_s.begin(), omega_rad_s.end());
  loci.valid.assign(count, false);
  loci.branches.assign(static_cast<std::size_t>(n), std::vector<Complex>(count, Complex(0.0)));

  Eigen::VectorXcd last = Eigen::VectorXcd::Zero(nn), before_last = last;
  Eigen::MatrixXcd last_vectors = Eigen::MatrixXcd::Zero(nn, nn);
  std::ptrdiff_t last_k = -1, before_last_k = -1;
  for (std::size_t k = 0; k < count; ++k) {
    if (values[k].size() == 0) continue;
    loci.valid[k] = true;
    const Eigenpairs e = eigenpairs(values[k], kFunction);
    std::vector<int> order(static_cast<std::size_t>(n));
    if (last_k < 0) {
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](int a, int b) {
        const Complex x = e.values(a), y = e.values(b);
        return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
      });
    } else {
      const auto kk = static_cast<std::ptrdiff_t>(k);
      const bool contiguous = before_last_k >= 0 && before_last_k == kk - 2 && last_k == kk - 1;
      Eigen::VectorXcd predicted = last;
      double step = 0.0;
      if (contiguous) {
        const double h_ratio =
            (omega_rad_s[k] - omega_rad_s[k - 1]) / (omega_rad_s[k - 1] - omega_rad_s[k - 2]);
        const Eigen::VectorXcd increment = (last - before_last) * h_ratio;
        if (options.predict) predicted += increment;
        step = increment.cwiseAbs().maxCoeff();
      } else {
        for (Eigen::Index b = 0; b < nn; ++b) {
          step = std::max(step, (e.values.array() - last(b)).abs().minCoeff());
        }
      }
      Eigen::MatrixXd cost(nn, nn);
      for (Eigen::Index b = 0; b < nn; ++b) {
        for (Eigen::Index j = 0; j < nn; ++j) {
          const double alignment = std::abs(last_vectors.col(b).dot(e.vectors.col(j)));
          cost(b, j) = std::abs(predicted(b) - e.values(j)) +
                       options.eigenvector_weight * step * std::max(0.0, 1.0 - alignment);
        }
      }
      order = min_cost_assignment(cost);
    }
    before_last = last;
    for (Eigen::Index b = 0; b < nn; ++b) {
      const Eigen::Index j = order[static_cast<std::size_t>(b)];
      last(b) = e.values(j);
      last_vectors.col(b) = e.vectors.col(j);
      loci.branches[static_cast<std::size_t>(b)][k] = e.values(j);
    }
    before_last_k = last_k;
    last_k = static_cast<std::ptrdiff_t>(k);
  }
  return loci;
}

// ---- Gershgorin bands -----------------------------------------------------------------------

GershgorinBands gershgorin_bands(const Eigen::MatrixXcd& l) {
  require_loop_matrix(l, "gershgorin_bands");
  return gershgorin_bands(l, Eigen::VectorXd::Ones(l.rows()));
}

GershgorinBands gershgorin_bands(const Eigen::MatrixXcd& l, const Eigen::VectorXd& d) {
  require_loop_matrix(l, "gershgorin_bands");
  require_scaling(d, l.rows(), "gershgorin_bands");
  const Eigen::Index n = l.rows();
  Eigen::MatrixXd off = Eigen::MatrixXd::Zero(n, n);  // |[D L D⁻¹]_ij|, zero diagonal
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (i != j) off(i, j) = d(i) * std::abs(l(i, j)) / d(j);
    }
  }
  GershgorinBands b;
  b.centre = l.diagonal();
  b.row_radius = off.rowwise().sum();
  b.column_radius = off.colwise().sum().transpose();
  const auto ratio = [](double radius, double denominator) {
    return denominator > 0.0 ? radius / denominator : kInf;
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    const double to_origin = std::abs(l(i, i));
    const double to_critical = std::abs(1.0 + l(i, i));
    b.row_ratio_origin = std::max(b.row_ratio_origin, ratio(b.row_radius(i), to_origin));
    b.column_ratio_origin = std::max(b.column_ratio_origin, ratio(b.column_radius(i), to_origin));
    b.row_ratio_critical = std::max(b.row_ratio_critical, ratio(b.row_radius(i), to_critical));
    b.column_ratio_critical =
        std::max(b.column_ratio_critical, ratio(b.column_radius(i), to_critical));
  }
  return b;
}

DominanceScaling optimal_dominance_scaling(const Eigen::MatrixXcd& l, DominanceReference reference,
                                           DominanceSide side,
                                           const DominanceScalingOptions& options) {
  constexpr const char* kFunction = "optimal_dominance_scaling";
  require_loop_matrix(l, kFunction);
  options.validate();
  if (side == DominanceSide::kRows) {
    return row_dominance_scaling(l, reference, options.reducible_floor, kFunction);
  }
  // Column discs of D L D⁻¹ are the row discs of (D L D⁻¹)ᵀ = D⁻¹ Lᵀ D, with the same centres.
  DominanceScaling s =
      row_dominance_scaling(l.transpose(), reference, options.reducible_floor, kFunction);
  s.d = s.d.cwiseInverse();
  s.d /= s.d(0);
  return s;
}

// ---- Principal gains and phases, normality ---------------------------------------------------

PrincipalGainsPhases principal_gains_phases(const Eigen::MatrixXcd& l) {
  constexpr const char* kFunction = "principal_gains_phases";
  require_loop_matrix(l, kFunction);
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(l, Eigen::ComputeFullU | Eigen::ComputeFullV);
  PrincipalGainsPhases result;
  result.gains = svd.singularValues();
  const Eigen::MatrixXcd u = svd.matrixU() * svd.matrixV().adjoint();
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(u, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error(std::string(kFunction) +
                             ": the eigenvalue iteration did not converge");
  }
  result.phases_rad.resize(l.rows());
  for (Eigen::Index i = 0; i < l.rows(); ++i)
    result.phases_rad(i) = std::arg(solver.eigenvalues()(i));
  std::sort(result.phases_rad.begin(), result.phases_rad.end());
  return result;
}

std::vector<Eigen::VectorXd> unwrap_principal_phases(std::span<const Eigen::VectorXd> phases) {
  std::vector<Eigen::VectorXd> out(phases.begin(), phases.end());
  const Eigen::VectorXd* previous = nullptr;
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (out[k].size() == 0) continue;
    if (!out[k].allFinite()) {
      throw std::invalid_argument("unwrap_principal_phases: phases[" + std::to_string(k) +
                                  "] has a non-finite entry");
    }
    // Wrapping each set into (−π, π] first makes the continuation independent of how the
    // caller's sets were wrapped.
    Eigen::VectorXd wrapped = out[k];
    for (Eigen::Index i = 0; i < wrapped.size(); ++i) {
      wrapped(i) = std::remainder(wrapped(i), kTwoPi);
      if (wrapped(i) <= -std::numbers::pi) wrapped(i) += kTwoPi;
    }
    std::sort(wrapped.begin(), wrapped.end());
    if (previous == nullptr) {
      out[k] = wrapped;
    } else {
      if (previous->size() != wrapped.size()) {
        throw std::invalid_argument("unwrap_principal_phases: phases[" + std::to_string(k) +
                                    "] has " + std::to_string(wrapped.size()) +
                                    " entries, the previous set " +
                                    std::to_string(previous->size()));
      }
      out[k] = continue_phases(*previous, wrapped);
    }
    previous = &out[k];
  }
  return out;
}

NormalityMeasures normality_measures(const Eigen::MatrixXcd& l) {
  constexpr const char* kFunction = "normality_measures";
  require_loop_matrix(l, kFunction);
  NormalityMeasures result;
  const double scale = l.cwiseAbs().maxCoeff();
  if (scale == 0.0) return result;
  // Both measures are scale-invariant; scaling to max |l_ij| = 1 keeps ‖L‖_F² from overflowing.
  const Eigen::MatrixXcd m = l / scale;
  const double frobenius = m.norm();
  const Eigen::ComplexSchur<Eigen::MatrixXcd> schur(m, /*computeU=*/false);
  if (schur.info() != Eigen::Success) {
    throw std::runtime_error(std::string(kFunction) + ": the Schur iteration did not converge");
  }
  const Eigen::MatrixXcd t = schur.matrixT();
  const double departure = t.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().norm();
  result.henrici_departure = std::min(1.0, departure / frobenius);
  result.commutator = (m.adjoint() * m - m * m.adjoint()).norm() / (frobenius * frobenius);
  return result;
}

// ---- Sensitivities --------------------------------------------------------------------------

LoopSensitivities loop_sensitivities(const Eigen::MatrixXcd& l, double singular_tolerance) {
  require_loop_matrix(l, "loop_sensitivities");
  if (!(singular_tolerance >= 0.0) || !std::isfinite(singular_tolerance)) {
    throw std::invalid_argument("loop_sensitivities: singular_tolerance must be finite and >= 0");
  }
  const Eigen::Index n = l.rows();
  const Eigen::MatrixXcd return_difference = Eigen::MatrixXcd::Identity(n, n) + l;
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(return_difference,
                                               Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  LoopSensitivities s;
  s.min_return_difference = sigma(n - 1);
  if (!(sigma(n - 1) > singular_tolerance * sigma(0))) {
    s.status = LoopSensitivities::Status::kSingular;
    return s;
  }
  // The SVD's inverse V Σ⁻¹ Wᴴ has the singular values of S exactly as 1/σ_i(I + L).
  s.sensitivity = svd.matrixV() * sigma.cwiseInverse().asDiagonal() * svd.matrixU().adjoint();
  // T = L·S rather than I − S: no cancellation where |L| is small and S ≈ I.
  s.complementary = l * s.sensitivity;
  s.sensitivity_singular_values = sigma.cwiseInverse().reverse();
  s.complementary_singular_values =
      Eigen::JacobiSVD<Eigen::MatrixXcd>(s.complementary).singularValues();
  s.max_sensitivity = s.sensitivity_singular_values(0);
  s.max_complementary = s.complementary_singular_values(0);
  s.channel_sensitivity = s.sensitivity.diagonal();
  return s;
}

// ---- Sequence-level analysis -----------------------------------------------------------------

MimoFrequencyAnalysis analyze_mimo_frequency(std::span<const double> omega_rad_s,
                                             std::span<const Eigen::MatrixXcd> values,
                                             const MimoFrequencyOptions& options) {
  constexpr const char* kFunction = "analyze_mimo_frequency";
  options.validate();
  const int n = require_sequence(omega_rad_s, values, kFunction);
  const bool scaled = options.band_scaling.size() > 0;
  if (scaled && n > 0) require_scaling(options.band_scaling, n, kFunction);

  MimoFrequencyAnalysis a;
  a.size = n;
  a.loci = track_characteristic_loci(omega_rad_s, values, options.loci);
  const std::size_t count = omega_rad_s.size();
  a.points.resize(count);
  std::vector<Eigen::VectorXd> phases(count);
  for (std::size_t k = 0; k < count; ++k) {
    MimoFrequencyPoint& p = a.points[k];
    p.omega_rad_s = omega_rad_s[k];
    const Eigen::MatrixXcd& l = values[k];
    if (l.size() == 0) continue;
    p.valid = true;
    p.bands = gershgorin_bands(l);
    if (scaled) p.scaled_bands = gershgorin_bands(l, options.band_scaling);
    using R = DominanceReference;
    using S = DominanceSide;
    p.rows_origin = optimal_dominance_scaling(l, R::kOrigin, S::kRows, options.dominance);
    p.columns_origin = optimal_dominance_scaling(l, R::kOrigin, S::kColumns, options.dominance);
    p.rows_critical = optimal_dominance_scaling(l, R::kCriticalPoint, S::kRows, options.dominance);
    p.columns_critical =
        optimal_dominance_scaling(l, R::kCriticalPoint, S::kColumns, options.dominance);
    p.principal = principal_gains_phases(l);
    phases[k] = p.principal.phases_rad;
    p.normality = normality_measures(l);
    p.sensitivities = loop_sensitivities(l, options.singular_tolerance);
  }
  const std::vector<Eigen::VectorXd> unwrapped = unwrap_principal_phases(phases);
  for (std::size_t k = 0; k < count; ++k) {
    if (a.points[k].valid) a.points[k].principal.phases_rad = unwrapped[k];
  }

  // A singular point makes the supremum over the axis unbounded whatever the other points say.
  const auto peak = [&](const auto& value_of) {
    GridPeak best;
    for (const MimoFrequencyPoint& p : a.points) {
      if (!p.valid) continue;
      if (p.sensitivities.status == LoopSensitivities::Status::kSingular) {
        return GridPeak{GridPeak::Status::kUnbounded, kInf, p.omega_rad_s};
      }
      const double v = value_of(p.sensitivities);
      if (best.status == GridPeak::Status::kNoData || v > best.value) {
        best = GridPeak{GridPeak::Status::kOk, v, p.omega_rad_s};
      }
    }
    return best;
  };
  a.sensitivity_peak = peak([](const LoopSensitivities& s) { return s.max_sensitivity; });
  a.complementary_peak = peak([](const LoopSensitivities& s) { return s.max_complementary; });
  for (int i = 0; i < n; ++i) {
    a.channel_sensitivity_peaks.push_back(
        peak([i](const LoopSensitivities& s) { return std::abs(s.channel_sensitivity(i)); }));
  }
  return a;
}

}  // namespace ambra::analysis
