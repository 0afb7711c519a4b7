#include "ambra/analysis/root.hpp"

#include <numbers>

namespace ambra::analysis {

Root make_root(std::complex<double> lambda) {
  Root root;
  root.value_rad_s = lambda;
  root.natural_frequency_rad_s = std::abs(lambda);
  root.natural_frequency_hz = root.natural_frequency_rad_s / (2.0 * std::numbers::pi);
  if (root.natural_frequency_rad_s > 0.0) {
    root.damping = -lambda.real() / root.natural_frequency_rad_s;
  }
  return root;
}

std::vector<Root> make_roots(const std::vector<std::complex<double>>& values) {
  std::vector<Root> roots;
  roots.reserve(values.size());
  for (const auto& value : values) roots.push_back(make_root(value));
  return roots;
}

}  // namespace ambra::analysis
