#include "ambra/lti/interconnect.hpp"

#include <stdexcept>
#include <string>

namespace ambra::lti {

namespace {

using Eigen::MatrixXd;

// x into r at (row, col). An empty x is skipped: r may then be empty too, and a block of an empty
// matrix at a non-zero offset offsets its null data pointer (undefined behaviour in Eigen 3.4.0's
// Block, which clang's UBSan reports; found by the libFuzzer target on 0-state systems).
void place(MatrixXd& r, Eigen::Index row, Eigen::Index col, const MatrixXd& x) {
  if (x.size() > 0) r.block(row, col, x.rows(), x.cols()) = x;
}

MatrixXd block_diagonal(const MatrixXd& x, const MatrixXd& y) {
  MatrixXd r = MatrixXd::Zero(x.rows() + y.rows(), x.cols() + y.cols());
  place(r, 0, 0, x);
  place(r, x.rows(), x.cols(), y);
  return r;
}

MatrixXd stack_rows(const MatrixXd& x, const MatrixXd& y) {
  MatrixXd r(x.rows() + y.rows(), x.cols());
  place(r, 0, 0, x);
  place(r, x.rows(), 0, y);
  return r;
}

MatrixXd stack_cols(const MatrixXd& x, const MatrixXd& y) {
  MatrixXd r(x.rows(), x.cols() + y.cols());
  place(r, 0, 0, x);
  place(r, 0, x.cols(), y);
  return r;
}

std::vector<std::string> concat(const std::vector<std::string>& x,
                                const std::vector<std::string>& y) {
  std::vector<std::string> r = x;
  r.insert(r.end(), y.begin(), y.end());
  return r;
}

std::string dims(const StateSpace& g) {
  return std::to_string(g.num_outputs()) + "x" + std::to_string(g.num_inputs());
}

}  // namespace

StateSpace series(const StateSpace& g1, const StateSpace& g2) {
  if (g1.num_outputs() != g2.num_inputs()) {
    throw std::invalid_argument("series: G1 (" + dims(g1) + ") has " +
                                std::to_string(g1.num_outputs()) + " outputs but G2 (" + dims(g2) +
                                ") has " + std::to_string(g2.num_inputs()) + " inputs");
  }
  const Eigen::Index n1 = g1.num_states(), n2 = g2.num_states();
  MatrixXd a = MatrixXd::Zero(n1 + n2, n1 + n2);
  place(a, 0, 0, g1.a());
  place(a, n1, 0, g2.b() * g1.c());
  place(a, n1, n1, g2.a());
  return StateSpace(a, stack_rows(g1.b(), g2.b() * g1.d()), stack_cols(g2.d() * g1.c(), g2.c()),
                    g2.d() * g1.d(), g1.input_names(), g2.output_names(),
                    concat(g1.state_names(), g2.state_names()));
}

StateSpace parallel(const StateSpace& g1, const StateSpace& g2) {
  if (g1.num_inputs() != g2.num_inputs() || g1.num_outputs() != g2.num_outputs()) {
    throw std::invalid_argument("parallel: G1 is " + dims(g1) + " but G2 is " + dims(g2));
  }
  return StateSpace(block_diagonal(g1.a(), g2.a()), stack_rows(g1.b(), g2.b()),
                    stack_cols(g1.c(), g2.c()), g1.d() + g2.d(), g1.input_names(),
                    g1.output_names(), concat(g1.state_names(), g2.state_names()));
}

StateSpace feedback(const StateSpace& g1, const StateSpace& g2, FeedbackSign sign) {
  if (g2.num_inputs() != g1.num_outputs() || g2.num_outputs() != g1.num_inputs()) {
    throw std::invalid_argument("feedback: the forward path G1 is " + dims(g1) +
                                ", so the feedback path G2 must be " +
                                std::to_string(g1.num_inputs()) + "x" +
                                std::to_string(g1.num_outputs()) + ", got " + dims(g2));
  }
  // u1 = r + s·y2 with s = -1 for negative feedback; eliminating the algebraic loop through
  // D1 and D2 needs E = (I - s·D2·D1)^-1.
  const double s = sign == FeedbackSign::kNegative ? -1.0 : 1.0;
  const Eigen::Index m1 = g1.num_inputs();
  const MatrixXd loop = MatrixXd::Identity(m1, m1) - s * g2.d() * g1.d();
  const Eigen::JacobiSVD<MatrixXd> svd(loop);
  const auto& sv = svd.singularValues();
  // A relative smallest singular value below 1e-12 means E would amplify rounding errors by
  // more than 1e12, i.e. the loop is algebraically singular to working precision.
  if (m1 > 0 && sv(m1 - 1) <= 1e-12 * sv(0)) {
    throw std::invalid_argument(
        "feedback: the loop is not well posed: I - s·D2·D1 is singular (direct feedthrough "
        "around the loop cancels the identity)");
  }
  const MatrixXd e = loop.inverse();
  const MatrixXd c1_closed = g1.c() + s * g1.d() * e * g2.d() * g1.c();
  const Eigen::Index n1 = g1.num_states(), n2 = g2.num_states();
  MatrixXd a(n1 + n2, n1 + n2);
  place(a, 0, 0, g1.a() + s * g1.b() * e * g2.d() * g1.c());
  place(a, 0, n1, s * g1.b() * e * g2.c());
  place(a, n1, 0, g2.b() * c1_closed);
  place(a, n1, n1, g2.a() + s * g2.b() * g1.d() * e * g2.c());
  const MatrixXd b = stack_rows(g1.b() * e, g2.b() * g1.d() * e);
  const MatrixXd c = stack_cols(c1_closed, s * g1.d() * e * g2.c());
  return StateSpace(a, b, c, g1.d() * e, g1.input_names(), g1.output_names(),
                    concat(g1.state_names(), g2.state_names()));
}

StateSpace append(const StateSpace& g1, const StateSpace& g2) {
  return StateSpace(block_diagonal(g1.a(), g2.a()), block_diagonal(g1.b(), g2.b()),
                    block_diagonal(g1.c(), g2.c()), block_diagonal(g1.d(), g2.d()),
                    concat(g1.input_names(), g2.input_names()),
                    concat(g1.output_names(), g2.output_names()),
                    concat(g1.state_names(), g2.state_names()));
}

StateSpace append(const std::vector<StateSpace>& systems) {
  if (systems.empty()) throw std::invalid_argument("append: needs at least one system");
  StateSpace result = systems.front();
  for (std::size_t i = 1; i < systems.size(); ++i) result = append(result, systems[i]);
  return result;
}

StateSpace select(const StateSpace& g, const std::vector<int>& inputs,
                  const std::vector<int>& outputs) {
  const auto check = [](int index, int count, const char* what) {
    if (index < 0 || index >= count) {
      throw std::invalid_argument(std::string("select: ") + what + " index " +
                                  std::to_string(index) + " is out of range [0, " +
                                  std::to_string(count) + ")");
    }
  };
  const Eigen::Index n = g.num_states();
  MatrixXd b(n, static_cast<Eigen::Index>(inputs.size()));
  MatrixXd c(static_cast<Eigen::Index>(outputs.size()), n);
  MatrixXd d(c.rows(), b.cols());
  std::vector<std::string> in_names, out_names;
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    check(inputs[j], g.num_inputs(), "input");
    if (n > 0) b.col(static_cast<Eigen::Index>(j)) = g.b().col(inputs[j]);
    in_names.push_back(g.input_names()[static_cast<std::size_t>(inputs[j])]);
  }
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    check(outputs[i], g.num_outputs(), "output");
    if (n > 0) c.row(static_cast<Eigen::Index>(i)) = g.c().row(outputs[i]);
    out_names.push_back(g.output_names()[static_cast<std::size_t>(outputs[i])]);
    for (std::size_t j = 0; j < inputs.size(); ++j) {
      d(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = g.d()(outputs[i], inputs[j]);
    }
  }
  return StateSpace(g.a(), b, c, d, in_names, out_names, g.state_names());
}

StateSpace select(const StateSpace& g, const std::vector<std::string>& inputs,
                  const std::vector<std::string>& outputs) {
  std::vector<int> in, out;
  for (const auto& name : inputs) in.push_back(g.input_index(name));
  for (const auto& name : outputs) out.push_back(g.output_index(name));
  return select(g, in, out);
}

StateSpace rename(const StateSpace& g, std::vector<std::string> input_names,
                  std::vector<std::string> output_names) {
  return StateSpace(
      g.a(), g.b(), g.c(), g.d(), input_names.empty() ? g.input_names() : std::move(input_names),
      output_names.empty() ? g.output_names() : std::move(output_names), g.state_names());
}

}  // namespace ambra::lti
