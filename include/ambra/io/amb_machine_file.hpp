#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "ambra/io/overrides.hpp"
#include "ambra/io/rotor_geometry_file.hpp"
#include "ambra/models/amb_machine.hpp"

namespace ambra::io {

/// A rotor–bearing–controller machine file (format in docs/machine-files.md, example
/// examples/lantto-compressor.toml): [machine] (name, description, speed_rpm, max_speed_rpm),
/// [rotor] (M, D, K, G with optional G_scale, Bb, Cs, circulatory_damping), [[bearings]]
/// (name, kc [N/A], kp [N/m], L_dyn [H], kI [V/A], optional [bearings.magnetics]: the nonlinear
/// circuit of models::RadialBearingAxisParameters with pole_angle_deg and the iron as a law or a
/// two-point fit), [sensors] (gains), [controller] (coupling, [[controller.blocks]] with type =
/// pid | lowpass2 | leadlag | notch | tf | ss), [uncertainty], and [touchdown] (clearance_m,
/// contact_stiffness_n_per_m, contact_damping_n_s_per_m).
/// Speeds are read in rpm (1/min) and stored in rad/s, the pole angle in degrees and stored in rad.
struct AmbMachineFile {
  std::string source;
  std::string description;
  models::AmbMachine machine;
  /// The rotor's geometry when the file gives it (`[rotor] model = "beam"`); machine.rotor is
  /// then its reduction.
  std::optional<RotorGeometryInput> rotor_geometry;
};

/// Reads, applies `--set` overrides, validates. Throws InputError naming the file, line, field
/// and what was expected.
AmbMachineFile read_amb_machine_file(const std::filesystem::path& path,
                                     std::span<const Override> overrides = {});
AmbMachineFile parse_amb_machine_text(std::string_view toml_text, std::string source_name,
                                      std::span<const Override> overrides = {});

/// True when the document looks like a rotor–bearing–controller machine (has a [rotor] table),
/// so that commands can tell machine kinds apart.
bool is_amb_machine_file(const std::filesystem::path& path);

}  // namespace ambra::io
