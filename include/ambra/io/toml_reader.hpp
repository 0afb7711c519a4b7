#pragma once

#include <toml++/toml.h>

#include <Eigen/Dense>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ambra::io {

/// The values a number read from a machine file may take. Every number must be finite (TOML
/// allows inf and nan; machine files do not); on top of that it must lie within [lower, upper],
/// each end open or closed, and, when min_nonzero_magnitude > 0, be either 0 or at least that
/// large in magnitude (the window of a coefficient that may be zero: 0 or 1e-150 ≤ |x| ≤ 1e150).
struct NumberRange {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_inclusive = true;
  bool upper_inclusive = true;
  double min_nonzero_magnitude = 0.0;
  /// With min_nonzero_magnitude > 0: whether 0 itself is accepted.
  bool zero_allowed = true;

  /// Any finite number.
  static NumberRange Any() { return {}; }
  /// x > 0.
  static NumberRange Positive() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
  /// x ≥ 0.
  static NumberRange NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  /// lower ≤ x ≤ upper.
  static NumberRange Closed(double lower, double upper) { return {lower, upper, true, true}; }
  /// x = 0 or min ≤ |x| ≤ max (either sign).
  static NumberRange ZeroOrMagnitude(double min, double max) {
    return {-max, max, true, true, min};
  }
  /// x = 0 or min ≤ x ≤ max.
  static NumberRange ZeroOrBetween(double min, double max) { return {0.0, max, true, true, min}; }
  /// min ≤ |x| ≤ max (either sign, never 0).
  static NumberRange Magnitude(double min, double max) {
    NumberRange r{-max, max, true, true, min};
    r.zero_allowed = false;
    return r;
  }
  /// The window of a number that has no physical range of its own (a transfer-function
  /// coefficient, a state-space entry): 0 or kCoefficientMin ≤ |x| ≤ kCoefficientMax, so that
  /// squares and products of a few of them stay finite.
  static constexpr double kCoefficientMin = 1e-150;
  static constexpr double kCoefficientMax = 1e150;
  static NumberRange Coefficient() { return ZeroOrMagnitude(kCoefficientMin, kCoefficientMax); }

  /// True when x is finite and inside the range.
  bool contains(double x) const;
  /// "must be > 0", "must be in [0, 1]", "must be finite", ...
  std::string describe() const;
};

/// A parsed TOML document and the name it is reported under (normally the path as the user
/// wrote it). Remembers which keys `--set` overrides replaced, so that messages about them name
/// the line of the value they replaced and say that the value came from the command line.
class TomlDocument {
 public:
  /// The largest file from_file reads.
  static constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{16} << 20;  // 16 MiB

  /// Reads and parses a file. Throws InputError when it is missing, a directory, not a regular
  /// file (a FIFO, a device: checked before it is opened, so that nothing blocks), larger than
  /// kMaxFileBytes, cannot be read or is not valid TOML (with the line of the syntax error).
  static TomlDocument from_file(const std::filesystem::path& path);
  /// Parses TOML text; `source_name` is used in messages in place of a file name.
  static TomlDocument from_text(std::string_view text, std::string source_name);

  const std::string& source_name() const { return source_name_; }
  const toml::table& root() const { return root_; }
  toml::table& root() { return root_; }

  /// Records that the node at `path` (e.g. "state_space.a[0][1]") was replaced from the command
  /// line; `original_line` is the line of the value it replaced.
  void mark_overridden(const std::string& path, int original_line);
  /// The original line when `path` or a path enclosing it was overridden.
  std::optional<int> overridden_line(std::string_view path) const;

 private:
  TomlDocument(toml::table root, std::string source_name);

  toml::table root_;
  std::string source_name_;
  std::map<std::string, int, std::less<>> overridden_;
};

namespace detail {
struct ReaderState;
}

/// Typed, checked access to one table of a TomlDocument. Every read names the key relative to
/// this table; messages name the full dotted path ("bearing.kC"), the file and the line, and are
/// thrown as InputError. Units are only reported, never converted: the file holds SI values.
///
/// Every key asked for (present or not) is remembered; finish() then rejects every key in the
/// document that no reader asked for, so that a misspelt key is an error instead of a silently
/// used default. Readers made from one another share that record. The document must outlive
/// every reader made from it.
class TableReader {
 public:
  /// Reader of the document's top-level table.
  explicit TableReader(const TomlDocument& document);

  /// Dotted path of this table ("" for the top level).
  const std::string& path() const { return path_; }
  /// Dotted path of a key of this table.
  std::string path_of(std::string_view key) const;
  /// Line of the key's value, or of this table's header when the key is absent (0 if unknown).
  int line_of(std::string_view key) const;
  /// True when the key is present (the key counts as asked for).
  bool has(std::string_view key) const;

  /// Sub-table; throws when it is absent or not a table.
  TableReader require_table(std::string_view key) const;
  std::optional<TableReader> optional_table(std::string_view key) const;
  /// Array of tables (`[[key]]`); empty when absent.
  std::vector<TableReader> table_array(std::string_view key) const;

  /// A number (TOML integer or float) within `range`; `unit` (e.g. "N/A", "rad/s", "-") is shown
  /// in messages as "[unit]".
  double require_number(std::string_view key, std::string_view unit,
                        const NumberRange& range = NumberRange::Any()) const;
  std::optional<double> optional_number(std::string_view key, std::string_view unit,
                                        const NumberRange& range = NumberRange::Any()) const;
  double number_or(std::string_view key, double fallback, std::string_view unit,
                   const NumberRange& range = NumberRange::Any()) const;
  /// A number > 0.
  double require_positive(std::string_view key, std::string_view unit) const;
  /// A number ≥ 0.
  double require_nonnegative(std::string_view key, std::string_view unit) const;

  /// A TOML integer (a float such as 3.0 is refused) within [lower, upper].
  std::int64_t require_integer(std::string_view key,
                               std::int64_t lower = std::numeric_limits<std::int64_t>::min(),
                               std::int64_t upper = std::numeric_limits<std::int64_t>::max()) const;
  std::int64_t integer_or(std::string_view key, std::int64_t fallback,
                          std::int64_t lower = std::numeric_limits<std::int64_t>::min(),
                          std::int64_t upper = std::numeric_limits<std::int64_t>::max()) const;

  bool require_bool(std::string_view key) const;
  bool bool_or(std::string_view key, bool fallback) const;

  std::string require_string(std::string_view key) const;
  std::optional<std::string> optional_string(std::string_view key) const;
  std::string string_or(std::string_view key, std::string fallback) const;

  /// Index into `choices` of the string value; an unlisted string is an error that lists them.
  std::size_t require_choice(std::string_view key, std::span<const std::string_view> choices) const;
  std::optional<std::size_t> optional_choice(std::string_view key,
                                             std::span<const std::string_view> choices) const;
  /// An enumerator named by the string value.
  template <typename Enum>
  Enum require_enum(std::string_view key,
                    std::initializer_list<std::pair<std::string_view, Enum>> choices) const {
    return (choices.begin() + require_choice(key, names_of(choices)))->second;
  }
  template <typename Enum>
  Enum enum_or(std::string_view key, Enum fallback,
               std::initializer_list<std::pair<std::string_view, Enum>> choices) const {
    const auto index = optional_choice(key, names_of(choices));
    return index ? (choices.begin() + *index)->second : fallback;
  }

  /// An array of numbers, each within `range`, with at least `min_size` entries.
  std::vector<double> require_number_array(std::string_view key, std::string_view unit,
                                           const NumberRange& range = NumberRange::Any(),
                                           std::size_t min_size = 0) const;
  std::optional<std::vector<double>> optional_number_array(
      std::string_view key, std::string_view unit, const NumberRange& range = NumberRange::Any(),
      std::size_t min_size = 0) const;
  std::vector<std::string> require_string_array(std::string_view key) const;
  std::optional<std::vector<std::string>> optional_string_array(std::string_view key) const;

  /// A matrix written as an array of rows, `[[a11, a12], [a21, a22]]`; every row must have the
  /// same length and every entry lie within `range`. `[]` gives a 0×0 matrix.
  Eigen::MatrixXd require_matrix(std::string_view key, std::string_view unit,
                                 const NumberRange& range = NumberRange::Any()) const;
  std::optional<Eigen::MatrixXd> optional_matrix(
      std::string_view key, std::string_view unit,
      const NumberRange& range = NumberRange::Any()) const;

  /// Throws InputError about a key of this table: its line and value when present, this table's
  /// line otherwise. For checks the reader cannot make itself (dimensions, consistency).
  [[noreturn]] void fail(std::string_view key, const std::string& expectation) const;
  /// Throws InputError about this table as a whole.
  [[noreturn]] void fail_table(const std::string& expectation) const;

  /// Throws InputError for the first (by line) key at or below this table that no reader asked
  /// for, naming it, suggesting the closest allowed key and listing the allowed ones.
  void finish() const;

 private:
  TableReader(std::shared_ptr<detail::ReaderState> state, const toml::table* table,
              std::string path);

  template <typename Enum>
  static std::vector<std::string_view> names_of(
      std::initializer_list<std::pair<std::string_view, Enum>> choices) {
    std::vector<std::string_view> names;
    names.reserve(choices.size());
    for (const auto& choice : choices) names.push_back(choice.first);
    return names;
  }
  const toml::node* lookup(std::string_view key) const;
  const toml::node& require_node(std::string_view key, const std::string& expectation) const;

  std::shared_ptr<detail::ReaderState> state_;
  const toml::table* table_;
  std::string path_;
};

/// A short, single-line rendering of a TOML value for messages: numbers in shortest round-trip
/// form (-220.0 prints as -220), strings quoted, long arrays cut with "...".
std::string format_toml_value(const toml::node& node);

/// Keys of `candidates` close to `key` (edit distance at most 2, or equal ignoring case),
/// closest first: for "did you mean" hints.
std::vector<std::string> close_matches(std::string_view key,
                                       const std::vector<std::string>& candidates);

}  // namespace ambra::io
