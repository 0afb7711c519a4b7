#include "ambra/lti/state_space.hpp"

#include <sstream>
#include <stdexcept>

namespace ambra::lti {

namespace {

std::vector<std::string> default_names(const char* prefix, Eigen::Index n) {
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) names.push_back(prefix + std::to_string(i + 1));
  return names;
}

std::string shape(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

void check_names(std::vector<std::string>& names, Eigen::Index expected, const char* prefix,
                 const char* what) {
  if (names.empty()) {
    names = default_names(prefix, expected);
    return;
  }
  if (static_cast<Eigen::Index>(names.size()) != expected) {
    throw std::invalid_argument(std::string("StateSpace: ") + std::to_string(names.size()) + " " +
                                what + " names given for " + std::to_string(expected) + " " + what +
                                "s");
  }
}

int find_name(const std::vector<std::string>& names, const std::string& name, const char* what) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  std::ostringstream msg;
  msg << "no " << what << " named '" << name << "'; the " << what << "s are:";
  for (const auto& n : names) msg << " '" << n << "'";
  throw std::invalid_argument(msg.str());
}

}  // namespace

StateSpace::StateSpace(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c, Eigen::MatrixXd d,
                       std::vector<std::string> input_names, std::vector<std::string> output_names,
                       std::vector<std::string> state_names)
    : a_(std::move(a)),
      b_(std::move(b)),
      c_(std::move(c)),
      d_(std::move(d)),
      input_names_(std::move(input_names)),
      output_names_(std::move(output_names)),
      state_names_(std::move(state_names)) {
  const Eigen::Index n = a_.rows();
  if (a_.cols() != n) {
    throw std::invalid_argument("StateSpace: A must be square, got " + shape(a_));
  }
  // An empty B or C carries its other dimension only if Eigen was told it; accept 0-state
  // systems given as 0x0 A with B 0xm and C px0.
  if (b_.rows() != n) {
    throw std::invalid_argument("StateSpace: B must have as many rows as A (" + std::to_string(n) +
                                "), got " + shape(b_));
  }
  if (c_.cols() != n) {
    throw std::invalid_argument("StateSpace: C must have as many columns as A (" +
                                std::to_string(n) + "), got " + shape(c_));
  }
  if (d_.rows() != c_.rows() || d_.cols() != b_.cols()) {
    throw std::invalid_argument("StateSpace: D must be " + std::to_string(c_.rows()) + "x" +
                                std::to_string(b_.cols()) + " (outputs x inputs), got " +
                                shape(d_));
  }
  const auto finite = [](const Eigen::MatrixXd& m) { return m.array().isFinite().all(); };
  if (!finite(a_) || !finite(b_) || !finite(c_) || !finite(d_)) {
    throw std::invalid_argument("StateSpace: a matrix entry is not finite");
  }
  check_names(input_names_, b_.cols(), "u", "input");
  check_names(output_names_, c_.rows(), "y", "output");
  check_names(state_names_, n, "x", "state");
}

StateSpace StateSpace::Gain(Eigen::MatrixXd d, std::vector<std::string> input_names,
                            std::vector<std::string> output_names) {
  const Eigen::Index p = d.rows(), m = d.cols();
  return StateSpace(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, m), Eigen::MatrixXd(p, 0),
                    std::move(d), std::move(input_names), std::move(output_names));
}

int StateSpace::input_index(const std::string& name) const {
  return find_name(input_names_, name, "input");
}

int StateSpace::output_index(const std::string& name) const {
  return find_name(output_names_, name, "output");
}

}  // namespace ambra::lti
