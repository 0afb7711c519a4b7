#include "ambra/lti/model_reduction.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "ambra/numerics/slicot.hpp"

namespace ambra::lti {

BalancedTruncation balanced_truncation(const StateSpace& sys, int order) {
  const int n = sys.num_states(), m = sys.num_inputs(), p = sys.num_outputs();
  if (order < 0 || order > n) {
    throw std::invalid_argument("balanced_truncation: order " + std::to_string(order) +
                                " must be in [0, " + std::to_string(n) + "]");
  }
  BalancedTruncation r;
  if (n == 0 || m == 0 || p == 0) {
    r.reduced = sys;
    return r;
  }
  Eigen::MatrixXd a = sys.a(), b = sys.b(), c = sys.c();
  int nr = order, ns = 0, iwarn = 0, info = 0;
  const double alpha = 0.0, tol = 0.0;
  std::vector<double> hsv(static_cast<std::size_t>(n));
  // AB09MD's minimum workspace, doubled for blocked LAPACK calls.
  const int ldwork = 2 * std::max(1, n * (2 * n + std::max({n, m, p}) + 5) + n * (n + 1) / 2);
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<int> iwork(static_cast<std::size_t>(n) + 1);
  const int lda = std::max(1, n), ldc = std::max(1, p);
  ab09md_("C", "B", "S", "F", &n, &m, &p, &nr, &alpha, a.data(), &lda, b.data(), &lda, c.data(),
          &ldc, &ns, hsv.data(), &tol, iwork.data(), dwork.data(), &ldwork, &iwarn, &info, 1, 1, 1,
          1);
  if (info < 0) std::abort();  // an argument ambra built is wrong: a broken invariant
  if (info > 0) {
    throw std::invalid_argument(
        info == 2 ? "balanced_truncation: the stable and unstable parts cannot be separated "
                    "(eigenvalues too close to the imaginary axis)"
                  : "balanced_truncation: AB09MD failed (info " + std::to_string(info) + ")");
  }
  r.unstable_states = n - ns;
  r.hankel_singular_values.assign(hsv.begin(), hsv.begin() + ns);
  const int kept_stable = nr - r.unstable_states;
  for (int i = kept_stable; i < ns; ++i)
    r.error_upper_bound += 2.0 * hsv[static_cast<std::size_t>(i)];
  r.error_lower_bound = kept_stable < ns ? hsv[static_cast<std::size_t>(kept_stable)] : 0.0;
  r.reduced = StateSpace(a.topLeftCorner(nr, nr), b.topRows(nr), c.leftCols(nr), sys.d(),
                         sys.input_names(), sys.output_names());
  return r;
}

}  // namespace ambra::lti
