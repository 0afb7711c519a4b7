#include "ambra/io/input_error.hpp"

#include <utility>

namespace ambra::io {

InputError::InputError(std::string file, int line, std::string field, std::string value,
                       std::string expectation)
    : std::runtime_error(format(file, line, field, value, expectation)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      value_(std::move(value)),
      expectation_(std::move(expectation)) {}

std::string InputError::format(const std::string& file, int line, const std::string& field,
                               const std::string& value, const std::string& expectation) {
  std::string text;
  if (!file.empty()) {
    text += file;
    // Appended piecewise: `":" + std::to_string(line)` trips GCC 12's false -Wrestrict
    // (GCC bug 105329) at -O3.
    if (line > 0) {
      text += ':';
      text += std::to_string(line);
    }
    text += ": ";
  }
  if (!field.empty()) {
    text += field;
    if (!value.empty()) {
      text += " = ";
      text += value;
    }
    text += ": ";
  }
  text += expectation;
  return text;
}

}  // namespace ambra::io
