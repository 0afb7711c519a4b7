#pragma once

#include <Eigen/Dense>
#include <complex>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "ambra/analysis/root.hpp"

namespace ambra::io {

/// A number as every JSON document of ambra writes it (docs/output-formats.md, "Numbers that are
/// not finite"): a finite x is a JSON number, +∞ and −∞ are the strings "inf" and "-inf", and NaN
/// is null (an undefined value: the document carries a status beside it that says why). Every
/// to_json of io writes its numbers through this function, so that no document holds a NaN or
/// Infinity token and all agree.
nlohmann::json json_number(double x);

/// json_number() of the value, or null when there is none.
nlohmann::json json_optional(const std::optional<double>& x);

/// An array of json_number().
nlohmann::json json_numbers(const std::vector<double>& values);
nlohmann::json json_numbers(const Eigen::VectorXd& values);

/// A complex number as the pair [re, im] of json_number().
nlohmann::json json_complex(std::complex<double> z);

/// A matrix as an array of rows of json_number().
nlohmann::json json_matrix(const Eigen::MatrixXd& m);

/// Roots as [{real_rad_s, imag_rad_s, natural_frequency_rad_s, natural_frequency_hz, damping}]
/// (damping null for λ = 0, where it is undefined).
nlohmann::json roots_json(const std::vector<analysis::Root>& roots);

}  // namespace ambra::io
