#include "ambra/io/input_kind.hpp"

#include <toml++/toml.h>

namespace ambra::io {

InputKind detect_input_kind(const std::string& path) {
  try {
    const toml::table document = toml::parse_file(path);
    if (document.contains("bearing") && !document.contains("rotor")) {
      return InputKind::kLevitationBearing;
    }
  } catch (const toml::parse_error&) {
    // The machine reader reports the syntax error with its position.
  }
  return InputKind::kRotorMachine;
}

}  // namespace ambra::io
