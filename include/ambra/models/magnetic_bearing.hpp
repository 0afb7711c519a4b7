#pragma once

#include <span>
#include <vector>

namespace ambra::models {

/// Frohlich–Kennelly law of a soft-magnetic steel, for H ≥ 0 and odd in H:
///   B(H) = μ0 H + J_s H / (H + H_a),
/// J_s the saturation polarization [T], H_a the field at half of J_s [A/m]. Initial relative
/// permeability 1 + J_s/(μ0 H_a); B never stops rising with the μ0 H of vacuum. The parameter
/// choice for non-oriented electrical steel is derived in docs/large-signal.md.
struct FrohlichKennellyLaw {
  double saturation_polarization_t = 0.0;  ///< J_s [T]
  double knee_field_a_per_m = 0.0;         ///< H_a [A/m]
};

/// B(H) of the law [T], H in A/m.
double flux_density_from_field(const FrohlichKennellyLaw& law, double mu0, double field_a_per_m);
/// The inverse H(B) [A/m]: the positive root of μ0 H² + (μ0 H_a + J_s − |B|) H − |B| H_a = 0,
/// with the sign of B. Finite for every finite B.
double field_from_flux_density(const FrohlichKennellyLaw& law, double mu0, double flux_density_t);
/// Differential permeability dB/dH = μ0 + J_s H_a / (|H| + H_a)² [H/m].
double differential_permeability(const FrohlichKennellyLaw& law, double mu0, double field_a_per_m);

/// The law through two points (H1, B1), (H2, B2) of a magnetization curve, H1 < H2, in polarization
/// J = B − μ0 H: J_s = (H1 − H2)/(H1/J1 − H2/J2), H_a = H1 (J_s/J1 − 1). Throws
/// std::invalid_argument unless 0 < H1 < H2, 0 < J1 < J2 and J1/H1 > J2/H2 (a saturating curve).
FrohlichKennellyLaw fit_frohlich_kennelly(double mu0, double field1_a_per_m, double flux_density1_t,
                                          double field2_a_per_m, double flux_density2_t);

/// One piece of the iron loop of an electromagnet: length along the flux [m] and cross-section
/// normal to it [m²]; it carries the full pole flux Φ, so B = Φ / cross_section.
struct IronSegment {
  double length_m = 0.0;
  double cross_section_m2 = 0.0;
};

/// One radial bearing axis: two opposing electromagnets, magnet 1 pulling toward +x at gap
/// g1 = g0 − x cos α with coil current i1 = max(i0 + i_c, 0), magnet 2 pulling toward −x at
/// g2 = g0 + x cos α with i2 = max(i0 − i_c, 0) (differential bias, unipolar amplifiers).
/// An electromagnet has `poles_per_magnet` poles, all at ±α to the axis, paired into horseshoes
/// (two gaps in series, N_p turns on each pole, all coils of a magnet in series). The loop of one
/// horseshoe is N_p i·2 = Φ·2g/(μ0 A_g) + Σ_k l_k H(Φ/A_k) (paper 000 section 2 computes the same
/// quantities with FEM; docs/large-signal.md). Fringing, leakage and eddy currents are neglected.
/// SI units throughout.
struct RadialBearingAxisParameters {
  double mu0 = 4e-7 * 3.14159265358979323846;  ///< permeability of vacuum [H/m]
  double turns_per_pole = 0.0;                 ///< N_p [-]
  int poles_per_magnet = 2;                    ///< P, even, ≥ 2 [-]
  double pole_angle_rad = 0.0;                 ///< α, pole axis to bearing axis, [0, π/2) [rad]
  double pole_face_area_m2 = 0.0;              ///< A_g, per pole [m²]
  double nominal_gap_m = 0.0;                  ///< g0, radial gap of a centred rotor [m]
  std::vector<IronSegment> iron_path;          ///< one horseshoe's iron loop, ≥ 1 segment
  FrohlichKennellyLaw iron;                    ///< B–H law of stator and rotor laminations
  double bias_current_a = 0.0;                 ///< i0 [A]
  double max_current_a = 0.0;                  ///< amplifier current limit, > i0 [A]
  double max_voltage_v = 0.0;                  ///< amplifier voltage limit [V]
  double coil_resistance_ohm = 0.0;            ///< R of one magnet's coils in series, ≥ 0 [Ω]

  /// Throws std::invalid_argument naming the first field that is not as expected: finite and
  /// positive, P even and ≥ 2, α in [0, π/2), i_max > i0, every iron segment finite and positive,
  /// R finite and ≥ 0.
  void validate() const;
};

enum class SolveStatus { kConverged, kIterationLimit };

/// The solved magnetic circuit of one electromagnet at coil current i and gap g.
struct MagnetFlux {
  double flux_wb = 0.0;                   ///< Φ through each pole [Wb]
  double gap_flux_density_t = 0.0;        ///< Φ / A_g [T]
  double peak_iron_flux_density_t = 0.0;  ///< max_k |Φ| / A_k [T]
  double dflux_dcurrent = 0.0;            ///< ∂Φ/∂i = 2 N_p / R'(Φ) [Wb/A]
  double dflux_dgap = 0.0;                ///< ∂Φ/∂g = −(2Φ/(μ0 A_g)) / R'(Φ) [Wb/m]
  int iterations = 0;
  SolveStatus status = SolveStatus::kConverged;
};

/// Solves N_p i·2 = 2gΦ/(μ0 A_g) + Σ l_k H(Φ/A_k) for Φ by Newton's method safeguarded by
/// bisection on the bracket [0, 2 N_p |i| μ0 A_g/(2g)]; the residual is increasing and convex in
/// Φ, so the solve converges for every finite i, g > 0; the derivatives follow by implicit
/// differentiation, R'(Φ) = 2g/(μ0 A_g) + Σ l_k / (A_k dB/dH). Throws std::invalid_argument for
/// non-finite i or g ≤ 0.
MagnetFlux solve_magnet_flux(const RadialBearingAxisParameters& p, double current_a, double gap_m);

/// The circuit read the other way, explicit in the flux (no solve): the coil current that drives
/// pole flux Φ across gap g, i = [Φ·2g/(μ0 A_g) + Σ_k l_k H(Φ/A_k)] / (2 N_p) [A], odd in Φ. The
/// time-domain simulation carries Φ as the state, so that Faraday's law dψ/dt = u − R i with
/// ψ = P N_p Φ needs no inner iteration. Needs p valid (not checked here, for speed) and g > 0.
double current_from_flux(const RadialBearingAxisParameters& p, double flux_wb, double gap_m);

/// The magnet's pull for pole flux Φ [N]: P cos α Φ² / (2 μ0 A_g) (Maxwell stress, projected).
double force_from_flux(const RadialBearingAxisParameters& p, double flux_wb);

/// One electromagnet's force along the bearing axis and its coil quantities.
struct MagnetState {
  double current_a = 0.0;
  double gap_m = 0.0;
  MagnetFlux flux;
  double force_n = 0.0;             ///< P cos α Φ²/(2 μ0 A_g), Maxwell stress projected [N]
  double dforce_dcurrent = 0.0;     ///< ∂F/∂i [N/A]
  double dforce_dgap = 0.0;         ///< ∂F/∂g [N/m], ≤ 0
  double flux_linkage_wb = 0.0;     ///< ψ = P N_p Φ [Wb]
  double inductance_h = 0.0;        ///< L_dyn = ∂ψ/∂i = P N_p ∂Φ/∂i [H]
  double dflux_linkage_dgap = 0.0;  ///< ∂ψ/∂g [Wb/m], the motion-induced voltage per gap speed
};
MagnetState evaluate_magnet(const RadialBearingAxisParameters& p, double current_a, double gap_m);

/// The axis at control current i_c and displacement x with its linearization
/// f ≈ f0 + k_C Δi_c + k_p Δx (paper 000 eq. A1, k_p > 0 a negative stiffness):
///   f = F1 − F2,  k_C = ∂f/∂i_c,  k_p = ∂f/∂x = −cos α (∂F1/∂g + ∂F2/∂g).
struct AxisState {
  MagnetState magnet1;  ///< pulls toward +x
  MagnetState magnet2;  ///< pulls toward −x
  double force_n = 0.0;
  double current_stiffness_n_per_a = 0.0;   ///< k_C [N/A]
  double position_stiffness_n_per_m = 0.0;  ///< k_p [N/m]
  /// Inductance of the control path [H]: the mean L_dyn of the coils that carry current
  /// (differential drive, u_c = (u1 − u2)/2 = ½(L1 + L2) di_c/dt); L1 alone once i2 is clipped.
  double control_inductance_h = 0.0;
  SolveStatus status = SolveStatus::kConverged;  ///< iteration_limit if either solve hit it
};

/// Throws std::invalid_argument for non-finite i_c or x, or |x| cos α ≥ g0 (a closed gap).
AxisState evaluate_axis(const RadialBearingAxisParameters& p, double control_current_a,
                        double displacement_m);
/// f(i_c, x) [N].
double axis_force(const RadialBearingAxisParameters& p, double control_current_a,
                  double displacement_m);

enum class OperatingPointStatus { kFound, kExceedsCurrentLimit, kIterationLimit };

/// The control current that carries a static load with the rotor at x: f(i_c, x) = load, with
/// |i_c| ≤ i_max − i0 so no coil exceeds the amplifier limit; beyond that the limit current is
/// returned with status kExceedsCurrentLimit. f is increasing in i_c; Newton on k_C with a
/// bisection safeguard.
struct StaticOperatingPoint {
  double load_n = 0.0;
  double control_current_a = 0.0;
  AxisState state;
  OperatingPointStatus status = OperatingPointStatus::kFound;
};
StaticOperatingPoint find_static_operating_point(const RadialBearingAxisParameters& p,
                                                 double load_n, double displacement_m = 0.0);

/// Static load capacity along the axis with the rotor centred [N]: f at i1 = i_max, i2 = 0.
double load_capacity(const RadialBearingAxisParameters& p);

/// One point of the airgap × static-load sweep: the parameters with nominal_gap_m = gap_m.
struct SpreadPoint {
  double gap_m = 0.0;
  StaticOperatingPoint operating_point;
};
std::vector<SpreadPoint> sweep_gap_and_load(const RadialBearingAxisParameters& p,
                                            std::span<const double> gaps_m,
                                            std::span<const double> loads_n);

/// The spread over the points that were found, summarized the way paper 000 section 2 sets its
/// nominal values: k_C,nom = (min + max)/2; k_p,nom = k_p at the point of smallest k_C (the most
/// loaded), so that k_C,min/k_p,nom is that point's true ratio.
struct ParameterSpread {
  double current_stiffness_min = 0.0, current_stiffness_max = 0.0, current_stiffness_nominal = 0.0;
  double position_stiffness_min = 0.0, position_stiffness_max = 0.0;
  double position_stiffness_at_min_current_stiffness = 0.0;
  double inductance_min_h = 0.0, inductance_max_h = 0.0;
  int points_used = 0;
};
ParameterSpread summarize_spread(std::span<const SpreadPoint> points);

}  // namespace ambra::models
