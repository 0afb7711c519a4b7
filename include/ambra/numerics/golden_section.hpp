#pragma once

// Golden-section search, shared by the gain sets (minimum over the circle) and the
// generalized Nyquist diagram (minimum over the D-scaling and between grid angles).

#include <limits>

namespace ambra::numerics {

struct GoldenMinimum {
  double argument = 0.0;
  double value = std::numeric_limits<double>::infinity();
};

// The minimum of f on [lo, hi] by golden section: exact (to the final bracket) for a
// quasiconvex f. Steps until the bracket is at most tol wide or max_steps were taken, or as
// soon as a value below `enough` is seen. Returns the smallest value seen, an attained value of f
// whatever its shape (so a caller that needs only an upper bound of the minimum is safe).
template <class F>
GoldenMinimum golden_section_minimum(const F& f, double lo, double hi, double tol, int max_steps,
                                     double enough = -std::numeric_limits<double>::infinity()) {
  constexpr double kInverseGolden = 0.6180339887498949;  // (√5 − 1)/2
  double x1 = hi - kInverseGolden * (hi - lo), x2 = lo + kInverseGolden * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  GoldenMinimum best;
  auto keep = [&](double x, double v) {
    if (v < best.value) best = {x, v};
  };
  keep(x1, f1);
  keep(x2, f2);
  for (int step = 0; step < max_steps && hi - lo > tol && best.value >= enough; ++step) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kInverseGolden * (hi - lo);
      f1 = f(x1);
      keep(x1, f1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kInverseGolden * (hi - lo);
      f2 = f(x2);
      keep(x2, f2);
    }
  }
  return best;
}

}  // namespace ambra::numerics
