#include "ambra/models/rotor_geometry.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ambra/numerics/argument_checks.hpp"

namespace ambra::models {

namespace {

using numerics::require_in_closed;

// The ranges of the physical inputs: wide enough for every machine built (rubber to diamond,
// aerogel to osmium, a micro-rotor to a turbine-generator shaft), narrow enough that 1e300 and
// 1e-300 are refused as the typing errors they are before they overflow a matrix entry.
constexpr double kMinModulus = 1e4, kMaxModulus = 1e13;  // Pa
constexpr double kMinDensity = 1.0, kMaxDensity = 1e5;   // kg/m³
constexpr double kMinLength = 1e-6, kMaxLength = 100.0;  // m
constexpr double kMaxDiameter = 10.0;                    // m
constexpr double kMaxAddedMass = 1e6;                    // kg
constexpr double kMaxInertia = 1e6;                      // kg·m²
constexpr double kMaxSupportStiffness = 1e12;            // N/m
constexpr double kMaxSupportDamping = 1e9;               // N·s/m
// Beyond this many elements a dense eigenproblem of 2(N+1) unknowns takes minutes: refused.
constexpr double kMaxElements = 1000.0;

std::string indexed(const char* table, std::size_t i, const char* field) {
  return std::string(table) + "[" + std::to_string(i) + "]." + field;
}

}  // namespace

double shear_modulus_from_poisson(double youngs_modulus_pa, double poisson_ratio) {
  require_in_closed(youngs_modulus_pa, kMinModulus, kMaxModulus, "E");
  numerics::require_in_open(poisson_ratio, -1.0, 0.5, "nu");
  return youngs_modulus_pa / (2.0 * (1.0 + poisson_ratio));
}

double cowper_shear_coefficient(double inner_over_outer, double poisson_ratio) {
  const double m2 = inner_over_outer * inner_over_outer;
  const double a = (1.0 + m2) * (1.0 + m2);
  return 6.0 * (1.0 + poisson_ratio) * a /
         ((7.0 + 6.0 * poisson_ratio) * a + (20.0 + 12.0 * poisson_ratio) * m2);
}

double RotorGeometry::length_m() const {
  double length = 0.0;
  for (const ShaftSection& s : shaft) length += s.length_m;
  return length;
}

void RotorGeometry::validate() const {
  if (materials.empty()) {
    throw std::invalid_argument("materials: a rotor by geometry needs at least one material");
  }
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const Material& m = materials[i];
    require_in_closed(m.youngs_modulus_pa, kMinModulus, kMaxModulus, indexed("materials", i, "E"));
    // G = E/(2(1 + ν)) with ν < 0.5 is above E/3: the softest accepted E allows that G.
    require_in_closed(m.shear_modulus_pa, kMinModulus / 3.0, kMaxModulus,
                      indexed("materials", i, "G"));
    require_in_closed(m.density_kg_m3, kMinDensity, kMaxDensity, indexed("materials", i, "rho"));
    const double nu = m.youngs_modulus_pa / (2.0 * m.shear_modulus_pa) - 1.0;
    if (!(nu > -1.0 && nu < 0.5)) {
      numerics::reject_argument(indexed("materials", i, "G"), m.shear_modulus_pa,
                                "must give a Poisson ratio E/(2G) - 1 in (-1, 0.5), got " +
                                    numerics::shortest_decimal(nu));
    }
  }
  if (shaft.empty()) {
    throw std::invalid_argument("rotor.shaft: a rotor by geometry needs at least one section");
  }
  for (std::size_t i = 0; i < shaft.size(); ++i) {
    const ShaftSection& s = shaft[i];
    require_in_closed(s.length_m, kMinLength, kMaxLength, indexed("rotor.shaft", i, "length"));
    const std::pair<double, double> ends[] = {{s.outer_diameter_left_m, s.inner_diameter_left_m},
                                              {s.outer_diameter_right_m, s.inner_diameter_right_m}};
    const char* outer_names[] = {"outer_diameter_left", "outer_diameter_right"};
    const char* inner_names[] = {"inner_diameter_left", "inner_diameter_right"};
    for (int e = 0; e < 2; ++e) {
      const auto [outer, inner] = ends[e];
      require_in_closed(outer, kMinLength, kMaxDiameter, indexed("rotor.shaft", i, outer_names[e]));
      require_in_closed(inner, 0.0, kMaxDiameter, indexed("rotor.shaft", i, inner_names[e]));
      if (!(inner < outer)) {
        numerics::reject_argument(
            indexed("rotor.shaft", i, inner_names[e]), inner,
            "must be less than the outer diameter " + numerics::shortest_decimal(outer));
      }
    }
    if (s.material < 0 || static_cast<std::size_t>(s.material) >= materials.size()) {
      throw std::invalid_argument(indexed("rotor.shaft", i, "material") + " = " +
                                  std::to_string(s.material) + ": must name one of the " +
                                  std::to_string(materials.size()) + " materials");
    }
    require_in_closed(s.added_mass_kg, 0.0, kMaxAddedMass, indexed("rotor.shaft", i, "added_mass"));
    require_in_closed(s.added_polar_inertia_kg_m2, 0.0, kMaxInertia,
                      indexed("rotor.shaft", i, "added_polar_inertia"));
    if (s.stiffness_outer_diameter_m != 0.0) {
      require_in_closed(s.stiffness_outer_diameter_m, kMinLength, kMaxDiameter,
                        indexed("rotor.shaft", i, "stiffness_diameter"));
      const double inner = std::max(s.inner_diameter_left_m, s.inner_diameter_right_m);
      if (!(s.stiffness_outer_diameter_m > inner)) {
        numerics::reject_argument(
            indexed("rotor.shaft", i, "stiffness_diameter"), s.stiffness_outer_diameter_m,
            "must exceed the inner diameter " + numerics::shortest_decimal(inner));
      }
    }
  }
  const double length = length_m();
  require_in_closed(length, kMinLength, kMaxLength, "rotor.shaft (total length)");
  for (std::size_t i = 0; i < disks.size(); ++i) {
    const RigidDisk& d = disks[i];
    require_in_closed(d.position_m, 0.0, length, indexed("rotor.disks", i, "position"));
    require_in_closed(d.mass_kg, 0.0, kMaxAddedMass, indexed("rotor.disks", i, "mass"));
    require_in_closed(d.polar_inertia_kg_m2, 0.0, kMaxInertia,
                      indexed("rotor.disks", i, "polar_inertia"));
    require_in_closed(d.diametral_inertia_kg_m2, 0.0, kMaxInertia,
                      indexed("rotor.disks", i, "diametral_inertia"));
    // A body's principal moments obey I_z ≤ I_x + I_y: the polar at most twice the diametral
    // (equal for a thin disk); 1e-12 relative leaves the rounding of computed inertias.
    if (!(d.polar_inertia_kg_m2 <= 2.0 * d.diametral_inertia_kg_m2 * (1.0 + 1e-12))) {
      numerics::reject_argument(indexed("rotor.disks", i, "polar_inertia"), d.polar_inertia_kg_m2,
                                "must be at most twice the diametral inertia " +
                                    numerics::shortest_decimal(d.diametral_inertia_kg_m2) +
                                    " (no rigid body has I_z > I_x + I_y)");
    }
  }
  for (std::size_t i = 0; i < bearing_positions_m.size(); ++i) {
    require_in_closed(bearing_positions_m[i], 0.0, length,
                      "bearings[" + std::to_string(i) + "].position");
  }
  for (std::size_t i = 0; i < sensor_positions_m.size(); ++i) {
    require_in_closed(sensor_positions_m[i], 0.0, length,
                      "sensors[" + std::to_string(i) + "].position");
  }
  for (std::size_t i = 0; i < supports.size(); ++i) {
    const PassiveSupport& p = supports[i];
    require_in_closed(p.position_m, 0.0, length, indexed("rotor.supports", i, "position"));
    const std::pair<double, const char*> coefficients[] = {
        {p.k_xx, "k_xx"}, {p.k_xy, "k_xy"}, {p.k_yx, "k_yx"}, {p.k_yy, "k_yy"},
        {p.c_xx, "c_xx"}, {p.c_xy, "c_xy"}, {p.c_yx, "c_yx"}, {p.c_yy, "c_yy"}};
    for (const auto& [value, name] : coefficients) {
      // 1e12 N/m is a rigid support for any rotor (a 1 m steel shaft of 1 m diameter is 1e11);
      // 1e9 N·s/m damps any mode critically many times over.
      const double bound = name[0] == 'k' ? kMaxSupportStiffness : kMaxSupportDamping;
      require_in_closed(value, -bound, bound, indexed("rotor.supports", i, name));
    }
  }
  require_in_closed(max_element_length_m, length / kMaxElements, kMaxLength,
                    "rotor.mesh.max_element_length");
}

}  // namespace ambra::models
