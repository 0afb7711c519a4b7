#include "ambra/io/json_format.hpp"

#include <cmath>

namespace ambra::io {

nlohmann::json json_number(double x) {
  if (std::isnan(x)) return nullptr;
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

nlohmann::json json_optional(const std::optional<double>& x) {
  return x ? json_number(*x) : nlohmann::json(nullptr);
}

nlohmann::json json_numbers(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (const double v : values) out.push_back(json_number(v));
  return out;
}

nlohmann::json json_numbers(const Eigen::VectorXd& values) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < values.size(); ++i) out.push_back(json_number(values(i)));
  return out;
}

nlohmann::json json_complex(std::complex<double> z) {
  return nlohmann::json::array({json_number(z.real()), json_number(z.imag())});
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

nlohmann::json roots_json(const std::vector<analysis::Root>& roots) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& root : roots) {
    out.push_back({{"real_rad_s", json_number(root.value_rad_s.real())},
                   {"imag_rad_s", json_number(root.value_rad_s.imag())},
                   {"natural_frequency_rad_s", json_number(root.natural_frequency_rad_s)},
                   {"natural_frequency_hz", json_number(root.natural_frequency_hz)},
                   {"damping", json_optional(root.damping)}});
  }
  return out;
}

}  // namespace ambra::io
