#include "ambra/models/magnetic_bearing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "ambra/numerics/argument_checks.hpp"

namespace ambra::models {

using numerics::require_finite;
using numerics::require_positive;

double flux_density_from_field(const FrohlichKennellyLaw& law, double mu0, double field_a_per_m) {
  const double h = std::abs(field_a_per_m);
  const double b = mu0 * h + law.saturation_polarization_t * h / (h + law.knee_field_a_per_m);
  return std::copysign(b, field_a_per_m);
}

double field_from_flux_density(const FrohlichKennellyLaw& law, double mu0, double flux_density_t) {
  const double b = std::abs(flux_density_t);
  const double ha = law.knee_field_a_per_m;
  const double a = mu0 * ha + law.saturation_polarization_t - b;
  // sqrt(a² + 4 μ0 b H_a) as a hypot so that no square overflows at absurd flux densities.
  const double root = std::hypot(a, 2.0 * std::sqrt(mu0 * b * ha));
  // Each branch avoids the cancellation of the textbook root formula on its side of a = 0.
  const double h = a > 0.0 ? 2.0 * b * ha / (a + root) : (root - a) / (2.0 * mu0);
  return std::copysign(h, flux_density_t);
}

double differential_permeability(const FrohlichKennellyLaw& law, double mu0, double field_a_per_m) {
  const double denominator = std::abs(field_a_per_m) + law.knee_field_a_per_m;
  return mu0 + law.saturation_polarization_t * law.knee_field_a_per_m / (denominator * denominator);
}

FrohlichKennellyLaw fit_frohlich_kennelly(double mu0, double field1_a_per_m, double flux_density1_t,
                                          double field2_a_per_m, double flux_density2_t) {
  require_positive(field1_a_per_m, "H1");
  require_positive(field2_a_per_m, "H2");
  const double j1 = flux_density1_t - mu0 * field1_a_per_m;
  const double j2 = flux_density2_t - mu0 * field2_a_per_m;
  if (!(field1_a_per_m < field2_a_per_m && j1 > 0.0 && j1 < j2 &&
        j1 / field1_a_per_m > j2 / field2_a_per_m)) {
    throw std::invalid_argument(
        "fit_frohlich_kennelly: points must satisfy 0 < H1 < H2, 0 < J1 < J2 and "
        "J1/H1 > J2/H2 (a saturating curve)");
  }
  FrohlichKennellyLaw law;
  law.saturation_polarization_t =
      (field1_a_per_m - field2_a_per_m) / (field1_a_per_m / j1 - field2_a_per_m / j2);
  law.knee_field_a_per_m = field1_a_per_m * (law.saturation_polarization_t / j1 - 1.0);
  return law;
}

void RadialBearingAxisParameters::validate() const {
  require_positive(mu0, "mu0");
  require_positive(turns_per_pole, "turns_per_pole");
  if (poles_per_magnet < 2 || poles_per_magnet % 2 != 0) {
    throw std::invalid_argument("poles_per_magnet = " + std::to_string(poles_per_magnet) +
                                ": must be even and >= 2 (poles pair into horseshoes)");
  }
  if (!(std::isfinite(pole_angle_rad) && pole_angle_rad >= 0.0 &&
        pole_angle_rad < 0.5 * std::numbers::pi)) {
    throw std::invalid_argument("pole_angle_rad = " + std::to_string(pole_angle_rad) +
                                ": must be finite and in [0, pi/2)");
  }
  require_positive(pole_face_area_m2, "pole_face_area_m2");
  require_positive(nominal_gap_m, "nominal_gap_m");
  if (iron_path.empty()) {
    throw std::invalid_argument("iron_path: must have at least one segment");
  }
  for (std::size_t k = 0; k < iron_path.size(); ++k) {
    for (const auto& [value, field] :
         {std::pair{iron_path[k].length_m, "length_m"},
          std::pair{iron_path[k].cross_section_m2, "cross_section_m2"}}) {
      if (!(std::isfinite(value) && value > 0.0)) {
        throw std::invalid_argument("iron_path[" + std::to_string(k) + "]." + field + " = " +
                                    std::to_string(value) + ": must be finite and > 0");
      }
    }
  }
  require_positive(iron.saturation_polarization_t, "iron.saturation_polarization_t");
  require_positive(iron.knee_field_a_per_m, "iron.knee_field_a_per_m");
  require_positive(bias_current_a, "bias_current_a");
  require_positive(max_current_a, "max_current_a");
  if (!(max_current_a > bias_current_a)) {
    throw std::invalid_argument("max_current_a = " + std::to_string(max_current_a) +
                                ": must be > bias_current_a = " + std::to_string(bias_current_a));
  }
  require_positive(max_voltage_v, "max_voltage_v");
  if (!(std::isfinite(coil_resistance_ohm) && coil_resistance_ohm >= 0.0)) {
    throw std::invalid_argument("coil_resistance_ohm = " + std::to_string(coil_resistance_ohm) +
                                ": must be finite and >= 0");
  }
}

MagnetFlux solve_magnet_flux(const RadialBearingAxisParameters& p, double current_a, double gap_m) {
  p.validate();
  require_finite(current_a, "current_a");
  require_positive(gap_m, "gap_m");
  const double gap_reluctance = 2.0 * gap_m / (p.mu0 * p.pole_face_area_m2);
  const double mmf = 2.0 * p.turns_per_pole * std::abs(current_a);

  const auto iron_mmf = [&](double flux) {
    double sum = 0.0;
    for (const IronSegment& s : p.iron_path) {
      sum += s.length_m * field_from_flux_density(p.iron, p.mu0, flux / s.cross_section_m2);
    }
    return sum;
  };
  const auto slope = [&](double flux) {
    double sum = gap_reluctance;
    for (const IronSegment& s : p.iron_path) {
      const double h = field_from_flux_density(p.iron, p.mu0, flux / s.cross_section_m2);
      sum += s.length_m / (s.cross_section_m2 * differential_permeability(p.iron, p.mu0, h));
    }
    return sum;
  };

  MagnetFlux r;
  // The circuit is odd in i: solve for |i| and restore the sign.
  double flux = 0.0;
  if (mmf > 0.0) {
    // The iron only adds reluctance, so the air-only flux bounds the root from above.
    double lo = 0.0;
    double hi = mmf / gap_reluctance;
    flux = hi;
    constexpr int max_iterations = 200;
    r.status = SolveStatus::kIterationLimit;
    for (int it = 1; it <= max_iterations; ++it) {
      r.iterations = it;
      const double residual = gap_reluctance * flux + iron_mmf(flux) - mmf;
      if (residual > 0.0) {
        hi = flux;
      } else if (residual < 0.0) {
        lo = flux;
      } else {
        r.status = SolveStatus::kConverged;
        break;
      }
      const double newton = flux - residual / slope(flux);
      const double next = (newton > lo && newton < hi) ? newton : 0.5 * (lo + hi);
      const double step = std::abs(next - flux);
      flux = next;
      // The residual is convex, so Newton from above converges quadratically; the step bound is a
      // few ulps of the answer, below which the residual is rounding noise.
      if (step <= 4.0 * std::numeric_limits<double>::epsilon() * flux || hi - lo <= 0.0) {
        r.status = SolveStatus::kConverged;
        break;
      }
    }
  }
  const double total_slope = slope(flux);
  r.flux_wb = std::copysign(flux, current_a);
  r.gap_flux_density_t = r.flux_wb / p.pole_face_area_m2;
  for (const IronSegment& s : p.iron_path) {
    r.peak_iron_flux_density_t = std::max(r.peak_iron_flux_density_t, flux / s.cross_section_m2);
  }
  r.dflux_dcurrent = 2.0 * p.turns_per_pole / total_slope;
  r.dflux_dgap = -(2.0 * r.flux_wb / (p.mu0 * p.pole_face_area_m2)) / total_slope;
  return r;
}

double current_from_flux(const RadialBearingAxisParameters& p, double flux_wb, double gap_m) {
  double mmf = flux_wb * 2.0 * gap_m / (p.mu0 * p.pole_face_area_m2);
  for (const IronSegment& s : p.iron_path) {
    mmf += s.length_m * field_from_flux_density(p.iron, p.mu0, flux_wb / s.cross_section_m2);
  }
  return mmf / (2.0 * p.turns_per_pole);
}

double force_from_flux(const RadialBearingAxisParameters& p, double flux_wb) {
  return static_cast<double>(p.poles_per_magnet) * std::cos(p.pole_angle_rad) * flux_wb * flux_wb /
         (2.0 * p.mu0 * p.pole_face_area_m2);
}

MagnetState evaluate_magnet(const RadialBearingAxisParameters& p, double current_a, double gap_m) {
  MagnetState m;
  m.current_a = current_a;
  m.gap_m = gap_m;
  m.flux = solve_magnet_flux(p, current_a, gap_m);
  const double poles = static_cast<double>(p.poles_per_magnet);
  const double force_per_flux2 =
      poles * std::cos(p.pole_angle_rad) / (2.0 * p.mu0 * p.pole_face_area_m2);
  const double phi = m.flux.flux_wb;
  m.force_n = force_per_flux2 * phi * phi;
  m.dforce_dcurrent = 2.0 * force_per_flux2 * phi * m.flux.dflux_dcurrent;
  m.dforce_dgap = 2.0 * force_per_flux2 * phi * m.flux.dflux_dgap;
  m.flux_linkage_wb = poles * p.turns_per_pole * phi;
  m.inductance_h = poles * p.turns_per_pole * m.flux.dflux_dcurrent;
  m.dflux_linkage_dgap = poles * p.turns_per_pole * m.flux.dflux_dgap;
  return m;
}

AxisState evaluate_axis(const RadialBearingAxisParameters& p, double control_current_a,
                        double displacement_m) {
  require_finite(control_current_a, "control_current_a");
  require_finite(displacement_m, "displacement_m");
  const double cos_alpha = std::cos(p.pole_angle_rad);
  const double gap_change = displacement_m * cos_alpha;
  if (!(std::abs(gap_change) < p.nominal_gap_m)) {
    throw std::invalid_argument("displacement_m = " + std::to_string(displacement_m) +
                                ": |x| cos(alpha) must be < nominal_gap_m (the gap closes)");
  }
  const double raw1 = p.bias_current_a + control_current_a;
  const double raw2 = p.bias_current_a - control_current_a;
  AxisState a;
  a.magnet1 = evaluate_magnet(p, std::max(raw1, 0.0), p.nominal_gap_m - gap_change);
  a.magnet2 = evaluate_magnet(p, std::max(raw2, 0.0), p.nominal_gap_m + gap_change);
  // A clipped coil stays at zero current whatever i_c does; F ∝ Φ² makes ∂F/∂i vanish at i = 0,
  // so the force is C¹ across the clip.
  const double active1 = raw1 > 0.0 ? 1.0 : 0.0;
  const double active2 = raw2 > 0.0 ? 1.0 : 0.0;
  a.force_n = a.magnet1.force_n - a.magnet2.force_n;
  a.current_stiffness_n_per_a =
      active1 * a.magnet1.dforce_dcurrent + active2 * a.magnet2.dforce_dcurrent;
  a.position_stiffness_n_per_m = -cos_alpha * (a.magnet1.dforce_dgap + a.magnet2.dforce_dgap);
  a.control_inductance_h =
      (active1 * a.magnet1.inductance_h + active2 * a.magnet2.inductance_h) / (active1 + active2);
  if (a.magnet1.flux.status != SolveStatus::kConverged ||
      a.magnet2.flux.status != SolveStatus::kConverged) {
    a.status = SolveStatus::kIterationLimit;
  }
  return a;
}

double axis_force(const RadialBearingAxisParameters& p, double control_current_a,
                  double displacement_m) {
  return evaluate_axis(p, control_current_a, displacement_m).force_n;
}

StaticOperatingPoint find_static_operating_point(const RadialBearingAxisParameters& p,
                                                 double load_n, double displacement_m) {
  require_finite(load_n, "load_n");
  StaticOperatingPoint op;
  op.load_n = load_n;
  const double limit = p.max_current_a - p.bias_current_a;
  double lo = -limit;
  double hi = limit;
  const AxisState at_hi = evaluate_axis(p, hi, displacement_m);
  const AxisState at_lo = evaluate_axis(p, lo, displacement_m);
  if (load_n >= at_hi.force_n || load_n <= at_lo.force_n) {
    const bool above = load_n >= at_hi.force_n;
    op.control_current_a = above ? hi : lo;
    op.state = above ? at_hi : at_lo;
    op.status = (op.state.force_n == load_n) ? OperatingPointStatus::kFound
                                             : OperatingPointStatus::kExceedsCurrentLimit;
    return op;
  }
  // The unloaded axis needs no control current; it is the natural first guess.
  double ic = 0.0;
  op.status = OperatingPointStatus::kIterationLimit;
  constexpr int max_iterations = 200;
  for (int it = 0; it < max_iterations; ++it) {
    op.state = evaluate_axis(p, ic, displacement_m);
    const double residual = op.state.force_n - load_n;
    if (residual > 0.0) {
      hi = ic;
    } else if (residual < 0.0) {
      lo = ic;
    } else {
      op.status = OperatingPointStatus::kFound;
      break;
    }
    const double kc = op.state.current_stiffness_n_per_a;
    const double newton = kc > 0.0 ? ic - residual / kc : 0.5 * (lo + hi);
    const double next = (newton > lo && newton < hi) ? newton : 0.5 * (lo + hi);
    const double step = std::abs(next - ic);
    ic = next;
    // A force resolved to a few ulps of the larger of load and f(i_max) is as close as f can be
    // evaluated; the current step bound catches the bracket collapsing onto a root.
    if (std::abs(residual) <= 1e-12 * std::max(std::abs(load_n), at_hi.force_n) ||
        step <= 4.0 * std::numeric_limits<double>::epsilon() * limit) {
      op.state = evaluate_axis(p, ic, displacement_m);
      op.status = OperatingPointStatus::kFound;
      break;
    }
  }
  op.control_current_a = ic;
  if (op.state.status != SolveStatus::kConverged) {
    op.status = OperatingPointStatus::kIterationLimit;
  }
  return op;
}

double load_capacity(const RadialBearingAxisParameters& p) {
  return axis_force(p, p.max_current_a - p.bias_current_a, 0.0);
}

std::vector<SpreadPoint> sweep_gap_and_load(const RadialBearingAxisParameters& p,
                                            std::span<const double> gaps_m,
                                            std::span<const double> loads_n) {
  p.validate();
  std::vector<SpreadPoint> points;
  points.reserve(gaps_m.size() * loads_n.size());
  for (double gap : gaps_m) {
    RadialBearingAxisParameters at_gap = p;
    at_gap.nominal_gap_m = gap;
    at_gap.validate();
    for (double load : loads_n) {
      points.push_back({gap, find_static_operating_point(at_gap, load)});
    }
  }
  return points;
}

ParameterSpread summarize_spread(std::span<const SpreadPoint> points) {
  ParameterSpread s;
  constexpr double inf = std::numeric_limits<double>::infinity();
  s.current_stiffness_min = s.position_stiffness_min = s.inductance_min_h = inf;
  s.current_stiffness_max = s.position_stiffness_max = s.inductance_max_h = -inf;
  for (const SpreadPoint& pt : points) {
    if (pt.operating_point.status != OperatingPointStatus::kFound) continue;
    const AxisState& a = pt.operating_point.state;
    ++s.points_used;
    if (a.current_stiffness_n_per_a < s.current_stiffness_min) {
      s.current_stiffness_min = a.current_stiffness_n_per_a;
      s.position_stiffness_at_min_current_stiffness = a.position_stiffness_n_per_m;
    }
    s.current_stiffness_max = std::max(s.current_stiffness_max, a.current_stiffness_n_per_a);
    s.position_stiffness_min = std::min(s.position_stiffness_min, a.position_stiffness_n_per_m);
    s.position_stiffness_max = std::max(s.position_stiffness_max, a.position_stiffness_n_per_m);
    s.inductance_min_h = std::min(s.inductance_min_h, a.control_inductance_h);
    s.inductance_max_h = std::max(s.inductance_max_h, a.control_inductance_h);
  }
  if (s.points_used == 0) {
    throw std::invalid_argument("summarize_spread: no operating point was found");
  }
  s.current_stiffness_nominal = 0.5 * (s.current_stiffness_min + s.current_stiffness_max);
  return s;
}

}  // namespace ambra::models
