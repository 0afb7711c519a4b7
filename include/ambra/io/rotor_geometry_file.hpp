#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ambra/io/overrides.hpp"
#include "ambra/io/toml_reader.hpp"
#include "ambra/models/finite_element_rotor.hpp"
#include "ambra/models/rotor_geometry.hpp"

namespace ambra::io {

/// A rotor given by its geometry in a machine file (`[rotor] model = "beam"`), as read: the
/// geometry and how it is reduced to the machine model's modal rotor. docs/machine-files.md
/// lists the keys.
struct RotorGeometryInput {
  models::RotorGeometry geometry;
  models::ModalReductionOptions reduction;
  /// The finite-element rotor and its free-free modes, built once by the machine file's reader
  /// (read_amb_machine_file) for the reduction and kept for `ambra rotor`'s analyses.
  models::FiniteElementRotor finite_elements;
  models::FreeFreeModes modes;
};

/// Reads `[[materials]]`, the beam keys of `[rotor]` with `[[rotor.shaft]]`, `[[rotor.disks]]`,
/// `[[rotor.supports]]` and `[rotor.mesh]`, `position_m` of every `[[bearings]]` table and
/// `positions_m` of `[sensors]`. Every number is range-checked where it is read and every
/// consistency rule (a bore below its outer diameter, a plane on the rotor, a named material)
/// is reported at its table and line: InputError, never a model's exception.
RotorGeometryInput read_rotor_geometry(const TableReader& root, const TableReader& rotor,
                                       const std::vector<TableReader>& bearings,
                                       const std::optional<TableReader>& sensors);

/// The machine file `path` (with `overrides`) in today's modal form: its `[rotor]` replaced by
/// `rotor`'s matrices (the reduction ambra analyses), `[[materials]]` and the bearing and sensor
/// positions removed, every other table as it was (comments are not kept: the file is written
/// anew). The text is read back before it is returned; throws InputError when it is not a
/// valid machine file.
std::string modal_machine_text(const std::filesystem::path& path,
                               std::span<const Override> overrides,
                               const models::ModalRotor& rotor);

}  // namespace ambra::io
