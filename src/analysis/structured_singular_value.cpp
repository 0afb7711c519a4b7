#include "ambra/analysis/structured_singular_value.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>
#include <stdexcept>

#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/real_eigenvalue_crossings.hpp"
#include "ambra/numerics/semidefinite_program.hpp"

namespace ambra::analysis {

using cd = std::complex<double>;

namespace {

constexpr cd kJ{0.0, 1.0};

struct PlacedBlock {
  UncertaintyBlock block;
  Eigen::Index offset = 0;
  bool is_real() const { return block.kind == UncertaintyBlock::Kind::kRepeatedReal; }
  bool is_full() const { return block.kind == UncertaintyBlock::Kind::kFullComplex; }
};

std::vector<PlacedBlock> place_blocks(const BlockStructure& structure, Eigen::Index n) {
  if (structure.empty()) {
    throw std::invalid_argument("structured singular value: the block structure is empty");
  }
  std::vector<PlacedBlock> placed;
  Eigen::Index offset = 0;
  for (const UncertaintyBlock& b : structure) {
    if (b.size < 1) {
      throw std::invalid_argument(
          "structured singular value: every uncertainty block needs a size of at least 1");
    }
    placed.push_back({b, offset});
    offset += b.size;
  }
  if (offset != n) {
    throw std::invalid_argument("structured singular value: the block sizes add up to " +
                                std::to_string(offset) + " but M is " + std::to_string(n) + "×" +
                                std::to_string(n));
  }
  return placed;
}

// Hermitian r×r basis placed at (offset, offset): E_ii, E_ij + E_ji, i(E_ij − E_ji).
void append_hermitian_basis(std::vector<Eigen::MatrixXcd>& basis, Eigen::Index n,
                            Eigen::Index offset, Eigen::Index r) {
  for (Eigen::Index i = 0; i < r; ++i) {
    for (Eigen::Index j = i; j < r; ++j) {
      Eigen::MatrixXcd e = Eigen::MatrixXcd::Zero(n, n);
      e(offset + i, offset + j) = 1.0;
      e(offset + j, offset + i) = 1.0;
      basis.push_back(e);
      if (j == i) continue;
      e.setZero();
      e(offset + i, offset + j) = kJ;
      e(offset + j, offset + i) = -kJ;
      basis.push_back(e);
    }
  }
}

// D commutes with every Δ of the structure: a full Hermitian block for a repeated scalar, d·I
// for a full block. G is Hermitian on the real blocks and zero elsewhere.
std::vector<Eigen::MatrixXcd> d_scaling_basis(const std::vector<PlacedBlock>& blocks,
                                              Eigen::Index n) {
  std::vector<Eigen::MatrixXcd> basis;
  for (const PlacedBlock& b : blocks) {
    if (b.is_full()) {
      Eigen::MatrixXcd e = Eigen::MatrixXcd::Zero(n, n);
      e.block(b.offset, b.offset, b.block.size, b.block.size).setIdentity();
      basis.push_back(e);
    } else {
      append_hermitian_basis(basis, n, b.offset, b.block.size);
    }
  }
  return basis;
}

std::vector<Eigen::MatrixXcd> g_scaling_basis(const std::vector<PlacedBlock>& blocks,
                                              Eigen::Index n) {
  std::vector<Eigen::MatrixXcd> basis;
  for (const PlacedBlock& b : blocks) {
    if (b.is_real()) append_hermitian_basis(basis, n, b.offset, b.block.size);
  }
  return basis;
}

// H ⪰ 0 ⇔ [[Re H, −Im H], [Im H, Re H]] ⪰ 0: the real symmetric form DSDP takes.
Eigen::MatrixXd real_embedding(const Eigen::MatrixXcd& h) {
  const Eigen::Index n = h.rows();
  Eigen::MatrixXd out(2 * n, 2 * n);
  out << h.real(), -h.imag(), h.imag(), h.real();
  return out;
}

Eigen::MatrixXcd hermitian_part(const Eigen::MatrixXcd& h) { return 0.5 * (h + h.adjoint()); }

}  // namespace

BlockStructure complexified(const BlockStructure& structure) {
  BlockStructure out = structure;
  for (UncertaintyBlock& b : out) {
    if (b.kind == UncertaintyBlock::Kind::kRepeatedReal) {
      b.kind = UncertaintyBlock::Kind::kRepeatedComplex;
    }
  }
  return out;
}

bool has_real_blocks(const BlockStructure& structure) {
  return std::any_of(structure.begin(), structure.end(), [](const UncertaintyBlock& b) {
    return b.kind == UncertaintyBlock::Kind::kRepeatedReal;
  });
}

double certified_mu_upper_bound(const Eigen::MatrixXcd& m, const Eigen::MatrixXcd& d,
                                const Eigen::MatrixXcd& g) {
  if (d.rows() != m.rows() || d.cols() != m.cols()) return std::numeric_limits<double>::infinity();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(hermitian_part(d));
  if (es.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXd lambda = es.eigenvalues();
  // A D this close to singular gives no usable certificate (the bound would be rounding noise).
  if (!(lambda(0) > 1e-12 * std::max(1.0, lambda(lambda.size() - 1)))) {
    return std::numeric_limits<double>::infinity();
  }
  const Eigen::MatrixXcd d_inv_sqrt = es.eigenvectors() *
                                      lambda.cwiseSqrt().cwiseInverse().asDiagonal() *
                                      es.eigenvectors().adjoint();
  Eigen::MatrixXcd h = m.adjoint() * d * m;
  if (g.size() != 0) h += kJ * (g * m - m.adjoint() * g);
  const Eigen::MatrixXcd x = hermitian_part(d_inv_sqrt * h * d_inv_sqrt);
  const double top = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(x, Eigen::EigenvaluesOnly)
                         .eigenvalues()
                         .maxCoeff();
  return top > 0.0 ? std::sqrt(top) : 0.0;
}

namespace {

struct LmiCertificate {
  bool feasible = false;
  Eigen::MatrixXcd d;
  Eigen::MatrixXcd g;
};

// maximize t  s.t.  β²D − MᴴDM − j(GM − MᴴG) − tI ⪰ 0,  I ⪯ D ⪯ κI,  −κI ⪯ G ⪯ κI.
// Homogeneous in (D, G, t), so D ⪰ I only fixes the scale; t > 0 means the LMI holds strictly.
// The part of a block-local basis matrix on uncertainty block b, in the real form DSDP takes:
// 1×1 for a scalar (a 1×1 Hermitian block, or d·I of a full block), the 2r×2r embedding else.
Eigen::MatrixXd local_embedding(const Eigen::MatrixXcd& e, const PlacedBlock& b) {
  const Eigen::Index o = b.offset, r = b.block.size;
  if (r == 1 || b.is_full()) return Eigen::MatrixXd::Constant(1, 1, e(o, o).real());
  return real_embedding(e.block(o, o, r, r));
}

Eigen::Index local_size(const PlacedBlock& b) {
  return (b.block.size == 1 || b.is_full()) ? 1 : 2 * b.block.size;
}

// Which uncertainty block a block-local basis matrix lives on.
std::size_t owner_block(const Eigen::MatrixXcd& e, const std::vector<PlacedBlock>& blocks) {
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const PlacedBlock& b = blocks[k];
    if (e.block(b.offset, b.offset, b.block.size, b.block.size).cwiseAbs().maxCoeff() > 0.0) {
      return k;
    }
  }
  std::abort();  // every basis matrix is nonzero on exactly one block
}

LmiCertificate solve_scaling_lmi(const Eigen::MatrixXcd& m, double beta,
                                 const std::vector<PlacedBlock>& structure,
                                 const std::vector<Eigen::MatrixXcd>& d_basis,
                                 const std::vector<Eigen::MatrixXcd>& g_basis, double kappa,
                                 double gamma) {
  const Eigen::Index n = m.rows();
  const std::size_t nd = d_basis.size(), ng = g_basis.size();
  const std::size_t nv = nd + ng + 1;
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  // DSDP's form C − Σ y_i A_i ⪰ 0: A_i is minus the coefficient of y_i.
  numerics::SdpBlock lmi{zero, std::vector<Eigen::MatrixXd>(nv)};
  for (std::size_t i = 0; i < nd; ++i) {
    const Eigen::MatrixXcd& e = d_basis[i];
    lmi.a[i] = -real_embedding(hermitian_part(beta * beta * e - m.adjoint() * e * m));
  }
  for (std::size_t j = 0; j < ng; ++j) {
    const Eigen::MatrixXcd& f = g_basis[j];
    lmi.a[nd + j] = real_embedding(hermitian_part(kJ * (f * m - m.adjoint() * f)));
  }
  lmi.a[nv - 1] = Eigen::MatrixXd::Identity(2 * n, 2 * n);
  std::vector<numerics::SdpBlock> blocks;
  blocks.push_back(std::move(lmi));
  // The bounds are block diagonal: one small constraint per uncertainty block, so DSDP factors
  // 1×1 and 4×4 matrices instead of 2n×2n ones. I ⪯ D_k ⪯ κI; |G_k| ⪯ κI, or ⪯ γD_k if γ > 0.
  for (std::size_t k = 0; k < structure.size(); ++k) {
    const PlacedBlock& b = structure[k];
    const Eigen::Index q = local_size(b);
    const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(q, q);
    numerics::SdpBlock d_lower{-id, std::vector<Eigen::MatrixXd>(nv)};
    numerics::SdpBlock d_upper{kappa * id, std::vector<Eigen::MatrixXd>(nv)};
    const Eigen::MatrixXd g_offset =
        gamma > 0.0 ? Eigen::MatrixXd(Eigen::MatrixXd::Zero(q, q)) : Eigen::MatrixXd(kappa * id);
    numerics::SdpBlock g_upper{g_offset, std::vector<Eigen::MatrixXd>(nv)};
    numerics::SdpBlock g_lower{g_offset, std::vector<Eigen::MatrixXd>(nv)};
    for (std::size_t i = 0; i < nd; ++i) {
      if (owner_block(d_basis[i], structure) != k) continue;
      const Eigen::MatrixXd e = local_embedding(d_basis[i], b);
      d_lower.a[i] = -e;
      d_upper.a[i] = e;
      if (gamma > 0.0) {
        g_upper.a[i] = -gamma * e;
        g_lower.a[i] = -gamma * e;
      }
    }
    blocks.push_back(std::move(d_lower));
    blocks.push_back(std::move(d_upper));
    if (!b.is_real()) continue;
    for (std::size_t j = 0; j < ng; ++j) {
      if (owner_block(g_basis[j], structure) != k) continue;
      const Eigen::MatrixXd f = local_embedding(g_basis[j], b);
      g_upper.a[nd + j] = f;
      g_lower.a[nd + j] = -f;
    }
    blocks.push_back(std::move(g_upper));
    blocks.push_back(std::move(g_lower));
  }
  Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nv));
  b(b.size() - 1) = 1.0;
  const numerics::SdpResult r = numerics::solve_semidefinite_program(b, blocks);
  LmiCertificate out;
  out.d = Eigen::MatrixXcd::Zero(n, n);
  out.g = Eigen::MatrixXcd::Zero(n, n);
  for (std::size_t i = 0; i < nd; ++i) out.d += r.y(static_cast<Eigen::Index>(i)) * d_basis[i];
  for (std::size_t j = 0; j < ng; ++j) {
    out.g += r.y(static_cast<Eigen::Index>(nd + j)) * g_basis[j];
  }
  // Whatever DSDP's status, the caller re-checks (D, G) exactly; t > 0 only says it is worth it.
  out.feasible = r.y(r.y.size() - 1) > 0.0 && std::isfinite(r.y(r.y.size() - 1));
  return out;
}

// Osborne's iteration with one factor per block: D₀MD₀⁻¹ with the off-diagonal row and column
// parts of every block of equal Frobenius norm. Factors of a block without coupling stay 1.
Eigen::VectorXd balance_blocks(const Eigen::MatrixXcd& m, const std::vector<PlacedBlock>& blocks) {
  const Eigen::Index n = m.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  Eigen::MatrixXcd work = m;
  for (int sweep = 0; sweep < 60; ++sweep) {
    bool moved = false;
    for (const PlacedBlock& b : blocks) {
      const Eigen::Index o = b.offset, r = b.block.size;
      const double diag_rows = work.middleRows(o, r).middleCols(o, r).squaredNorm();
      const double rows = work.middleRows(o, r).squaredNorm() - diag_rows;
      const double cols = work.middleCols(o, r).squaredNorm() - diag_rows;
      if (!(rows > 0.0) || !(cols > 0.0)) continue;
      const double f = std::pow(cols / rows, 0.25);  // rows ×f, columns ÷f
      if (std::abs(f - 1.0) < 1e-3) continue;
      moved = true;
      work.middleRows(o, r) *= f;
      work.middleCols(o, r) /= f;
      d.segment(o, r) *= f;
    }
    if (!moved) break;
  }
  return d;
}

Eigen::MatrixXcd balanced(const Eigen::MatrixXcd& m, const Eigen::VectorXd& d) {
  return d.asDiagonal() * m * d.cwiseInverse().asDiagonal();
}

// Whether every block's D is a scalar (full blocks and 1×1 scalars): then the D-scaling bound is
// inf over x of σ̄(e^X M e^{−X}), X = diag(x_k I), a convex function of x (Sezginer, Overton,
// "The largest singular value of e^X A e^{−X} is convex on convex sets of commuting matrices",
// IEEE TAC 35(2), 1990).
bool scalar_d_structure(const std::vector<PlacedBlock>& blocks) {
  return std::all_of(blocks.begin(), blocks.end(),
                     [](const PlacedBlock& b) { return b.is_full() || b.block.size == 1; });
}

// σ̄(DMD⁻¹) and its gradient in x = log d: ∂σ̄/∂x_k = σ̄(‖u_k‖² − ‖v_k‖²) with the singular
// vectors (u, v) of σ̄ restricted to block k.
double scaled_norm(const Eigen::MatrixXcd& m, const std::vector<PlacedBlock>& blocks,
                   const Eigen::VectorXd& x, Eigen::VectorXd* gradient) {
  const Eigen::Index n = m.rows();
  Eigen::VectorXd d(n);
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    d.segment(blocks[k].offset, blocks[k].block.size)
        .setConstant(std::exp(x(static_cast<Eigen::Index>(k))));
  }
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(balanced(m, d),
                                               Eigen::ComputeThinU | Eigen::ComputeThinV);
  const double sigma = svd.singularValues()(0);
  if (gradient != nullptr) {
    gradient->resize(static_cast<Eigen::Index>(blocks.size()));
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      const PlacedBlock& b = blocks[k];
      (*gradient)(static_cast<Eigen::Index>(k)) =
          sigma * (svd.matrixU().col(0).segment(b.offset, b.block.size).squaredNorm() -
                   svd.matrixV().col(0).segment(b.offset, b.block.size).squaredNorm());
    }
  }
  return sigma;
}

// The diagonal d of the best D found by BFGS with a backtracking line search on the convex,
// nonsmooth σ̄(e^X M e^{−X}) (BFGS handles such functions well in practice: A. Lewis, M. Overton,
// "Nonsmooth optimization via quasi-Newton methods", Math. Program. 141, 2013). The caller
// certifies whatever it returns.
Eigen::VectorXd minimize_scaled_norm(const Eigen::MatrixXcd& m,
                                     const std::vector<PlacedBlock>& blocks) {
  const Eigen::Index nb = static_cast<Eigen::Index>(blocks.size());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nb), g, g_new;
  double f = scaled_norm(m, blocks, x, &g);
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(nb, nb);  // inverse Hessian estimate
  for (int it = 0; it < 100 && nb > 1; ++it) {
    Eigen::VectorXd p = -h * g;
    if (p.dot(g) >= 0.0) {
      h.setIdentity();
      p = -g;
    }
    double step = 1.0, f_new = f;
    Eigen::VectorXd x_new = x;
    for (int ls = 0; ls < 40; ++ls, step *= 0.5) {
      x_new = x + step * p;
      f_new = scaled_norm(m, blocks, x_new, &g_new);
      if (f_new <= f + 1e-4 * step * p.dot(g)) break;
    }
    if (!(f_new < f)) break;
    const Eigen::VectorXd sx = x_new - x, y = g_new - g;
    const double sy = sx.dot(y);
    if (sy > 1e-14 * sx.norm() * y.norm()) {
      const Eigen::MatrixXd i = Eigen::MatrixXd::Identity(nb, nb);
      h = (i - sx * y.transpose() / sy) * h * (i - y * sx.transpose() / sy) +
          sx * sx.transpose() / sy;
    }
    const bool small = f - f_new <= 1e-12 * f;
    x = x_new;
    f = f_new;
    g = g_new;
    if (small) break;
  }
  Eigen::VectorXd d(m.rows());
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    d.segment(blocks[k].offset, blocks[k].block.size)
        .setConstant(std::exp(x(static_cast<Eigen::Index>(k))));
  }
  return d;
}

// ---- lower bounds -----------------------------------------------------------------------------

double spectral_norm(const Eigen::MatrixXcd& a) {
  if (a.size() == 0) return 0.0;
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(a).singularValues()(0);
}

double smallest_singular_value(const Eigen::MatrixXcd& a) {
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXcd>(a).singularValues();
  return s(s.size() - 1);
}

// The dominant eigenvalue of A with its right and left eigenvectors (Ax = λx, yᴴA = λyᴴ).
struct EigenTriple {
  cd lambda;
  Eigen::VectorXcd right;
  Eigen::VectorXcd left;
};

EigenTriple dominant_eigen(const Eigen::MatrixXcd& a) {
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> right(a);
  Eigen::Index k = 0;
  right.eigenvalues().cwiseAbs().maxCoeff(&k);
  const cd lambda = right.eigenvalues()(k);
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> left(a.adjoint());
  Eigen::Index kl = 0;
  (left.eigenvalues().array() - std::conj(lambda)).abs().minCoeff(&kl);
  return {lambda, right.eigenvectors().col(k), left.eigenvectors().col(kl)};
}

// Δ's block k maximizing Re(c·aₖᴴ Δₖ xₖ) over the unit ball of its kind: the step of the
// alignment (power) iteration, which moves Δ to where the first-order gain of |λ(MΔ)| is largest.
void align_block(const PlacedBlock& b, cd c, const Eigen::VectorXcd& a, const Eigen::VectorXcd& x,
                 Eigen::MatrixXcd& delta) {
  const Eigen::Index o = b.offset, r = b.block.size;
  const Eigen::VectorXcd ak = a.segment(o, r), xk = x.segment(o, r);
  auto blk = delta.block(o, o, r, r);
  if (b.is_full()) {
    const double na = ak.norm(), nx = xk.norm();
    if (na == 0.0 || nx == 0.0) return;
    blk = std::exp(-kJ * std::arg(c)) * ak * xk.adjoint() / (na * nx);
    return;
  }
  const cd inner = c * ak.dot(xk);  // c·aₖᴴxₖ
  if (std::abs(inner) == 0.0) return;
  if (b.is_real()) {
    blk = (inner.real() >= 0.0 ? 1.0 : -1.0) * Eigen::MatrixXcd::Identity(r, r);
  } else {
    blk = std::exp(-kJ * std::arg(inner)) * Eigen::MatrixXcd::Identity(r, r);
  }
}

// Alignment iteration from Δ (every block on the unit sphere of its kind); returns the best Δ
// and |λ| seen. Real blocks are kept at ±1 here; the mixed lower bound starts from this Δ.
double align(const Eigen::MatrixXcd& m, const std::vector<PlacedBlock>& blocks,
             Eigen::MatrixXcd& delta, int iterations) {
  Eigen::MatrixXcd best = delta;
  double best_value = 0.0;
  int stalled = 0;
  for (int it = 0; it < iterations && stalled < 8; ++it) {
    const EigenTriple e = dominant_eigen(m * delta);
    const double value = std::abs(e.lambda);
    if (value > best_value * (1.0 + 1e-12)) {
      best_value = value;
      best = delta;
      stalled = 0;
    } else {
      ++stalled;
    }
    const cd yx = e.left.dot(e.right);
    if (value == 0.0 || std::abs(yx) == 0.0) break;
    const cd c = std::conj(e.lambda) / yx;
    const Eigen::VectorXcd a = m.adjoint() * e.left;
    Eigen::MatrixXcd next = delta;
    for (const PlacedBlock& b : blocks) align_block(b, c, a, e.right, next);
    if ((next - delta).norm() < 1e-13) break;
    delta = next;
  }
  delta = best;
  return best_value;
}

Eigen::MatrixXcd random_unit_delta(const std::vector<PlacedBlock>& blocks, Eigen::Index n,
                                   std::mt19937& gen) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  Eigen::MatrixXcd delta = Eigen::MatrixXcd::Zero(n, n);
  for (const PlacedBlock& b : blocks) {
    const Eigen::Index o = b.offset, r = b.block.size;
    if (b.is_real()) {
      delta.block(o, o, r, r).setIdentity();
      if (normal(gen) < 0.0) delta.block(o, o, r, r) *= -1.0;
    } else if (b.is_full()) {
      Eigen::VectorXcd u(r), v(r);
      for (Eigen::Index i = 0; i < r; ++i) {
        u(i) = cd(normal(gen), normal(gen));
        v(i) = cd(normal(gen), normal(gen));
      }
      delta.block(o, o, r, r) = u * v.adjoint() / (u.norm() * v.norm());
    } else {
      delta.block(o, o, r, r) = std::exp(kJ * phase(gen)) * Eigen::MatrixXcd::Identity(r, r);
    }
  }
  return delta;
}

// One free coordinate of Δ for the mixed lower bound: a real block's value s ∈ [−1, 1] or a
// complex block's phase s ∈ [0, 2π) (multiplying the aligned block).
struct FreeCoordinate {
  std::size_t block = 0;
  bool phase = false;
  double lo = -1.0, hi = 1.0;
};

Eigen::MatrixXcd with_coordinate(const Eigen::MatrixXcd& base, const PlacedBlock& b,
                                 const FreeCoordinate& f, double s) {
  Eigen::MatrixXcd delta = base;
  auto blk = delta.block(b.offset, b.offset, b.block.size, b.block.size);
  if (f.phase) {
    blk = std::exp(kJ * s) * base.block(b.offset, b.offset, b.block.size, b.block.size);
  } else {
    blk = s * Eigen::MatrixXcd::Identity(b.block.size, b.block.size);
  }
  return delta;
}

Eigen::VectorXcd eigenvalues_of(const Eigen::MatrixXcd& a) {
  return Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(a, false).eigenvalues();
}

// With every block of Δ(s) in its unit ball, a real eigenvalue λ of MΔ(s) gives the
// destabilizing Δ(s)/λ (real blocks stay real, σ̄ = 1/|λ|), so μ ≥ |λ|. Along the sweep of one
// free coordinate the eigenvalues are followed by nearest matching between grid points; where
// the imaginary part of one changes sign it is bisected to a real eigenvalue.
void sweep_for_real_eigenvalues(const Eigen::MatrixXcd& m, const std::vector<PlacedBlock>& blocks,
                                const Eigen::MatrixXcd& base, const FreeCoordinate& f, int points,
                                MuBounds& best) {
  const PlacedBlock& b = blocks[f.block];
  numerics::find_real_eigenvalue_crossings(
      [&](double s) { return eigenvalues_of(m * with_coordinate(base, b, f, s)); },
      [&](int k) { return f.lo + (f.hi - f.lo) * k / points; }, points,
      [&](cd p, cd q) { return std::max(std::abs(p.real()), std::abs(q.real())) <= best.lower; },
      [&](double s, double lambda) {
        if (std::abs(lambda) <= best.lower) return;
        best.lower = std::abs(lambda);
        best.perturbation = with_coordinate(base, b, f, s) / lambda;
      });
}

void complex_lower_bound(const Eigen::MatrixXcd& m, const std::vector<PlacedBlock>& blocks,
                         const MuOptions& options, MuBounds& out) {
  const Eigen::Index n = m.rows();
  std::mt19937 gen(20260613);
  for (int start = 0; start <= options.lower_starts; ++start) {
    // The identity first: every block of it is in its unit ball with σ̄ = 1.
    Eigen::MatrixXcd delta = start == 0 ? Eigen::MatrixXcd(Eigen::MatrixXcd::Identity(n, n))
                                        : random_unit_delta(blocks, n, gen);
    const double value = align(m, blocks, delta, options.lower_iterations);
    if (value <= out.lower) continue;
    const cd lambda = dominant_eigen(m * delta).lambda;
    out.lower = std::abs(lambda);
    out.perturbation = delta / lambda;  // every block is complex here
  }
}

void mixed_lower_bound(const Eigen::MatrixXcd& m, const std::vector<PlacedBlock>& blocks,
                       const MuOptions& options, MuBounds& out) {
  const Eigen::Index n = m.rows();
  std::vector<std::size_t> real_blocks;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    if (blocks[k].is_real()) real_blocks.push_back(k);
  }
  // Starting directions: the alignment iteration's Δ (real blocks at the sign it prefers) from
  // several starts, the rounded complex alignment, and for up to six real blocks every sign
  // pattern up to an overall sign (−Δ only negates the eigenvalues), one coordinate swept.
  std::mt19937 gen(20260613);
  std::vector<Eigen::MatrixXcd> bases;
  for (int start = 0; start <= options.lower_starts; ++start) {
    Eigen::MatrixXcd delta = random_unit_delta(blocks, n, gen);
    align(m, blocks, delta, options.lower_iterations);
    bases.push_back(delta);
  }
  {
    // The complex alignment of the complexified structure, its real blocks rounded to the sign
    // of their real part: where the worst complex Δ is nearly real (low frequencies of an AMB
    // loop), this starts the sweep next to the real worst case.
    std::vector<PlacedBlock> relaxed = blocks;
    for (PlacedBlock& b : relaxed) {
      if (b.is_real()) b.block.kind = UncertaintyBlock::Kind::kRepeatedComplex;
    }
    for (int start = 0; start <= std::min(options.lower_starts, 2); ++start) {
      Eigen::MatrixXcd delta = start == 0 ? Eigen::MatrixXcd(Eigen::MatrixXcd::Identity(n, n))
                                          : random_unit_delta(relaxed, n, gen);
      align(m, relaxed, delta, options.lower_iterations);
      for (const PlacedBlock& b : blocks) {
        if (!b.is_real()) continue;
        const double sign = delta(b.offset, b.offset).real() >= 0.0 ? 1.0 : -1.0;
        delta.block(b.offset, b.offset, b.block.size, b.block.size) =
            sign * Eigen::MatrixXcd::Identity(b.block.size, b.block.size);
      }
      bases.push_back(delta);
    }
  }
  const std::size_t p = real_blocks.size();
  if (p <= 6) {
    const Eigen::MatrixXcd aligned = bases.front();
    for (unsigned pattern = 0; pattern < (1u << (p > 0 ? p - 1 : 0)); ++pattern) {
      Eigen::MatrixXcd delta = aligned;
      for (std::size_t i = 0; i < p; ++i) {
        const PlacedBlock& b = blocks[real_blocks[i]];
        const double sign = (i > 0 && ((pattern >> (i - 1)) & 1u)) ? -1.0 : 1.0;
        delta.block(b.offset, b.offset, b.block.size, b.block.size) =
            sign * Eigen::MatrixXcd::Identity(b.block.size, b.block.size);
      }
      bases.push_back(delta);
    }
  }
  for (const Eigen::MatrixXcd& base : bases) {
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      FreeCoordinate f;
      f.block = k;
      if (!blocks[k].is_real()) {
        f.phase = true;
        f.lo = 0.0;
        f.hi = 2.0 * std::numbers::pi;
      }
      sweep_for_real_eigenvalues(m, blocks, base, f, options.sweep_points, out);
    }
  }
}

}  // namespace

void MuOptions::validate() const {
  if (!(relative_tolerance >= 1e-12 && relative_tolerance < 1.0)) {
    numerics::reject_argument("mu.relative_tolerance", relative_tolerance, "must be in [1e-12, 1)");
  }
  if (!(std::isfinite(scaling_bound) && scaling_bound > 1.0)) {
    numerics::reject_argument("mu.scaling_bound", scaling_bound, "must be finite and > 1");
  }
  numerics::require_non_negative(real_scaling_ratio, "mu.real_scaling_ratio");
  numerics::require_count(lower_iterations, 0, 100'000, "mu.lower_iterations");
  numerics::require_count(lower_starts, 0, 100'000, "mu.lower_starts");
  numerics::require_count(sweep_points, 1, 100'000, "mu.sweep_points");
  numerics::require_count(max_lmi_solves, 1, 100'000, "mu.max_lmi_solves");
}

MuBounds structured_singular_value(const Eigen::MatrixXcd& m_in, const BlockStructure& structure,
                                   const MuOptions& options) {
  options.validate();
  if (m_in.rows() != m_in.cols()) {
    throw std::invalid_argument("structured singular value: M must be square, it is " +
                                std::to_string(m_in.rows()) + "×" + std::to_string(m_in.cols()));
  }
  if (!m_in.allFinite()) {
    throw std::invalid_argument("structured singular value: M has a non-finite entry");
  }
  const Eigen::Index n = m_in.rows();
  const std::vector<PlacedBlock> blocks = place_blocks(structure, n);
  const bool mixed = has_real_blocks(structure);
  MuBounds out;
  out.balance = balance_blocks(m_in, blocks);
  // Everything below works on the balanced M̃ = D₀MD₀⁻¹: same μ, same Δ (D₀ commutes with it).
  const Eigen::MatrixXcd m = balanced(m_in, out.balance);
  out.d_scaling = Eigen::MatrixXcd::Identity(n, n);
  out.g_scaling = Eigen::MatrixXcd::Zero(n, n);
  const double norm = spectral_norm(m);
  out.upper = norm;  // D = I, G = 0
  if (norm == 0.0) return out;
  // μ(M̃) = ‖M̃‖·μ(M̃/‖M̃‖): the LMI is solved for the normalized matrix, whose bound is ≤ 1.
  const Eigen::MatrixXcd mn = m / norm;

  if (!options.compute_lower) {
  } else if (mixed) {
    mixed_lower_bound(m, blocks, options, out);
  } else {
    complex_lower_bound(m, blocks, options, out);
  }
  if (out.perturbation.size() != 0) {
    out.singularity =
        smallest_singular_value(Eigen::MatrixXcd::Identity(n, n) - m_in * out.perturbation);
  }

  const std::vector<Eigen::MatrixXcd> d_basis = d_scaling_basis(blocks, n);
  const std::vector<Eigen::MatrixXcd> g_basis =
      mixed ? g_scaling_basis(blocks, n) : std::vector<Eigen::MatrixXcd>{};
  double hi = 1.0;               // certified, normalized
  double lo = out.lower / norm;  // μ ≥ lo, so no β below it can be certified
  bool probe_top = false;
  if (!mixed && scalar_d_structure(blocks)) {
    // inf over diagonal D of σ̄(DMD⁻¹) directly (convex in log d), then one LMI just below it
    // shows whether the bisection has anything left to find.
    const Eigen::VectorXd d = minimize_scaled_norm(mn, blocks);
    const Eigen::MatrixXcd dd = d.cwiseAbs2().cast<cd>().asDiagonal();  // D of the LMI is d²
    const double certified = certified_mu_upper_bound(mn, dd, Eigen::MatrixXcd());
    if (certified < hi) {
      hi = certified;
      out.d_scaling = dd;
      probe_top = true;
    }
  }
  while ((hi - lo) > options.relative_tolerance * hi && out.lmi_solves < options.max_lmi_solves) {
    const double beta = probe_top ? hi * (1.0 - 0.5 * options.relative_tolerance) : 0.5 * (lo + hi);
    probe_top = false;
    const LmiCertificate c = solve_scaling_lmi(mn, beta, blocks, d_basis, g_basis,
                                               options.scaling_bound, options.real_scaling_ratio);
    ++out.lmi_solves;
    const double certified = c.feasible ? certified_mu_upper_bound(mn, c.d, c.g) : hi;
    if (certified < hi) {
      hi = certified;
      out.d_scaling = c.d;
      out.g_scaling = c.g * norm;  // ×‖M̃‖²: the LMI in M̃ = ‖M̃‖·M̂ holds with ‖M̃‖·G
      lo = std::min(lo, hi);
      if (certified > beta) lo = std::max(lo, beta);  // feasible at β only up to rounding
    } else {
      lo = beta;
    }
  }
  // The certificate in M̃'s own scale, so that it reproduces the reported bound exactly.
  out.upper = std::max(hi * norm, certified_mu_upper_bound(m, out.d_scaling, out.g_scaling));
  out.bisection_floor = lo * norm;
  out.status = (hi - lo) > options.relative_tolerance * hi ? MuBounds::Status::kSolveLimit
                                                           : MuBounds::Status::kConverged;
  return out;
}

}  // namespace ambra::analysis

namespace ambra::analysis {

MuCertificate certify_mu_below(const Eigen::MatrixXcd& m_in, const BlockStructure& structure,
                               double beta, const MuCertificate* hint, const MuOptions& options) {
  options.validate();
  if (m_in.rows() != m_in.cols() || !m_in.allFinite()) {
    throw std::invalid_argument("certify_mu_below: M must be square and finite");
  }
  const Eigen::Index n = m_in.rows();
  const std::vector<PlacedBlock> blocks = place_blocks(structure, n);
  if (hint != nullptr && hint->certified && hint->balance.size() == n &&
      certified_mu_upper_bound(balanced(m_in, hint->balance), hint->d_scaling, hint->g_scaling) <
          beta) {
    return *hint;
  }
  MuCertificate out;
  out.balance = balance_blocks(m_in, blocks);
  const Eigen::MatrixXcd m = balanced(m_in, out.balance);
  const double norm = spectral_norm(m);
  out.d_scaling = Eigen::MatrixXcd::Identity(n, n);
  out.g_scaling = Eigen::MatrixXcd::Zero(n, n);
  if (norm < beta) {
    out.certified = true;
    return out;
  }
  const bool mixed = has_real_blocks(structure);
  if (!mixed && scalar_d_structure(blocks)) {
    const Eigen::VectorXd d = minimize_scaled_norm(m, blocks);
    const Eigen::MatrixXcd dd = d.cwiseAbs2().cast<cd>().asDiagonal();
    if (certified_mu_upper_bound(m, dd, Eigen::MatrixXcd()) < beta) {
      out.d_scaling = dd;
      out.certified = true;
      return out;
    }
  }
  const LmiCertificate c =
      solve_scaling_lmi(m / norm, beta / norm, blocks, d_scaling_basis(blocks, n),
                        mixed ? g_scaling_basis(blocks, n) : std::vector<Eigen::MatrixXcd>{},
                        options.scaling_bound, options.real_scaling_ratio);
  if (!c.feasible) return out;
  out.d_scaling = c.d;
  out.g_scaling = c.g * norm;
  out.certified = certified_mu_upper_bound(m, out.d_scaling, out.g_scaling) < beta;
  return out;
}

}  // namespace ambra::analysis

namespace ambra::analysis {

double mu_upper_bound_with(const Eigen::MatrixXcd& m, const MuCertificate& c) {
  if (c.balance.size() != m.rows() || c.d_scaling.rows() != m.rows()) {
    return std::numeric_limits<double>::infinity();
  }
  return certified_mu_upper_bound(balanced(m, c.balance), c.d_scaling, c.g_scaling);
}

MuCertificate balanced_norm_certificate(const Eigen::MatrixXcd& m,
                                        const BlockStructure& structure) {
  const Eigen::Index n = m.rows();
  MuCertificate c;
  c.balance = balance_blocks(m, place_blocks(structure, n));
  c.d_scaling = Eigen::MatrixXcd::Identity(n, n);
  c.g_scaling = Eigen::MatrixXcd::Zero(n, n);
  c.certified = true;
  return c;
}

}  // namespace ambra::analysis
