#include "ambra/io/amb_machine_file.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "ambra/io/input_error.hpp"
#include "ambra/io/toml_reader.hpp"

namespace ambra::io {

namespace {

using models::ControllerBlock;

// The physical ranges of the fields (docs/machine-files.md says why each): generous for every
// machine from a lab bearing to a large turbomachine, but refusing values no machine has (1e300,
// 1e-300, subnormals) and values whose products overflow the analyses.
const NumberRange kGainRange = NumberRange::ZeroOrMagnitude(1e-6, 1e9);             // A/m
const NumberRange kDerivativeGainRange = NumberRange::ZeroOrMagnitude(1e-12, 1e6);  // A*s/m
const NumberRange kTimeRange = NumberRange::ZeroOrBetween(1e-12, 1e6);              // s
const NumberRange kFrequencyRange = NumberRange::Closed(1e-3, 1e9);                 // rad/s
const NumberRange kDampingRange = NumberRange::Closed(1e-6, 1e3);                   // -
const NumberRange kZeroDampingRange = NumberRange::ZeroOrBetween(1e-9, 1e3);        // -
const NumberRange kGapRange = NumberRange::Closed(1e-6, 1.0);                       // m
const NumberRange kAreaRange = NumberRange::Closed(1e-10, 10.0);                    // m^2
const NumberRange kCurrentRange = NumberRange::Closed(1e-6, 1e4);                   // A
const NumberRange kTurnsRange = NumberRange::Closed(1.0, 1e6);                      // -
const NumberRange kPermeabilityRange = NumberRange::Closed(1e-7, 1e-5);             // H/m
const NumberRange kFactorRange = NumberRange::Closed(1e-6, 1e6);                    // -
const NumberRange kSpeedRange = NumberRange::Closed(0.0, 1e7);                      // 1/min
const NumberRange kParticipationRange = NumberRange::ZeroOrMagnitude(1e-9, 1e9);    // -

models::ControllerBlockKind read_block_kind(const TableReader& t) {
  enum class Kind { kPid, kLowPass2, kLeadLag, kNotch, kPoleZero, kTf, kSs };
  const Kind kind = t.require_enum<Kind>("type", {{"pid", Kind::kPid},
                                                  {"lowpass2", Kind::kLowPass2},
                                                  {"leadlag", Kind::kLeadLag},
                                                  {"notch", Kind::kNotch},
                                                  {"polezero", Kind::kPoleZero},
                                                  {"tf", Kind::kTf},
                                                  {"ss", Kind::kSs}});
  switch (kind) {
    case Kind::kPid: {
      models::PidBlock b;
      b.proportional_gain = t.require_number("kp", "A/m", kGainRange);
      b.integral_time_s = t.number_or("Ti", 0.0, "s", kTimeRange);
      b.derivative_gain = t.number_or("kd", 0.0, "A*s/m", kDerivativeGainRange);
      b.derivative_filter_time_s = t.number_or("Tf", 0.0, "s", kTimeRange);
      if (b.derivative_gain != 0.0 && !(b.derivative_filter_time_s > 0.0)) {
        t.fail("Tf",
               "a derivative term needs a filter time constant Tf > 0 [s] (else the "
               "controller is improper)");
      }
      return b;
    }
    case Kind::kLowPass2:
      return models::LowPass2Block{t.require_number("omega_rad_s", "rad/s", kFrequencyRange),
                                   t.require_number("zeta", "-", kDampingRange)};
    case Kind::kLeadLag:
      return models::LeadLagBlock{t.number_or("gain", 1.0, "-", NumberRange::Magnitude(1e-9, 1e9)),
                                  t.require_number("zero_rad_s", "rad/s", kFrequencyRange),
                                  t.require_number("pole_rad_s", "rad/s", kFrequencyRange)};
    case Kind::kNotch:
      return models::NotchBlock{t.require_number("omega_rad_s", "rad/s", kFrequencyRange),
                                t.require_number("zeta_zero", "-", kZeroDampingRange),
                                t.require_number("zeta_pole", "-", kDampingRange)};
    case Kind::kPoleZero:
      return models::PoleZeroPairBlock{t.require_number("zero_rad_s", "rad/s", kFrequencyRange),
                                       t.require_number("zeta_zero", "-", kZeroDampingRange),
                                       t.require_number("pole_rad_s", "rad/s", kFrequencyRange),
                                       t.require_number("zeta_pole", "-", kDampingRange)};
    case Kind::kTf: {
      const std::vector<double> num =
          t.require_number_array("num", "-", NumberRange::Coefficient(), 1);
      const std::vector<double> den =
          t.require_number_array("den", "-", NumberRange::Coefficient(), 1);
      lti::RationalFunction f{lti::Polynomial(num), lti::Polynomial(den)};
      if (f.denominator.is_zero()) t.fail("den", "the denominator must not be zero");
      if (!f.is_proper()) t.fail("num", "the block must be proper (deg num <= deg den)");
      return models::TransferFunctionBlock{f};
    }
    case Kind::kSs: {
      const Eigen::MatrixXd a = t.require_matrix("A", "-", NumberRange::Coefficient());
      const Eigen::MatrixXd b = t.require_matrix("B", "-", NumberRange::Coefficient());
      const Eigen::MatrixXd c = t.require_matrix("C", "-", NumberRange::Coefficient());
      const Eigen::MatrixXd d = t.require_matrix("D", "-", NumberRange::Coefficient());
      if (a.rows() != a.cols()) t.fail("A", "must be square");
      if (b.rows() != a.rows() || b.cols() != 1) {
        t.fail("B", "must be a column with one row per state (the block is SISO)");
      }
      if (c.cols() != a.rows() || c.rows() != 1) {
        t.fail("C", "must be a row with one column per state (the block is SISO)");
      }
      if (d.rows() != 1 || d.cols() != 1) t.fail("D", "must be 1x1 (the block is SISO)");
      return models::StateSpaceBlock{lti::StateSpace(a, b, c, d)};
    }
  }
  t.fail("type", "unknown block type");
}

// A [lower, upper] pair of the [uncertainty] table; the model's validation checks the order.
void read_pair(const TableReader& t, std::string_view key, std::string_view unit,
               const NumberRange& range, double& lower, double& upper) {
  if (const auto v = t.optional_number_array(key, unit, range, 2)) {
    if (v->size() != 2) t.fail(key, "must be [lower, upper], two numbers");
    lower = (*v)[0];
    upper = (*v)[1];
  }
}

void read_uncertainty(const TableReader& t, models::GainUncertainty& u) {
  read_pair(t, "bearing_gain", "-", kFactorRange, u.gains.bearing_lower, u.gains.bearing_upper);
  u.phase_rad = t.number_or("bearing_phase_deg", 0.0, "deg", {0.0, 90.0, true, false}) *
                3.14159265358979323846 / 180.0;
  u.cross_coupling =
      t.number_or("bearing_cross_coupling", u.cross_coupling, "-", {0.0, 1.0, true, false});
  read_pair(t, "sensor_gain", "-", kFactorRange, u.gains.sensor_lower, u.gains.sensor_upper);
  read_pair(t, "structured_band_hz", "Hz", NumberRange::Closed(1e-3, 1e9), u.structured_min_hz,
            u.structured_max_hz);
  u.performance_radius =
      t.number_or("performance_radius", u.performance_radius, "-", NumberRange::Closed(1e-6, 1e3));
}

// The readers of one [bearings.magnetics] table, kept for the line numbers of later messages.
struct MagneticsReaders {
  TableReader table;
  TableReader iron;
  std::vector<TableReader> iron_path;
};

// [bearings.magnetics]: the nonlinear magnetic circuit of the bearing's axes
// (docs/machine-files.md, docs/large-signal.md). Degrees at the edge, radians inside; the iron
// either as the Frohlich-Kennelly parameters or as two points of a magnetization curve to fit them
// through.
MagneticsReaders read_magnetics(const TableReader& t, models::RadialBearingAxisParameters& p) {
  p.mu0 = t.number_or("mu0", p.mu0, "H/m", kPermeabilityRange);
  p.turns_per_pole = t.require_number("turns_per_pole", "-", kTurnsRange);
  p.poles_per_magnet = static_cast<int>(t.integer_or("poles_per_magnet", 2, 2, 1000000));
  if (p.poles_per_magnet % 2 != 0) {
    t.fail("poles_per_magnet", "must be even (the poles of a magnet pair into horseshoes)");
  }
  // deg / 180 · π rather than deg · π / 180: 22.5 / 180 = 1/8 exactly, so π/8 comes out exact.
  p.pole_angle_rad =
      t.require_number("pole_angle_deg", "deg", NumberRange{0.0, 90.0, true, false}) / 180.0 *
      std::numbers::pi;
  p.pole_face_area_m2 = t.require_number("pole_face_area_m2", "m^2", kAreaRange);
  p.nominal_gap_m = t.require_number("nominal_gap_m", "m", kGapRange);
  p.bias_current_a = t.require_number("bias_current_a", "A", kCurrentRange);
  p.max_current_a = t.require_number("max_current_a", "A", NumberRange::Closed(1e-6, 1e5));
  p.max_voltage_v = t.require_number("max_voltage_v", "V", NumberRange::Closed(1e-3, 1e6));
  p.coil_resistance_ohm =
      t.number_or("coil_resistance_ohm", 0.0, "ohm", NumberRange::ZeroOrBetween(1e-6, 1e6));

  TableReader iron = t.require_table("iron");
  const bool fitted = iron.has("fit");
  const bool direct = iron.has("saturation_polarization_t") || iron.has("knee_field_a_per_m");
  if (fitted && direct) {
    iron.fail("fit",
              "give either fit = [[H1, B1], [H2, B2]] or saturation_polarization_t and "
              "knee_field_a_per_m, not both");
  }
  if (fitted) {
    const Eigen::MatrixXd fit =
        iron.require_matrix("fit", "A/m, T", NumberRange::Closed(1e-6, 1e8));
    if (fit.rows() != 2 || fit.cols() != 2) {
      iron.fail("fit", "must be two points [[H1, B1], [H2, B2]] [A/m, T] of the B-H curve");
    }
    try {
      p.iron = models::fit_frohlich_kennelly(p.mu0, fit(0, 0), fit(0, 1), fit(1, 0), fit(1, 1));
    } catch (const std::invalid_argument&) {
      iron.fail("fit",
                "the points must satisfy 0 < H1 < H2, 0 < J1 < J2 and J1/H1 > J2/H2 with "
                "J = B - mu0 H (a saturating curve)");
    }
  } else if (direct) {
    p.iron.saturation_polarization_t =
        iron.require_number("saturation_polarization_t", "T", NumberRange::Closed(1e-3, 10.0));
    p.iron.knee_field_a_per_m =
        iron.require_number("knee_field_a_per_m", "A/m", NumberRange::Closed(1e-3, 1e8));
  } else {
    iron.fail_table(
        "expected either fit = [[H1, B1], [H2, B2]] [A/m, T] or saturation_polarization_t [T] "
        "and knee_field_a_per_m [A/m]");
  }

  std::vector<TableReader> path = t.table_array("iron_path");
  if (path.empty()) {
    t.fail("iron_path",
           "expected at least one segment: iron_path = [{ length_m = .., cross_section_m2 = .. }, "
           "...] [m, m^2]");
  }
  for (const TableReader& segment : path) {
    p.iron_path.push_back(
        {segment.require_number("length_m", "m", NumberRange::Closed(1e-6, 100.0)),
         segment.require_number("cross_section_m2", "m^2", kAreaRange)});
  }
  return {t, std::move(iron), std::move(path)};
}

// The rotor as paper 000's modal matrices (A3).
void read_modal_rotor(const TableReader& rotor, models::ModalRotor& r) {
  r.mass = rotor.require_matrix("M", "modal kg", NumberRange::ZeroOrMagnitude(1e-12, 1e9));
  const Eigen::Index n = r.mass.rows();
  r.damping = rotor.optional_matrix("D", "N*s/m", NumberRange::ZeroOrMagnitude(1e-12, 1e12))
                  .value_or(Eigen::MatrixXd::Zero(n, n));
  r.stiffness = rotor.optional_matrix("K", "N/m", NumberRange::ZeroOrMagnitude(1e-12, 1e15))
                    .value_or(Eigen::MatrixXd::Zero(n, n));
  const double g_scale = rotor.number_or("G_scale", 1.0, "-", NumberRange::Closed(1e-12, 1e12));
  r.gyroscopic =
      g_scale * rotor.optional_matrix("G", "kg*m^2", NumberRange::ZeroOrMagnitude(1e-15, 1e12))
                    .value_or(Eigen::MatrixXd::Zero(n, n));
  r.bearing_input = rotor.require_matrix("Bb", "-", kParticipationRange);
  r.sensor_output = rotor.require_matrix("Cs", "-", kParticipationRange);
  r.circulatory_damping = rotor.bool_or("circulatory_damping", true);
  r.mode_names = rotor.optional_string_array("modes").value_or(std::vector<std::string>{});
}

struct Readers {
  std::optional<TableReader> machine, rotor, sensors, controller, uncertainty, touchdown;
  std::vector<TableReader> bearings;
  std::vector<std::optional<MagneticsReaders>> magnetics;  ///< one per bearing
  std::vector<TableReader> blocks;
};

// A field of one bearing's magnetics ("nominal_gap_m", "iron.knee_field_a_per_m",
// "iron_path[1].length_m") at the table that holds it.
void report_at_magnetics_field(const MagneticsReaders& m, const std::string& key,
                               const std::string& expectation) {
  if (key.rfind("iron.", 0) == 0) {
    const std::string sub = key.substr(5);
    // A fitted law has no parameter keys: point at the fit.
    if (!m.iron.has(sub) && m.iron.has("fit")) m.iron.fail("fit", expectation);
    m.iron.fail(sub, expectation);
  }
  if (key.rfind("iron_path[", 0) == 0) {
    const std::size_t k = std::stoul(key.substr(10));
    const auto dot = key.find('.');
    if (k < m.iron_path.size() && dot != std::string::npos) {
      m.iron_path[k].fail(key.substr(dot + 1), expectation);
    }
  }
  m.table.fail(key, expectation);
}

// Maps a MachineFieldError's field ("rotor.M", "bearings[1].kc", ...) back to the table that
// holds it, so the message carries the line of the offending value.
[[noreturn]] void report_at_field(const TableReader& root, const Readers& r,
                                  const models::MachineFieldError& e) {
  const std::string& field = e.field();
  const auto dot = field.find('.');
  const std::string head = field.substr(0, dot);
  const std::string key = dot == std::string::npos ? "" : field.substr(dot + 1);
  if (head == "rotor" && r.rotor) r.rotor->fail(key, e.expectation());
  if (head == "sensors" && r.sensors) r.sensors->fail(key, e.expectation());
  if (head == "controller" && r.controller) r.controller->fail(key, e.expectation());
  if (head == "machine" && r.machine) r.machine->fail(key, e.expectation());
  if (head == "uncertainty" && r.uncertainty) r.uncertainty->fail(key, e.expectation());
  if (head == "touchdown" && r.touchdown) r.touchdown->fail(key, e.expectation());
  if (head.rfind("bearings[", 0) == 0) {
    const std::size_t j = std::stoul(head.substr(9));
    if (key.rfind("magnetics.", 0) == 0 && j < r.magnetics.size() && r.magnetics[j]) {
      report_at_magnetics_field(*r.magnetics[j], key.substr(10), e.expectation());
    }
    if (j < r.bearings.size()) r.bearings[j].fail(key, e.expectation());
  }
  root.fail(head, e.expectation());
}

AmbMachineFile build_machine_file(TomlDocument& document, std::span<const Override> overrides) {
  apply_overrides(document, overrides);
  const TableReader root(document);
  AmbMachineFile f;
  f.source = document.source_name();
  models::AmbMachine& m = f.machine;
  Readers r;

  r.machine = root.require_table("machine");
  m.name = r.machine->require_string("name");
  f.description = r.machine->string_or("description", "");
  m.nominal_speed_rad_s =
      models::rpm_to_rad_s(r.machine->number_or("speed_rpm", 0.0, "1/min", kSpeedRange));
  m.max_speed_rad_s =
      models::rpm_to_rad_s(r.machine->require_number("max_speed_rpm", "1/min", kSpeedRange));
  if (m.nominal_speed_rad_s > m.max_speed_rad_s) {
    r.machine->fail("speed_rpm", "must not exceed max_speed_rpm");
  }

  r.rotor = root.require_table("rotor");
  const TableReader& rotor = *r.rotor;
  enum class RotorModel { kModal, kBeam };
  const RotorModel rotor_model = rotor.enum_or<RotorModel>(
      "model", RotorModel::kModal, {{"modal", RotorModel::kModal}, {"beam", RotorModel::kBeam}});
  if (rotor_model == RotorModel::kModal) read_modal_rotor(rotor, m.rotor);

  r.bearings = root.table_array("bearings");
  if (r.bearings.empty()) root.fail("bearings", "at least one [[bearings]] table is required");
  for (const TableReader& b : r.bearings) {
    models::RadialBearing bearing;
    bearing.name = b.string_or("name", "");
    bearing.current_stiffness_n_per_a = b.require_number("kc", "N/A", {1e-3, 1e7});
    bearing.negative_stiffness_n_per_m =
        b.require_number("kp", "N/m", NumberRange::ZeroOrBetween(1e-3, 1e12));
    bearing.dynamic_inductance_h = b.require_number("L_dyn", "H", {1e-9, 1e3});
    bearing.current_feedback_v_per_a = b.require_number("kI", "V/A", {1e-6, 1e6});
    r.magnetics.emplace_back();
    if (const auto magnetics = b.optional_table("magnetics")) {
      bearing.magnetics.emplace();
      r.magnetics.back() = read_magnetics(*magnetics, *bearing.magnetics);
    }
    m.bearings.push_back(bearing);
  }
  if ((r.touchdown = root.optional_table("touchdown"))) {
    models::TouchdownBearing& td = m.touchdown.emplace();
    td.clearance_m = r.touchdown->require_number("clearance_m", "m", {1e-7, 1.0});
    td.contact_stiffness_n_per_m =
        r.touchdown->require_number("contact_stiffness_n_per_m", "N/m", {1.0, 1e13});
    td.contact_damping_n_s_per_m = r.touchdown->number_or("contact_damping_n_s_per_m", 0.0, "N*s/m",
                                                          NumberRange::ZeroOrBetween(1e-6, 1e9));
  }

  r.sensors = root.optional_table("sensors");
  if (rotor_model == RotorModel::kBeam) {
    f.rotor_geometry = read_rotor_geometry(root, rotor, r.bearings, r.sensors);
    RotorGeometryInput& g = *f.rotor_geometry;
    g.finite_elements = models::build_finite_element_rotor(g.geometry);
    std::optional<models::FreeFreeModes> modes = models::free_free_modes(g.finite_elements);
    if (!modes) {
      rotor.fail("model",
                 "the rotor's free-free modes cannot be computed: its masses and "
                 "stiffnesses span too many decades for the mass matrix to be positive "
                 "definite in double precision; check the units of the shaft, disks "
                 "and added masses");
    }
    g.modes = std::move(*modes);
    try {
      m.rotor = models::reduce_to_modal_rotor(g.finite_elements, g.modes, g.reduction);
    } catch (const std::invalid_argument& e) {
      // "rotor.modes.bending = N: the mesh has only ..." or "rotor.modes.damping: 3 ratios for 2
      // bending modes ...": the field and value are the table's.
      const std::string what = e.what();
      const auto colon = what.find(": ");
      const bool damping = what.rfind("rotor.modes.damping", 0) == 0;
      rotor.require_table("modes").fail(damping ? "damping_ratios" : "bending",
                                        colon == std::string::npos ? what : what.substr(colon + 2));
    }
  }
  const int outputs = 2 * static_cast<int>(m.rotor.sensor_output.rows());
  m.sensor_gains.assign(outputs, 1.0);
  if (r.sensors) {
    if (const auto g = r.sensors->optional_number_array("gains", "-", kFactorRange, 1)) {
      if (static_cast<int>(g->size()) != outputs) {
        r.sensors->fail("gains", "expected " + std::to_string(outputs) +
                                     " gains, x then y for each sensor plane (rows of rotor.Cs)");
      }
      m.sensor_gains = *g;
    }
  }

  r.controller = root.require_table("controller");
  enum class Structure { kDecentralized, kModal };
  const Structure structure = r.controller->enum_or<Structure>(
      "structure", Structure::kDecentralized,
      {{"decentralized", Structure::kDecentralized}, {"modal", Structure::kModal}});
  if (structure == Structure::kModal) {
    // Paper 000's translatory/rotary controller: both matrices follow from B_b and C_S; a
    // coupling or sensor_transform written as well would contradict them.
    for (const char* key : {"coupling", "sensor_transform"}) {
      if (r.controller->has(key)) {
        r.controller->fail(key,
                           "is computed from rotor.Bb and rotor.Cs when structure = "
                           "\"modal\"; remove it (or use structure = \"decentralized\")");
      }
    }
    try {
      const models::ModalStructure modal =
          models::modal_structure(m.rotor, models::rigid_body_modes(m.rotor));
      m.controller.coupling = modal.coupling;
      m.controller.sensor_transform = modal.sensor_transform;
      m.controller.channel_names = modal.channel_names;
    } catch (const models::MachineFieldError& e) {
      report_at_field(root, r, e);
    }
  } else {
    m.controller.coupling = r.controller->require_matrix("coupling", "-", kParticipationRange);
    if (auto t = r.controller->optional_matrix("sensor_transform", "-", kParticipationRange)) {
      m.controller.sensor_transform = std::move(*t);
    }
  }
  const int controller_channels = m.controller.num_channels(outputs / 2);
  r.blocks = r.controller->table_array("blocks");
  for (const TableReader& b : r.blocks) {
    ControllerBlock block{read_block_kind(b), {}};
    if (const auto channels =
            b.optional_number_array("channels", "-", NumberRange::Positive(), 1)) {
      for (double c : *channels) {
        if (c != std::floor(c) || c > static_cast<double>(controller_channels)) {
          b.fail(
              "channels",
              "expected controller-channel numbers 1.." + std::to_string(controller_channels) +
                  (m.controller.sensor_transform.size() == 0 ? " (the sensor planes)"
                                                             : " (rows of the sensor transform)"));
        }
        block.channels.push_back(static_cast<int>(c) - 1);
      }
    }
    m.controller.blocks.push_back(std::move(block));
  }
  if ((r.uncertainty = root.optional_table("uncertainty"))) {
    read_uncertainty(*r.uncertainty, m.uncertainty);
  }
  root.finish();
  try {
    models::validate_machine(m);
  } catch (const models::MachineFieldError& e) {
    report_at_field(root, r, e);
  }
  return f;
}

}  // namespace

AmbMachineFile read_amb_machine_file(const std::filesystem::path& path,
                                     std::span<const Override> overrides) {
  TomlDocument document = TomlDocument::from_file(path);
  return build_machine_file(document, overrides);
}

AmbMachineFile parse_amb_machine_text(std::string_view toml_text, std::string source_name,
                                      std::span<const Override> overrides) {
  TomlDocument document = TomlDocument::from_text(toml_text, std::move(source_name));
  return build_machine_file(document, overrides);
}

bool is_amb_machine_file(const std::filesystem::path& path) {
  const TomlDocument document = TomlDocument::from_file(path);
  return document.root().contains("rotor");
}

}  // namespace ambra::io
