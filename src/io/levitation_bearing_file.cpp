#include "ambra/io/levitation_bearing_file.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "ambra/io/input_error.hpp"
#include "ambra/io/toml_reader.hpp"

namespace ambra::io {

namespace {

using analysis::BearingParameter;

constexpr std::array<BearingParameter, 6> kBoxParameters{BearingParameter::kResistance,
                                                         BearingParameter::kBiasCurrent,
                                                         BearingParameter::kGap,
                                                         BearingParameter::kMass,
                                                         BearingParameter::kTurnsSquaredArea,
                                                         BearingParameter::kDerating};

// The physical range of each parameter of the bearing (docs/machine-files.md says why): from a
// lab bearing to a large machine, refusing values no bearing has and whose products overflow.
NumberRange bearing_parameter_range(BearingParameter p) {
  switch (p) {
    case BearingParameter::kResistance:
      return NumberRange::Closed(1e-6, 1e6);  // ohm
    case BearingParameter::kBiasCurrent:
      return NumberRange::Closed(1e-6, 1e4);  // A
    case BearingParameter::kGap:
      return NumberRange::Closed(1e-6, 1.0);  // m: an airgap between 1 um and 1 m
    case BearingParameter::kMass:
      return NumberRange::Closed(1e-6, 1e6);  // kg
    case BearingParameter::kTurnsSquaredArea:
      return NumberRange::Closed(1e-10, 1e13);  // m^2: N in [1, 1e6] times A_g in [1e-10, 10]
    case BearingParameter::kDerating:
      return NumberRange::Closed(1e-3, 1.0);  // -
  }
  return NumberRange::Positive();
}

analysis::ParameterInterval read_interval(const TableReader& t, BearingParameter p) {
  const char* key = analysis::parameter_name(p);
  const std::vector<double> v =
      t.require_number_array(key, analysis::parameter_unit(p), bearing_parameter_range(p), 2);
  if (v.size() != 2) t.fail(key, "must be [lower, upper], two numbers");
  if (!(v[0] < v[1]))
    t.fail(key, "must be [lower, upper] with lower < upper (an empty or inverted interval)");
  if (p == BearingParameter::kDerating && v[1] > 1.0) {
    t.fail(key, "the derating factor's upper end must be <= 1");
  }
  return {p, v[0], v[1]};
}

void read_limits(const TableReader& t, analysis::LimitsOptions& o) {
  o.sweep_fraction =
      t.number_or("sweep_fraction", o.sweep_fraction, "-", NumberRange::Closed(1e-6, 0.99));
  o.sweep_points = static_cast<int>(t.integer_or("sweep_points", o.sweep_points, 2, 100000));
  if (const auto g = t.optional_number_array(
          "gamma_sweep", "-", bearing_parameter_range(BearingParameter::kDerating), 2)) {
    if (g->size() != 2 || !((*g)[0] < (*g)[1])) {
      t.fail("gamma_sweep", "must be [lower, upper] with 0 < lower < upper <= 1");
    }
    o.derating_lower = (*g)[0];
    o.derating_upper = (*g)[1];
  }
  o.box_interior_samples =
      static_cast<int>(t.integer_or("box_interior_samples", o.box_interior_samples, 0, 1000000));
  if (const auto box = t.optional_table("box")) {
    for (BearingParameter p : kBoxParameters) {
      if (box->has(analysis::parameter_name(p))) o.box.push_back(read_interval(*box, p));
    }
    if (o.box.empty()) box->fail_table("must give at least one of R, I0, G0, m, N2Ag, gamma");
  }
  if (const auto s = t.optional_table("surfaces")) {
    if (const auto wc =
            s->optional_number_array("wc_rad_s", "rad/s", NumberRange::Closed(1e-3, 1e9), 2)) {
      if (wc->size() != 2 || !((*wc)[0] < (*wc)[1])) {
        s->fail("wc_rad_s", "must be [min, max] with 0 < min < max [rad/s]");
      }
      o.surface_bandwidth_min_rad_s = (*wc)[0];
      o.surface_bandwidth_max_rad_s = (*wc)[1];
    }
    o.surface_points = static_cast<int>(s->integer_or("points", o.surface_points, 2, 10000));
    if (const auto rho = s->optional_number_array("rho", "-", NumberRange::Closed(1e-6, 1.0), 1)) {
      o.surface_levels = *rho;
    }
    if (const auto k = s->optional_number_array("k", "-", NumberRange::NonNegative(), 1)) {
      o.surface_degrees.clear();
      for (double v : *k) {
        if (v != std::floor(v) || v > 64) s->fail("k", "must list integers in [0, 64]");
        o.surface_degrees.push_back(static_cast<int>(v));
      }
    }
  }
}

LevitationBearingFile build_bearing_file(TomlDocument& document,
                                         std::span<const Override> overrides) {
  apply_overrides(document, overrides);
  const TableReader root(document);
  LevitationBearingFile f;
  f.source = document.source_name();
  const TableReader machine = root.require_table("machine");
  f.name = machine.require_string("name");
  f.description = machine.string_or("description", "");

  const TableReader b = root.require_table("bearing");
  auto& p = f.bearing;
  p.mu0 = b.number_or("mu0", 4e-7 * std::numbers::pi, "H/m", NumberRange::Closed(1e-7, 1e-5));
  p.turns = b.require_number("N", "-", NumberRange::Closed(1.0, 1e6));
  p.gap_area_m2 = b.require_number("A_g", "m^2", NumberRange::Closed(1e-10, 10.0));
  p.mass_kg = b.require_number("m", "kg", bearing_parameter_range(BearingParameter::kMass));
  p.nominal_gap_m = b.require_number("G0", "m", bearing_parameter_range(BearingParameter::kGap));
  p.resistance_ohm =
      b.require_number("R", "ohm", bearing_parameter_range(BearingParameter::kResistance));
  p.bias_current_a =
      b.require_number("I0", "A", bearing_parameter_range(BearingParameter::kBiasCurrent));
  p.derating = b.number_or("gamma", 1.0, "-", bearing_parameter_range(BearingParameter::kDerating));

  if (const auto limits = root.optional_table("limits")) read_limits(*limits, f.limits);
  root.finish();
  try {
    f.limits.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(f.source, 0, "", "", e.what());
  }
  return f;
}

}  // namespace

LevitationBearingFile read_levitation_bearing_file(const std::filesystem::path& path,
                                                   std::span<const Override> overrides) {
  TomlDocument document = TomlDocument::from_file(path);
  return build_bearing_file(document, overrides);
}

LevitationBearingFile parse_levitation_bearing_text(std::string_view toml_text,
                                                    std::string source_name,
                                                    std::span<const Override> overrides) {
  TomlDocument document = TomlDocument::from_text(toml_text, std::move(source_name));
  return build_bearing_file(document, overrides);
}

}  // namespace ambra::io
