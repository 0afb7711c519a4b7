#include "ambra/analysis/supported_rotor.hpp"

#include <Spectra/GenEigsRealShiftSolver.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "ambra/lti/poles_zeros.hpp"
#include "ambra/numerics/check.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/dense_eigenvalues.hpp"

namespace ambra::analysis {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Sparse = Eigen::SparseMatrix<double>;
using cd = std::complex<double>;

struct SupportedRotorSecondOrderSystem {
  Sparse mass, stiffness, damping;  // damping: the supports' and, block by block, the shaft's
  const MatrixXd* shaft_damping = nullptr;  // one plane's dense C (null: undamped shaft)
  Eigen::SparseLU<Sparse> lu;               // of stiffness
};

namespace {

// Arnoldi's tolerance on the Ritz values (Spectra's default): the poles are accurate to about
// this, relative, which the verdict's band (1e-8 |λ|) leaves a hundredfold above.
constexpr double kArnoldiTolerance = 1e-10;
constexpr double kBandRelative = 1e-8;
// s = 0 is taken as a pole when the supports' stiffness on the rigid-body modes, Φ_rᵀK_sΦ_r
// [rad²/s²], has a singular value below this fraction of the largest free-free ω²: the
// condition number of the supported stiffness would exceed 1e12, and its LU would carry
// no digits the poles could use.
constexpr double kRegularStiffness = 1e-12;

Sparse sparse_of(const MatrixXd& dense) { return dense.sparseView(0.0, 0.0); }

// (A − 0·I)⁻¹ for the state matrix A = [0 I; −M⁻¹K −M⁻¹C] of M q̈ + C q̇ + K q = 0, state [q; q̇]:
// A [u; v] = [a; b] gives v = a and K u = −(M b + C a), one solve with K's LU per product.
class ShiftInvertOperator {
 public:
  using Scalar = double;

  ShiftInvertOperator(const SupportedRotorSecondOrderSystem& s, const Sparse* gyroscopic,
                      double speed_rad_s)
      : s_(s), gyroscopic_(gyroscopic), speed_(speed_rad_s) {}

  Eigen::Index rows() const { return 2 * s_.mass.rows(); }
  Eigen::Index cols() const { return rows(); }
  void set_shift(double sigma) { AMBRA_DEMAND(sigma == 0.0); }

  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Index n = s_.mass.rows();
    const Eigen::Map<const VectorXd> a(x_in, n), b(x_in + n, n);
    VectorXd rhs = s_.mass * b + s_.damping * a;
    if (gyroscopic_ != nullptr) rhs += speed_ * (*gyroscopic_ * a);
    if (s_.shaft_damping != nullptr) {
      const Eigen::Index plane = s_.shaft_damping->rows();
      for (Eigen::Index offset = 0; offset < n; offset += plane) {
        rhs.segment(offset, plane) += *s_.shaft_damping * a.segment(offset, plane);
      }
    }
    Eigen::Map<VectorXd>(y_out, n) = -s_.lu.solve(rhs);
    Eigen::Map<VectorXd>(y_out + n, n) = a;
  }

 private:
  const SupportedRotorSecondOrderSystem& s_;
  const Sparse* gyroscopic_;
  double speed_;
};

// The eigenvalues nearest to 0 of one second-order system with the displacement part of their
// eigenvectors, enough of them to pass |λ| = limit; none when Arnoldi does not get there.
struct NearestPoles {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd shapes;
};

std::optional<NearestPoles> nearest_poles(const SupportedRotorSecondOrderSystem& s,
                                          const Sparse* gyroscopic, double speed_rad_s,
                                          double limit_rad_s, Eigen::Index first_guess) {
  ShiftInvertOperator op(s, gyroscopic, speed_rad_s);
  const Eigen::Index size = op.rows();
  for (Eigen::Index nev = first_guess; 2 * nev + 1 <= size; nev *= 2) {
    Spectra::GenEigsRealShiftSolver<ShiftInvertOperator> solver(op, nev, 2 * nev + 1, 0.0);
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, 1000, kArnoldiTolerance,
                   Spectra::SortRule::SmallestMagn);
    // Not converged (a cluster the restarts cannot separate with this subspace) or not far
    // enough: a subspace twice as large.
    if (solver.info() != Spectra::CompInfo::Successful) continue;
    const Eigen::VectorXcd values = solver.eigenvalues();
    if (values.size() == 0 || !values.allFinite()) return std::nullopt;
    if (values.cwiseAbs().maxCoeff() > limit_rad_s) {
      return NearestPoles{values, solver.eigenvectors().topRows(s.mass.rows())};
    }
  }
  return std::nullopt;
}

}  // namespace

SupportedRotorEigenproblem::SupportedRotorEigenproblem(
    const models::FiniteElementRotor& rotor, const models::FreeFreeModes& modes,
    const models::ModalReductionOptions& reduction)
    : plane_dofs_(rotor.num_dofs()), has_supports_(!rotor.supports.empty()) {
  AMBRA_DEMAND(modes.shapes.rows() == rotor.num_dofs() && modes.shapes.cols() == rotor.num_dofs());
  const Eigen::Index n = rotor.num_dofs();
  const models::ModalRotor all = models::reduce_to_modal_rotor(
      rotor, modes, models::keep_every_mode(reduction, static_cast<int>(n) - 2));
  mode_names_ = all.mode_names;
  mass_times_modes_ = rotor.mass * modes.shapes;
  free_free_rad_s_ = modes.frequencies_rad_s;
  const MatrixXd shaft_damping = models::physical_damping(rotor, modes, all);

  const models::SupportedRotorMatrices two_planes = models::supported_rotor_matrices(rotor);
  const MatrixXd& support_k = two_planes.support_stiffness;
  const MatrixXd& support_c = two_planes.support_damping;
  dense_mass_ = two_planes.mass;
  dense_stiffness_ = two_planes.stiffness + support_k;
  dense_damping_ = support_c;
  dense_damping_.topLeftCorner(n, n) += shaft_damping;
  dense_damping_.bottomRightCorner(n, n) += shaft_damping;
  polar_ = sparse_of(two_planes.gyroscopic);

  for (const models::PassiveSupport& p : rotor.supports) {
    if (p.k_xy != 0.0 || p.k_yx != 0.0 || p.c_xy != 0.0 || p.c_yx != 0.0) cross_coupled_ = true;
  }
  identical_planes_ = !cross_coupled_ &&
                      support_k.topLeftCorner(n, n) == support_k.bottomRightCorner(n, n) &&
                      support_c.topLeftCorner(n, n) == support_c.bottomRightCorner(n, n);

  // Whether the supports hold both rigid-body modes in both planes (module comment above).
  MatrixXd rigid = MatrixXd::Zero(2 * n, 4);
  rigid.block(0, 0, n, 2) = modes.shapes.leftCols(2);
  rigid.block(n, 2, n, 2) = modes.shapes.leftCols(2);
  const MatrixXd on_rigid = rigid.transpose() * support_k * rigid;
  const Eigen::VectorXd sv = Eigen::JacobiSVD<MatrixXd>(on_rigid).singularValues();
  const double top = modes.frequencies_rad_s.maxCoeff();
  if (!(sv(3) > kRegularStiffness * top * top)) return;

  const bool shaft_damped = shaft_damping.cwiseAbs().maxCoeff() > 0.0;
  auto system = [&](const MatrixXd& m, const MatrixXd& k, const MatrixXd& c) {
    auto s = std::make_unique<SupportedRotorSecondOrderSystem>();
    s->mass = sparse_of(m);
    s->stiffness = sparse_of(k);
    s->damping = sparse_of(c);
    s->mass.makeCompressed();
    s->stiffness.makeCompressed();
    s->lu.compute(s->stiffness);
    if (s->lu.info() != Eigen::Success) s.reset();
    return s;
  };
  // The shaft's damping enters each system block by block, through shaft_damping_ below.
  coupled_ = system(dense_mass_, dense_stiffness_, support_c);
  if (!cross_coupled_) {
    plane_x_ =
        system(rotor.mass, dense_stiffness_.topLeftCorner(n, n), support_c.topLeftCorner(n, n));
    plane_y_ = system(rotor.mass, dense_stiffness_.bottomRightCorner(n, n),
                      support_c.bottomRightCorner(n, n));
    if (plane_x_ == nullptr || plane_y_ == nullptr) coupled_.reset();
  }
  if (shaft_damped) {
    shaft_damping_ = shaft_damping;
    for (SupportedRotorSecondOrderSystem* s : {coupled_.get(), plane_x_.get(), plane_y_.get()}) {
      if (s != nullptr) s->shaft_damping = &shaft_damping_;
    }
  }
}

SupportedRotorEigenproblem::~SupportedRotorEigenproblem() = default;

std::vector<ModalPole> SupportedRotorEigenproblem::label(const Eigen::VectorXcd& values,
                                                         const Eigen::MatrixXcd& shapes,
                                                         double max_frequency_rad_s) const {
  const Eigen::Index n = plane_dofs_;
  std::vector<ModalPole> out;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const cd lambda = values(i);
    if (std::abs(lambda) > max_frequency_rad_s) continue;
    // As closed_loop_modal_poles: a real pole's imaginary part is rounding; an oscillatory
    // pole's lower half is its conjugate's row.
    const bool oscillatory = std::abs(lambda.imag()) > 1e-8 * std::abs(lambda);
    if (oscillatory && lambda.imag() < 0.0) continue;
    ModalPole pole;
    pole.root = make_root(oscillatory ? lambda : cd(lambda.real(), 0.0));
    const Eigen::VectorXcd eta_x = mass_times_modes_.transpose() * shapes.col(i).head(n);
    const Eigen::VectorXcd eta_y = mass_times_modes_.transpose() * shapes.col(i).tail(n);
    Eigen::Index k = 0;
    (eta_x.cwiseAbs2() + eta_y.cwiseAbs2()).maxCoeff(&k);
    pole.mode = static_cast<int>(k);
    pole.mode_name = mode_names_[static_cast<std::size_t>(k)];
    if (oscillatory) label_whirl(pole, eta_x(k), eta_y(k), values, i);
    out.push_back(pole);
  }
  std::sort(out.begin(), out.end(), [](const ModalPole& a, const ModalPole& b) {
    return a.root.natural_frequency_rad_s < b.root.natural_frequency_rad_s;
  });
  return out;
}

std::optional<std::vector<ModalPole>> SupportedRotorEigenproblem::shift_invert_poles(
    double speed_rad_s, double max_frequency_hz, double& band) const {
  const double limit = numerics::kTwoPi * max_frequency_hz;
  // Each free-free mode below 1.5 times the limit gives one conjugate pair per plane (the
  // supports stiffen, the gyroscopic split lowers the backward whirl), and two more modes for
  // the first pole beyond the limit; nearest_poles doubles the count until it passes it.
  const Eigen::Index modes_below = (free_free_rad_s_.array() <= 1.5 * limit).count() + 2;
  const Eigen::Index n = plane_dofs_;
  std::optional<NearestPoles> found;
  if (speed_rad_s == 0.0 && !cross_coupled_) {
    const std::optional<NearestPoles> x =
        nearest_poles(*plane_x_, nullptr, 0.0, limit, 2 * modes_below);
    if (!x) return std::nullopt;
    const std::optional<NearestPoles> y =
        identical_planes_ ? x : nearest_poles(*plane_y_, nullptr, 0.0, limit, 2 * modes_below);
    if (!y) return std::nullopt;
    NearestPoles both;
    both.values.resize(x->values.size() + y->values.size());
    both.values << x->values, y->values;
    both.shapes = Eigen::MatrixXcd::Zero(2 * n, both.values.size());
    both.shapes.topLeftCorner(n, x->values.size()) = x->shapes;
    both.shapes.bottomRightCorner(n, y->values.size()) = y->shapes;
    found = std::move(both);
  } else {
    found = nearest_poles(*coupled_, &polar_, speed_rad_s, limit, 4 * modes_below);
  }
  if (!found) return std::nullopt;
  band = kBandRelative * found->values.cwiseAbs().maxCoeff();
  return label(found->values, found->shapes, limit);
}

std::vector<ModalPole> SupportedRotorEigenproblem::dense_poles(double speed_rad_s,
                                                               double& band) const {
  const Eigen::Index n = 2 * plane_dofs_;
  const Eigen::LLT<MatrixXd> mass(dense_mass_);
  MatrixXd a = MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -mass.solve(dense_stiffness_);
  a.bottomRightCorner(n, n) = -mass.solve(dense_damping_ + speed_rad_s * MatrixXd(polar_));
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
  if (const auto d = numerics::dense_eigen_decomposition(a)) {
    values = d->values;
    vectors = d->vectors;
  } else {
    const Eigen::EigenSolver<MatrixXd> eig(a);
    if (eig.info() != Eigen::Success) {
      throw std::runtime_error(
          "the poles of the rotor on its supports: neither LAPACK's nor "
          "Eigen's eigenvalue iteration converged");
    }
    values = eig.eigenvalues();
    vectors = eig.eigenvectors();
  }
  band = std::max(lti::imaginary_axis_band(a), kBandRelative * values.cwiseAbs().maxCoeff());
  return label(values, vectors.topRows(n), std::numeric_limits<double>::infinity());
}

std::vector<ModalPole> SupportedRotorEigenproblem::poles(double speed_rad_s,
                                                         double max_frequency_hz, double& band,
                                                         SupportedRotorMethod& method) const {
  if (coupled_ != nullptr) {
    if (std::optional<std::vector<ModalPole>> p =
            shift_invert_poles(speed_rad_s, max_frequency_hz, band)) {
      method = SupportedRotorMethod::kShiftInvert;
      return std::move(*p);
    }
  }
  method = SupportedRotorMethod::kDense;
  return dense_poles(speed_rad_s, band);
}

CampbellResult sweep_supported_rotor_campbell(const SupportedRotorEigenproblem& problem,
                                              const CampbellOptions& options,
                                              const std::string& name, int* dense_points) {
  options.validate();
  if (!problem.has_supports()) {
    throw std::invalid_argument(
        "the rotor has no [[rotor.supports]]: the Campbell diagram of the rotor on its own "
        "supports needs at least one (the machine's Campbell diagram with its AMBs is "
        "`ambra campbell`)");
  }
  if (!(options.max_speed_rad_s > 0.0)) {
    throw std::invalid_argument("campbell.max_speed_rad_s: the top speed must be > 0");
  }
  CampbellResult result;
  result.machine = name;
  if (dense_points != nullptr) *dense_points = 0;
  for (int i = 0; i < options.speeds; ++i) {
    const double speed = options.max_speed_rad_s * i / (options.speeds - 1);
    double band = 0.0;
    SupportedRotorMethod method = SupportedRotorMethod::kShiftInvert;
    const std::vector<ModalPole> p = problem.poles(speed, options.max_frequency_hz, band, method);
    if (method == SupportedRotorMethod::kDense && dense_points != nullptr) ++*dense_points;
    append_campbell_point(result, speed, p, band, options.max_frequency_hz);
  }
  return result;
}

}  // namespace ambra::analysis
