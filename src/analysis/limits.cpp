#include "ambra/analysis/limits.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "ambra/lti/frequency_grid.hpp"

namespace ambra::analysis {

namespace {

using models::LevitationBearingParameters;

constexpr std::array<BearingParameter, 5> kPhysicalParameters{
    BearingParameter::kResistance, BearingParameter::kBiasCurrent, BearingParameter::kGap,
    BearingParameter::kMass, BearingParameter::kTurnsSquaredArea};

BoundMeaning meaning(double bound) {
  BoundMeaning m;
  m.bound = bound;
  m.margin = std::isinf(bound) ? 0.0 : 1.0 / bound;
  m.best_zone = iso14839_zone(bound);
  return m;
}

std::vector<ParameterInterval> default_box(const LevitationBearingParameters& b) {
  std::vector<ParameterInterval> box;
  for (BearingParameter p : kPhysicalParameters) {
    const double v = parameter_value(b, p);
    box.push_back({p, 0.5 * v, 1.5 * v});
  }
  box.push_back({BearingParameter::kDerating, 0.5, 1.0});
  return box;
}

// Radical-inverse (van der Corput) in `base`: the coordinates of the Halton sequence, which
// covers the box's interior evenly and reproducibly.
double radical_inverse(int index, int base) {
  double result = 0.0, f = 1.0 / base;
  for (int i = index; i > 0; i /= base) {
    result += f * (i % base);
    f /= base;
  }
  return result;
}

BoxCase evaluate_case(const LevitationBearingParameters& b) {
  const models::UnstablePoleAndZero pz = models::unstable_pole_and_zero(b);
  return {analysis::self_sensing_bound(pz.p0_rad_s, pz.z0_rad_s), pz.p0_rad_s, pz.z0_rad_s, b};
}

BoxLimits search_box(const LevitationBearingParameters& nominal,
                     const std::vector<ParameterInterval>& intervals, int interior_samples) {
  BoxLimits box;
  box.intervals = intervals;
  const auto corner = [&](const std::vector<double>& unit) {
    LevitationBearingParameters b = nominal;
    for (std::size_t i = 0; i < intervals.size(); ++i) {
      const auto& iv = intervals[i];
      b = with_parameter(b, iv.parameter, iv.lower + unit[i] * (iv.upper - iv.lower));
    }
    return b;
  };
  const std::size_t d = intervals.size();
  bool first = true;
  for (std::size_t mask = 0; mask < (std::size_t{1} << d); ++mask) {
    std::vector<double> unit(d);
    for (std::size_t i = 0; i < d; ++i) unit[i] = (mask >> i) & 1U ? 1.0 : 0.0;
    const BoxCase c = evaluate_case(corner(unit));
    if (first || c.b_cm < box.best.b_cm) box.best = c;
    if (first || c.b_cm > box.worst.b_cm) box.worst = c;
    first = false;
    ++box.vertices_checked;
  }
  static constexpr std::array<int, 8> kPrimes{2, 3, 5, 7, 11, 13, 17, 19};
  box.vertices_are_extreme = true;
  for (int k = 1; k <= interior_samples; ++k) {
    std::vector<double> unit(d);
    for (std::size_t i = 0; i < d; ++i) unit[i] = radical_inverse(k, kPrimes[i % kPrimes.size()]);
    const BoxCase c = evaluate_case(corner(unit));
    // Relative 1e-12: two evaluations of the same B_CM through a 3×3 eigenproblem differ by
    // rounding only; an interior point beating a vertex by more would disprove monotonicity.
    if (c.b_cm < box.best.b_cm * (1.0 - 1e-12) || c.b_cm > box.worst.b_cm * (1.0 + 1e-12)) {
      box.vertices_are_extreme = false;
      if (c.b_cm < box.best.b_cm) box.best = c;
      if (c.b_cm > box.worst.b_cm) box.worst = c;
    }
    ++box.interior_samples;
  }
  return box;
}

ConstrainedLimits constrained(double p0, double z0, double b_cm, const HighFrequencyConstraint& c) {
  ConstrainedLimits r;
  r.constraint = c;
  if (c.relative_degree >= 2) {
    r.theorem3_raw = theorem3_sensitivity_pm(p0, c);
    r.sensitivity_pm = meaning(std::max(1.0, *r.theorem3_raw));
  }
  r.theorem4_raw = theorem4_complementary_pm(p0, c);
  r.theorem5_raw = theorem5_sensitivity_cm(p0, z0, c);
  r.theorem6_raw = theorem6_complementary_cm(p0, z0, c);
  r.complementary_pm = meaning(std::max(1.0, r.theorem4_raw));
  r.sensitivity_cm = meaning(std::max(b_cm, r.theorem5_raw));
  r.complementary_cm = meaning(std::max(b_cm, r.theorem6_raw));
  return r;
}

std::string verdict(const LimitsResult& r) {
  std::ostringstream s;
  s.precision(4);
  const double b = r.unconstrained.b_cm;
  s << "Self-sensing: no LTI controller can make ||S|| or ||T|| smaller than B_CM = " << b
    << " (p0 = " << r.plant.p0_rad_s << " rad/s lies within "
    << 100.0 * (r.plant.z0_rad_s - r.plant.p0_rad_s) / r.plant.z0_rad_s
    << " % of the zero z0 = " << r.plant.z0_rad_s << " rad/s), so its Nyquist curve passes within "
    << 1.0 / b << " of -1 and the best ISO 14839-3 zone is " << iso14839_zone(b)
    << "; position-sensed: only ||S||, ||T|| > 1 is forced (zone A reachable).";
  return s.str();
}

}  // namespace

const char* parameter_name(BearingParameter p) {
  switch (p) {
    case BearingParameter::kResistance:
      return "R";
    case BearingParameter::kBiasCurrent:
      return "I0";
    case BearingParameter::kGap:
      return "G0";
    case BearingParameter::kMass:
      return "m";
    case BearingParameter::kTurnsSquaredArea:
      return "N2Ag";
    case BearingParameter::kDerating:
      return "gamma";
  }
  return "?";
}

const char* parameter_unit(BearingParameter p) {
  switch (p) {
    case BearingParameter::kResistance:
      return "ohm";
    case BearingParameter::kBiasCurrent:
      return "A";
    case BearingParameter::kGap:
      return "m";
    case BearingParameter::kMass:
      return "kg";
    case BearingParameter::kTurnsSquaredArea:
      return "m^2";
    case BearingParameter::kDerating:
      return "-";
  }
  return "?";
}

double parameter_value(const LevitationBearingParameters& b, BearingParameter p) {
  switch (p) {
    case BearingParameter::kResistance:
      return b.resistance_ohm;
    case BearingParameter::kBiasCurrent:
      return b.bias_current_a;
    case BearingParameter::kGap:
      return b.nominal_gap_m;
    case BearingParameter::kMass:
      return b.mass_kg;
    case BearingParameter::kTurnsSquaredArea:
      return b.turns * b.turns * b.gap_area_m2;
    case BearingParameter::kDerating:
      return b.derating;
  }
  return 0.0;
}

LevitationBearingParameters with_parameter(LevitationBearingParameters b, BearingParameter p,
                                           double value) {
  switch (p) {
    case BearingParameter::kResistance:
      b.resistance_ohm = value;
      break;
    case BearingParameter::kBiasCurrent:
      b.bias_current_a = value;
      break;
    case BearingParameter::kGap:
      b.nominal_gap_m = value;
      break;
    case BearingParameter::kMass:
      b.mass_kg = value;
      break;
    case BearingParameter::kTurnsSquaredArea:
      b.gap_area_m2 = value / (b.turns * b.turns);
      break;
    case BearingParameter::kDerating:
      b.derating = value;
      break;
  }
  return b;
}

void LimitsOptions::validate() const {
  if (!(sweep_fraction > 0.0 && sweep_fraction < 1.0)) {
    throw std::invalid_argument("limits.sweep_fraction = " + std::to_string(sweep_fraction) +
                                ": must be in (0, 1) so that every swept value stays > 0");
  }
  if (sweep_points < 2) {
    throw std::invalid_argument("limits.sweep_points = " + std::to_string(sweep_points) +
                                ": must be >= 2");
  }
  if (!(derating_lower > 0.0 && derating_lower < derating_upper && derating_upper <= 1.0)) {
    throw std::invalid_argument("limits.gamma_sweep = [" + std::to_string(derating_lower) + ", " +
                                std::to_string(derating_upper) +
                                "]: must satisfy 0 < lower < upper <= 1");
  }
  for (const auto& iv : box) {
    const std::string name = std::string("limits.box.") + parameter_name(iv.parameter);
    if (!(std::isfinite(iv.lower) && std::isfinite(iv.upper) && iv.lower < iv.upper)) {
      throw std::invalid_argument(name + " = [" + std::to_string(iv.lower) + ", " +
                                  std::to_string(iv.upper) +
                                  "]: the interval is empty or inverted; expected [lower, upper] "
                                  "with lower < upper");
    }
    if (iv.lower <= 0.0) {
      throw std::invalid_argument(name + ": the lower end " + std::to_string(iv.lower) +
                                  " must be > 0 [" + parameter_unit(iv.parameter) + "]");
    }
    if (iv.parameter == BearingParameter::kDerating && iv.upper > 1.0) {
      throw std::invalid_argument(name + ": the upper end " + std::to_string(iv.upper) +
                                  " must be <= 1 (a derating factor)");
    }
  }
  if (box.size() > 8) {
    throw std::invalid_argument("limits.box: at most the six parameters R, I0, G0, m, N2Ag, gamma");
  }
  if (box_interior_samples < 0) {
    throw std::invalid_argument("limits.box_interior_samples must be >= 0");
  }
  if (constraint) constraint->validate();
  if (!(surface_bandwidth_min_rad_s > 0.0 &&
        surface_bandwidth_min_rad_s < surface_bandwidth_max_rad_s &&
        std::isfinite(surface_bandwidth_max_rad_s))) {
    throw std::invalid_argument(
        "limits.surfaces.wc_rad_s: must be [min, max] with 0 < min < max [rad/s]");
  }
  if (surface_points < 2) throw std::invalid_argument("limits.surfaces.points must be >= 2");
  for (double rho : surface_levels) HighFrequencyConstraint{1.0, rho, 2}.validate();
  for (int k : surface_degrees) HighFrequencyConstraint{1.0, 0.5, k}.validate();
}

double self_sensing_bound(const LevitationBearingParameters& b) { return evaluate_case(b).b_cm; }

LimitsResult analyze_limits(const std::string& name, const LevitationBearingParameters& b,
                            const LimitsOptions& options) {
  b.validate();
  options.validate();
  LimitsResult r;
  r.name = name;
  r.bearing = b;
  const models::LevitationBearingConstants c = models::derive_constants(b);
  const models::UnstablePoleAndZero pz = models::unstable_pole_and_zero(b);
  r.plant = {c.inductance_h, c.current_gain, c.position_gain, b.resistance_ohm / c.inductance_h,
             pz.p0_rad_s,    pz.z0_rad_s};

  const double b_cm = analysis::self_sensing_bound(pz.p0_rad_s, pz.z0_rad_s);
  r.unconstrained.bode_integral = bode_sensitivity_integral(pz.p0_rad_s);
  r.unconstrained.sensitivity_pm = meaning(1.0);
  r.unconstrained.complementary_pm = meaning(1.0);
  r.unconstrained.sensitivity_cm = meaning(b_cm);
  r.unconstrained.complementary_cm = meaning(b_cm);
  r.unconstrained.b_cm = b_cm;

  if (options.constraint)
    r.theorems = constrained(pz.p0_rad_s, pz.z0_rad_s, b_cm, *options.constraint);

  for (BearingParameter p : kPhysicalParameters) {
    ParameterSweep sweep;
    sweep.parameter = p;
    const double nominal = parameter_value(b, p);
    for (double f : lti::linear_grid(1.0 - options.sweep_fraction, 1.0 + options.sweep_fraction,
                                     options.sweep_points)) {
      sweep.values.push_back(f * nominal);
      sweep.b_cm.push_back(self_sensing_bound(with_parameter(b, p, f * nominal)));
    }
    r.sweeps.push_back(std::move(sweep));
  }
  r.derating_sweep.parameter = BearingParameter::kDerating;
  for (double g :
       lti::linear_grid(options.derating_lower, options.derating_upper, options.sweep_points)) {
    r.derating_sweep.values.push_back(g);
    r.derating_sweep.b_cm.push_back(
        self_sensing_bound(with_parameter(b, BearingParameter::kDerating, g)));
  }
  r.derating_0_6_increase =
      self_sensing_bound(with_parameter(b, BearingParameter::kDerating, 0.6)) /
          self_sensing_bound(with_parameter(b, BearingParameter::kDerating, 1.0)) -
      1.0;

  r.box = search_box(b, options.box.empty() ? default_box(b) : options.box,
                     options.box_interior_samples);

  const std::vector<double> bandwidths =
      lti::log_grid(options.surface_bandwidth_min_rad_s, options.surface_bandwidth_max_rad_s,
                    options.surface_points);
  for (const char* bound : {"S_PM", "T_PM", "S_CM", "T_CM"}) {
    for (int k : options.surface_degrees) {
      if (std::string(bound) == "S_PM" && k < 2) continue;
      for (double rho : options.surface_levels) {
        BoundCurve curve{bound, rho, k, bandwidths, {}};
        for (double wc : bandwidths) {
          const ConstrainedLimits cl = constrained(pz.p0_rad_s, pz.z0_rad_s, b_cm, {wc, rho, k});
          const std::string which = bound;
          curve.value.push_back(which == "S_PM"   ? cl.sensitivity_pm->bound
                                : which == "T_PM" ? cl.complementary_pm.bound
                                : which == "S_CM" ? cl.sensitivity_cm.bound
                                                  : cl.complementary_cm.bound);
        }
        r.surfaces.push_back(std::move(curve));
      }
    }
  }
  r.verdict = verdict(r);
  return r;
}

}  // namespace ambra::analysis
