#include "ambra/models/finite_element_rotor.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/check.hpp"
#include "ambra/numerics/constants.hpp"
#include "ambra/numerics/dense_eigenvalues.hpp"

namespace ambra::models {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

using numerics::kPi;

// Positions closer than this fraction of the rotor's length are one node: a bearing given at a
// section end to the last printed digit must not make an element of 1e-16 m.
constexpr double kCoincidentRelative = 1e-9;

struct CrossSection {
  double area = 0.0;
  double second_moment = 0.0;  // I = π(d_o⁴ − d_i⁴)/64
};

CrossSection annulus(double outer, double inner) {
  return {kPi / 4.0 * (outer * outer - inner * inner),
          kPi / 64.0 * (std::pow(outer, 4) - std::pow(inner, 4))};
}

// The node nearest to z (the mesh has one within kCoincidentRelative of every forced position).
int node_at(const VectorXd& nodes, double z) {
  Eigen::Index best = 0;
  (nodes.array() - z).abs().minCoeff(&best);
  return static_cast<int>(best);
}

}  // namespace

BeamElementMatrices timoshenko_element(double length_m, double bending_stiffness_n_m2,
                                       double shear_stiffness_n, double mass_per_length_kg_m,
                                       double diametral_inertia_per_length_kg_m,
                                       double polar_inertia_per_length_kg_m) {
  const double l = length_m;
  const double phi = shear_stiffness_n > 0.0 && std::isfinite(shear_stiffness_n)
                         ? 12.0 * bending_stiffness_n_m2 / (shear_stiffness_n * l * l)
                         : 0.0;
  const double p2 = phi * phi;
  BeamElementMatrices e;
  const double k = bending_stiffness_n_m2 / ((1.0 + phi) * l * l * l);
  e.stiffness << 12.0, 6.0 * l, -12.0, 6.0 * l,                     //
      6.0 * l, (4.0 + phi) * l * l, -6.0 * l, (2.0 - phi) * l * l,  //
      -12.0, -6.0 * l, 12.0, -6.0 * l,                              //
      6.0 * l, (2.0 - phi) * l * l, -6.0 * l, (4.0 + phi) * l * l;
  e.stiffness *= k;

  const double m11 = 13.0 / 35.0 + 7.0 * phi / 10.0 + p2 / 3.0;
  const double m12 = (11.0 / 210.0 + 11.0 * phi / 120.0 + p2 / 24.0) * l;
  const double m13 = 9.0 / 70.0 + 3.0 * phi / 10.0 + p2 / 6.0;
  const double m14 = -(13.0 / 420.0 + 3.0 * phi / 40.0 + p2 / 24.0) * l;
  const double m22 = (1.0 / 105.0 + phi / 60.0 + p2 / 120.0) * l * l;
  const double m24 = -(1.0 / 140.0 + phi / 60.0 + p2 / 120.0) * l * l;
  Eigen::Matrix4d translational;
  translational << m11, m12, m13, m14,  //
      m12, m22, -m14, m24,              //
      m13, -m14, m11, -m12,             //
      m14, m24, -m12, m22;
  translational *= mass_per_length_kg_m * l / ((1.0 + phi) * (1.0 + phi));

  const double r11 = 6.0 / 5.0;
  const double r12 = (1.0 / 10.0 - phi / 2.0) * l;
  const double r22 = (2.0 / 15.0 + phi / 6.0 + p2 / 3.0) * l * l;
  const double r24 = (-1.0 / 30.0 - phi / 6.0 + p2 / 6.0) * l * l;
  Eigen::Matrix4d rotary;
  rotary << r11, r12, -r11, r12,  //
      r12, r22, -r12, r24,        //
      -r11, -r12, r11, -r12,      //
      r12, r24, -r12, r22;
  rotary /= (1.0 + phi) * (1.0 + phi) * l;

  e.mass = translational + diametral_inertia_per_length_kg_m * rotary;
  e.polar = polar_inertia_per_length_kg_m * rotary;
  return e;
}

FiniteElementRotor build_finite_element_rotor(const RotorGeometry& g) {
  g.validate();
  const double length = g.length_m();
  const double merge = kCoincidentRelative * length;

  // starts[i] is where section i begins; the last entry is the rotor's end.
  std::vector<double> starts{0.0};
  for (const ShaftSection& s : g.shaft) starts.push_back(starts.back() + s.length_m);
  std::vector<double> forced = starts;
  for (const RigidDisk& d : g.disks) forced.push_back(d.position_m);
  for (const PassiveSupport& p : g.supports) forced.push_back(p.position_m);
  forced.insert(forced.end(), g.bearing_positions_m.begin(), g.bearing_positions_m.end());
  forced.insert(forced.end(), g.sensor_positions_m.begin(), g.sensor_positions_m.end());
  std::sort(forced.begin(), forced.end());
  std::vector<double> breaks;
  for (const double p : forced) {
    if (breaks.empty() || p - breaks.back() > merge) breaks.push_back(p);
  }
  if (length - breaks.back() <= merge) breaks.back() = length;

  std::vector<double> nodes{0.0};
  for (std::size_t i = 1; i < breaks.size(); ++i) {
    const double span = breaks[i] - breaks[i - 1];
    const int pieces = std::max(
        1, static_cast<int>(std::ceil(span / g.max_element_length_m - kCoincidentRelative)));
    for (int k = 1; k < pieces; ++k) nodes.push_back(breaks[i - 1] + span * k / pieces);
    nodes.push_back(breaks[i]);
  }

  FiniteElementRotor r;
  r.node_positions_m =
      Eigen::Map<const VectorXd>(nodes.data(), static_cast<Eigen::Index>(nodes.size()));
  const Eigen::Index dofs = 2 * r.node_positions_m.size();
  r.mass = MatrixXd::Zero(dofs, dofs);
  r.stiffness = MatrixXd::Zero(dofs, dofs);
  r.polar = MatrixXd::Zero(dofs, dofs);

  for (Eigen::Index e = 0; e + 1 < r.node_positions_m.size(); ++e) {
    const double z0 = r.node_positions_m(e), z1 = r.node_positions_m(e + 1);
    const double mid = 0.5 * (z0 + z1);
    // The section holding the element's midpoint: the last one that starts before it.
    const auto after = std::upper_bound(starts.begin() + 1, starts.end() - 1, mid);
    const std::size_t index = static_cast<std::size_t>(after - starts.begin()) - 1;
    const ShaftSection& s = g.shaft[index];
    const Material& mat = g.materials[static_cast<std::size_t>(s.material)];
    const double t = (mid - starts[index]) / s.length_m;
    const double outer =
        s.outer_diameter_left_m + t * (s.outer_diameter_right_m - s.outer_diameter_left_m);
    const double inner =
        s.inner_diameter_left_m + t * (s.inner_diameter_right_m - s.inner_diameter_left_m);
    const CrossSection mass_section = annulus(outer, inner);
    const double stiffness_outer =
        s.stiffness_outer_diameter_m > 0.0 ? s.stiffness_outer_diameter_m : outer;
    const CrossSection stiff_section = annulus(stiffness_outer, inner);
    const double nu = mat.youngs_modulus_pa / (2.0 * mat.shear_modulus_pa) - 1.0;
    const double kappa = cowper_shear_coefficient(inner / stiffness_outer, nu);
    const double shear =
        g.shear_deformation ? kappa * mat.shear_modulus_pa * stiff_section.area : 0.0;
    const double added_polar = s.added_polar_inertia_kg_m2 / s.length_m;
    const double mu = mat.density_kg_m3 * mass_section.area + s.added_mass_kg / s.length_m;
    const double shaft_diametral =
        g.rotary_inertia ? mat.density_kg_m3 * mass_section.second_moment : 0.0;
    const double j = shaft_diametral + 0.5 * added_polar;
    const double p = 2.0 * mat.density_kg_m3 * mass_section.second_moment + added_polar;
    const BeamElementMatrices m = timoshenko_element(
        z1 - z0, mat.youngs_modulus_pa * stiff_section.second_moment, shear, mu, j, p);
    r.mass.block<4, 4>(2 * e, 2 * e) += m.mass;
    r.stiffness.block<4, 4>(2 * e, 2 * e) += m.stiffness;
    r.polar.block<4, 4>(2 * e, 2 * e) += m.polar;
  }
  for (const RigidDisk& d : g.disks) {
    const int n = node_at(r.node_positions_m, d.position_m);
    r.mass(2 * n, 2 * n) += d.mass_kg;
    r.mass(2 * n + 1, 2 * n + 1) += d.diametral_inertia_kg_m2;
    r.polar(2 * n + 1, 2 * n + 1) += d.polar_inertia_kg_m2;
  }
  r.supports = g.supports;
  for (const PassiveSupport& p : g.supports)
    r.support_nodes.push_back(node_at(r.node_positions_m, p.position_m));
  for (const double b : g.bearing_positions_m)
    r.bearing_nodes.push_back(node_at(r.node_positions_m, b));
  for (const double s : g.sensor_positions_m)
    r.sensor_nodes.push_back(node_at(r.node_positions_m, s));
  return r;
}

namespace {

// The rigid-body motions of the free rotor: translation t (w = 1, θ = 0) and the rotation s
// about z = 0 (w = z, θ = 1); the beam's strains (w' − θ and θ') vanish on both exactly.
void rigid_motions(const FiniteElementRotor& r, VectorXd& translation, VectorXd& rotation) {
  translation = VectorXd::Zero(r.num_dofs());
  rotation = VectorXd::Zero(r.num_dofs());
  for (int i = 0; i < r.num_nodes(); ++i) {
    translation(2 * i) = 1.0;
    rotation(2 * i) = r.node_positions_m(i);
    rotation(2 * i + 1) = 1.0;
  }
}

}  // namespace

SupportedRotorMatrices supported_rotor_matrices(const FiniteElementRotor& r) {
  const Eigen::Index n = r.num_dofs();
  SupportedRotorMatrices m;
  m.mass = m.stiffness = m.support_stiffness = m.support_damping = m.gyroscopic =
      MatrixXd::Zero(2 * n, 2 * n);
  m.mass.topLeftCorner(n, n) = m.mass.bottomRightCorner(n, n) = r.mass;
  m.stiffness.topLeftCorner(n, n) = m.stiffness.bottomRightCorner(n, n) = r.stiffness;
  m.gyroscopic.topRightCorner(n, n) = r.polar;
  m.gyroscopic.bottomLeftCorner(n, n) = -r.polar;
  for (std::size_t i = 0; i < r.supports.size(); ++i) {
    const PassiveSupport& p = r.supports[i];
    const Eigen::Index x = 2 * r.support_nodes[i], y = n + x;
    m.support_stiffness(x, x) += p.k_xx;
    m.support_stiffness(x, y) += p.k_xy;
    m.support_stiffness(y, x) += p.k_yx;
    m.support_stiffness(y, y) += p.k_yy;
    m.support_damping(x, x) += p.c_xx;
    m.support_damping(x, y) += p.c_xy;
    m.support_damping(y, x) += p.c_yx;
    m.support_damping(y, y) += p.c_yy;
  }
  return m;
}

std::optional<std::vector<std::complex<double>>> supported_rotor_poles(const FiniteElementRotor& r,
                                                                       double speed_rad_s) {
  const Eigen::Index n = r.num_dofs();
  const SupportedRotorMatrices m = supported_rotor_matrices(r);
  const MatrixXd k = m.stiffness + m.support_stiffness;
  const MatrixXd c = speed_rad_s * m.gyroscopic + m.support_damping;
  // M⁻¹ through its Cholesky factor, once for both planes.
  const Eigen::LLT<MatrixXd> mass(r.mass);
  MatrixXd a = MatrixXd::Zero(4 * n, 4 * n);
  a.block(0, 2 * n, 2 * n, 2 * n).setIdentity();
  for (const Eigen::Index plane : {Eigen::Index{0}, n}) {
    a.block(2 * n + plane, 0, n, 2 * n) = -mass.solve(k.middleRows(plane, n));
    a.block(2 * n + plane, 2 * n, n, 2 * n) = -mass.solve(c.middleRows(plane, n));
  }
  const std::optional<Eigen::VectorXcd> eig = numerics::dense_eigenvalues(a);
  if (!eig) return std::nullopt;
  std::vector<std::complex<double>> poles(eig->begin(), eig->end());
  std::sort(poles.begin(), poles.end(), [](std::complex<double> x, std::complex<double> y) {
    return x.imag() != y.imag() ? x.imag() < y.imag() : x.real() < y.real();
  });
  return poles;
}

RotorMassProperties rotor_mass_properties(const FiniteElementRotor& r) {
  VectorXd t, s;
  rigid_motions(r, t, s);
  RotorMassProperties p;
  p.mass_kg = t.dot(r.mass * t);
  p.center_of_gravity_m = t.dot(r.mass * s) / p.mass_kg;
  p.diametral_inertia_kg_m2 =
      s.dot(r.mass * s) - p.mass_kg * p.center_of_gravity_m * p.center_of_gravity_m;
  p.polar_inertia_kg_m2 = s.dot(r.polar * s);
  p.length_m = r.node_positions_m(r.node_positions_m.size() - 1);
  return p;
}

std::optional<FreeFreeModes> free_free_modes(const FiniteElementRotor& r) {
  AMBRA_DEMAND(r.num_nodes() >= 2);
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> solver(r.stiffness, r.mass);
  if (solver.info() != Eigen::Success || !solver.eigenvalues().allFinite()) return std::nullopt;

  VectorXd t, s;
  rigid_motions(r, t, s);
  const double m = t.dot(r.mass * t);
  const VectorXd tilt = s - (t.dot(r.mass * s) / m) * t;
  const Eigen::Index n = r.num_dofs();
  FreeFreeModes modes;
  modes.frequencies_rad_s = VectorXd::Zero(n);
  modes.shapes.resize(n, n);
  modes.shapes.col(0) = t / std::sqrt(m);
  modes.shapes.col(1) = tilt / std::sqrt(tilt.dot(r.mass * tilt));
  // The solver's two lowest eigenpairs are the rigid-body ones (ω² ≈ ±ε‖K‖/‖M‖): replaced by
  // the exact ones above; the bending modes are M-orthogonal to them up to rounding, which one
  // Gram–Schmidt pass in the M inner product removes.
  for (Eigen::Index k = 2; k < n; ++k) {
    VectorXd phi = solver.eigenvectors().col(k);
    for (Eigen::Index q = 0; q < 2; ++q) {
      phi -= modes.shapes.col(q).dot(r.mass * phi) * modes.shapes.col(q);
    }
    modes.shapes.col(k) = phi / std::sqrt(phi.dot(r.mass * phi));
    modes.frequencies_rad_s(k) = std::sqrt(std::max(0.0, solver.eigenvalues()(k)));
  }
  if (!modes.shapes.allFinite()) return std::nullopt;
  return modes;
}

void ModalReductionOptions::validate() const {
  // The mesh's own count (at most 2 per node) is checked by the reduction; this bound only keeps
  // the number sane: a 1000-element mesh has about 2000 bending modes, and the truncation check
  // keeps them all. (A machine file's `bending` is limited to 200 where it is read.)
  numerics::require_count(bending_modes, 0, 10'000, "rotor.modes.bending");
  numerics::require_in_closed(max_frequency_hz, 0.0, 1e7, "rotor.modes.max_frequency");
  for (std::size_t i = 0; i < damping_ratios.size(); ++i) {
    numerics::require_in_closed(damping_ratios[i], 0.0, 1.0,
                                "rotor.modes.damping[" + std::to_string(i) + "]");
  }
  numerics::require_in_closed(rayleigh_mass_per_s, 0.0, 1e6, "rotor.modes.rayleigh_mass_per_s");
  numerics::require_in_closed(rayleigh_stiffness_s, 0.0, 1.0, "rotor.modes.rayleigh_stiffness_s");
  if (!damping_ratios.empty() && (rayleigh_mass_per_s > 0.0 || rayleigh_stiffness_s > 0.0)) {
    throw std::invalid_argument(
        "rotor.modes: damping_ratios and Rayleigh damping both given; give one of them");
  }
}

ModalRotor reduce_to_modal_rotor(const FiniteElementRotor& r, const FreeFreeModes& modes,
                                 const ModalReductionOptions& options) {
  options.validate();
  const Eigen::Index available = modes.shapes.cols() - 2;
  Eigen::Index bending = 0;
  if (options.max_frequency_hz > 0.0) {
    const double limit = 2.0 * kPi * options.max_frequency_hz;
    while (bending < available && modes.frequencies_rad_s(2 + bending) < limit) ++bending;
  } else {
    bending = options.bending_modes;
    if (bending > available) {
      throw std::invalid_argument("rotor.modes.bending = " + std::to_string(bending) +
                                  ": the mesh has only " + std::to_string(available) +
                                  " bending modes; refine the mesh or keep fewer");
    }
  }
  if (options.damping_ratios.size() > 1 &&
      options.damping_ratios.size() != static_cast<std::size_t>(bending)) {
    throw std::invalid_argument(
        "rotor.modes.damping: " + std::to_string(options.damping_ratios.size()) + " ratios for " +
        std::to_string(bending) + " bending modes; give one for all or one per mode");
  }
  const Eigen::Index n = 2 + bending;
  const MatrixXd phi = modes.shapes.leftCols(n);
  ModalRotor m;
  m.mass = MatrixXd::Identity(n, n);
  m.stiffness = MatrixXd::Zero(n, n);
  m.damping = MatrixXd::Zero(n, n);
  for (Eigen::Index k = 2; k < n; ++k) {
    const double w = modes.frequencies_rad_s(k);
    m.stiffness(k, k) = w * w;
    const double zeta = options.damping_ratios.empty() ? 0.0
                        : options.damping_ratios.size() == 1
                            ? options.damping_ratios.front()
                            : options.damping_ratios[static_cast<std::size_t>(k - 2)];
    m.damping(k, k) =
        2.0 * zeta * w + options.rayleigh_mass_per_s + options.rayleigh_stiffness_s * w * w;
  }
  const MatrixXd g = phi.transpose() * r.polar * phi;
  m.gyroscopic = 0.5 * (g + g.transpose());
  // Entries below 1e-12 of the largest are the rounding of a zero (the translation mode has no
  // rotation at all: its row is ~1e-20 where the tilt's is ~1e-1), which would pass for a
  // coupling and which a machine file could not even hold (G's window starts at 1e-15).
  const double g_max = m.gyroscopic.cwiseAbs().maxCoeff();
  m.gyroscopic =
      m.gyroscopic.unaryExpr([g_max](double x) { return std::abs(x) <= 1e-12 * g_max ? 0.0 : x; });
  m.bearing_input.resize(n, static_cast<Eigen::Index>(r.bearing_nodes.size()));
  for (std::size_t j = 0; j < r.bearing_nodes.size(); ++j) {
    m.bearing_input.col(static_cast<Eigen::Index>(j)) = phi.row(2 * r.bearing_nodes[j]).transpose();
  }
  m.sensor_output.resize(static_cast<Eigen::Index>(r.sensor_nodes.size()), n);
  for (std::size_t i = 0; i < r.sensor_nodes.size(); ++i) {
    m.sensor_output.row(static_cast<Eigen::Index>(i)) = phi.row(2 * r.sensor_nodes[i]);
  }
  m.circulatory_damping = options.circulatory_damping;
  m.mode_names = {"translation", "tilt"};
  for (Eigen::Index k = 0; k < bending; ++k)
    m.mode_names.push_back("bending " + std::to_string(k + 1));
  return m;
}

ModalReductionOptions keep_every_mode(const ModalReductionOptions& reduction, int bending_modes) {
  ModalReductionOptions all = reduction;
  all.max_frequency_hz = 0.0;
  all.bending_modes = bending_modes;
  if (reduction.damping_ratios.size() > 1) {
    AMBRA_DEMAND(reduction.damping_ratios.size() <= static_cast<std::size_t>(bending_modes));
    all.damping_ratios.assign(
        static_cast<std::size_t>(bending_modes),
        *std::min_element(reduction.damping_ratios.begin(), reduction.damping_ratios.end()));
    std::copy(reduction.damping_ratios.begin(), reduction.damping_ratios.end(),
              all.damping_ratios.begin());
  }
  return all;
}

MatrixXd physical_damping(const FiniteElementRotor& r, const FreeFreeModes& modes,
                          const ModalRotor& modal) {
  AMBRA_DEMAND(modes.shapes.cols() == r.num_dofs() && modal.num_modes() == r.num_dofs());
  const MatrixXd m_phi = r.mass * modes.shapes;
  return m_phi * modal.damping * m_phi.transpose();
}

}  // namespace ambra::models
