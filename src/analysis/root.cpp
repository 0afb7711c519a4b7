#include "ambra/analysis/root.hpp"

#include <cmath>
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

nlohmann::json json_number(double x) {
  if (std::isnan(x)) return nullptr;
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

nlohmann::json json_matrix(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(json_number(m(i, j)));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json roots_json(const std::vector<Root>& roots) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& root : roots) {
    out.push_back(
        {{"real_rad_s", json_number(root.value_rad_s.real())},
         {"imag_rad_s", json_number(root.value_rad_s.imag())},
         {"natural_frequency_rad_s", json_number(root.natural_frequency_rad_s)},
         {"natural_frequency_hz", json_number(root.natural_frequency_hz)},
         {"damping", root.damping ? json_number(*root.damping) : nlohmann::json(nullptr)}});
  }
  return out;
}

}  // namespace ambra::analysis
