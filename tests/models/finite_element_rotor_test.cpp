#include "ambra/models/finite_element_rotor.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "ambra/numerics/constants.hpp"

namespace ambra::models {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

using numerics::kPi;

// Steel: E = 211 GPa, ν = 0.3, ρ = 7810 kg/m³ (the values of Friswell et al.'s examples).
Material steel() { return {"steel", 211e9, 211e9 / 2.6, 7810.0}; }

ShaftSection cylinder(double length, double outer, double inner = 0.0) {
  ShaftSection s;
  s.length_m = length;
  s.outer_diameter_left_m = s.outer_diameter_right_m = outer;
  s.inner_diameter_left_m = s.inner_diameter_right_m = inner;
  return s;
}

RotorGeometry uniform_beam(double length, double outer, double inner, int elements) {
  RotorGeometry g;
  g.materials = {steel()};
  g.shaft = {cylinder(length, outer, inner)};
  g.max_element_length_m = length / elements;
  return g;
}

// The element's matrices reproduce the rigid-body integrals exactly (its shape functions
// interpolate w = a + bz, θ = b exactly, for any Φ): translation tᵀMt = μL; rotation about the
// left end sᵀMs = μL³/3 + jL, sᵀPs = pL; and Ks = Kt = 0. 1e-14 relative: a few roundings of
// O(1) coefficients.
TEST(FiniteElementRotor, ElementMatricesKeepRigidBodyIntegrals) {
  const double l = 0.13, mu = 4.2, j = 0.07, p = 0.14;
  for (const double shear : {0.0, 3e7, 1e9}) {  // Φ = 0, large, small
    const BeamElementMatrices e = timoshenko_element(l, 2.5e4, shear, mu, j, p);
    const Eigen::Vector4d t(1.0, 0.0, 1.0, 0.0), s(0.0, 1.0, l, 1.0);
    EXPECT_NEAR(t.dot(e.mass * t), mu * l, 1e-14 * mu * l) << shear;
    EXPECT_NEAR(s.dot(e.mass * s), mu * l * l * l / 3.0 + j * l, 1e-14 * mu * l) << shear;
    EXPECT_NEAR(s.dot(e.polar * s), p * l, 1e-14 * p * l) << shear;
    EXPECT_NEAR(t.dot(e.polar * t), 0.0, 1e-14 * p * l) << shear;
    EXPECT_LT((e.stiffness * t).norm(), 1e-12 * e.stiffness.norm());
    EXPECT_LT((e.stiffness * s).norm(), 1e-12 * e.stiffness.norm());
    EXPECT_LT((e.mass - e.mass.transpose()).norm(), 1e-15 * e.mass.norm());
  }
}

// Euler–Bernoulli, Φ = 0: the textbook coefficients (Przemieniecki 1968, Friswell et al. 2010
// ch. 5): K = EI/L³·[12 6L −12 6L; 6L 4L² −6L 2L²; ...], M = μL/420·[156 22L 54 −13L; ...].
TEST(FiniteElementRotor, EulerBernoulliElementIsTheTextbookOne) {
  const double l = 0.5, ei = 3.0, mu = 2.0;
  const BeamElementMatrices e = timoshenko_element(l, ei, 0.0, mu, 0.0, 0.0);
  Eigen::Matrix4d k, m;
  k << 12, 6 * l, -12, 6 * l, 6 * l, 4 * l * l, -6 * l, 2 * l * l, -12, -6 * l, 12, -6 * l, 6 * l,
      2 * l * l, -6 * l, 4 * l * l;
  m << 156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l, 54, 13 * l, 156, -22 * l,
      -13 * l, -3 * l * l, -22 * l, 4 * l * l;
  EXPECT_LT((e.stiffness - ei / (l * l * l) * k).norm(), 1e-14 * e.stiffness.norm());
  EXPECT_LT((e.mass - mu * l / 420.0 * m).norm(), 1e-14 * e.mass.norm());
}

// Free-free uniform Euler–Bernoulli beam: ω_n = (β_nL)²·√(EI/(μL⁴)) with β_nL = 4.7300408,
// 7.8532046, 10.9956078, the roots of cos βL cosh βL = 1 (Blevins, "Formulas for natural
// frequency and mode shape", the free-free beam; the values issue 20 quotes). Cubic Hermite
// elements with a consistent mass converge from above as h⁴: halving the mesh divides the
// errors by 16 (12 to 17 allowed: the h⁴ term and the next one), and 80 elements are within
// 1e-6 of all three (3e-7 expected from the rate; the β values' 8 digits give 2e-8).
TEST(FiniteElementRotor, FreeFreeEulerBernoulliBeamFrequencies) {
  const double length = 1.2, d = 0.05;
  const double beta_l[] = {4.7300408, 7.8532046, 10.9956078};
  const double area = kPi * d * d / 4.0, inertia = kPi * std::pow(d, 4) / 64.0;
  const double scale = std::sqrt(211e9 * inertia / (7810.0 * area * std::pow(length, 4)));
  const auto errors = [&](int elements) {
    RotorGeometry g = uniform_beam(length, d, 0.0, elements);
    g.shear_deformation = false;
    g.rotary_inertia = false;
    const FreeFreeModes modes = free_free_modes(build_finite_element_rotor(g)).value();
    EXPECT_EQ(modes.frequencies_rad_s(0), 0.0);
    EXPECT_EQ(modes.frequencies_rad_s(1), 0.0);
    std::vector<double> e;
    for (int k = 0; k < 3; ++k) {
      const double exact = beta_l[k] * beta_l[k] * scale;
      e.push_back(modes.frequencies_rad_s(2 + k) / exact - 1.0);
    }
    return e;
  };
  const std::vector<double> e10 = errors(10), e20 = errors(20), e80 = errors(80);
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(e10[k], 0.0) << k;
    const double rate = e10[k] / e20[k];
    EXPECT_GT(rate, 12.0) << k;
    EXPECT_LT(rate, 17.0) << k;
    EXPECT_LT(std::abs(e80[k]), 1e-6) << k;
  }
}

// The lower root ω² of Timoshenko's frequency equation of a simply supported beam, mode
// k = nπ/L (exact: the sine modes satisfy the supports):
//   (ρ²I/κG) ω⁴ − (ρA + ρIk²(1 + E/κG)) ω² + EIk⁴ = 0
// (Timoshenko 1921; in this form in Han, Benaroya and Wei 1999, "Dynamics of transversely
// vibrating beams using four engineering theories", J. Sound Vib. 225(5), the Timoshenko beam).
double timoshenko_pinned_frequency(int n, double length, double outer, double inner) {
  const Material m = steel();
  const double area = kPi / 4.0 * (outer * outer - inner * inner);
  const double i = kPi / 64.0 * (std::pow(outer, 4) - std::pow(inner, 4));
  const double nu = m.youngs_modulus_pa / (2.0 * m.shear_modulus_pa) - 1.0;
  const double kg = cowper_shear_coefficient(inner / outer, nu) * m.shear_modulus_pa;
  const double k = n * kPi / length, rho = m.density_kg_m3, e = m.youngs_modulus_pa;
  const double a = rho * rho * i / kg;
  const double b = rho * area + rho * i * k * k * (1.0 + e / kg);
  const double c = e * i * std::pow(k, 4);
  const double w2 = 2.0 * c / (b + std::sqrt(b * b - 4.0 * a * c));  // the lower root, stably
  return std::sqrt(w2);
}

// The pinned-pinned beam from the free-free model: deflections at both ends removed from K and
// M (the rotations stay free).
Eigen::VectorXd pinned_frequencies(const FiniteElementRotor& r) {
  const int n = r.num_dofs();
  std::vector<int> keep;
  for (int i = 0; i < n; ++i) {
    if (i != 0 && i != n - 2) keep.push_back(i);
  }
  const auto size = static_cast<Eigen::Index>(keep.size());
  MatrixXd k(size, size), m(size, size);
  for (Eigen::Index a = 0; a < size; ++a) {
    for (Eigen::Index b = 0; b < size; ++b) {
      k(a, b) = r.stiffness(keep[a], keep[b]);
      m(a, b) = r.mass(keep[a], keep[b]);
    }
  }
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> s(k, m);
  return s.eigenvalues().cwiseSqrt();
}

// Against the exact Timoshenko frequencies, slender (L/d = 20) and thick (L/d = 3), solid and
// hollow (d_i/d_o = 0.6). The element is exact in statics, but as the mesh is refined Φ grows
// as 1/h² and its shape functions tend to linear ones: the frequencies converge as h², not h⁴
// (measured: errors fall by 4.0 per halving, from 2e-5 (slender, mode 1) to 6e-4 (thick,
// mode 3) at 60 elements). So the test is that rate (3.6 to 4.4 from 60 to 120 elements) and
// the Richardson extrapolation (4ω_h − ω_2h)/3 of the two meshes, which removes the h² term:
// within 1e-6 of the exact frequency (the h⁴ remainder is ~1e-8). The thick solid beam's first
// frequency is 12 % below the Euler–Bernoulli one: the test tells shear and rotary inertia
// from their absence.
TEST(FiniteElementRotor, PinnedPinnedTimoshenkoBeamFrequencies) {
  const double d = 0.1;
  for (const double slenderness : {20.0, 3.0}) {
    for (const double inner : {0.0, 0.06}) {
      const double length = slenderness * d;
      const VectorXd coarse =
          pinned_frequencies(build_finite_element_rotor(uniform_beam(length, d, inner, 60)));
      const VectorXd fine =
          pinned_frequencies(build_finite_element_rotor(uniform_beam(length, d, inner, 120)));
      for (int n = 1; n <= 3; ++n) {
        const double exact = timoshenko_pinned_frequency(n, length, d, inner);
        const double rate = (coarse(n - 1) - exact) / (fine(n - 1) - exact);
        EXPECT_GT(rate, 3.6) << slenderness << " " << inner << " " << n;
        EXPECT_LT(rate, 4.4) << slenderness << " " << inner << " " << n;
        const double extrapolated = (4.0 * fine(n - 1) - coarse(n - 1)) / 3.0;
        EXPECT_NEAR(extrapolated / exact, 1.0, 1e-6) << slenderness << " " << inner << " " << n;
      }
      if (slenderness == 3.0 && inner == 0.0) {
        const double area = kPi * d * d / 4.0, i = kPi * std::pow(d, 4) / 64.0;
        const double euler = std::pow(kPi / length, 2) * std::sqrt(211e9 * i / (7810.0 * area));
        EXPECT_LT(fine(0), 0.9 * euler);
      }
    }
  }
}

// A stepped solid shaft with a hollow section, a conical one, added mass and a disk: mass,
// centre of gravity and inertias against the integrals by hand (cylinders: m = ρπ(d_o² −
// d_i²)L/4, I_p = m(d_o² + d_i²)/8, I_d about its centre m(d_o² + d_i²)/16 + mL²/12), to 1e-12
// relative for the cylinders (the element integrates them exactly); the cone, by the stepped
// approximation, to 1e-5 with elements of 5 mm.
TEST(FiniteElementRotor, RigidBodyPropertiesAreTheIntegrals) {
  RotorGeometry g;
  g.materials = {steel()};
  ShaftSection s1 = cylinder(0.2, 0.05);
  ShaftSection s2 = cylinder(0.3, 0.08, 0.03);
  s2.added_mass_kg = 4.0;
  s2.added_polar_inertia_kg_m2 = 0.01;
  g.shaft = {s1, s2};
  g.disks = {{"impeller", 0.5, 3.0, 0.02, 0.012}};
  g.max_element_length_m = 0.05;
  const RotorMassProperties p = rotor_mass_properties(build_finite_element_rotor(g));

  struct Piece {
    double m, z, ip, id;  // mass, centre, polar, diametral about its centre
  };
  const auto tube = [](double l, double o, double i, double z) {
    const double m = 7810.0 * kPi * (o * o - i * i) * l / 4.0;
    return Piece{m, z, m * (o * o + i * i) / 8.0, m * (o * o + i * i) / 16.0 + m * l * l / 12.0};
  };
  const std::vector<Piece> pieces = {tube(0.2, 0.05, 0.0, 0.1),
                                     tube(0.3, 0.08, 0.03, 0.35),
                                     {4.0, 0.35, 0.01, 4.0 * 0.09 / 12.0 + 0.005},
                                     {3.0, 0.5, 0.02, 0.012}};
  double m = 0.0, mz = 0.0, ip = 0.0;
  for (const Piece& q : pieces) {
    m += q.m;
    mz += q.m * q.z;
    ip += q.ip;
  }
  const double zc = mz / m;
  double id = 0.0;
  for (const Piece& q : pieces) id += q.id + q.m * (q.z - zc) * (q.z - zc);
  EXPECT_NEAR(p.mass_kg, m, 1e-12 * m);
  EXPECT_NEAR(p.center_of_gravity_m, zc, 1e-12 * 0.5);
  EXPECT_NEAR(p.polar_inertia_kg_m2, ip, 1e-12 * ip);
  EXPECT_NEAR(p.diametral_inertia_kg_m2, id, 1e-12 * id);
  EXPECT_NEAR(p.length_m, 0.5, 1e-15);

  // A solid cone frustum, d from 0.1 to 0.04 over 0.3 m: m = ρπL(D² + Dd + d²)/12. Each of the
  // stepped approximation's elements takes its midpoint diameter, and so misses
  // ρπ/4·d'²h³/12 of its mass (d' = dd/dz, h its length): the model's mass is exactly the cone's
  // less ρπd'²Lh²/48 (a 1.6e-5 deficit with 5 mm elements, falling as h²).
  RotorGeometry cone;
  cone.materials = {steel()};
  ShaftSection c = cylinder(0.3, 0.1);
  c.outer_diameter_right_m = 0.04;
  cone.shaft = {c};
  cone.max_element_length_m = 0.005;
  const double frustum = 7810.0 * kPi * 0.3 * (0.01 + 0.004 + 0.0016) / 12.0;
  const double slope = 0.06 / 0.3;
  const double stepped = frustum - 7810.0 * kPi * slope * slope * 0.3 * 0.005 * 0.005 / 48.0;
  EXPECT_NEAR(rotor_mass_properties(build_finite_element_rotor(cone)).mass_kg, stepped,
              1e-12 * frustum);
}

// Mass-normalized modes: ΦᵀMΦ = I (1e-9: the eigensolver's residuals on a matrix pair whose
// entries span 1e-8 to 1e9) and ΦᵀKΦ = diag(ω²) to 1e-12·‖K‖·‖φ‖² (a rounding of each product
// entry), with K·φ of the rigid-body modes at rounding level (they are K's null space exactly).
TEST(FiniteElementRotor, ModesAreMassNormalized) {
  RotorGeometry g = uniform_beam(0.8, 0.06, 0.02, 16);
  g.disks = {{"disk", 0.6, 5.0, 0.03, 0.02}};
  const FiniteElementRotor r = build_finite_element_rotor(g);
  const FreeFreeModes modes = free_free_modes(r).value();
  const MatrixXd& phi = modes.shapes;
  const MatrixXd mm = phi.transpose() * r.mass * phi;
  EXPECT_LT((mm - MatrixXd::Identity(mm.rows(), mm.cols())).cwiseAbs().maxCoeff(), 1e-9);
  const MatrixXd kk = phi.leftCols(6).transpose() * r.stiffness * phi.leftCols(6);
  for (int k = 0; k < 6; ++k) {
    const double w2 = modes.frequencies_rad_s(k) * modes.frequencies_rad_s(k);
    EXPECT_NEAR(kk(k, k), w2, 1e-12 * r.stiffness.norm() * phi.col(k).squaredNorm()) << k;
  }
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT((r.stiffness * phi.col(k)).norm(), 1e-12 * r.stiffness.norm() * phi.col(k).norm());
  }
}

// The reduced modal rotor: the shapes at the bearing and sensor nodes, K = diag(ω²),
// D = diag(2ζω), G = ΦᵀPΦ symmetric, mode names; the rigid-body rows of B_b are those of the
// exact rigid modes (translation 1/√m at every plane, tilt (z − z_cg)/√I_d).
TEST(FiniteElementRotor, ReductionGivesTheModalRotor) {
  RotorGeometry g = uniform_beam(0.8, 0.06, 0.0, 16);
  g.bearing_positions_m = {0.1, 0.7};
  g.sensor_positions_m = {0.05, 0.75};
  const FiniteElementRotor r = build_finite_element_rotor(g);
  const FreeFreeModes modes = free_free_modes(r).value();
  ModalReductionOptions options;
  options.bending_modes = 2;
  options.damping_ratios = {0.01};
  const ModalRotor m = reduce_to_modal_rotor(r, modes, options);
  ASSERT_EQ(m.num_modes(), 4);
  EXPECT_EQ(m.num_bearings(), 2);
  EXPECT_EQ(m.num_sensors(), 2);
  EXPECT_EQ(m.mode_name(0), "translation");
  EXPECT_EQ(m.mode_name(3), "bending 2");
  EXPECT_EQ(m.stiffness(1, 1), 0.0);
  EXPECT_EQ(m.stiffness(2, 2), modes.frequencies_rad_s(2) * modes.frequencies_rad_s(2));
  EXPECT_EQ(m.damping(3, 3), 2.0 * 0.01 * modes.frequencies_rad_s(3));
  EXPECT_EQ(m.gyroscopic, m.gyroscopic.transpose());
  // The translation mode has no rotation: no gyroscopic coupling, exactly (not 1e-20).
  EXPECT_EQ(m.gyroscopic.row(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(m.gyroscopic(1, 1), 0.0);
  const RotorMassProperties p = rotor_mass_properties(r);
  for (int j = 0; j < 2; ++j) {
    const double zb = g.bearing_positions_m[j];
    EXPECT_NEAR(m.bearing_input(0, j), 1.0 / std::sqrt(p.mass_kg), 1e-12);
    EXPECT_NEAR(m.bearing_input(1, j),
                (zb - p.center_of_gravity_m) / std::sqrt(p.diametral_inertia_kg_m2), 1e-12);
    EXPECT_EQ(m.bearing_input(2, j), modes.shapes(2 * r.bearing_nodes[j], 2));
    EXPECT_EQ(m.sensor_output(j, 3), modes.shapes(2 * r.sensor_nodes[j], 3));
  }
  // Every mode below 2 kHz instead: as many as the frequencies say.
  options.max_frequency_hz = 2000.0;
  int below = 0;
  for (int k = 2; k < modes.frequencies_rad_s.size(); ++k) {
    if (modes.frequencies_rad_s(k) < 2.0 * kPi * 2000.0) ++below;
  }
  EXPECT_EQ(reduce_to_modal_rotor(r, modes, options).num_modes(), 2 + below);
}

// A stiff, light shaft (E = 1e13 Pa, ρ = 100 kg/m³) with a central disk on two equal springs at
// its ends: the rigid
// rotor's translation √(2k/m) and its tilt, I_dω² ∓ I_pΩω − k_t = 0 with k_t = 2k(L/2)², whose
// roots split into the forward whirl ω_f = (I_pΩ + √(I_p²Ω² + 4I_dk_t))/(2I_d) and the backward
// ω_b = (−I_pΩ + √(…))/(2I_d) (Friswell et al. 2010, section 3.5, the rigid rotor on flexible
// supports). m, I_d and I_p are the model's own (checked against the integrals above). The
// shaft bends under the support forces (k/k_shaft ≈ 5e-6, k_shaft = 48EI/L³) and under its own
// inertia loads at the forward whirl's 930 rad/s (≈ m_shaft ω² L²/12 / (k_shaft L²/4) ≈ 6e-6;
// with a steel shaft 2e-4, which is why the shaft is light): 2e-5 relative bounds both. Ω =
// 500 rad/s puts the backward tilt (111 rad/s) below the translation (139) and the forward one
// (930) above it; the first bending mode is above 1e4 rad/s.
TEST(FiniteElementRotor, GyroscopicSplitOfARigidRotorOnSprings) {
  RotorGeometry g;
  g.materials = {{"stiff", 1e13, 1e13 / 2.6, 100.0}};
  g.shaft = {cylinder(0.5, 0.1)};
  g.disks = {{"disk", 0.25, 10.0, 0.2, 0.12}};
  g.max_element_length_m = 0.05;
  const double k = 1e5;
  g.supports = {{"left", 0.0, k, 0.0, 0.0, k}, {"right", 0.5, k, 0.0, 0.0, k}};
  const FiniteElementRotor r = build_finite_element_rotor(g);
  const RotorMassProperties p = rotor_mass_properties(r);
  ASSERT_NEAR(p.center_of_gravity_m, 0.25, 1e-12);
  const double speed = 500.0;
  const double kt = 2.0 * k * 0.25 * 0.25;
  const double root =
      std::sqrt(std::pow(p.polar_inertia_kg_m2 * speed, 2) + 4.0 * p.diametral_inertia_kg_m2 * kt);
  const double forward = (p.polar_inertia_kg_m2 * speed + root) / (2.0 * p.diametral_inertia_kg_m2);
  const double backward =
      (-p.polar_inertia_kg_m2 * speed + root) / (2.0 * p.diametral_inertia_kg_m2);
  const double translation = std::sqrt(2.0 * k / p.mass_kg);
  const auto poles = supported_rotor_poles(r, speed);
  ASSERT_TRUE(poles.has_value());
  ASSERT_EQ(poles->size(), static_cast<std::size_t>(4 * r.num_dofs()));
  // The three lowest positive frequencies: backward tilt, translation (twice: x and y), forward.
  std::vector<double> low;
  for (const std::complex<double>& z : *poles) {
    if (z.imag() > 0.0 && z.imag() < 1e4) low.push_back(z.imag());
  }
  std::sort(low.begin(), low.end());
  ASSERT_EQ(low.size(), 4u);
  const double expected[] = {backward, translation, translation, forward};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(low[i] / expected[i], 1.0, 2e-5) << i;
  EXPECT_LT(backward, translation);  // the split is real: Ω I_p moves the tilt across
  EXPECT_GT(forward, translation);
}

// A peer: ROSS's rotor_example() (petrobras/ross, ross/rotor_assembly.py): a 1.5 m solid shaft
// of 50 mm in six 0.25 m Timoshenko elements (steel E = 211 GPa, G = 81.2 GPa, ρ = 7810 kg/m³),
// disks at nodes 2 and 4 given by their geometry (width 70 mm, bore 50 mm, outer 280 and
// 350 mm), bearings at both ends with k_xx = 1e6, k_yy = 0.8e6 N/m, no damping. Its doctest
// prints np.round(rotor.wd[:4]) = [83, 87, 255, 274] rad/s at standstill: ambra's four lowest
// frequencies on the same mesh must round to the same integers (ROSS gives no more digits).
TEST(FiniteElementRotor, RossRotorExampleFrequencies) {
  RotorGeometry g;
  g.materials = {{"steel", 211e9, 81.2e9, 7810.0}};
  g.shaft = {cylinder(1.5, 0.05)};
  g.max_element_length_m = 0.25;
  for (const auto& [z, outer] : {std::pair{0.5, 0.28}, std::pair{1.0, 0.35}}) {
    const double m = 7810.0 * kPi * (outer * outer - 0.05 * 0.05) * 0.07 / 4.0;
    const double ip = m * (outer * outer + 0.05 * 0.05) / 8.0;
    g.disks.push_back({"disk", z, m, ip, ip / 2.0 + m * 0.07 * 0.07 / 12.0});
  }
  g.supports = {{"left", 0.0, 1e6, 0.0, 0.0, 0.8e6}, {"right", 1.5, 1e6, 0.0, 0.0, 0.8e6}};
  const FiniteElementRotor r = build_finite_element_rotor(g);
  ASSERT_EQ(r.num_nodes(), 7);
  const auto poles = supported_rotor_poles(r, 0.0);
  ASSERT_TRUE(poles.has_value());
  std::vector<double> w;
  for (const std::complex<double>& z : *poles) {
    if (z.imag() > 1.0) w.push_back(z.imag());
  }
  std::sort(w.begin(), w.end());
  ASSERT_GE(w.size(), 4u);
  const double ross[] = {83.0, 87.0, 255.0, 274.0};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(std::round(w[i]), ross[i]) << w[i];
}

// Friswell, Penny, Garvey and Lees, "Dynamics of Rotating Machines" (2010), examples 5.9.1
// (isotropic bearings), 5.9.2 (anisotropic) and 5.9.9 (overhung disk), as ROSS rebuilds and
// checks them (petrobras/ross, ross/tests/test_examples.py, rotor_example1..3, asserted there to
// 1e-3 relative): the shaft of the ROSS peer test above (1.5 m, 50 mm, steel E = 211 GPa,
// G = 81.2 GPa, ρ = 7810 kg/m³) in six Timoshenko elements of 0.25 m, the disks from their
// geometry. The lowest six natural frequencies |λ| [rad/s] at 0 and 4000 1/min, printed with
// two decimals; ambra's agree to the printed digits: 1e-4 relative covers the rounding of the
// smallest (76.19: 6.6e-5). ROSS builds 5.9.2 with 48 elements; its printed values are those
// of six (ambra's 48-element model gives 679.30 and 716.56 for the fifth and sixth, 3e-4 below
// the printed 679.49 and 716.79, as a refined mesh converges from above; ROSS's 1e-3 passes
// either), so six it is here.
struct FriswellExample {
  const char* name;
  double element;
  std::vector<std::pair<double, double>> disks;  // position [m], outer diameter [m]
  std::vector<double> supports;                  // positions [m]
  double kxx, kyy;
  std::vector<double> standstill, at_4000_rpm;
};

TEST(FiniteElementRotor, FriswellExamplesAsRossChecksThem) {
  const std::vector<FriswellExample> examples = {
      {"5.9.1",
       0.25,
       {{0.5, 0.28}, {1.0, 0.35}},
       {0.0, 1.5},
       1e6,
       1e6,
       {86.66, 86.66, 274.31, 274.31, 716.78, 716.78},
       {85.39, 87.80, 251.78, 294.71, 600.18, 827.08}},
      {"5.9.2",
       0.25,
       {{0.5, 0.28}, {1.0, 0.35}},
       {0.0, 1.5},
       1e6,
       8e5,
       {82.65, 86.66, 254.52, 274.31, 679.49, 716.79},
       {82.33, 86.86, 239.64, 287.25, 583.49, 806.89}},
      {"5.9.9",
       0.25,
       {{1.5, 0.35}},
       {0.0, 1.0},
       1e7,
       1e7,
       {90.14, 90.14, 630.73, 630.73, 830.43, 830.43},
       {76.19, 103.91, 565.99, 634.23, 647.75, 1174.2}},
  };
  for (const FriswellExample& x : examples) {
    RotorGeometry g;
    g.materials = {{"steel", 211e9, 81.2e9, 7810.0}};
    g.shaft = {cylinder(1.5, 0.05)};
    g.max_element_length_m = x.element;
    for (const auto& [z, outer] : x.disks) {
      const double m = 7810.0 * kPi * (outer * outer - 0.05 * 0.05) * 0.07 / 4.0;
      const double ip = m * (outer * outer + 0.05 * 0.05) / 8.0;
      g.disks.push_back({"disk", z, m, ip, ip / 2.0 + m * 0.07 * 0.07 / 12.0});
    }
    for (const double z : x.supports) g.supports.push_back({"bearing", z, x.kxx, 0.0, 0.0, x.kyy});
    const FiniteElementRotor r = build_finite_element_rotor(g);
    for (const bool spinning : {false, true}) {
      const auto poles = supported_rotor_poles(r, spinning ? 4000.0 * kPi / 30.0 : 0.0);
      ASSERT_TRUE(poles.has_value());
      std::vector<double> w;
      for (const std::complex<double>& z : *poles) {
        if (z.imag() > 0.0) w.push_back(std::abs(z));
      }
      std::sort(w.begin(), w.end());
      const std::vector<double>& expected = spinning ? x.at_4000_rpm : x.standstill;
      ASSERT_GE(w.size(), expected.size());
      for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_NEAR(w[i] / expected[i], 1.0, 1e-4)
            << "example " << x.name << (spinning ? " at 4000 1/min" : " at standstill") << ", mode "
            << i << ": " << w[i];
      }
    }
  }
}

// Rayleigh damping of the shaft through the modal reduction: keeping every mode, the physical
// damping C = MΦ diag(α + βω²) ΦᵀM is αM + βK less α on the rigid-body modes (which get none:
// α(M − MΦ_rΦ_rᵀM)), because ΦᵀMΦ = I gives MΦΦᵀM = M and MΦΩ²ΦᵀM = K. The eigenvectors are
// accurate to ~1e-12 relative on a 40-element mesh: 1e-9 of ‖αM + βK‖.
TEST(FiniteElementRotor, RayleighDampingIsAlphaMPlusBetaK) {
  const FiniteElementRotor r = build_finite_element_rotor(uniform_beam(0.8, 0.06, 0.02, 40));
  const FreeFreeModes modes = free_free_modes(r).value();
  ModalReductionOptions rayleigh;
  rayleigh.rayleigh_mass_per_s = 3.0;
  rayleigh.rayleigh_stiffness_s = 2e-5;
  const ModalRotor all =
      reduce_to_modal_rotor(r, modes, keep_every_mode(rayleigh, r.num_dofs() - 2));
  const MatrixXd mr = r.mass * modes.shapes.leftCols(2);
  const MatrixXd expected = 3.0 * (r.mass - mr * mr.transpose()) + 2e-5 * r.stiffness;
  EXPECT_LT((physical_damping(r, modes, all) - expected).norm(),
            1e-9 * (3.0 * r.mass + 2e-5 * r.stiffness).norm());
  EXPECT_EQ(all.damping(0, 0), 0.0);
  EXPECT_EQ(all.damping(1, 1), 0.0);
  const double w = modes.frequencies_rad_s(2);
  EXPECT_DOUBLE_EQ(all.damping(2, 2), 3.0 + 2e-5 * w * w);
  ModalReductionOptions both = rayleigh;
  both.damping_ratios = {0.01};
  EXPECT_THROW(both.validate(), std::invalid_argument);
}

// Every plane gets its own node: a support, a disk, a bearing and a sensor between the uniform
// mesh's nodes (every 50 mm) are nodes of the mesh, exactly where the file puts them.
TEST(FiniteElementRotor, EveryPlaneIsANode) {
  RotorGeometry g = uniform_beam(0.8, 0.06, 0.0, 16);
  g.supports = {{"seal", 0.123, 1e5, 0.0, 0.0, 1e5}};
  g.disks = {{"disk", 0.611, 1.0, 0.002, 0.0015}};
  g.bearing_positions_m = {0.207};
  g.sensor_positions_m = {0.333};
  const FiniteElementRotor r = build_finite_element_rotor(g);
  EXPECT_EQ(r.node_positions_m(r.support_nodes.at(0)), 0.123);
  EXPECT_EQ(r.node_positions_m(r.bearing_nodes.at(0)), 0.207);
  EXPECT_EQ(r.node_positions_m(r.sensor_nodes.at(0)), 0.333);
  EXPECT_TRUE((r.node_positions_m.array() == 0.611).any());
  for (Eigen::Index i = 0; i + 1 < r.node_positions_m.size(); ++i) {
    EXPECT_LE(r.node_positions_m(i + 1) - r.node_positions_m(i), 0.05 * (1.0 + 1e-12)) << i;
  }
}

// Bad geometry gets a message naming the field.
TEST(FiniteElementRotor, BadGeometryIsRefusedByField) {
  const auto message = [](const RotorGeometry& g) {
    try {
      g.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  RotorGeometry g = uniform_beam(0.5, 0.05, 0.0, 10);
  RotorGeometry bad = g;
  bad.shaft[0].inner_diameter_left_m = 0.05;
  EXPECT_NE(message(bad).find("rotor.shaft[0].inner_diameter_left"), std::string::npos);
  bad = g;
  bad.shaft[0].length_m = -1.0;
  EXPECT_NE(message(bad).find("rotor.shaft[0].length"), std::string::npos);
  bad = g;
  bad.materials[0].shear_modulus_pa = bad.materials[0].youngs_modulus_pa / 2.9;  // ν = 0.45 fine
  EXPECT_EQ(message(bad), "accepted");
  bad.materials[0].shear_modulus_pa = bad.materials[0].youngs_modulus_pa / 3.2;  // ν = 0.6
  EXPECT_NE(message(bad).find("Poisson"), std::string::npos);
  bad = g;
  bad.materials[0] = {"rubber-like", 1e4, 1e4 / 2.6, 1000.0};  // the softest E, ν = 0.3: accepted
  EXPECT_EQ(message(bad), "accepted");
  bad = g;
  bad.materials[0].density_kg_m3 = 1e300;
  EXPECT_NE(message(bad).find("materials[0].rho"), std::string::npos);
  bad = g;
  bad.bearing_positions_m = {0.6};
  EXPECT_NE(message(bad).find("bearings[0].position"), std::string::npos);
  bad = g;
  bad.disks = {{"d", 0.2, 1.0, 0.03, 0.01}};  // I_p > 2 I_d
  EXPECT_NE(message(bad).find("rotor.disks[0].polar_inertia"), std::string::npos);
  bad = g;
  bad.max_element_length_m = 1e-6;
  EXPECT_NE(message(bad).find("max_element_length"), std::string::npos);
  bad = g;
  bad.shaft[0].material = 1;
  EXPECT_NE(message(bad).find("rotor.shaft[0].material"), std::string::npos);

  ModalReductionOptions options;
  options.bending_modes = 40;  // the 10-element mesh has 18
  const FiniteElementRotor r = build_finite_element_rotor(g);
  EXPECT_THROW(reduce_to_modal_rotor(r, free_free_modes(r).value(), options),
               std::invalid_argument);
}

}  // namespace
}  // namespace ambra::models
