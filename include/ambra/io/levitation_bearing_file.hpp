#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "ambra/analysis/limits.hpp"
#include "ambra/io/overrides.hpp"
#include "ambra/models/levitation_bearing.hpp"

namespace ambra::io {

/// A one-degree-of-freedom levitation bearing file (paper 003; format in docs/machine-files.md):
///   [machine]  name, description
///   [bearing]  mu0 (optional, default 4π·1e-7 H/m), N, A_g [m²], m [kg], G0 [m], R [Ω], I0 [A],
///              gamma (optional, default 1, in (0, 1])
///   [limits]   optional analysis settings: sweep_fraction, sweep_points, gamma_sweep = [lo, hi],
///              box_interior_samples, [limits.box] with R, I0, G0, m, N2Ag, gamma = [lower, upper]
///              as absolute values, [limits.surfaces] wc_rad_s = [min, max], points, rho = [...],
///              k = [...]
/// A plain value, validated once: every physical quantity finite and > 0, γ in (0, 1], every
/// interval non-empty and in order, no unknown keys.
struct LevitationBearingFile {
  std::string name;
  std::string description;
  std::string source;
  models::LevitationBearingParameters bearing;
  analysis::LimitsOptions limits;
};

/// Reads the file, applies the overrides, validates. Throws InputError (file, line, field).
LevitationBearingFile read_levitation_bearing_file(const std::filesystem::path& path,
                                                   std::span<const Override> overrides = {});
/// As read_levitation_bearing_file(), from TOML text.
LevitationBearingFile parse_levitation_bearing_text(std::string_view toml_text,
                                                    std::string source_name,
                                                    std::span<const Override> overrides = {});

}  // namespace ambra::io
