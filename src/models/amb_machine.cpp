#include "ambra/models/amb_machine.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace ambra::models {

namespace {

[[noreturn]] void reject(const std::string& field, const std::string& expectation) {
  throw MachineFieldError(field, expectation);
}

std::string shape(const Eigen::MatrixXd& m) {
  std::ostringstream out;
  out << m.rows() << "x" << m.cols();
  return out.str();
}

void require_shape(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols,
                   const std::string& field) {
  if (m.rows() != rows || m.cols() != cols) {
    std::ostringstream expected;
    expected << "expected a " << rows << "x" << cols << " matrix, got " << shape(m);
    reject(field, expected.str());
  }
  if (!m.allFinite()) reject(field, "expected finite entries");
}

// Symmetry is judged relative to the largest entry: machine files carry 2–4 significant digits,
// so exact symmetry of the printed numbers is what is expected (1e-12 allows only rounding).
void require_symmetric(const Eigen::MatrixXd& m, const std::string& field) {
  const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    reject(field, "expected a symmetric matrix");
  }
}

// Positive (semi)definiteness from the smallest eigenvalue, with a tolerance of n·ε·‖m‖ for the
// semidefinite case so that exact zeros (rigid-body stiffness) pass.
void require_definite(const Eigen::MatrixXd& m, bool strictly, const std::string& field) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m, Eigen::EigenvaluesOnly);
  const double lowest = eig.eigenvalues().minCoeff();
  const double tol =
      static_cast<double>(m.rows()) * 1e-15 * eig.eigenvalues().cwiseAbs().maxCoeff();
  if (strictly ? !(lowest > tol) : lowest < -tol) {
    std::ostringstream out;
    out << "expected a symmetric positive " << (strictly ? "definite" : "semidefinite")
        << " matrix, its smallest eigenvalue is " << lowest;
    reject(field, out.str());
  }
}

// The numerical rank of m: singular values above 1e-10 of the largest (the matrices hold 2–4
// significant digits; dependence well above rounding is dependence).
Eigen::Index numerical_rank(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const Eigen::VectorXd& sigma = svd.singularValues();
  const double largest = sigma.maxCoeff();
  if (!(largest > 0.0)) return 0;
  Eigen::Index rank = 0;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    if (sigma(i) > 1e-10 * largest) ++rank;
  }
  return rank;
}

// A matrix that must have full rank min(rows, cols): B_b (every bearing moves the rotor its own
// way) and C_S (every sensor plane sees its own combination of modes).
void require_full_rank(const Eigen::MatrixXd& m, const std::string& field, const std::string& why) {
  const Eigen::Index required = std::min(m.rows(), m.cols());
  const Eigen::Index rank = numerical_rank(m);
  if (rank < required) {
    reject(field, "has rank " + std::to_string(rank) + " < required " + std::to_string(required) +
                      " (" + why + ")");
  }
}

void require_positive_field(double value, const std::string& field) {
  if (!(std::isfinite(value) && value > 0.0)) reject(field, "expected a finite positive number");
}

// RadialBearingAxisParameters::validate() as a MachineFieldError of `at` + "magnetics." + the
// field its message starts with ("NAME = VALUE: must be ..." or "NAME: must ..."), the angle in
// the degrees of machine files.
void validate_magnetics(const RadialBearingAxisParameters& p, const std::string& at) {
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    const std::size_t colon = message.find(": ");
    std::string name = message.substr(0, std::min(message.find(" = "), colon));
    std::string expectation = colon == std::string::npos ? message : message.substr(colon + 2);
    if (name == "pole_angle_rad") {
      name = "pole_angle_deg";
      expectation = "expected an angle in [0, 90) degrees";
    }
    reject(at + "magnetics." + name, expectation);
  }
}

}  // namespace

std::vector<std::string> AmbMachine::bearing_channel_names() const {
  std::vector<std::string> names;
  for (const char* dir : {"x", "y"}) {
    for (int j = 0; j < rotor.num_bearings(); ++j) {
      const bool named = j < static_cast<int>(bearings.size()) && !bearings[j].name.empty();
      names.push_back(std::string(dir) + (named ? "_" + bearings[j].name : std::to_string(j + 1)));
    }
  }
  return names;
}

std::vector<std::string> AmbMachine::sensor_channel_names() const {
  std::vector<std::string> names;
  for (const char* dir : {"x", "y"}) {
    for (int j = 0; j < rotor.num_sensors(); ++j) {
      names.push_back(std::string("s") + dir + std::to_string(j + 1));
    }
  }
  return names;
}

void validate_machine(const AmbMachine& machine) {
  const ModalRotor& r = machine.rotor;
  const Eigen::Index n = r.mass.rows();
  if (n < 1) reject("rotor.M", "expected at least one mode");
  require_shape(r.mass, n, n, "rotor.M");
  require_shape(r.damping, n, n, "rotor.D");
  require_shape(r.stiffness, n, n, "rotor.K");
  require_shape(r.gyroscopic, n, n, "rotor.G");
  if (r.bearing_input.rows() != n || r.bearing_input.cols() < 1) {
    reject("rotor.Bb", "expected " + std::to_string(n) +
                           " rows (one per mode) and a column per "
                           "bearing, got " +
                           shape(r.bearing_input));
  }
  require_shape(r.bearing_input, n, r.bearing_input.cols(), "rotor.Bb");
  if (r.sensor_output.cols() != n || r.sensor_output.rows() < 1) {
    reject("rotor.Cs", "expected " + std::to_string(n) +
                           " columns (one per mode) and a row per "
                           "sensor plane, got " +
                           shape(r.sensor_output));
  }
  require_shape(r.sensor_output, r.sensor_output.rows(), n, "rotor.Cs");
  require_full_rank(r.bearing_input, "rotor.Bb",
                    "min(modes, bearings): a zero column is a bearing that moves no mode, "
                    "dependent columns are bearings that cannot be told apart");
  require_full_rank(r.sensor_output, "rotor.Cs",
                    "min(modes, sensor planes): a zero row is a sensor that sees no mode, "
                    "dependent rows are sensors that cannot be told apart");
  require_symmetric(r.mass, "rotor.M");
  require_symmetric(r.damping, "rotor.D");
  require_symmetric(r.stiffness, "rotor.K");
  require_symmetric(r.gyroscopic, "rotor.G");
  require_definite(r.mass, true, "rotor.M");
  require_definite(r.damping, false, "rotor.D");
  require_definite(r.stiffness, false, "rotor.K");

  if (!r.mode_names.empty() && static_cast<Eigen::Index>(r.mode_names.size()) != n) {
    reject("rotor.modes", "expected " + std::to_string(n) + " names, one per mode (row of M)");
  }
  const int nb = r.num_bearings();
  if (static_cast<int>(machine.bearings.size()) != nb) {
    reject("bearings", "expected " + std::to_string(nb) +
                           " bearings (one per column of rotor.Bb), "
                           "got " +
                           std::to_string(machine.bearings.size()));
  }
  for (int j = 0; j < nb; ++j) {
    const RadialBearing& b = machine.bearings[j];
    const std::string at = "bearings[" + std::to_string(j) + "].";
    require_positive_field(b.current_stiffness_n_per_a, at + "kc");
    require_positive_field(b.dynamic_inductance_h, at + "L_dyn");
    require_positive_field(b.current_feedback_v_per_a, at + "kI");
    if (!(std::isfinite(b.negative_stiffness_n_per_m) && b.negative_stiffness_n_per_m >= 0.0)) {
      reject(at + "kp", "expected a finite non-negative number");
    }
    if (b.magnetics) validate_magnetics(*b.magnetics, at);
  }
  if (const std::optional<TouchdownBearing>& td = machine.touchdown) {
    require_positive_field(td->clearance_m, "touchdown.clearance_m");
    require_positive_field(td->contact_stiffness_n_per_m, "touchdown.contact_stiffness_n_per_m");
    if (!(std::isfinite(td->contact_damping_n_s_per_m) && td->contact_damping_n_s_per_m >= 0.0)) {
      reject("touchdown.contact_damping_n_s_per_m", "expected a finite non-negative number");
    }
    // The rotor must land on the retainer before it reaches the poles: the clearance stays below
    // every magnetic gap.
    for (int j = 0; j < nb; ++j) {
      const std::optional<RadialBearingAxisParameters>& p = machine.bearings[j].magnetics;
      if (p && !(td->clearance_m < p->nominal_gap_m)) {
        std::ostringstream out;
        out << "expected a clearance below the magnetic gap bearings[" << j
            << "].magnetics.nominal_gap_m = " << p->nominal_gap_m
            << " m (the rotor must touch down before it touches the poles)";
        reject("touchdown.clearance_m", out.str());
      }
    }
  }
  if (static_cast<int>(machine.sensor_gains.size()) != machine.num_outputs()) {
    reject("sensors.gains", "expected " + std::to_string(machine.num_outputs()) +
                                " gains (x then y for each sensor plane)");
  }
  for (std::size_t j = 0; j < machine.sensor_gains.size(); ++j) {
    require_positive_field(machine.sensor_gains[j], "sensors.gains");
  }
  const int nc = machine.controller.num_channels(r.num_sensors());
  if (machine.controller.sensor_transform.size() != 0) {
    if (nc < 1) reject("controller.sensor_transform", "expected at least one row");
    require_shape(machine.controller.sensor_transform, nc, r.num_sensors(),
                  "controller.sensor_transform");
  }
  require_shape(machine.controller.coupling, nb, nc, "controller.coupling");
  for (const ControllerBlock& block : machine.controller.blocks) {
    for (int c : block.channels) {
      if (c < 0 || c >= nc) {
        reject("controller.blocks",
               "expected controller-channel indices between 1 and " + std::to_string(nc));
      }
    }
  }
  if (!machine.controller.channel_names.empty() &&
      static_cast<int>(machine.controller.channel_names.size()) != nc) {
    reject("controller.channel_names", "expected " + std::to_string(nc) + " names");
  }
  const GainUncertainty& u = machine.uncertainty;
  if (!(u.gains.bearing_lower > 0.0 && u.gains.bearing_lower <= 1.0 &&
        u.gains.bearing_upper >= 1.0 && std::isfinite(u.gains.bearing_upper))) {
    reject("uncertainty.bearing_gain", "expected [lower, upper] with 0 < lower <= 1 <= upper");
  }
  if (!(u.phase_rad >= 0.0 && u.phase_rad < 1.5707963267948966)) {
    reject("uncertainty.bearing_phase_deg", "expected a phase in [0, 90) degrees");
  }
  if (!(u.cross_coupling >= 0.0 && u.cross_coupling < 1.0)) {
    reject("uncertainty.bearing_cross_coupling", "expected a ratio in [0, 1)");
  }
  if (u.phase_rad > 0.0 && u.cross_coupling > 0.0) {
    reject("uncertainty.bearing_phase_deg",
           "expected 0 when bearing_cross_coupling > 0: the gain sets of the generalized Nyquist "
           "diagram take a phase error of the diagonal or real cross-coupling, not both "
           "(docs/machine-files.md, [uncertainty]); study the phase with "
           "bearing_cross_coupling = 0");
  }
  if (!(u.gains.sensor_lower > 0.0 && u.gains.sensor_lower <= 1.0 && u.gains.sensor_upper >= 1.0 &&
        std::isfinite(u.gains.sensor_upper))) {
    reject("uncertainty.sensor_gain", "expected [lower, upper] with 0 < lower <= 1 <= upper");
  }
  if (!(u.structured_min_hz > 0.0 && u.structured_max_hz >= u.structured_min_hz &&
        std::isfinite(u.structured_max_hz))) {
    reject("uncertainty.structured_band_hz", "expected [min, max] with 0 < min <= max [Hz]");
  }
  if (!(u.performance_radius > 0.0 && std::isfinite(u.performance_radius))) {
    reject("uncertainty.performance_radius", "expected a positive radius");
  }
  if (!(std::isfinite(machine.nominal_speed_rad_s) && machine.nominal_speed_rad_s >= 0.0)) {
    reject("machine.speed_rpm", "expected a finite non-negative speed");
  }
  if (!(std::isfinite(machine.max_speed_rad_s) && machine.max_speed_rad_s >= 0.0)) {
    reject("machine.max_speed_rpm", "expected a finite non-negative speed");
  }
}

std::vector<int> rigid_body_modes(const ModalRotor& rotor) {
  std::vector<int> modes;
  for (Eigen::Index i = 0; i < rotor.stiffness.rows(); ++i) {
    if (rotor.stiffness.row(i).cwiseAbs().maxCoeff() == 0.0 &&
        rotor.stiffness.col(i).cwiseAbs().maxCoeff() == 0.0) {
      modes.push_back(static_cast<int>(i));
    }
  }
  return modes;
}

ModalStructure modal_structure(const ModalRotor& rotor, const std::vector<int>& rigid_modes) {
  const int k = static_cast<int>(rigid_modes.size());
  if (k != rotor.num_sensors() || k != rotor.num_bearings()) {
    throw MachineFieldError(
        "controller.structure",
        "a modal controller needs as many rigid-body modes (zero rows of rotor.K) as sensor "
        "planes and bearings; the rotor has " +
            std::to_string(k) + " rigid modes, " + std::to_string(rotor.num_sensors()) +
            " sensor planes and " + std::to_string(rotor.num_bearings()) + " bearings");
  }
  const Eigen::Index n = rotor.stiffness.rows();
  if (rotor.sensor_output.cols() != n) {
    throw MachineFieldError("rotor.Cs", "expected " + std::to_string(n) +
                                            " columns (one per mode, as rotor.K has rows), got " +
                                            std::to_string(rotor.sensor_output.cols()));
  }
  if (rotor.bearing_input.rows() != n) {
    throw MachineFieldError("rotor.Bb", "expected " + std::to_string(n) +
                                            " rows (one per mode, as rotor.K has), got " +
                                            std::to_string(rotor.bearing_input.rows()));
  }
  Eigen::MatrixXd cs(k, k), bb(k, k);
  for (int j = 0; j < k; ++j) {
    cs.col(j) = rotor.sensor_output.col(rigid_modes[static_cast<std::size_t>(j)]);
    bb.row(j) = rotor.bearing_input.row(rigid_modes[static_cast<std::size_t>(j)]);
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu_cs(cs), lu_bb(bb);
  // 1e-10: the rigid-body columns of C_S (rows of B_b) must be independent well above
  // rounding, or the modal controller would amplify sensor noise without bound. Judged by the
  // singular values: FullPivLU::rcond() is NaN for an exactly singular matrix (and 1 for any
  // 1×1 one), so it would let a singular matrix through.
  const auto refuse_dependent = [&](const Eigen::MatrixXd& part, const char* field,
                                    const char* what) {
    const Eigen::Index rank = numerical_rank(part);
    if (rank < k) {
      throw MachineFieldError(
          field, std::string("its rigid-body ") + what + " have rank " + std::to_string(rank) +
                     " < required " + std::to_string(k) +
                     " (one per rigid mode): the sensors or bearings cannot tell the rigid modes "
                     "apart, so no modal controller (controller.structure = \"modal\") exists");
    }
  };
  refuse_dependent(cs, "rotor.Cs", "columns");
  refuse_dependent(bb, "rotor.Bb", "rows");
  ModalStructure modal{lu_cs.inverse(), lu_bb.inverse(), {}};
  for (int mode : rigid_modes) {
    modal.channel_names.push_back(mode < static_cast<int>(rotor.mode_names.size())
                                      ? rotor.mode_names[static_cast<std::size_t>(mode)]
                                      : "mode " + std::to_string(mode + 1));
  }
  return modal;
}

}  // namespace ambra::models
