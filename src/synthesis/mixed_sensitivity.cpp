#include "ambra/synthesis/mixed_sensitivity.hpp"

#include <Eigen/Dense>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "ambra/lti/hinf_norm.hpp"
#include "ambra/lti/interconnect.hpp"
#include "ambra/lti/poles_zeros.hpp"

namespace ambra::synthesis {

namespace {

using Eigen::MatrixXd;

void check_weight(const std::optional<lti::StateSpace>& w, int inputs, const char* name,
                  const char* signal) {
  if (w && w->num_inputs() != inputs) {
    throw std::invalid_argument(std::string("mixed sensitivity: ") + name + " has " +
                                std::to_string(w->num_inputs()) + " inputs but weighs " + signal +
                                " with " + std::to_string(inputs) + " channels");
  }
}

// Built by appending: GCC 12 reports a false -Wrestrict on "literal" + std::string.
std::string numbered(const char* prefix, int index) {
  std::string name(prefix);
  name += std::to_string(index + 1);
  return name;
}

}  // namespace

GeneralizedPlant mixed_sensitivity_plant(const lti::StateSpace& g,
                                         const MixedSensitivityWeights& weights) {
  const int ny = g.num_outputs(), nu = g.num_inputs(), ng = g.num_states();
  check_weight(weights.sensitivity, ny, "W1", "the error e");
  check_weight(weights.control_sensitivity, nu, "W2", "the control u");
  check_weight(weights.complementary, ny, "W3", "the plant output G u");
  if (!weights.sensitivity && !weights.control_sensitivity && !weights.complementary) {
    throw std::invalid_argument("mixed sensitivity: give at least one of W1, W2, W3");
  }
  const lti::StateSpace none = lti::StateSpace::Gain(MatrixXd::Zero(0, 1));
  const auto& w1 = weights.sensitivity ? *weights.sensitivity : none;
  const auto& w2 = weights.control_sensitivity ? *weights.control_sensitivity : none;
  const auto& w3 = weights.complementary ? *weights.complementary : none;
  const int n1 = weights.sensitivity ? w1.num_states() : 0;
  const int n2 = weights.control_sensitivity ? w2.num_states() : 0;
  const int n3 = weights.complementary ? w3.num_states() : 0;
  const int z1 = weights.sensitivity ? w1.num_outputs() : 0;
  const int z2 = weights.control_sensitivity ? w2.num_outputs() : 0;
  const int z3 = weights.complementary ? w3.num_outputs() : 0;
  const int n = ng + n1 + n2 + n3, nz = z1 + z2 + z3;

  // e = r - C x_G - D u and G u = C x_G + D u feed the weights; columns [r, u].
  MatrixXd a = MatrixXd::Zero(n, n), b = MatrixXd::Zero(n, ny + nu);
  MatrixXd c = MatrixXd::Zero(nz + ny, n), d = MatrixXd::Zero(nz + ny, ny + nu);
  a.topLeftCorner(ng, ng) = g.a();
  b.block(0, ny, ng, nu) = g.b();
  int row = 0;
  if (weights.sensitivity) {
    const int s = ng;
    a.block(s, s, n1, n1) = w1.a();
    a.block(s, 0, n1, ng) = -w1.b() * g.c();
    b.block(s, 0, n1, ny) = w1.b();
    b.block(s, ny, n1, nu) = -w1.b() * g.d();
    c.block(row, s, z1, n1) = w1.c();
    c.block(row, 0, z1, ng) = -w1.d() * g.c();
    d.block(row, 0, z1, ny) = w1.d();
    d.block(row, ny, z1, nu) = -w1.d() * g.d();
    row += z1;
  }
  if (weights.control_sensitivity) {
    const int s = ng + n1;
    a.block(s, s, n2, n2) = w2.a();
    b.block(s, ny, n2, nu) = w2.b();
    c.block(row, s, z2, n2) = w2.c();
    d.block(row, ny, z2, nu) = w2.d();
    row += z2;
  }
  if (weights.complementary) {
    const int s = ng + n1 + n2;
    a.block(s, s, n3, n3) = w3.a();
    a.block(s, 0, n3, ng) = w3.b() * g.c();
    b.block(s, ny, n3, nu) = w3.b() * g.d();
    c.block(row, s, z3, n3) = w3.c();
    c.block(row, 0, z3, ng) = w3.d() * g.c();
    d.block(row, ny, z3, nu) = w3.d() * g.d();
    row += z3;
  }
  c.block(row, 0, ny, ng) = -g.c();
  d.block(row, 0, ny, ny) = MatrixXd::Identity(ny, ny);
  d.block(row, ny, ny, nu) = -g.d();

  std::vector<std::string> inputs, outputs;
  for (int i = 0; i < ny; ++i) inputs.push_back(numbered("r", i));
  for (int i = 0; i < nu; ++i) inputs.push_back(numbered("u", i));
  for (int i = 0; i < z1; ++i) outputs.push_back(numbered("z_S", i));
  for (int i = 0; i < z2; ++i) outputs.push_back(numbered("z_KS", i));
  for (int i = 0; i < z3; ++i) outputs.push_back(numbered("z_T", i));
  for (int i = 0; i < ny; ++i) outputs.push_back(numbered("e", i));
  GeneralizedPlant p{lti::StateSpace(a, b, c, d, inputs, outputs), nu, ny};
  p.validate();
  return p;
}

lti::StateSpace sensitivity_of(const lti::StateSpace& g, const lti::StateSpace& k) {
  const lti::StateSpace loop = lti::series(k, g);
  const auto ny = g.num_outputs();
  return lti::feedback(lti::StateSpace::Gain(MatrixXd::Identity(ny, ny)), loop);
}

lti::StateSpace complementary_of(const lti::StateSpace& g, const lti::StateSpace& k) {
  const lti::StateSpace loop = lti::series(k, g);
  const auto ny = g.num_outputs();
  return lti::feedback(loop, lti::StateSpace::Gain(MatrixXd::Identity(ny, ny)));
}

LoopNorms loop_norms(const lti::StateSpace& g, const lti::StateSpace& k) {
  LoopNorms r;
  const lti::StateSpace s = sensitivity_of(g, k);
  r.stable = lti::is_stable(s);
  if (!r.stable) {
    r.sensitivity = r.complementary = r.control_sensitivity =
        std::numeric_limits<double>::infinity();
    return r;
  }
  const lti::HinfNorm ns = lti::hinf_norm(s);
  const lti::HinfNorm nt = lti::hinf_norm(complementary_of(g, k));
  const lti::HinfNorm nks = lti::hinf_norm(lti::feedback(k, g));
  r.sensitivity = ns.value;
  r.sensitivity_peak_rad_s = ns.peak_frequency_rad_s;
  r.complementary = nt.value;
  r.complementary_peak_rad_s = nt.peak_frequency_rad_s;
  r.control_sensitivity = nks.value;
  return r;
}

}  // namespace ambra::synthesis
