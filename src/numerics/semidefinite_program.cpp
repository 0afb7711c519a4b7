#include "ambra/numerics/semidefinite_program.hpp"

#include <memory>
#include <stdexcept>

extern "C" {
#include <dsdp5.h>
}

#include "ambra/numerics/argument_checks.hpp"

namespace ambra::numerics {

namespace {

void check(int info, const char* what) {
  if (info != 0) throw std::runtime_error(std::string("DSDP: ") + what + " failed");
}

// DSDP's packed symmetric storage: entry (i, j), i ≥ j, at i(i+1)/2 + j.
std::vector<double> packed(const Eigen::MatrixXd& m) {
  const Eigen::Index n = m.rows();
  std::vector<double> out(static_cast<std::size_t>(n * (n + 1) / 2));
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j <= i; ++j) {
      out[static_cast<std::size_t>(i * (i + 1) / 2 + j)] = 0.5 * (m(i, j) + m(j, i));
    }
  }
  return out;
}

std::string reason_text(DSDPTerminationReason r) {
  switch (r) {
    case DSDP_CONVERGED:
      return "converged";
    case DSDP_INFEASIBLE_START:
      return "infeasible start";
    case DSDP_SMALL_STEPS:
      return "short steps (numerical difficulties)";
    case DSDP_INDEFINITE_SCHUR_MATRIX:
      return "indefinite Schur matrix";
    case DSDP_MAX_IT:
      return "iteration limit";
    case DSDP_NUMERICAL_ERROR:
      return "numerical error";
    case DSDP_UPPERBOUND:
      return "objective bound reached";
    case DSDP_USER_TERMINATION:
      return "stopped";
    default:
      return "not finished";
  }
}

}  // namespace

void SdpOptions::validate() const {
  require_in_open(gap_tolerance, 0.0, 1.0, "sdp.gap_tolerance");
  require_count(max_iterations, 1, 100'000, "sdp.max_iterations");
}

SdpResult solve_semidefinite_program(const Eigen::VectorXd& b, const std::vector<SdpBlock>& blocks,
                                     const SdpOptions& options) {
  options.validate();
  const int m = static_cast<int>(b.size());
  if (m < 1) throw std::invalid_argument("solve_semidefinite_program: needs at least one variable");
  for (const SdpBlock& block : blocks) {
    const Eigen::Index n = block.c.rows();
    if (block.c.cols() != n || n < 1 ||
        (!block.a.empty() && block.a.size() != static_cast<std::size_t>(m))) {
      throw std::invalid_argument("solve_semidefinite_program: block sizes do not match");
    }
    for (const Eigen::MatrixXd& a : block.a) {
      if (a.size() != 0 && (a.rows() != n || a.cols() != n)) {
        throw std::invalid_argument("solve_semidefinite_program: constraint matrix size");
      }
    }
  }
  DSDP dsdp = nullptr;
  check(DSDPCreate(m, &dsdp), "DSDPCreate");
  const std::unique_ptr<std::remove_pointer_t<DSDP>, int (*)(DSDP)> owner(dsdp, DSDPDestroy);
  SDPCone cone = nullptr;
  check(DSDPCreateSDPCone(dsdp, static_cast<int>(blocks.size()), &cone), "DSDPCreateSDPCone");
  // DSDP keeps pointers to the data until it is destroyed: the arrays live here until then.
  std::vector<std::vector<double>> storage;
  storage.reserve(blocks.size() * static_cast<std::size_t>(m + 1));
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const int block = static_cast<int>(k);
    const int n = static_cast<int>(blocks[k].c.rows());
    check(SDPConeSetBlockSize(cone, block, n), "SDPConeSetBlockSize");
    storage.push_back(packed(blocks[k].c));
    check(SDPConeSetADenseVecMat(cone, block, 0, n, 1.0, storage.back().data(),
                                 static_cast<int>(storage.back().size())),
          "SDPConeSetADenseVecMat");
    for (int i = 0; i < static_cast<int>(blocks[k].a.size()); ++i) {
      const Eigen::MatrixXd& a = blocks[k].a[static_cast<std::size_t>(i)];
      if (a.size() == 0 || a.isZero(0.0)) continue;
      storage.push_back(packed(a));
      check(SDPConeSetADenseVecMat(cone, block, i + 1, n, 1.0, storage.back().data(),
                                   static_cast<int>(storage.back().size())),
            "SDPConeSetADenseVecMat");
    }
  }
  for (int i = 0; i < m; ++i) check(DSDPSetDualObjective(dsdp, i + 1, b(i)), "objective");
  check(DSDPSetGapTolerance(dsdp, options.gap_tolerance), "DSDPSetGapTolerance");
  check(DSDPSetMaxIts(dsdp, options.max_iterations), "DSDPSetMaxIts");
  check(DSDPSetup(dsdp), "DSDPSetup");
  SdpResult r;
  r.y = Eigen::VectorXd::Zero(m);
  if (DSDPSolve(dsdp) != 0) {
    r.reason = "solve failed";
    return r;
  }
  DSDPTerminationReason reason = CONTINUE_ITERATING;
  DSDPSolutionType type = DSDP_PDUNKNOWN;
  DSDPStopReason(dsdp, &reason);
  DSDPGetSolutionType(dsdp, &type);
  r.reason = reason_text(reason);
  r.unbounded = type == DSDP_UNBOUNDED;
  r.infeasible = type == DSDP_INFEASIBLE;
  r.converged = reason == DSDP_CONVERGED && type == DSDP_PDFEASIBLE;
  check(DSDPGetY(dsdp, r.y.data(), m), "DSDPGetY");
  DSDPGetDObjective(dsdp, &r.objective);
  // DSDP bounds every y_i by ±1e7 (its default) instead of diverging: a solution on that
  // bound is an unbounded objective.
  double y_lower = 0.0, y_upper = 0.0;
  DSDPGetYBounds(dsdp, &y_lower, &y_upper);
  for (int i = 0; i < m; ++i) {
    if (r.y(i) >= 0.99 * y_upper || r.y(i) <= 0.99 * y_lower) r.unbounded = true;
  }
  if (r.unbounded) {
    r.converged = false;
    r.reason = "unbounded (a variable reached DSDP's bound)";
  }
  return r;
}

}  // namespace ambra::numerics
