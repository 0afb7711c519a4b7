#pragma once

#include <stdexcept>
#include <string>

namespace ambra::io {

/// A problem with what the user gave ambra: a machine file, a `--set` override or a file name.
/// Carries where the problem is and what was expected, so that every front end can report it the
/// same way. what() reads
///   `file:line: field = value: expectation`
/// e.g. `examples/x.toml:12: bearing.kC = -220: must be > 0 [N/A]`. Parts that are unknown are
/// left out with their separator: line 0 gives `file: ...`, an empty value gives `file:line:
/// field: expectation`, an empty field gives `file:line: expectation`.
class InputError : public std::runtime_error {
 public:
  /// `line` is 1-based; 0 when unknown. `field` is the dotted path of the offending key (e.g.
  /// "state_space.a[1][0]"); `value` is the offending value as written (may be empty);
  /// `expectation` says what would have been accepted.
  InputError(std::string file, int line, std::string field, std::string value,
             std::string expectation);

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  const std::string& field() const noexcept { return field_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& expectation() const noexcept { return expectation_; }

  /// The text what() returns, for the given parts.
  static std::string format(const std::string& file, int line, const std::string& field,
                            const std::string& value, const std::string& expectation);

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string value_;
  std::string expectation_;
};

}  // namespace ambra::io
