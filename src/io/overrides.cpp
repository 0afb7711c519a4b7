#include "ambra/io/overrides.hpp"

#include <cctype>
#include <cmath>
#include <optional>
#include <variant>

#include "ambra/io/input_error.hpp"
#include "ambra/io/toml_reader.hpp"

namespace ambra::io {

namespace {

constexpr const char* kOrigin = "--set";

/// One step of an override path: a key of a table or an index into an array.
using Step = std::variant<std::string, std::size_t>;

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) {
    text.remove_prefix(1);
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) {
    text.remove_suffix(1);
  }
  return text;
}

bool is_key_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
}

/// Parses "a.b[0][1].c"; std::nullopt when malformed.
std::optional<std::vector<Step>> parse_path(std::string_view path) {
  std::vector<Step> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    const std::size_t start = i;
    while (i < path.size() && is_key_char(path[i])) ++i;
    if (i == start) return std::nullopt;
    steps.emplace_back(std::string(path.substr(start, i - start)));
    while (i < path.size() && path[i] == '[') {
      const std::size_t digits = ++i;
      std::size_t index = 0;
      while (i < path.size() && std::isdigit(static_cast<unsigned char>(path[i])) != 0) {
        index = index * 10 + static_cast<std::size_t>(path[i] - '0');
        ++i;
      }
      if (i == digits || i >= path.size() || path[i] != ']') return std::nullopt;
      ++i;
      steps.emplace_back(index);
    }
    if (i == path.size()) break;
    if (path[i] != '.' || i + 1 == path.size()) return std::nullopt;
    ++i;
  }
  if (steps.empty()) return std::nullopt;
  return steps;
}

std::string step_path(const std::string& parent, const Step& step) {
  if (const auto* key = std::get_if<std::string>(&step)) {
    return parent.empty() ? *key : parent + "." + *key;
  }
  return parent + "[" + std::to_string(std::get<std::size_t>(step)) + "]";
}

std::string join_keys(const toml::table& table) {
  std::string out;
  for (const auto& [name, node] : table) out += (out.empty() ? "" : ", ") + std::string(name.str());
  return out;
}

int node_line(const TomlDocument& document, const toml::node& node, const std::string& path) {
  if (const auto line = document.overridden_line(path)) return *line;
  return static_cast<int>(node.source().begin.line);
}

/// The new value as a concrete node of the type that `existing` has.
class Replacement {
 public:
  Replacement(const TomlDocument& document, const toml::node& existing, const std::string& path,
              const std::string& text)
      : document_(document), existing_(existing), path_(path), text_(text) {}

  /// Calls `store` with the new concrete node (toml::value<T>, toml::array or toml::table).
  template <typename Store>
  void build(Store&& store) const {
    const std::optional<toml::table> parsed = parse_value();
    const toml::node* value = parsed ? parsed->get("v") : nullptr;
    if (existing_.is_string()) {
      if (value != nullptr && value->is_string()) return store(*value->as_string());
      // Not a quoted TOML string: take the text literally.
      return store(toml::value<std::string>(text_));
    }
    if (value == nullptr) fail("is not a TOML value (" + parse_problem_ + ")");
    if (existing_.is_integer()) {
      if (value->is_integer()) return store(*value->as_integer());
      if (const auto* f = value->as_floating_point()) {
        const double x = f->get();
        // 2^63 bounds what int64 holds; an integral float within it converts exactly.
        if (std::isfinite(x) && std::floor(x) == x && std::fabs(x) < 9.2e18) {
          return store(toml::value<std::int64_t>(static_cast<std::int64_t>(x)));
        }
      }
      fail("must be an integer, like the value it replaces");
    }
    if (existing_.is_floating_point()) {
      if (value->is_floating_point()) return store(*value->as_floating_point());
      if (const auto* i = value->as_integer()) {
        return store(toml::value<double>(static_cast<double>(i->get())));
      }
      fail("must be a number, like the value it replaces");
    }
    if (existing_.is_boolean()) {
      if (value->is_boolean()) return store(*value->as_boolean());
      fail("must be true or false, like the value it replaces");
    }
    if (existing_.is_array()) {
      if (value->is_array()) return store(*value->as_array());
      fail("must be an array, like the value it replaces");
    }
    if (existing_.type() == value->type()) {
      return value->visit([&](const auto& concrete) { store(concrete); });
    }
    fail("must have the type of the value it replaces");
  }

  [[noreturn]] void fail(const std::string& expectation) const {
    throw InputError(document_.source_name(), node_line(document_, existing_, path_), path_,
                     text_ + " (--set)", expectation);
  }

 private:
  std::optional<toml::table> parse_value() const {
    try {
      toml::table parsed = toml::parse("v = " + text_, std::string_view(kOrigin));
      if (parsed.size() == 1 && parsed.contains("v")) return parsed;
      parse_problem_ = "more than one value";
    } catch (const toml::parse_error& error) {
      parse_problem_ = std::string(error.description());
    }
    return std::nullopt;
  }

  const TomlDocument& document_;
  const toml::node& existing_;
  const std::string& path_;
  const std::string& text_;
  mutable std::string parse_problem_;
};

void apply_one(TomlDocument& document, const Override& override_) {
  const auto steps = parse_path(override_.path);
  if (!steps) {
    throw InputError(kOrigin, 0, "", "",
                     "'" + override_.text() + "': the path must look like table.key or key[0]");
  }
  const std::string& file = document.source_name();
  const std::string shown_value = override_.value + " (--set)";
  toml::node* current = &document.root();
  std::string path;
  for (std::size_t k = 0; k < steps->size(); ++k) {
    const Step& step = (*steps)[k];
    const std::string parent_path = path;
    path = step_path(path, step);
    toml::node* next = nullptr;
    if (const auto* key = std::get_if<std::string>(&step)) {
      auto* table = current->as_table();
      if (table == nullptr) {
        throw InputError(file, node_line(document, *current, parent_path), path, shown_value,
                         "'" + parent_path + "' is " +
                             (current->is_array() ? "an array: index it as " + parent_path + "[0]"
                                                  : "not a table"));
      }
      next = table->get(*key);
      if (next == nullptr) {
        std::vector<std::string> keys;
        for (const auto& [name, node] : *table) keys.emplace_back(name.str());
        std::string expectation = "no such key in the file (--set only changes keys it has)";
        if (const auto near = close_matches(*key, keys); !near.empty()) {
          expectation += "; did you mean '" + step_path(parent_path, near.front()) + "'?";
        }
        const std::string where =
            parent_path.empty() ? "at the top level" : "in [" + parent_path + "]";
        expectation += keys.empty() ? " (no keys " + where + ")"
                                    : " (keys " + where + ": " + join_keys(*table) + ")";
        const int line = parent_path.empty() ? 0 : node_line(document, *current, parent_path);
        throw InputError(file, line, path, shown_value, expectation);
      }
    } else {
      const std::size_t index = std::get<std::size_t>(step);
      auto* array = current->as_array();
      if (array == nullptr) {
        throw InputError(file, node_line(document, *current, parent_path), path, shown_value,
                         "'" + parent_path + "' is not an array, so it cannot be indexed");
      }
      if (index >= array->size()) {
        throw InputError(file, node_line(document, *current, parent_path), path, shown_value,
                         "index out of range: '" + parent_path + "' has " +
                             std::to_string(array->size()) + " element" +
                             (array->size() == 1 ? "" : "s"));
      }
      next = array->get(index);
    }
    if (k + 1 < steps->size()) {
      current = next;
      continue;
    }
    if (const auto* table = next->as_table()) {
      throw InputError(file, node_line(document, *next, path), path, shown_value,
                       "is a table; set one of its keys instead (" + join_keys(*table) + ")");
    }
    const int original_line = node_line(document, *next, path);
    const Replacement replacement(document, *next, path, override_.value);
    if (const auto* key = std::get_if<std::string>(&step)) {
      auto& table = *current->as_table();
      replacement.build([&](const auto& node) { table.insert_or_assign(*key, node); });
    } else {
      auto& array = *current->as_array();
      const auto position =
          array.begin() + static_cast<std::ptrdiff_t>(std::get<std::size_t>(step));
      replacement.build([&](const auto& node) { array.replace(position, node); });
    }
    document.mark_overridden(path, original_line);
  }
}

}  // namespace

Override parse_override(std::string_view assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string_view::npos) {
    throw InputError(kOrigin, 0, "", "",
                     "'" + std::string(assignment) + "' must be written path.to.key=value");
  }
  Override result{std::string(trim(assignment.substr(0, equals))),
                  std::string(trim(assignment.substr(equals + 1)))};
  if (!parse_path(result.path)) {
    throw InputError(kOrigin, 0, "", "",
                     "'" + std::string(assignment) +
                         "': the path must look like table.key or table.key[0] (bare keys only)");
  }
  if (result.value.empty()) {
    throw InputError(kOrigin, 0, "", "", "'" + std::string(assignment) + "': no value after '='");
  }
  return result;
}

std::vector<Override> parse_overrides(std::span<const std::string> assignments) {
  std::vector<Override> overrides;
  overrides.reserve(assignments.size());
  for (const auto& assignment : assignments) overrides.push_back(parse_override(assignment));
  return overrides;
}

void apply_overrides(TomlDocument& document, std::span<const Override> overrides) {
  for (const auto& override_ : overrides) apply_one(document, override_);
}

}  // namespace ambra::io
