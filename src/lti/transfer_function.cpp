#include "ambra/lti/transfer_function.hpp"

#include <limits>
#include <stdexcept>

namespace ambra::lti {

std::complex<double> RationalFunction::evaluate(std::complex<double> s) const {
  return numerator.evaluate(s) / denominator.evaluate(s);
}

int RationalFunction::relative_degree() const {
  if (numerator.is_zero()) return std::numeric_limits<int>::max();
  return denominator.degree() - numerator.degree();
}

namespace {

std::vector<std::string> names_or_default(std::vector<std::string> names, std::size_t n,
                                          const char* prefix, const char* what) {
  if (names.empty()) {
    for (std::size_t i = 0; i < n; ++i) names.push_back(prefix + std::to_string(i + 1));
  } else if (names.size() != n) {
    throw std::invalid_argument("TransferFunction: " + std::to_string(names.size()) + " " + what +
                                " names given for " + std::to_string(n) + " " + what + "s");
  }
  return names;
}

}  // namespace

TransferFunction::TransferFunction(Polynomial numerator, Polynomial denominator,
                                   std::string input_name, std::string output_name)
    : TransferFunction({{RationalFunction{std::move(numerator), std::move(denominator)}}},
                       {std::move(input_name)}, {std::move(output_name)}) {}

TransferFunction::TransferFunction(std::vector<std::vector<RationalFunction>> channels,
                                   std::vector<std::string> input_names,
                                   std::vector<std::string> output_names)
    : channels_(std::move(channels)) {
  if (channels_.empty() || channels_.front().empty()) {
    throw std::invalid_argument("TransferFunction: needs at least one output and one input");
  }
  const std::size_t m = channels_.front().size();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].size() != m) {
      throw std::invalid_argument("TransferFunction: row " + std::to_string(i + 1) + " has " +
                                  std::to_string(channels_[i].size()) + " channels, row 1 has " +
                                  std::to_string(m));
    }
    for (std::size_t j = 0; j < m; ++j) {
      if (channels_[i][j].denominator.is_zero()) {
        throw std::invalid_argument("TransferFunction: channel (" + std::to_string(i + 1) + "," +
                                    std::to_string(j + 1) + ") has a zero denominator");
      }
    }
  }
  input_names_ = names_or_default(std::move(input_names), m, "u", "input");
  output_names_ = names_or_default(std::move(output_names), channels_.size(), "y", "output");
}

int TransferFunction::num_inputs() const { return static_cast<int>(channels_.front().size()); }

bool TransferFunction::is_proper() const {
  for (const auto& row : channels_) {
    for (const auto& ch : row) {
      if (!ch.is_proper()) return false;
    }
  }
  return true;
}

Eigen::MatrixXcd TransferFunction::evaluate(std::complex<double> s) const {
  Eigen::MatrixXcd g(num_outputs(), num_inputs());
  for (int i = 0; i < num_outputs(); ++i) {
    for (int j = 0; j < num_inputs(); ++j) g(i, j) = channels_[i][j].evaluate(s);
  }
  return g;
}

}  // namespace ambra::lti
