#include "ambra/io/rotor_geometry_file.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ambra/io/amb_machine_file.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "ambra/numerics/constants.hpp"

namespace ambra::io {

namespace {

// The ranges of models/rotor_geometry.cpp's validate(), here with the file's lines.
const NumberRange kModulus = NumberRange::Closed(1e4, 1e13);                     // Pa
const NumberRange kDensity = NumberRange::Closed(1.0, 1e5);                      // kg/m^3
const NumberRange kLength = NumberRange::Closed(1e-6, 100.0);                    // m
const NumberRange kPosition = NumberRange::Closed(0.0, 100.0);                   // m
const NumberRange kDiameter = NumberRange::Closed(1e-6, 10.0);                   // m
const NumberRange kBore = NumberRange::ZeroOrBetween(1e-6, 10.0);                // m
const NumberRange kMass = NumberRange::ZeroOrBetween(1e-9, 1e6);                 // kg
const NumberRange kInertia = NumberRange::ZeroOrBetween(1e-15, 1e6);             // kg*m^2
const NumberRange kSupportStiffness = NumberRange::ZeroOrMagnitude(1e-3, 1e12);  // N/m
const NumberRange kSupportDamping = NumberRange::ZeroOrMagnitude(1e-6, 1e9);     // N*s/m

models::Material read_material(const TableReader& t) {
  models::Material m;
  m.name = t.require_string("name");
  m.youngs_modulus_pa = t.require_number("E", "Pa", kModulus);
  m.density_kg_m3 = t.require_number("rho", "kg/m^3", kDensity);
  const bool has_g = t.has("G"), has_nu = t.has("nu");
  if (has_g == has_nu)
    t.fail_table("give the shear modulus G [Pa] or the Poisson ratio nu, one of them");
  if (has_nu) {
    const double nu = t.require_number("nu", "-", {-0.999, 0.499});
    m.shear_modulus_pa = m.youngs_modulus_pa / (2.0 * (1.0 + nu));
  } else {
    m.shear_modulus_pa = t.require_number("G", "Pa", kModulus);
    const double nu = m.youngs_modulus_pa / (2.0 * m.shear_modulus_pa) - 1.0;
    if (!(nu > -1.0 && nu < 0.5)) {
      t.fail("G", "must give a Poisson ratio E/(2G) - 1 in (-1, 0.5); this gives " +
                      numerics::shortest_decimal(nu));
    }
  }
  return m;
}

int material_index(const TableReader& t, const std::vector<models::Material>& materials) {
  const std::string name = t.require_string("material");
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return static_cast<int>(i);
  }
  std::string names;
  for (const models::Material& m : materials)
    names += (names.empty() ? "\"" : ", \"") + m.name + "\"";
  t.fail("material",
         "must name one of the [[materials]]: " + (names.empty() ? "(none given)" : names));
}

// A diameter given once (a cylinder) or at both ends (a cone): `<stem>_m`, or `<stem>_left_m`
// and `<stem>_right_m`.
std::pair<double, double> read_end_diameters(const TableReader& t, const std::string& stem,
                                             const NumberRange& range, double fallback) {
  const std::string both = stem + "_m", left = stem + "_left_m", right = stem + "_right_m";
  const bool has_both = t.has(both), has_left = t.has(left), has_right = t.has(right);
  if (has_both && (has_left || has_right)) {
    t.fail(both,
           "give " + both + " (a cylinder) or " + left + " and " + right + " (a cone), not both");
  }
  if (has_left != has_right)
    t.fail(has_left ? left : right, "needs " + (has_left ? right : left) + " as well");
  if (has_left) return {t.require_number(left, "m", range), t.require_number(right, "m", range)};
  if (has_both || fallback < 0.0) {
    const double d = t.require_number(both, "m", range);
    return {d, d};
  }
  return {fallback, fallback};
}

models::ShaftSection read_section(const TableReader& t,
                                  const std::vector<models::Material>& materials) {
  models::ShaftSection s;
  s.length_m = t.require_number("length_m", "m", kLength);
  std::tie(s.outer_diameter_left_m, s.outer_diameter_right_m) =
      read_end_diameters(t, "outer_diameter", kDiameter, -1.0);
  std::tie(s.inner_diameter_left_m, s.inner_diameter_right_m) =
      read_end_diameters(t, "inner_diameter", kBore, 0.0);
  const auto check_bore = [&t](double inner, double outer, const char* key) {
    if (!(inner < outer)) {
      t.fail(t.has(key) ? key : "inner_diameter_m",
             "the bore must be smaller than the outer diameter " +
                 numerics::shortest_decimal(outer) + " m");
    }
  };
  check_bore(s.inner_diameter_left_m, s.outer_diameter_left_m, "inner_diameter_left_m");
  check_bore(s.inner_diameter_right_m, s.outer_diameter_right_m, "inner_diameter_right_m");
  s.material = material_index(t, materials);
  s.added_mass_kg = t.number_or("added_mass_kg", 0.0, "kg", kMass);
  s.added_polar_inertia_kg_m2 = t.number_or("added_polar_inertia_kg_m2", 0.0, "kg*m^2", kInertia);
  if (t.has("stiffness_diameter_m")) {
    s.stiffness_outer_diameter_m = t.require_number("stiffness_diameter_m", "m", kDiameter);
    if (s.outer_diameter_left_m != s.outer_diameter_right_m) {
      t.fail("stiffness_diameter_m", "applies to a cylindrical section only (this one is a cone)");
    }
    const double bore = std::max(s.inner_diameter_left_m, s.inner_diameter_right_m);
    if (!(s.stiffness_outer_diameter_m > bore)) {
      t.fail("stiffness_diameter_m",
             "must exceed the bore " + numerics::shortest_decimal(bore) + " m");
    }
  }
  return s;
}

models::RigidDisk read_disk(const TableReader& t, const std::vector<models::Material>& materials) {
  models::RigidDisk d;
  d.name = t.string_or("name", "");
  d.position_m = t.require_number("position_m", "m", kPosition);
  if (t.has("mass_kg")) {
    for (const char* key : {"outer_diameter_m", "inner_diameter_m", "length_m", "material"}) {
      if (t.has(key))
        t.fail(key, "give the disk by mass and inertias or by its dimensions, not both");
    }
    d.mass_kg = t.require_number("mass_kg", "kg", kMass);
    d.polar_inertia_kg_m2 = t.require_number("polar_inertia_kg_m2", "kg*m^2", kInertia);
    d.diametral_inertia_kg_m2 = t.require_number("diametral_inertia_kg_m2", "kg*m^2", kInertia);
    if (!(d.polar_inertia_kg_m2 <= 2.0 * d.diametral_inertia_kg_m2 * (1.0 + 1e-12))) {
      t.fail("polar_inertia_kg_m2",
             "must be at most twice diametral_inertia_kg_m2 (no rigid body has "
             "I_z > I_x + I_y; a thin disk has I_p = 2 I_d)");
    }
    return d;
  }
  // A hollow cylinder of the named material: m = ρπ(D² − d²)ℓ/4, I_p = m(D² + d²)/8,
  // I_d = m(D² + d²)/16 + mℓ²/12 about its centre.
  const double outer = t.require_number("outer_diameter_m", "m", kDiameter);
  const double inner = t.number_or("inner_diameter_m", 0.0, "m", kBore);
  if (!(inner < outer)) t.fail("inner_diameter_m", "must be smaller than outer_diameter_m");
  const double length = t.require_number("length_m", "m", kLength);
  const double rho =
      materials[static_cast<std::size_t>(material_index(t, materials))].density_kg_m3;
  const double d2 = outer * outer + inner * inner;
  d.mass_kg = rho * numerics::kPi * (outer * outer - inner * inner) * length / 4.0;
  d.polar_inertia_kg_m2 = d.mass_kg * d2 / 8.0;
  d.diametral_inertia_kg_m2 = d.mass_kg * d2 / 16.0 + d.mass_kg * length * length / 12.0;
  return d;
}

models::PassiveSupport read_support(const TableReader& t) {
  models::PassiveSupport p;
  p.name = t.string_or("name", "");
  p.position_m = t.require_number("position_m", "m", kPosition);
  double* const stiffness[] = {&p.k_xx, &p.k_xy, &p.k_yx, &p.k_yy};
  double* const damping[] = {&p.c_xx, &p.c_xy, &p.c_yx, &p.c_yy};
  const char* const suffix[] = {"xx", "xy", "yx", "yy"};
  for (int i = 0; i < 4; ++i) {
    *stiffness[i] = t.number_or(std::string("k_") + suffix[i], 0.0, "N/m", kSupportStiffness);
    *damping[i] = t.number_or(std::string("c_") + suffix[i], 0.0, "N*s/m", kSupportDamping);
  }
  return p;
}

void require_on_rotor(const TableReader& t, const char* key, double position, double length) {
  if (position > length * (1.0 + 1e-12)) {
    t.fail(key, "must lie on the rotor, in [0, " + numerics::shortest_decimal(length) +
                    "] m (the sum of the shaft sections' lengths)");
  }
}

}  // namespace

RotorGeometryInput read_rotor_geometry(const TableReader& root, const TableReader& rotor,
                                       const std::vector<TableReader>& bearings,
                                       const std::optional<TableReader>& sensors) {
  RotorGeometryInput in;
  models::RotorGeometry& g = in.geometry;
  const std::vector<TableReader> materials = root.table_array("materials");
  if (materials.empty())
    root.fail("materials", "a rotor with model = \"beam\" needs [[materials]]");
  for (const TableReader& t : materials) {
    g.materials.push_back(read_material(t));
    for (std::size_t i = 0; i + 1 < g.materials.size(); ++i) {
      if (g.materials[i].name == g.materials.back().name) t.fail("name", "names a material twice");
    }
  }
  const std::vector<TableReader> shaft = rotor.table_array("shaft");
  if (shaft.empty())
    rotor.fail("shaft", "a rotor with model = \"beam\" needs [[rotor.shaft]] sections");
  for (const TableReader& t : shaft) g.shaft.push_back(read_section(t, g.materials));
  const double length = g.length_m();
  if (!(length <= 100.0)) rotor.fail("shaft", "the sections add up to more than 100 m");
  for (const TableReader& t : rotor.table_array("disks")) {
    g.disks.push_back(read_disk(t, g.materials));
    require_on_rotor(t, "position_m", g.disks.back().position_m, length);
  }
  for (const TableReader& t : rotor.table_array("supports")) {
    g.supports.push_back(read_support(t));
    require_on_rotor(t, "position_m", g.supports.back().position_m, length);
  }
  for (const TableReader& b : bearings) {
    g.bearing_positions_m.push_back(b.require_number("position_m", "m", kPosition));
    require_on_rotor(b, "position_m", g.bearing_positions_m.back(), length);
  }
  if (!sensors) root.fail("sensors", "a rotor with model = \"beam\" needs [sensors] positions_m");
  g.sensor_positions_m = sensors->require_number_array("positions_m", "m", kPosition, 1);
  for (const double p : g.sensor_positions_m) require_on_rotor(*sensors, "positions_m", p, length);
  g.shear_deformation = rotor.bool_or("shear_deformation", true);
  g.rotary_inertia = rotor.bool_or("rotary_inertia", true);
  const TableReader mesh = rotor.require_table("mesh");
  g.max_element_length_m = mesh.require_number("max_element_length_m", "m", kLength);
  if (g.max_element_length_m < length / 1000.0) {
    mesh.fail("max_element_length_m", "gives more than 1000 elements; at least " +
                                          numerics::shortest_decimal(length / 1000.0) + " m");
  }

  models::ModalReductionOptions& r = in.reduction;
  const TableReader modes = rotor.require_table("modes");
  const bool by_count = modes.has("bending"), by_frequency = modes.has("max_frequency_hz");
  if (by_count == by_frequency) {
    modes.fail_table(
        "give bending (how many bending modes to keep) or max_frequency_hz (every "
        "one below it), one of them");
  }
  if (by_count) r.bending_modes = static_cast<int>(modes.require_integer("bending", 0, 200));
  if (by_frequency)
    r.max_frequency_hz = modes.require_number("max_frequency_hz", "Hz", {1e-3, 1e7});
  r.damping_ratios =
      modes.optional_number_array("damping_ratios", "-", NumberRange::Closed(0.0, 1.0))
          .value_or(std::vector<double>{});
  // Rayleigh damping of the shaft: α up to 1e6 1/s, β up to 1 s (ζ = βω/2 reaches 1 at
  // 2 rad/s), each 0 or a magnitude a real shaft could have.
  r.rayleigh_mass_per_s =
      modes.number_or("rayleigh_mass_per_s", 0.0, "1/s", NumberRange::ZeroOrBetween(1e-9, 1e6));
  r.rayleigh_stiffness_s =
      modes.number_or("rayleigh_stiffness_s", 0.0, "s", NumberRange::ZeroOrBetween(1e-15, 1.0));
  if (modes.has("damping_ratios") &&
      (modes.has("rayleigh_mass_per_s") || modes.has("rayleigh_stiffness_s"))) {
    modes.fail(modes.has("rayleigh_mass_per_s") ? "rayleigh_mass_per_s" : "rayleigh_stiffness_s",
               "is Rayleigh damping, and damping_ratios is given too: give one of them");
  }
  r.circulatory_damping = rotor.bool_or("circulatory_damping", true);
  try {
    g.validate();
    r.validate();
  } catch (const std::invalid_argument& e) {
    // Every rule of validate() is checked above with its line; this is the safety net.
    rotor.fail_table(e.what());
  }
  return in;
}

namespace {

toml::array toml_rows(const Eigen::MatrixXd& m) {
  toml::array rows;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    toml::array row;
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

std::string modal_machine_text(const std::filesystem::path& path,
                               std::span<const Override> overrides,
                               const models::ModalRotor& rotor) {
  TomlDocument document = TomlDocument::from_file(path);
  apply_overrides(document, overrides);
  toml::table root = document.root();
  root.erase("materials");
  toml::table modal;
  toml::array names;
  for (const std::string& n : rotor.mode_names) names.push_back(n);
  modal.insert("modes", std::move(names));
  modal.insert("M", toml_rows(rotor.mass));
  modal.insert("D", toml_rows(rotor.damping));
  modal.insert("K", toml_rows(rotor.stiffness));
  modal.insert("G", toml_rows(rotor.gyroscopic));
  modal.insert("Bb", toml_rows(rotor.bearing_input));
  modal.insert("Cs", toml_rows(rotor.sensor_output));
  modal.insert("circulatory_damping", rotor.circulatory_damping);
  root.insert_or_assign("rotor", std::move(modal));
  if (toml::array* bearings = root["bearings"].as_array()) {
    for (toml::node& b : *bearings) {
      if (toml::table* t = b.as_table()) t->erase("position_m");
    }
  }
  if (toml::table* sensors = root["sensors"].as_table()) sensors->erase("positions_m");
  std::ostringstream text;
  text << "# The modal form of " << document.source_name()
       << " written by `ambra rotor --write-modal`: its rotor as the\n"
          "# mass-normalized free-free modes ambra analyses (M = I, K = diag(w^2), D = "
          "diag(2 zeta w));\n# every other table as in the file.\n\n"
       << toml::toml_formatter{root} << "\n";
  // Read back: the file must be one ambra accepts, with the same rotor.
  (void)parse_amb_machine_text(text.str(), document.source_name() + " (modal form)");
  return text.str();
}

}  // namespace ambra::io
