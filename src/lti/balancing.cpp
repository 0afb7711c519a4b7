#include "ambra/lti/balancing.hpp"

#include <algorithm>
#include <cmath>

namespace ambra::lti {
namespace {

// A system without inputs or outputs has a B or C with no columns or rows, whose data pointer is
// null: taking its row or column would offset a null pointer (undefined behaviour that clang's
// UBSan reports), so the similarity transform leaves such a matrix alone.
void scale_state(Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c, Eigen::Index j,
                 double f) {
  a.col(j) *= f;
  a.row(j) /= f;
  if (c.size() > 0) c.col(j) *= f;
  if (b.size() > 0) b.row(j) /= f;
}

}  // namespace

void balance_states(Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c) {
  const Eigen::Index n = a.rows();
  for (int sweep = 0; sweep < 20; ++sweep) {
    bool changed = false;
    for (Eigen::Index j = 0; j < n; ++j) {
      // Off-diagonal norms summed directly: subtracting a(j, j)² from the full norms would
      // lose an off-diagonal part far below the diagonal, the very case balancing is for.
      const double column = std::hypot(a.col(j).head(j).norm(), a.col(j).tail(n - j - 1).norm());
      const double row = std::hypot(a.row(j).head(j).norm(), a.row(j).tail(n - j - 1).norm());
      if (!(column > 0.0) || !(row > 0.0)) continue;
      const long exponent = std::lround(0.5 * (std::log2(row) - std::log2(column)));
      const double f = std::ldexp(1.0, static_cast<int>(exponent));
      if (f == 1.0 || column * f + row / f >= 0.95 * (column + row)) continue;
      scale_state(a, b, c, j, f);
      changed = true;
    }
    if (!changed) break;
  }
}

void balance_states_with_io(Eigen::MatrixXd& a, Eigen::MatrixXd& b, Eigen::MatrixXd& c) {
  const Eigen::Index n = a.rows();
  for (int sweep = 0; sweep < 50; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double col = a.col(i).cwiseAbs().sum() - std::abs(a(i, i)) +
                         (c.size() > 0 ? c.col(i).cwiseAbs().sum() : 0.0);
      const double row = a.row(i).cwiseAbs().sum() - std::abs(a(i, i)) +
                         (b.size() > 0 ? b.row(i).cwiseAbs().sum() : 0.0);
      if (col == 0.0 || row == 0.0) continue;
      const double f = std::exp2(std::round(0.5 * std::log2(row / col)));
      if (!(col * f + row / f < 0.95 * (col + row))) continue;
      scale_state(a, b, c, i, f);
      changed = true;
    }
    if (!changed) break;
  }
}

StateSpace balance_states_with_io(const StateSpace& system) {
  Eigen::MatrixXd a = system.a(), b = system.b(), c = system.c();
  balance_states_with_io(a, b, c);
  return StateSpace(a, b, c, system.d(), system.input_names(), system.output_names(),
                    system.state_names());
}

double power_of_two_ratio(double from, double to) {
  const long exponent = std::lround(std::log2(to) - std::log2(from));
  return std::ldexp(1.0, static_cast<int>(std::clamp(exponent, -1000L, 1000L)));
}

}  // namespace ambra::lti
