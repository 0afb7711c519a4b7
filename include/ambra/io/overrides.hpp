#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ambra::io {

class TomlDocument;

/// One `--set path=value` assignment from the command line.
///
/// `path` is a dotted key path into the machine file, with `[i]` (0-based) to step into an array:
/// `bearing.kC`, `state_space.a[1][0]`, `transfer_function.channel[0].numerator`. Keys are bare
/// TOML keys (letters, digits, '_' and '-'); quoted keys are not supported.
///
/// `value` is read as a TOML value (`3`, `2.5e-3`, `true`, `"text"`, `[1, 2]`, `[[0, 1], [-4,
/// -0.4]]`). Where the value it replaces is a string, text that is not a quoted TOML string is
/// taken literally, so `--set system.form=transfer_function` needs no shell-quoted quotes.
struct Override {
  std::string path;
  std::string value;
  /// The assignment as the user wrote it, for reports.
  std::string text() const { return path + "=" + value; }
};

/// Splits "path=value" at the first '='. Throws InputError (file "--set") when there is no '=',
/// the path is empty or malformed, or the value is empty.
Override parse_override(std::string_view assignment);
std::vector<Override> parse_overrides(std::span<const std::string> assignments);

/// Replaces, in order, the value at each override's path, before the document is validated.
/// The path must already exist in the file: an unknown key is an error naming the closest keys
/// (so a typo cannot silently add an ignored key), and so is an index past the end of an array.
/// The new value must have the type of the one it replaces, except that an integer may replace
/// a float and a float with an integral value may replace an integer; an array may replace an
/// array whatever its contents (the reader checks those); a table cannot be replaced. Each
/// replaced path is recorded in the document (TomlDocument::mark_overridden). Throws InputError
/// naming the file, the line of the replaced value and the path.
void apply_overrides(TomlDocument& document, std::span<const Override> overrides);

}  // namespace ambra::io
