#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ambra/io/overrides.hpp"
#include "ambra/lti/state_space.hpp"
#include "ambra/models/lti_model.hpp"

namespace ambra::io {

/// Reads a system file, applies the overrides to it, then validates it. Checks, each failure an
/// InputError with file, line and field path:
/// - TOML syntax; every required key present with the right type; no unknown keys anywhere;
/// - every number finite;
/// - state space: A square and non-empty, B with as many rows as A, C with as many columns as A,
///   D (optional, zeros by default) outputs×inputs, name lists of the right length, no
///   duplicate names;
/// - transfer function: no zero denominator, every channel proper (deg n ≤ deg d); for MIMO,
///   every channel's input and output listed, no channel given twice.
/// Never prints.
models::LtiModel read_lti_file(const std::filesystem::path& path, std::span<const Override> overrides = {});

/// As read_lti_file(), from TOML text; `source_name` stands for the file name in messages.
models::LtiModel parse_lti_text(std::string_view toml_text, std::string source_name,
                        std::span<const Override> overrides = {});

/// A system file (form = "state_space") holding `system`, readable by read_lti_file() and
/// `ambra lti`: [system] name and description, [state_space] states/inputs/outputs and a, b, c,
/// d, every number in the shortest form that reads back to the same double. `header` is written
/// first as comment lines (each prefixed by "# "). Throws std::invalid_argument for an empty
/// name or a system without states (the file format needs a non-empty A).
std::string format_lti_file(const lti::StateSpace& system, const std::string& name,
                            const std::string& description, const std::string& header = "");

}  // namespace ambra::io
