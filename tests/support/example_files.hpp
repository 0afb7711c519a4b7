#pragma once

// The bundled machine files the tests read (examples/), under one name each.

#include <string>

namespace ambra::testing {

inline const std::string kExamplesDir = std::string(AMBRA_SOURCE_DIR) + "/examples/";
/// Paper 000's compressor: rotor, bearings, sensors, controller and uncertainty.
inline const std::string kCompressorFile = kExamplesDir + "lantto-compressor.toml";
/// Paper 003's MBC500 levitation bearing.
inline const std::string kMbc500File = kExamplesDir + "mbc500.toml";

}  // namespace ambra::testing
