#pragma once

#include <string>
#include <vector>

namespace ambra::models {

/// An isotropic, linear elastic material. SI units throughout.
struct Material {
  std::string name;
  double youngs_modulus_pa = 0.0;  ///< E [Pa], > 0
  double shear_modulus_pa = 0.0;   ///< G [Pa], > 0; E/(2(1 + ν)) for a Poisson ratio ν
  double density_kg_m3 = 0.0;      ///< ρ [kg/m³], > 0
};

/// G = E/(2(1 + ν)): the shear modulus of an isotropic material of Poisson ratio ν ∈ (−1, 0.5).
/// Throws std::invalid_argument for a ν outside that range.
double shear_modulus_from_poisson(double youngs_modulus_pa, double poisson_ratio);

/// One shaft section, a hollow circular cylinder or cone between axial positions z and
/// z + length_m (sections follow one another along the axis without gaps). The diameters at its
/// left and right ends describe a cone; equal ones a cylinder.
///
/// A section may carry non-structural mass: a lamination stack, a sleeve, a shrink fit adds mass
/// and inertia but no bending stiffness. `added_*` are totals over the section, distributed
/// uniformly along it; each thin slice of it has the diametral inertia of a thin disk, half its
/// polar one, so the added part's diametral inertia about the section's centre is
/// m·L²/12 + I_p/2, that of an axisymmetric cylinder. (A body that is not, an impeller: a
/// RigidDisk.) And the diameter that carries the bending may differ from the one that carries
/// mass (`stiffness_outer_diameter_m`, e.g. a splined or keyed shaft).
struct ShaftSection {
  double length_m = 0.0;                   ///< > 0
  double outer_diameter_left_m = 0.0;      ///< > 0
  double outer_diameter_right_m = 0.0;     ///< > 0
  double inner_diameter_left_m = 0.0;      ///< ≥ 0, < outer
  double inner_diameter_right_m = 0.0;     ///< ≥ 0, < outer
  int material = 0;                        ///< index into RotorGeometry::materials
  double added_mass_kg = 0.0;              ///< non-structural mass over the section, ≥ 0
  double added_polar_inertia_kg_m2 = 0.0;  ///< its polar inertia, ≥ 0
  /// The outer diameter that carries bending and shear, when it is not the mass diameter (a
  /// cylinder: the same at both ends); 0: the mass diameters.
  double stiffness_outer_diameter_m = 0.0;
};

/// A rigid disk (impeller, thrust collar, coupling hub) at an axial position: mass and inertias
/// about its own centre, which lies on the axis at position_m.
struct RigidDisk {
  std::string name;
  double position_m = 0.0;
  double mass_kg = 0.0;                  ///< ≥ 0
  double polar_inertia_kg_m2 = 0.0;      ///< I_p ≥ 0
  double diametral_inertia_kg_m2 = 0.0;  ///< I_d ≥ 0
};

/// A passive support at an axial position: the touchdown bearing in contact, a seal, a test
/// rig's springs. Force on the rotor −[k_xx k_xy; k_yx k_yy][x; y] − [c_xx c_xy; c_yx c_yy][ẋ; ẏ]
/// at that position [N/m, N·s/m]; cross-coupled terms make it anisotropic or circulatory.
struct PassiveSupport {
  std::string name;
  double position_m = 0.0;
  double k_xx = 0.0, k_xy = 0.0, k_yx = 0.0, k_yy = 0.0;
  double c_xx = 0.0, c_xy = 0.0, c_yx = 0.0, c_yy = 0.0;
};

/// A rotor described by its geometry: the shaft from z = 0 (its left end) in axial order, rigid
/// disks, and the axial positions of the bearing (actuator) planes and of the sensor planes.
/// The rotor is axisymmetric: the same in the x–z and the y–z plane.
struct RotorGeometry {
  std::vector<Material> materials;
  std::vector<ShaftSection> shaft;
  std::vector<RigidDisk> disks;
  std::vector<double> bearing_positions_m;  ///< one per radial bearing, in [0, length]
  std::vector<double> sensor_positions_m;   ///< one per sensor plane, in [0, length]
  /// For the rotor's own analyses (its Campbell diagram on supports); the machine model's
  /// bearings are the AMBs.
  std::vector<PassiveSupport> supports;
  /// The longest element of the mesh; nodes are also forced at every section end, disk,
  /// bearing and sensor position.
  double max_element_length_m = 0.0;
  /// Timoshenko's shear deformation and the rotary inertia of the shaft's cross-sections;
  /// both off give the Euler–Bernoulli beam (for comparison with its textbook frequencies).
  bool shear_deformation = true;
  bool rotary_inertia = true;

  double length_m() const;

  /// Throws std::invalid_argument naming the field (`rotor.shaft[2].inner_diameter_left_m`)
  /// and what it must be.
  void validate() const;
};

/// Cowper's shear coefficient of a hollow circular section, κ = 6(1 + ν)(1 + m²)² /
/// ((7 + 6ν)(1 + m²)² + (20 + 12ν)m²), m = d_i/d_o (Cowper 1966, "The shear coefficient in
/// Timoshenko's beam theory", J. Appl. Mech. 33, table 1); a solid section (m = 0) gives
/// 6(1 + ν)/(7 + 6ν). ν = E/(2G) − 1.
double cowper_shear_coefficient(double inner_over_outer, double poisson_ratio);

}  // namespace ambra::models
