// Conversions between transfer functions and state space, and minimal realizations.
//
// The rank decisions of the staircase reductions are only as good as the scaling of the data:
// a companion realization of a denominator with roots near 1e4 rad/s has entries from 1 to
// 1e4^q, and a relative tolerance against its norm would call the unit subdiagonal zero. Every
// reduction therefore works on a copy scaled by powers of two (exact, so nothing is lost): A
// balanced by a diagonal similarity as LAPACK dgebal does, then the input and output channels
// brought to the size of A (controllability and observability depend on neither scaling).
// B and C are deliberately left out of the state balancing (unlike SLICOT TB01ID): once scaled
// to the size of A they would dominate the row and column norms of a companion matrix and undo
// its balance, spreading A's entries over ten decades again.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/lti/balancing.hpp"
#include "ambra/lti/frequency_response.hpp"
#include "ambra/lti/polynomial.hpp"
#include "ambra/lti/state_space.hpp"
#include "ambra/lti/transfer_function.hpp"
#include "ambra/numerics/constants.hpp"

namespace ambra::lti {
namespace {

using Complex = std::complex<double>;
using numerics::kEps;

// Two denominator roots of one column are taken as the same pole when they agree to this
// relative accuracy. Simple roots of different polynomials agree to ~1e-13 (eps times a modest
// root condition number); distinct poles of a real model differ far more. Roots that a looser
// test would have merged (multiple roots, computed to only eps^(1/k)) are kept apart; the
// staircase then removes the duplicate modes, so the realization stays correct either way.
constexpr double kSameRootTolerance = 1e-9;
// Absolute floor of root comparisons, in units of eps times the largest root magnitude: a
// computed root at the origin lands there only to within the rounding of the larger ones.
constexpr double kRootFloorFactor = 1e3;

// Relative degree decision from the Markov parameters c A^k b (k = 0, 1, ...): a parameter is
// taken as zero below this many times its rounding bound (k + 1)·n·eps·‖c‖·‖b‖·‖A‖^k.
constexpr double kMarkovSafety = 10.0;

// Tolerance of the structural (staircase) reduction that to_transfer_function applies to each
// channel before the determinant identity; the default of minimal_realization.
constexpr double kChannelStaircaseTolerance = 1e-10;

void check_relative_tolerance(double tolerance, const char* function, const char* what) {
  if (!(tolerance >= 0.0 && tolerance < 1.0)) {
    throw std::invalid_argument(std::string(function) + ": " + what + " must lie in [0, 1), got " +
                                std::to_string(tolerance));
  }
}

// 2^k closest (in log scale) to to/from, for positive finite from and to. Working with the
// logarithms avoids overflow of the ratio itself.
struct SignalScaling {
  Eigen::VectorXd input;   // B_scaled = B diag(input)
  Eigen::VectorXd output;  // C_scaled = diag(output) C
};

void scale_signals(const Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c,
                   SignalScaling& scaling) {
  const double a_norm = a.norm();
  const double target = a_norm > 0.0 ? a_norm : 1.0;
  for (Eigen::Index j = 0; j < b.cols(); ++j) {
    const double norm = b.col(j).norm();
    if (norm > 0.0) {
      const double f = power_of_two_ratio(norm, target);
      b.col(j) *= f;
      scaling.input(j) *= f;
    }
  }
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    const double norm = c.row(i).norm();
    if (norm > 0.0) {
      const double f = power_of_two_ratio(norm, target);
      c.row(i) *= f;
      scaling.output(i) *= f;
    }
  }
}

SignalScaling balance(Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c) {
  SignalScaling scaling{Eigen::VectorXd::Ones(b.cols()), Eigen::VectorXd::Ones(c.rows())};
  balance_states(a, b, c);
  // A alone is reducible for a series connection (controller states drive the plant's, nothing
  // drives back), and balancing it leaves the blocks as far apart as they were; balancing the
  // whole [A B; C 0] couples them through B and C. Without this step a loop L = P·C of an H∞
  // design (controller gains of 1e13 next to the coil's 1/L) lost all its states to the rank
  // threshold 1e-10·‖A‖.
  balance_states_with_io(a, b, c);
  scale_signals(a, b, c, scaling);
  return scaling;
}

// Controllability staircase (Van Dooren 1981; SLICOT TB01UD): an orthogonal state
// transformation, applied to (A, B, C) in place, after which
//   A = [Ac  *; 0  Anc],  B = [Bc; 0],
// with (Ac, Bc) controllable. Returns the order of Ac. Singular values at or below `threshold`
// count as zero, and the blocks they span are set to exact zeros so that truncating is exact.
Eigen::Index controllable_staircase(Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c,
                                    double threshold) {
  const Eigen::Index n = a.rows();
  Eigen::Index offset = 0;       // states already shown to be reachable
  Eigen::Index block_start = 0;  // first column of the block that drives the remaining states
  bool from_b = true;            // that block is in B (first step) or in A
  while (offset < n) {
    const Eigen::Index remaining = n - offset;
    const Eigen::Index width = from_b ? b.cols() : offset - block_start;
    if (width == 0) break;
    const Eigen::MatrixXd block =
        from_b ? Eigen::MatrixXd(b.bottomRows(remaining))
               : Eigen::MatrixXd(a.block(offset, block_start, remaining, width));
    // The SVD decides the rank; the transformation is then the Householder sequence of a QR
    // factorization of the leading singular vectors (rank reflectors whose first columns span
    // them), applied without forming it. A full U instead would cost O(remaining²·n) per step,
    // O(n⁴) for a single input.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(block, Eigen::ComputeThinU);
    const Eigen::VectorXd& sv = svd.singularValues();
    Eigen::Index rank = 0;
    while (rank < sv.size() && sv(rank) > threshold) ++rank;
    if (rank == 0) break;
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(svd.matrixU().leftCols(rank));
    const auto q = qr.householderQ();
    // Rows offset.. vanish left of block_start already, and stay so.
    a.block(offset, block_start, remaining, n - block_start).applyOnTheLeft(q.adjoint());
    a.rightCols(remaining).applyOnTheRight(q);
    b.bottomRows(remaining).applyOnTheLeft(q.adjoint());
    c.rightCols(remaining).applyOnTheRight(q);
    if (from_b) {
      b.bottomRows(remaining - rank).setZero();
    } else {
      a.block(offset + rank, block_start, remaining - rank, width).setZero();
    }
    block_start = offset;
    offset += rank;
    from_b = false;
  }
  return offset;
}

// ---------------------------------------------------------------------------------------------
// Roots as conjugate-closed sets, so that removing or merging roots keeps polynomials real.

struct RootSet {
  std::vector<double> real;
  std::vector<Complex> upper;  // imaginary part > 0; each stands for itself and its conjugate
};

RootSet split_conjugate_pairs(const std::vector<Complex>& roots) {
  RootSet set;
  std::vector<Complex> upper, lower;
  for (const Complex& r : roots) {
    if (r.imag() > 0.0) {
      upper.push_back(r);
    } else if (r.imag() < 0.0) {
      lower.push_back(r);
    } else {
      set.real.push_back(r.real());
    }
  }
  // Real eigensolvers return exact conjugate pairs; pairing by nearest conjugate only guards
  // against one that does not, and an unpaired root can only be a perturbed real one.
  std::vector<bool> taken(lower.size(), false);
  for (const Complex& u : upper) {
    std::size_t best = lower.size();
    double best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < lower.size(); ++k) {
      const double distance = std::abs(u - std::conj(lower[k]));
      if (!taken[k] && distance < best_distance) {
        best = k;
        best_distance = distance;
      }
    }
    if (best == lower.size()) {
      set.real.push_back(u.real());
    } else {
      taken[best] = true;
      set.upper.push_back(0.5 * (u + std::conj(lower[best])));
    }
  }
  for (std::size_t k = 0; k < lower.size(); ++k) {
    if (!taken[k]) set.real.push_back(lower[k].real());
  }
  return set;
}

std::vector<Complex> expand(const RootSet& set) {
  std::vector<Complex> roots;
  roots.reserve(set.real.size() + 2 * set.upper.size());
  for (double r : set.real) roots.emplace_back(r, 0.0);
  for (const Complex& u : set.upper) {
    roots.push_back(u);
    roots.push_back(std::conj(u));
  }
  return roots;
}

double largest_magnitude(const RootSet& set) {
  double largest = 0.0;
  for (double r : set.real) largest = std::max(largest, std::abs(r));
  for (const Complex& u : set.upper) largest = std::max(largest, std::abs(u));
  return largest;
}

// Matches each root of `roots` with a distinct pre-existing element of `pool` for which
// same(root, element) holds (the nearest such one); unmatched roots are appended to `pool`.
// Returns, per root, the index of its element in `pool`.
template <typename T, typename Same>
std::vector<std::size_t> merge_roots(std::vector<T>& pool, const std::vector<T>& roots, Same same) {
  const std::size_t existing = pool.size();
  std::vector<bool> used(existing, false);
  std::vector<std::size_t> indices;
  for (const T& r : roots) {
    std::size_t best = existing;
    double best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < existing; ++k) {
      const double distance = std::abs(r - pool[k]);
      if (!used[k] && same(r, pool[k]) && distance < best_distance) {
        best = k;
        best_distance = distance;
      }
    }
    if (best == existing) {
      pool.push_back(r);
      indices.push_back(pool.size() - 1);
    } else {
      used[best] = true;
      indices.push_back(best);
    }
  }
  return indices;
}

template <typename T>
std::vector<T> complement(const std::vector<T>& pool, const std::vector<std::size_t>& indices) {
  std::vector<bool> in(pool.size(), false);
  for (std::size_t k : indices) in[k] = true;
  std::vector<T> rest;
  for (std::size_t k = 0; k < pool.size(); ++k) {
    if (!in[k]) rest.push_back(pool[k]);
  }
  return rest;
}

// Removes pairs (zero, pole) closer than `tolerance` relative to the larger magnitude plus the
// absolute `floor`, real with real and upper with upper (a conjugate goes with its partner).
bool cancel_common_roots(RootSet& zeros, RootSet& poles, double tolerance, double floor) {
  bool cancelled = false;
  auto cancel = [&](auto& z_list, auto& p_list) {
    for (std::size_t i = 0; i < z_list.size();) {
      std::size_t best = p_list.size();
      double best_distance = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < p_list.size(); ++k) {
        const double distance = std::abs(z_list[i] - p_list[k]);
        const double allowed =
            tolerance * std::max(std::abs(z_list[i]), std::abs(p_list[k])) + floor;
        if (distance <= allowed && distance < best_distance) {
          best = k;
          best_distance = distance;
        }
      }
      if (best == p_list.size()) {
        ++i;
      } else {
        z_list.erase(z_list.begin() + static_cast<std::ptrdiff_t>(i));
        p_list.erase(p_list.begin() + static_cast<std::ptrdiff_t>(best));
        cancelled = true;
      }
    }
  };
  cancel(zeros.real, poles.real);
  cancel(zeros.upper, poles.upper);
  return cancelled;
}

std::vector<Complex> eigenvalues(const Eigen::MatrixXd& a, const char* function) {
  if (a.rows() == 0) return {};
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(a, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {
    throw std::runtime_error(std::string(function) + ": the eigenvalue iteration did not converge");
  }
  const Eigen::VectorXcd ev = solver.eigenvalues();
  return std::vector<Complex>(ev.data(), ev.data() + ev.size());
}

// The monic polynomial p / p.leading_coefficient(), with an exact leading one.
Polynomial monic(const Polynomial& p, double lead) {
  std::vector<double> c = p.coefficients();
  for (double& v : c) v /= lead;
  return Polynomial(std::move(c));
}

// ---------------------------------------------------------------------------------------------
// to_state_space

struct ColumnOverCommonDenominator {
  Polynomial denominator;              // monic least common denominator of the column
  std::vector<Polynomial> numerators;  // per output: G_ij = numerators[i] / denominator
};

ColumnOverCommonDenominator column_over_common_denominator(const TransferFunction& g, int j) {
  const int p = g.num_outputs();
  ColumnOverCommonDenominator column;
  column.numerators.assign(static_cast<std::size_t>(p), Polynomial());

  // Channels with the same monic denominator (the usual case: a column read from one model)
  // share it exactly, without going through its roots.
  std::vector<Polynomial> groups;
  std::vector<int> group_of(static_cast<std::size_t>(p), -1);
  std::vector<Polynomial> numerators(static_cast<std::size_t>(p));
  for (int i = 0; i < p; ++i) {
    const RationalFunction& ch = g.channel(i, j);
    if (ch.numerator.is_zero()) continue;
    const double lead = ch.denominator.leading_coefficient();
    const Polynomial den = monic(ch.denominator, lead);
    numerators[static_cast<std::size_t>(i)] = monic(ch.numerator, lead);
    const auto found = std::find(groups.begin(), groups.end(), den);
    group_of[static_cast<std::size_t>(i)] = static_cast<int>(found - groups.begin());
    if (found == groups.end()) groups.push_back(den);
  }
  if (groups.empty()) {
    column.denominator = Polynomial::Constant(1.0);
    return column;
  }

  // The highest-degree denominator seeds the root pool, so that the common denominator is it
  // times the roots that the others add, and the channels over it keep exact coefficients.
  std::vector<std::size_t> order(groups.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return groups[x].degree() > groups[y].degree();
  });
  std::vector<RootSet> group_roots(groups.size());
  double root_scale = 0.0;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    group_roots[k] = split_conjugate_pairs(groups[k].roots());
    root_scale = std::max(root_scale, largest_magnitude(group_roots[k]));
  }
  const double floor = kRootFloorFactor * kEps * root_scale;
  auto same = [&](auto r, auto u) {
    return std::abs(r - u) <= kSameRootTolerance * std::max(std::abs(r), std::abs(u)) + floor;
  };
  RootSet pool;
  std::vector<std::vector<std::size_t>> used_real(groups.size()), used_upper(groups.size());
  for (std::size_t k : order) {
    used_real[k] = merge_roots(pool.real, group_roots[k].real, same);
    used_upper[k] = merge_roots(pool.upper, group_roots[k].upper, same);
  }
  auto cofactor = [&](std::size_t k) {
    const RootSet rest{complement(pool.real, used_real[k]), complement(pool.upper, used_upper[k])};
    return Polynomial::FromRoots(expand(rest));
  };
  std::vector<Polynomial> cofactors(groups.size());
  for (std::size_t k = 0; k < groups.size(); ++k) cofactors[k] = cofactor(k);
  column.denominator = groups[order.front()] * cofactors[order.front()];
  for (int i = 0; i < p; ++i) {
    const int k = group_of[static_cast<std::size_t>(i)];
    if (k < 0) continue;
    column.numerators[static_cast<std::size_t>(i)] =
        numerators[static_cast<std::size_t>(i)] * cofactors[static_cast<std::size_t>(k)];
  }
  return column;
}

}  // namespace

StateSpace minimal_realization(const StateSpace& sys, double tolerance) {
  check_relative_tolerance(tolerance, "minimal_realization", "tolerance");
  const Eigen::Index n = sys.num_states();
  if (n == 0) return sys;
  Eigen::MatrixXd a = sys.a(), b = sys.b(), c = sys.c();
  const SignalScaling scaling = balance(a, b, c);

  const Eigen::Index nc = controllable_staircase(a, b, c, tolerance * std::max(a.norm(), b.norm()));
  // Observability of (A, C) is controllability of the dual (Aᵀ, Cᵀ).
  Eigen::MatrixXd at = a.topLeftCorner(nc, nc).transpose();
  Eigen::MatrixXd bt = c.leftCols(nc).transpose();
  Eigen::MatrixXd ct = b.topRows(nc).transpose();
  const Eigen::Index no =
      controllable_staircase(at, bt, ct, tolerance * std::max(at.norm(), bt.norm()));
  // A minimal system is returned as given: its coordinates and state names stay meaningful.
  if (nc == n && no == n) return sys;

  Eigen::MatrixXd a_min = at.topLeftCorner(no, no).transpose();
  Eigen::MatrixXd b_min = ct.leftCols(no).transpose() * scaling.input.cwiseInverse().asDiagonal();
  Eigen::MatrixXd c_min = scaling.output.cwiseInverse().asDiagonal() * bt.topRows(no).transpose();
  return StateSpace(std::move(a_min), std::move(b_min), std::move(c_min), sys.d(),
                    sys.input_names(), sys.output_names());
}

StateSpace to_state_space(const TransferFunction& g, double tolerance) {
  check_relative_tolerance(tolerance, "to_state_space", "tolerance");
  const int p = g.num_outputs();
  const int m = g.num_inputs();
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j < m; ++j) {
      const RationalFunction& ch = g.channel(i, j);
      if (!ch.is_proper()) {
        throw std::invalid_argument(
            "to_state_space: channel from input '" + g.input_names()[static_cast<std::size_t>(j)] +
            "' to output '" + g.output_names()[static_cast<std::size_t>(i)] +
            "' is improper (numerator degree " + std::to_string(ch.numerator.degree()) +
            " > denominator degree " + std::to_string(ch.denominator.degree()) +
            "), so it has no state-space realization");
      }
    }
  }

  std::vector<ColumnOverCommonDenominator> columns;
  Eigen::Index n = 0;
  for (int j = 0; j < m; ++j) {
    columns.push_back(column_over_common_denominator(g, j));
    n += columns.back().denominator.degree();
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, m);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(p, n);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(p, m);
  Eigen::Index offset = 0;
  for (int j = 0; j < m; ++j) {
    // Controllable companion form of column j: with x = [s^(q-1), ..., s, 1]ᵀ u / den,
    //   A = [-a1 ... -aq; I 0], b = e1, and row i of C holds the remainder of numerator i.
    const ColumnOverCommonDenominator& column = columns[static_cast<std::size_t>(j)];
    const int q = column.denominator.degree();
    for (int k = 0; k < q; ++k) {
      a(offset, offset + k) = -column.denominator.coefficient_of_power(q - 1 - k);
      if (k + 1 < q) a(offset + k + 1, offset + k) = 1.0;
    }
    if (q > 0) b(offset, j) = 1.0;
    for (int i = 0; i < p; ++i) {
      const Polynomial& num = column.numerators[static_cast<std::size_t>(i)];
      const double direct = num.coefficient_of_power(q);
      d(i, j) = direct;
      // The strictly proper remainder num - direct·den, coefficient by coefficient (the s^q
      // terms cancel exactly since den is monic).
      for (int k = 0; k < q; ++k) {
        const int power = q - 1 - k;
        c(i, offset + k) = num.coefficient_of_power(power) -
                           direct * column.denominator.coefficient_of_power(power);
      }
    }
    offset += q;
  }
  // Companion matrices span many decades (the coefficients grow like |root|^k); the realization
  // is returned balanced even when the staircase removes nothing, since every later use of it
  // (eigenvalues, frequency responses) would otherwise inherit that spread.
  balance_states(a, b, c);
  const StateSpace companion(std::move(a), std::move(b), std::move(c), std::move(d),
                             g.input_names(), g.output_names());
  return minimal_realization(companion, tolerance);
}

namespace {

// n_ij / d_ij of one SISO channel (A, b, c, d), by the rank-one determinant identity
//   c (sI - A)^-1 b = [det(sI - A + α b c) - det(sI - A)] / (α det(sI - A)).
RationalFunction channel_transfer_function(const StateSpace& channel,
                                           double cancellation_tolerance) {
  const Eigen::Index n = channel.num_states();
  const double direct = channel.d()(0, 0);
  const RationalFunction static_gain{direct == 0.0 ? Polynomial() : Polynomial::Constant(direct),
                                     Polynomial::Constant(1.0)};
  if (n == 0) return static_gain;
  // Eigen's eigensolver does not balance; a diagonal similarity leaves the channel unchanged.
  Eigen::MatrixXd a = channel.a(), b_matrix = channel.b(), c_matrix = channel.c();
  balance_states(a, b_matrix, c_matrix);
  const Eigen::VectorXd b = b_matrix.col(0);
  const Eigen::RowVectorXd c = c_matrix.row(0);
  const double b_norm = b.norm();
  const double c_norm = c.norm();
  if (b_norm == 0.0 || c_norm == 0.0) return static_gain;

  // The relative degree r is that of the first Markov parameter c A^(r-1) b above rounding,
  // which is also the leading numerator coefficient (Faddeev-LeVerrier: the s^(n-1-k)
  // coefficient of c adj(sI - A) b is c A^k b plus multiples of c A^i b, i < k). Powers of A are
  // taken normalized by ‖A‖ to stay in range.
  const double a_norm = a.norm();
  const double scale = a_norm > 0.0 ? a_norm : 1.0;
  Eigen::VectorXd v = b;
  int relative_degree = 0;
  double leading = 0.0;
  double power = 1.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double markov = c.dot(v);
    const double rounding = static_cast<double>((k + 1) * n) * kEps * c_norm * b_norm;
    if (std::abs(markov) > kMarkovSafety * rounding) {
      relative_degree = static_cast<int>(k + 1);
      leading = markov * power;
      break;
    }
    v = a * v / scale;
    power *= scale;
  }
  if (relative_degree == 0) return static_gain;

  // α makes ‖α b c‖ the size of ‖A‖, so that the two characteristic polynomials differ at the
  // scale of their own coefficients and the subtraction keeps its relative accuracy.
  const double alpha = power_of_two_ratio(b_norm * c_norm, scale);
  const std::vector<Complex> poles = eigenvalues(a, "to_transfer_function");
  const Polynomial den = Polynomial::FromRoots(poles);
  const Polynomial perturbed =
      Polynomial::FromRoots(eigenvalues(a - alpha * b * c, "to_transfer_function"));
  const Polynomial difference = perturbed - den;
  const int num_degree = static_cast<int>(n) - relative_degree;
  std::vector<double> coefficients(static_cast<std::size_t>(num_degree + 1));
  coefficients[0] = leading;
  for (int k = 1; k <= num_degree; ++k) {
    coefficients[static_cast<std::size_t>(k)] =
        difference.coefficient_of_power(num_degree - k) / alpha;
  }
  Polynomial num = Polynomial(std::move(coefficients)) + direct * den;

  RootSet zeros = split_conjugate_pairs(num.roots());
  RootSet pole_set = split_conjugate_pairs(poles);
  const double floor = kRootFloorFactor * kEps * largest_magnitude(pole_set);
  if (!cancel_common_roots(zeros, pole_set, cancellation_tolerance, floor)) {
    return RationalFunction{std::move(num), den};
  }
  return RationalFunction{Polynomial::FromRoots(expand(zeros), num.leading_coefficient()),
                          Polynomial::FromRoots(expand(pole_set))};
}

}  // namespace

TransferFunction to_transfer_function(const StateSpace& sys, double cancellation_tolerance) {
  check_relative_tolerance(cancellation_tolerance, "to_transfer_function",
                           "cancellation_tolerance");
  // Each channel is first reduced to its own minimal realization, so that the modes it does not
  // see are removed structurally (exactly, by orthogonal transformations) rather than by
  // matching computed roots; a tighter cancellation tolerance also tightens this reduction.
  const double staircase_tolerance = std::min(kChannelStaircaseTolerance, cancellation_tolerance);
  const int p = sys.num_outputs();
  const int m = sys.num_inputs();
  std::vector<std::vector<RationalFunction>> channels(static_cast<std::size_t>(p));
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j < m; ++j) {
      const StateSpace channel(sys.a(), sys.b().col(j), sys.c().row(i), sys.d().block(i, j, 1, 1));
      channels[static_cast<std::size_t>(i)].push_back(channel_transfer_function(
          minimal_realization(channel, staircase_tolerance), cancellation_tolerance));
    }
  }
  return TransferFunction(std::move(channels), sys.input_names(), sys.output_names());
}

double realization_mismatch(const TransferFunction& g, const StateSpace& ss) {
  constexpr Complex kOffAxis{0.3, 0.9};
  std::vector<Complex> points{{0.0, 1.0}};
  for (const auto& row : g.channels()) {
    for (const RationalFunction& channel : row) {
      for (const Complex& r : channel.denominator.roots()) {
        const double scale = std::abs(r);
        if (std::isfinite(scale) && scale > 0.0) points.push_back(scale * kOffAxis);
      }
    }
  }
  const HessenbergRealization realization(ss);
  double worst = 0.0;
  for (const Complex& s : points) {
    const Eigen::MatrixXcd want = g.evaluate(s);
    if (!want.allFinite()) continue;
    ResponseStatus status = ResponseStatus::kOk;
    const Eigen::MatrixXcd got = realization.evaluate(s, &status);
    if (status != ResponseStatus::kOk || !got.allFinite()) continue;
    const double size = want.norm();
    const double difference = (got - want).norm();
    if (difference == 0.0) continue;
    worst =
        std::max(worst, size > 0.0 ? difference / size : std::numeric_limits<double>::infinity());
  }
  return worst;
}

}  // namespace ambra::lti
