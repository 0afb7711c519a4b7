#include "ambra/lti/frequency_response.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "ambra/lti/balancing.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/dense_eigenvalues.hpp"

namespace ambra::lti {

namespace {

using Complex = std::complex<double>;
using RowMajorComplex = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

using numerics::kEps;
// Eigenvalues from a backward-stable QR iteration are exact for a matrix within about
// n·ε·‖A‖ of A; 1e3·ε·‖A‖ is that scale with room for n up to ~1e3 states.
constexpr double kPoleDistanceFactor = 1e3 * kEps;

}  // namespace

bool FrequencyResponse::all_ok() const {
  return std::all_of(status.begin(), status.end(),
                     [](ResponseStatus s) { return s == ResponseStatus::kOk; });
}

HessenbergRealization::HessenbergRealization(const StateSpace& sys) : d_(sys.d()) {
  const Eigen::Index n = sys.num_states();
  if (n == 0) {
    h_ = Eigen::MatrixXd(0, 0);
    b_ = sys.b();
    c_ = sys.c();
    return;
  }
  // Interconnected machine loops mix states of very different scale (modal coordinates, coil
  // currents, controller states with 1e9 gains in companion form); an exact power-of-two
  // balancing of [A B; C 0] first keeps the Hessenberg solve accurate to rounding.
  Eigen::MatrixXd a = sys.a();
  Eigen::MatrixXd b = sys.b();
  Eigen::MatrixXd c = sys.c();
  balance_states_with_io(a, b, c);
  numerics::HessenbergForm hess = numerics::hessenberg_form(a);
  h_ = std::move(hess.h);
  b_ = hess.q.transpose() * b;
  c_ = c * hess.q;
  // Without eigenvalues (no iteration converged) only an exactly singular sI - H is detected.
  if (const std::optional<Eigen::VectorXcd> eigenvalues = numerics::dense_eigenvalues(h_)) {
    eigenvalues_.assign(eigenvalues->begin(), eigenvalues->end());
  }
  pole_distance_tolerance_ =
      kPoleDistanceFactor * std::max(1.0, a.cwiseAbs().colwise().sum().maxCoeff());
}

Eigen::MatrixXcd HessenbergRealization::evaluate(Complex s, ResponseStatus* status,
                                                 Eigen::MatrixXcd* derivative) const {
  const Eigen::Index n = h_.rows();
  *status = ResponseStatus::kOk;
  for (const Complex& lambda : eigenvalues_) {
    if (std::abs(s - lambda) <= pole_distance_tolerance_) {
      *status = ResponseStatus::kAtPole;
      return {};
    }
  }
  if (n == 0) {
    if (derivative != nullptr) *derivative = Eigen::MatrixXcd::Zero(d_.rows(), d_.cols());
    return d_.cast<Complex>();
  }

  // Factor sI - H = P·L·U in place by Gaussian elimination: on an upper Hessenberg matrix only
  // the subdiagonal needs eliminating, each step touching rows k and k+1, so O(n²) in all. The
  // same row operations turn B̃ into Z = L⁻¹P·B̃ (O(n·m)). Then G = (C̃·U⁻¹)·Z + D, where
  // Y = C̃·U⁻¹ is formed row by row of U: after y(:, i) is known, row i of U is subtracted from
  // the remaining columns of every output, a contiguous axpy in this row-major layout, which
  // Eigen vectorizes (a column-oriented back substitution would stride through U).
  RowMajorComplex u = (-h_).cast<Complex>();
  u.diagonal().array() += s;
  RowMajorComplex z = b_.cast<Complex>();
  // The elimination M = E_{n-2}P_{n-2}···E_0P_0 (M(sI - H) = U), kept for the derivative.
  std::vector<Complex> multipliers(derivative != nullptr ? static_cast<std::size_t>(n) : 0, 0.0);
  std::vector<char> swapped(multipliers.size(), 0);
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (std::abs(u(k + 1, k)) > std::abs(u(k, k))) {
      u.row(k).segment(k, n - k).swap(u.row(k + 1).segment(k, n - k));
      z.row(k).swap(z.row(k + 1));
      if (derivative != nullptr) swapped[static_cast<std::size_t>(k)] = 1;
    }
    if (u(k, k) == Complex(0.0)) continue;  // column already eliminated: nothing to do
    const Complex l = u(k + 1, k) / u(k, k);
    if (derivative != nullptr) multipliers[static_cast<std::size_t>(k)] = l;
    u.row(k + 1).segment(k + 1, n - k - 1) -= l * u.row(k).segment(k + 1, n - k - 1);
    u(k + 1, k) = 0.0;
    z.row(k + 1) -= l * z.row(k);
  }
  RowMajorComplex y = c_.cast<Complex>();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (u(i, i) == Complex(0.0)) {
      *status = ResponseStatus::kAtPole;
      return {};
    }
    y.col(i) /= u(i, i);
    const Eigen::Index rest = n - i - 1;
    if (rest == 0) continue;
    for (Eigen::Index q = 0; q < y.rows(); ++q) {
      y.row(q).segment(i + 1, rest) -= y(q, i) * u.row(i).segment(i + 1, rest);
    }
  }
  Eigen::MatrixXcd g = y * z;
  g += d_.cast<Complex>();
  if (!g.allFinite()) {
    *status = ResponseStatus::kAtPole;
    return {};
  }
  if (derivative != nullptr) {
    // G' = -(C̃ (sI - H)⁻¹)((sI - H)⁻¹ B̃) with (sI - H)⁻¹ = U⁻¹M: the right factor is U⁻¹Z by
    // back substitution (row i of U against the rows below it, already solved), the left one
    // Y·M, applying E_k (column k -= l_k·column k+1) and then P_k (a column swap) for
    // k = n-2, ..., 0.
    for (Eigen::Index i = n - 1; i >= 0; --i) {
      const Eigen::Index rest = n - i - 1;
      if (rest > 0) z.row(i) -= u.row(i).segment(i + 1, rest) * z.middleRows(i + 1, rest);
      z.row(i) /= u(i, i);
    }
    for (Eigen::Index k = n - 2; k >= 0; --k) {
      const auto index = static_cast<std::size_t>(k);
      y.col(k) -= multipliers[index] * y.col(k + 1);
      if (swapped[index] != 0) y.col(k).swap(y.col(k + 1));
    }
    *derivative = -(y * z);
    if (!derivative->allFinite()) {
      *status = ResponseStatus::kAtPole;
      return {};
    }
  }
  return g;
}

FrequencyResponse frequency_response(const StateSpace& sys, std::span<const double> omega_rad_s) {
  const HessenbergRealization realization(sys);
  FrequencyResponse r;
  r.omega_rad_s.assign(omega_rad_s.begin(), omega_rad_s.end());
  r.values.reserve(omega_rad_s.size());
  r.status.reserve(omega_rad_s.size());
  for (double w : omega_rad_s) {
    ResponseStatus st;
    r.values.push_back(realization.evaluate(Complex(0.0, w), &st));
    r.status.push_back(st);
  }
  return r;
}

FrequencyResponse frequency_response_dense(const StateSpace& sys,
                                           std::span<const double> omega_rad_s) {
  const Eigen::Index n = sys.num_states();
  const Eigen::MatrixXcd a = sys.a().cast<Complex>();
  const Eigen::MatrixXcd b = sys.b().cast<Complex>();
  const Eigen::MatrixXcd c = sys.c().cast<Complex>();
  const Eigen::MatrixXcd d = sys.d().cast<Complex>();
  FrequencyResponse r;
  r.omega_rad_s.assign(omega_rad_s.begin(), omega_rad_s.end());
  for (double w : omega_rad_s) {
    const Eigen::MatrixXcd m = Complex(0.0, w) * Eigen::MatrixXcd::Identity(n, n) - a;
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(m);
    Eigen::MatrixXcd g = c * lu.solve(b) + d;
    // The LU's reciprocal condition estimate tells whether jω is numerically an eigenvalue.
    const bool at_pole = n > 0 && lu.rcond() <= kPoleDistanceFactor;
    if (at_pole || !g.allFinite()) {
      r.values.emplace_back();
      r.status.push_back(ResponseStatus::kAtPole);
    } else {
      r.values.push_back(std::move(g));
      r.status.push_back(ResponseStatus::kOk);
    }
  }
  return r;
}

FrequencyResponse frequency_response(const TransferFunction& g,
                                     std::span<const double> omega_rad_s) {
  FrequencyResponse r;
  r.omega_rad_s.assign(omega_rad_s.begin(), omega_rad_s.end());
  for (double w : omega_rad_s) {
    const Complex s(0.0, w);
    Eigen::MatrixXcd value(g.num_outputs(), g.num_inputs());
    bool at_pole = false;
    for (int i = 0; i < g.num_outputs() && !at_pole; ++i) {
      for (int j = 0; j < g.num_inputs(); ++j) {
        const RationalFunction& ch = g.channel(i, j);
        const Complex den = ch.denominator.evaluate(s);
        // Horner's rounding error is bounded by ~2·deg·ε·Σ|d_k||s|^k (Higham eq. 5.3):
        // below 1e3·ε of that scale the denominator is zero to working precision.
        if (std::abs(den) <= kPoleDistanceFactor * ch.denominator.evaluation_scale(s)) {
          at_pole = true;
          break;
        }
        value(i, j) = ch.numerator.evaluate(s) / den;
      }
    }
    if (at_pole) {
      r.values.emplace_back();
      r.status.push_back(ResponseStatus::kAtPole);
    } else {
      r.values.push_back(std::move(value));
      r.status.push_back(ResponseStatus::kOk);
    }
  }
  return r;
}

}  // namespace ambra::lti
