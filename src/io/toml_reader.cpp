#include "ambra/io/toml_reader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "ambra/io/input_error.hpp"
#include "text_format.hpp"

namespace ambra::io {

namespace {

std::string shortest(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  return std::string(buffer.data(), result.ptr);
}

std::string with_unit(std::string text, std::string_view unit) {
  if (!unit.empty()) text += " [" + std::string(unit) + "]";
  return text;
}

// A control character of `text` at byte `i`: C0 (below U+0020), DEL, or C1 (U+0080..U+009F,
// UTF-8 0xC2 0x80..0x9F). Its code point, or -1.
int control_character_at(std::string_view text, std::size_t i) {
  const auto byte = static_cast<unsigned char>(text[i]);
  if (byte < 0x20 || byte == 0x7f) return byte;
  if (byte == 0xc2 && i + 1 < text.size()) {
    const auto next = static_cast<unsigned char>(text[i + 1]);
    if (next >= 0x80 && next <= 0x9f) return next;
  }
  return -1;
}

std::string code_point_text(int code) {
  std::array<char, 16> buffer{};  // "\\u" or "U+" and up to 8 hex digits
  std::snprintf(buffer.data(), buffer.size(), "U+%04X", static_cast<unsigned>(code));
  return buffer.data();
}

// Quoted for a message, control characters written as \uXXXX so that none reaches a terminal.
std::string quote_text(std::string_view text) {
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (const int code = control_character_at(text, i); code >= 0) {
      std::array<char, 16> buffer{};  // "\\u" or "U+" and up to 8 hex digits
      std::snprintf(buffer.data(), buffer.size(), "\\u%04X", static_cast<unsigned>(code));
      out += buffer.data();
      if (code >= 0x80) ++i;
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string type_phrase(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

std::optional<double> as_number(const toml::node& node) {
  if (const auto* f = node.as_floating_point()) return f->get();
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string lowercase(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string element_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// NumberRange

bool NumberRange::contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (min_nonzero_magnitude > 0.0) {
    if (x == 0.0) return zero_allowed && (lower_inclusive ? lower <= 0.0 : lower < 0.0);
    if (std::abs(x) < min_nonzero_magnitude) return false;
  }
  if (lower_inclusive ? x < lower : x <= lower) return false;
  if (upper_inclusive ? x > upper : x >= upper) return false;
  return true;
}

std::string NumberRange::describe() const {
  if (min_nonzero_magnitude > 0.0) {
    const std::string zero = zero_allowed ? "0 or " : "";
    if (lower == -upper) {
      return std::string(zero_allowed ? "must be 0 or " : "must ") + "have a magnitude in [" +
             shortest(min_nonzero_magnitude) + ", " + shortest(upper) + "]";
    }
    return "must be " + zero + "in [" + shortest(std::max(lower, min_nonzero_magnitude)) + ", " +
           shortest(upper) + "]";
  }
  const bool has_lower = std::isfinite(lower);
  const bool has_upper = std::isfinite(upper);
  if (has_lower && has_upper) {
    return "must be in " + std::string(lower_inclusive ? "[" : "(") + shortest(lower) + ", " +
           shortest(upper) + (upper_inclusive ? "]" : ")");
  }
  if (has_lower)
    return std::string("must be ") + (lower_inclusive ? ">= " : "> ") + shortest(lower);
  if (has_upper)
    return std::string("must be ") + (upper_inclusive ? "<= " : "< ") + shortest(upper);
  return "must be finite";
}

// ---------------------------------------------------------------------------------------------
// TomlDocument

TomlDocument::TomlDocument(toml::table root, std::string source_name)
    : root_(std::move(root)), source_name_(std::move(source_name)) {}

TomlDocument TomlDocument::from_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  // Stat before open: opening a FIFO blocks until a writer comes, and a device (/dev/zero) or a
  // huge file would be read until memory runs out.
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) {
    throw InputError(name, 0, "", "", "cannot open the file: it does not exist");
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(name, 0, "", "", "is a directory, not a file (expected a TOML file)");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(name, 0, "", "",
                     "not a regular file (a FIFO, socket or device); expected a TOML file");
  }
  const auto too_large = [&] {
    return InputError(name, 0, "", "",
                      "larger than " + std::to_string(kMaxFileBytes >> 20) +
                          " MiB, the most a machine file may hold");
  };
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (!error && size > kMaxFileBytes) throw too_large();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name, 0, "", "", "cannot open the file for reading");
  // In chunks, stopping past the cap: the file may have grown since the stat.
  std::string text;
  std::vector<char> chunk(1 << 16);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxFileBytes) throw too_large();
  }
  if (in.bad()) throw InputError(name, 0, "", "", "error while reading the file");
  return from_text(text, name);
}

TomlDocument TomlDocument::from_text(std::string_view text, std::string source_name) {
  try {
    // The name is passed as a string_view copy; toml++ keeps its own copy in source regions.
    toml::table root = toml::parse(text, std::string_view(source_name));
    return TomlDocument(std::move(root), std::move(source_name));
  } catch (const toml::parse_error& error) {
    throw InputError(source_name, static_cast<int>(error.source().begin.line), "", "",
                     "not valid TOML: " + std::string(error.description()));
  }
}

void TomlDocument::mark_overridden(const std::string& path, int original_line) {
  overridden_[path] = original_line;
}

std::optional<int> TomlDocument::overridden_line(std::string_view path) const {
  // Walk up the path: an override of "a.b" covers "a.b[0]" and "a.b.c" but not "a.bc".
  std::string_view candidate = path;
  while (!candidate.empty()) {
    if (const auto it = overridden_.find(candidate); it != overridden_.end()) return it->second;
    const auto cut = candidate.find_last_of(".[");
    if (cut == std::string_view::npos) break;
    candidate = candidate.substr(0, cut);
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Shared reader state

namespace detail {

struct ReaderState {
  const TomlDocument* document = nullptr;
  /// Keys asked for, per table path, in the order first asked (the order they are listed in).
  std::map<std::string, std::vector<std::string>, std::less<>> asked;
  /// Paths of the tables (and elements of table arrays) that readers were made for.
  std::set<std::string, std::less<>> opened;

  void note_asked(const std::string& table_path, std::string_view key) {
    auto& keys = asked[table_path];
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.emplace_back(key);
  }

  int line_of(const toml::node& node, std::string_view path) const {
    if (const auto line = document->overridden_line(path)) return *line;
    return static_cast<int>(node.source().begin.line);
  }

  std::string value_of(const toml::node& node, std::string_view path) const {
    std::string text = format_toml_value(node);
    if (document->overridden_line(path)) text += " (--set)";
    return text;
  }

  [[noreturn]] void fail_at(const toml::node& node, const std::string& path,
                            const std::string& expectation) const {
    throw InputError(document->source_name(), line_of(node, path), path, value_of(node, path),
                     expectation);
  }
};

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// TableReader

TableReader::TableReader(const TomlDocument& document)
    : state_(std::make_shared<detail::ReaderState>()), table_(&document.root()) {
  state_->document = &document;
  state_->opened.insert(path_);
}

TableReader::TableReader(std::shared_ptr<detail::ReaderState> state, const toml::table* table,
                         std::string path)
    : state_(std::move(state)), table_(table), path_(std::move(path)) {
  state_->opened.insert(path_);
}

std::string TableReader::path_of(std::string_view key) const { return child_path(path_, key); }

const toml::node* TableReader::lookup(std::string_view key) const {
  state_->note_asked(path_, key);
  return table_->get(key);
}

int TableReader::line_of(std::string_view key) const {
  if (const toml::node* node = table_->get(key)) return state_->line_of(*node, path_of(key));
  // The top-level table has no header line of its own.
  if (path_.empty()) return 0;
  return state_->line_of(*table_, path_);
}

bool TableReader::has(std::string_view key) const { return lookup(key) != nullptr; }

void TableReader::fail(std::string_view key, const std::string& expectation) const {
  if (const toml::node* node = table_->get(key)) state_->fail_at(*node, path_of(key), expectation);
  throw InputError(state_->document->source_name(), line_of(key), path_of(key), "", expectation);
}

void TableReader::fail_table(const std::string& expectation) const {
  const int line = path_.empty() ? 0 : state_->line_of(*table_, path_);
  throw InputError(state_->document->source_name(), line, path_, "", expectation);
}

const toml::node& TableReader::require_node(std::string_view key,
                                            const std::string& expectation) const {
  if (const toml::node* node = lookup(key)) return *node;
  // A near miss among the keys nobody asked for is most likely a typo of this one.
  std::vector<std::string> unasked;
  const auto& asked = state_->asked[path_];
  for (const auto& [name, node] : *table_) {
    if (std::find(asked.begin(), asked.end(), name.str()) == asked.end()) {
      unasked.emplace_back(name.str());
    }
  }
  std::string message = "missing; required: " + expectation;
  if (const auto near = close_matches(key, unasked); !near.empty()) {
    message += "; did you mean to write '" + std::string(key) + "' instead of '" + near.front() +
               "' (line " + std::to_string(line_of(near.front())) + ")?";
  }
  throw InputError(state_->document->source_name(), line_of(key), path_of(key), "", message);
}

TableReader TableReader::require_table(std::string_view key) const {
  const toml::node& node = require_node(key, "a table [" + path_of(key) + "]");
  if (!node.is_table())
    state_->fail_at(node, path_of(key), "must be a table, not " + type_phrase(node));
  return TableReader(state_, node.as_table(), path_of(key));
}

std::optional<TableReader> TableReader::optional_table(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return require_table(key);
}

std::vector<TableReader> TableReader::table_array(std::string_view key) const {
  const toml::node* node = lookup(key);
  if (node == nullptr) return {};
  const std::string path = path_of(key);
  const toml::array* array = node->as_array();
  if (array == nullptr) {
    state_->fail_at(
        *node, path,
        "must be an array of tables ([[" + path + "]] sections), not " + type_phrase(*node));
  }
  std::vector<TableReader> readers;
  state_->opened.insert(path);
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = *array->get(i);
    if (!element.is_table()) {
      state_->fail_at(element, element_path(path, i),
                      "must be a table ([[" + path + "]] section), not " + type_phrase(element));
    }
    readers.push_back(TableReader(state_, element.as_table(), element_path(path, i)));
  }
  return readers;
}

namespace {

double checked_number(const detail::ReaderState& state, const toml::node& node,
                      const std::string& path, std::string_view unit, const NumberRange& range) {
  const auto value = as_number(node);
  if (!value)
    state.fail_at(node, path, with_unit("must be a number", unit) + ", not " + type_phrase(node));
  // A NaN or an infinity is not finite before it is out of any range: "must be > 0" would
  // send the user looking for the wrong mistake.
  if (!std::isfinite(*value)) state.fail_at(node, path, with_unit("must be finite", unit));
  if (!range.contains(*value)) state.fail_at(node, path, with_unit(range.describe(), unit));
  return *value;
}

}  // namespace

double TableReader::require_number(std::string_view key, std::string_view unit,
                                   const NumberRange& range) const {
  const std::string wanted = with_unit("a number", unit);
  return checked_number(*state_, require_node(key, wanted), path_of(key), unit, range);
}

std::optional<double> TableReader::optional_number(std::string_view key, std::string_view unit,
                                                   const NumberRange& range) const {
  if (!has(key)) return std::nullopt;
  return require_number(key, unit, range);
}

double TableReader::number_or(std::string_view key, double fallback, std::string_view unit,
                              const NumberRange& range) const {
  return optional_number(key, unit, range).value_or(fallback);
}

double TableReader::require_positive(std::string_view key, std::string_view unit) const {
  return require_number(key, unit, NumberRange::Positive());
}

double TableReader::require_nonnegative(std::string_view key, std::string_view unit) const {
  return require_number(key, unit, NumberRange::NonNegative());
}

std::int64_t TableReader::require_integer(std::string_view key, std::int64_t lower,
                                          std::int64_t upper) const {
  const toml::node& node = require_node(key, "an integer");
  const auto* integer = node.as_integer();
  if (integer == nullptr) {
    state_->fail_at(node, path_of(key), "must be an integer, not " + type_phrase(node));
  }
  const std::int64_t value = integer->get();
  if (value < lower || value > upper) {
    std::string expectation = "must be an integer";
    if (lower != std::numeric_limits<std::int64_t>::min() &&
        upper != std::numeric_limits<std::int64_t>::max()) {
      expectation += " in [" + std::to_string(lower) + ", " + std::to_string(upper) + "]";
    } else if (lower != std::numeric_limits<std::int64_t>::min()) {
      expectation += " >= " + std::to_string(lower);
    } else {
      expectation += " <= " + std::to_string(upper);
    }
    state_->fail_at(node, path_of(key), expectation);
  }
  return value;
}

std::int64_t TableReader::integer_or(std::string_view key, std::int64_t fallback,
                                     std::int64_t lower, std::int64_t upper) const {
  if (!has(key)) return fallback;
  return require_integer(key, lower, upper);
}

bool TableReader::require_bool(std::string_view key) const {
  const toml::node& node = require_node(key, "true or false");
  const auto* boolean = node.as_boolean();
  if (boolean == nullptr) {
    state_->fail_at(node, path_of(key), "must be true or false, not " + type_phrase(node));
  }
  return boolean->get();
}

bool TableReader::bool_or(std::string_view key, bool fallback) const {
  if (!has(key)) return fallback;
  return require_bool(key);
}

namespace {

// Names and descriptions are printed to terminals and into summaries: a control character
// (an escape sequence, a carriage return) would be sent there raw.
const std::string& checked_text(const detail::ReaderState& state, const toml::node& node,
                                const std::string& path, const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (const int code = control_character_at(text, i); code >= 0) {
      state.fail_at(node, path,
                    "must not contain control characters (" + code_point_text(code) + " at byte " +
                        std::to_string(i) +
                        "): names and text are printed to terminals and reports");
    }
  }
  return text;
}

}  // namespace

std::string TableReader::require_string(std::string_view key) const {
  const toml::node& node = require_node(key, "a string");
  const auto* string = node.as_string();
  if (string == nullptr) {
    state_->fail_at(node, path_of(key), "must be a string, not " + type_phrase(node));
  }
  return checked_text(*state_, node, path_of(key), string->get());
}

std::optional<std::string> TableReader::optional_string(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return require_string(key);
}

std::string TableReader::string_or(std::string_view key, std::string fallback) const {
  if (!has(key)) return fallback;
  return require_string(key);
}

std::size_t TableReader::require_choice(std::string_view key,
                                        std::span<const std::string_view> choices) const {
  std::vector<std::string> names;
  for (const auto choice : choices) names.push_back(quote_text(choice));
  const std::string listing = "one of " + internal::comma_separated(names);
  const toml::node& node = require_node(key, listing);
  const auto* string = node.as_string();
  if (string == nullptr) {
    state_->fail_at(node, path_of(key), "must be " + listing + ", not " + type_phrase(node));
  }
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (string->get() == choices[i]) return i;
  }
  std::vector<std::string> plain(choices.begin(), choices.end());
  std::string expectation = "must be " + listing;
  if (const auto near = close_matches(string->get(), plain); !near.empty()) {
    expectation += " (did you mean \"" + near.front() + "\"?)";
  }
  state_->fail_at(node, path_of(key), expectation);
}

std::optional<std::size_t> TableReader::optional_choice(
    std::string_view key, std::span<const std::string_view> choices) const {
  if (!has(key)) return std::nullopt;
  return require_choice(key, choices);
}

std::vector<double> TableReader::require_number_array(std::string_view key, std::string_view unit,
                                                      const NumberRange& range,
                                                      std::size_t min_size) const {
  const std::string path = path_of(key);
  const std::string wanted = with_unit("an array of numbers", unit);
  const toml::node& node = require_node(key, wanted);
  const auto* array = node.as_array();
  if (array == nullptr)
    state_->fail_at(node, path, "must be " + wanted + ", not " + type_phrase(node));
  if (array->size() < min_size) {
    state_->fail_at(node, path,
                    "must have at least " + std::to_string(min_size) + " entr" +
                        (min_size == 1 ? "y" : "ies") + with_unit("", unit));
  }
  std::vector<double> values;
  values.reserve(array->size());
  for (std::size_t i = 0; i < array->size(); ++i) {
    values.push_back(checked_number(*state_, *array->get(i), element_path(path, i), unit, range));
  }
  return values;
}

std::optional<std::vector<double>> TableReader::optional_number_array(std::string_view key,
                                                                      std::string_view unit,
                                                                      const NumberRange& range,
                                                                      std::size_t min_size) const {
  if (!has(key)) return std::nullopt;
  return require_number_array(key, unit, range, min_size);
}

std::vector<std::string> TableReader::require_string_array(std::string_view key) const {
  const std::string path = path_of(key);
  const toml::node& node = require_node(key, "an array of strings");
  const auto* array = node.as_array();
  if (array == nullptr) {
    state_->fail_at(node, path, "must be an array of strings, not " + type_phrase(node));
  }
  std::vector<std::string> values;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = *array->get(i);
    const auto* string = element.as_string();
    if (string == nullptr) {
      state_->fail_at(element, element_path(path, i),
                      "must be a string, not " + type_phrase(element));
    }
    values.push_back(checked_text(*state_, element, element_path(path, i), string->get()));
  }
  return values;
}

std::optional<std::vector<std::string>> TableReader::optional_string_array(
    std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return require_string_array(key);
}

Eigen::MatrixXd TableReader::require_matrix(std::string_view key, std::string_view unit,
                                            const NumberRange& range) const {
  const std::string path = path_of(key);
  const std::string wanted =
      with_unit("a matrix written as an array of rows, e.g. [[1, 2], [3, 4]]", unit);
  const toml::node& node = require_node(key, wanted);
  const auto* rows = node.as_array();
  if (rows == nullptr)
    state_->fail_at(node, path, "must be " + wanted + ", not " + type_phrase(node));
  if (rows->empty()) return Eigen::MatrixXd(0, 0);
  std::size_t columns = 0;
  for (std::size_t i = 0; i < rows->size(); ++i) {
    const toml::node& row = *rows->get(i);
    const auto* row_array = row.as_array();
    if (row_array == nullptr) {
      std::string expectation = "must be a row (an array of numbers), not " + type_phrase(row);
      if (as_number(row))
        expectation += "; a single row is written [[" + format_toml_value(row) + ", ...]]";
      state_->fail_at(row, element_path(path, i), expectation);
    }
    if (i == 0) {
      columns = row_array->size();
      if (columns == 0) state_->fail_at(row, element_path(path, i), "a row must not be empty");
    } else if (row_array->size() != columns) {
      state_->fail_at(row, element_path(path, i),
                      "rows must all have the same length: row 0 has " + std::to_string(columns) +
                          " entries, row " + std::to_string(i) + " has " +
                          std::to_string(row_array->size()));
    }
  }
  Eigen::MatrixXd matrix(static_cast<Eigen::Index>(rows->size()),
                         static_cast<Eigen::Index>(columns));
  for (std::size_t i = 0; i < rows->size(); ++i) {
    const auto& row = *rows->get(i)->as_array();
    for (std::size_t j = 0; j < columns; ++j) {
      matrix(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          checked_number(*state_, *row.get(j), element_path(element_path(path, i), j), unit, range);
    }
  }
  return matrix;
}

std::optional<Eigen::MatrixXd> TableReader::optional_matrix(std::string_view key,
                                                            std::string_view unit,
                                                            const NumberRange& range) const {
  if (!has(key)) return std::nullopt;
  return require_matrix(key, unit, range);
}

void TableReader::finish() const {
  struct Unknown {
    int line;
    std::string path;
    std::string key;
    std::string table_path;
  };
  std::vector<Unknown> unknown;
  // Depth-first over the tables that readers were made for; a table nobody opened is either
  // unknown itself (reported at its key) or deliberately skipped by its parent.
  const auto visit = [&](const auto& self, const toml::table& table,
                         const std::string& table_path) -> void {
    const auto asked_it = state_->asked.find(table_path);
    for (const auto& [name, node] : table) {
      const std::string key(name.str());
      const std::string path = child_path(table_path, key);
      const bool asked = asked_it != state_->asked.end() &&
                         std::find(asked_it->second.begin(), asked_it->second.end(), key) !=
                             asked_it->second.end();
      if (!asked) {
        unknown.push_back({state_->line_of(node, path), path, key, table_path});
        continue;
      }
      if (!state_->opened.contains(path)) continue;
      if (const auto* sub = node.as_table()) {
        self(self, *sub, path);
      } else if (const auto* array = node.as_array()) {
        for (std::size_t i = 0; i < array->size(); ++i) {
          const std::string element = element_path(path, i);
          if (const auto* sub_table = array->get(i)->as_table();
              sub_table != nullptr && state_->opened.contains(element)) {
            self(self, *sub_table, element);
          }
        }
      }
    }
  };
  visit(visit, *table_, path_);
  if (unknown.empty()) return;
  std::stable_sort(unknown.begin(), unknown.end(),
                   [](const Unknown& a, const Unknown& b) { return a.line < b.line; });
  const Unknown& first = unknown.front();
  std::vector<std::string> allowed;
  if (const auto it = state_->asked.find(first.table_path); it != state_->asked.end()) {
    allowed = it->second;
  }
  std::string message = "unknown key";
  if (const auto near = close_matches(first.key, allowed); !near.empty()) {
    message += "; did you mean '" + near.front() + "'?";
  }
  const std::string where =
      first.table_path.empty() ? "at the top level" : "in [" + first.table_path + "]";
  message += allowed.empty()
                 ? " (no keys are read " + where + ")"
                 : " (allowed " + where + ": " + internal::comma_separated(allowed) + ")";
  if (unknown.size() > 1) {
    message += " and " + std::to_string(unknown.size() - 1) + " more unknown key" +
               (unknown.size() > 2 ? "s" : "");
  }
  throw InputError(state_->document->source_name(), first.line, first.path, "", message);
}

// ---------------------------------------------------------------------------------------------
// Free helpers

std::string format_toml_value(const toml::node& node) {
  constexpr std::size_t kMaxLength = 60;
  std::string text;
  if (const auto* integer = node.as_integer()) {
    text = std::to_string(integer->get());
  } else if (const auto* floating = node.as_floating_point()) {
    text = shortest(floating->get());
  } else if (const auto* boolean = node.as_boolean()) {
    text = boolean->get() ? "true" : "false";
  } else if (const auto* string = node.as_string()) {
    text = quote_text(string->get());
  } else if (const auto* array = node.as_array()) {
    text = "[";
    for (std::size_t i = 0; i < array->size() && text.size() < kMaxLength; ++i) {
      text += (i == 0 ? "" : ", ") + format_toml_value(*array->get(i));
    }
    text += "]";
  } else if (node.is_table()) {
    text = "{...}";
  } else {
    std::ostringstream out;
    if (const auto* date = node.as_date()) out << *date;
    if (const auto* time = node.as_time()) out << *time;
    if (const auto* date_time = node.as_date_time()) out << *date_time;
    text = out.str();
  }
  if (text.size() > kMaxLength) text = text.substr(0, kMaxLength - 3) + "...";
  return text;
}

std::vector<std::string> close_matches(std::string_view key,
                                       const std::vector<std::string>& candidates) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  const std::string lower_key = lowercase(key);
  for (const auto& candidate : candidates) {
    if (candidate == key) continue;
    // Case-only differences ("kc" for "kC") rank above any genuine edit; an edit as long as
    // the key itself ("a" for "b") is no hint.
    const std::size_t distance =
        lowercase(candidate) == lower_key ? 0 : edit_distance(lower_key, lowercase(candidate));
    if (distance <= 2 && distance < key.size()) {
      scored.emplace_back(distance, candidate);
    }
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (auto& [distance, name] : scored) out.push_back(std::move(name));
  return out;
}

}  // namespace ambra::io
