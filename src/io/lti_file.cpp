#include "ambra/io/lti_file.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "ambra/io/input_error.hpp"
#include "ambra/io/toml_reader.hpp"
#include "ambra/lti/transfer_function.hpp"
#include "ambra/numerics/argument_checks.hpp"
#include "text_format.hpp"

namespace ambra::io {

namespace {

// Size limits (docs/machine-files.md, "System files"): beyond them the analyses take minutes or
// their polynomials mean nothing.
constexpr Eigen::Index kMaxStates = 1000;
constexpr int kMaxTransferFunctionDegree = 100;

enum class Form { kStateSpace, kTransferFunction };

std::string dims(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "×" + std::to_string(m.cols());
}

std::string plural(Eigen::Index n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

/// Name list `key` of `reader`: absent gives {} (the system's defaults), present must have
/// `count` distinct non-empty names.
std::vector<std::string> read_names(const TableReader& reader, std::string_view key,
                                    Eigen::Index count, const std::string& what) {
  const auto names = reader.optional_string_array(key);
  if (!names) return {};
  if (static_cast<Eigen::Index>(names->size()) != count) {
    reader.fail(key, "must list " + plural(count, what) + ", one name each, but lists " +
                         std::to_string(names->size()));
  }
  for (std::size_t i = 0; i < names->size(); ++i) {
    if ((*names)[i].empty()) reader.fail(key, "names must not be empty");
    for (std::size_t j = 0; j < i; ++j) {
      if ((*names)[i] == (*names)[j])
        reader.fail(key, "names must be distinct: \"" + (*names)[i] + "\" appears twice");
    }
  }
  return *names;
}

lti::StateSpace read_state_space(const TableReader& ss) {
  const Eigen::MatrixXd a = ss.require_matrix("a", "", NumberRange::Coefficient());
  if (a.rows() == 0) ss.fail("a", "must be a non-empty square matrix (n×n with n ≥ 1)");
  if (a.rows() != a.cols()) ss.fail("a", "must be square (n×n), but is " + dims(a));
  const Eigen::Index n = a.rows();
  if (n > kMaxStates) {
    ss.fail("a", std::to_string(n) + " states, above the " + std::to_string(kMaxStates) +
                     " that ambra analyses (its eigenvalue problems of size 2n cost O(n³): about "
                     "two minutes at 1000 states); reduce the model first (balanced truncation)");
  }

  const Eigen::MatrixXd b = ss.require_matrix("b", "", NumberRange::Coefficient());
  if (b.rows() != n) {
    ss.fail("b", "must have " + plural(n, "row") + " (as many as a has), but has " +
                     std::to_string(b.rows()));
  }
  if (b.cols() == 0) ss.fail("b", "must have at least one column (one per input)");
  const Eigen::MatrixXd c = ss.require_matrix("c", "", NumberRange::Coefficient());
  if (c.cols() != n) {
    ss.fail("c", "must have " + plural(n, "column") + " (as many as a has rows), but has " +
                     std::to_string(c.cols()));
  }
  if (c.rows() == 0) ss.fail("c", "must have at least one row (one per output)");
  const Eigen::Index m = b.cols();
  const Eigen::Index p = c.rows();

  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(p, m);
  if (const auto given = ss.optional_matrix("d", "", NumberRange::Coefficient())) {
    if (given->rows() != p || given->cols() != m) {
      ss.fail("d", "must be " + std::to_string(p) + "×" + std::to_string(m) +
                       " (outputs × inputs, from the rows of c and the columns of b), but is " +
                       dims(*given));
    }
    d = *given;
  }
  auto inputs = read_names(ss, "inputs", m, "input");
  auto outputs = read_names(ss, "outputs", p, "output");
  auto states = read_names(ss, "states", n, "state");
  try {
    return lti::StateSpace(a, b, c, d, std::move(inputs), std::move(outputs), std::move(states));
  } catch (const std::invalid_argument& error) {
    ss.fail_table(std::string("not a valid state-space system: ") + error.what());
  }
}

/// numerator/denominator of one channel, checked.
lti::RationalFunction read_rational(const TableReader& reader) {
  const auto numerator_coefficients =
      reader.require_number_array("numerator", "", NumberRange::Coefficient());
  const auto denominator_coefficients =
      reader.require_number_array("denominator", "", NumberRange::Coefficient(), 1);
  lti::RationalFunction channel;
  channel.numerator = lti::Polynomial(numerator_coefficients);
  channel.denominator = lti::Polynomial(denominator_coefficients);
  if (channel.denominator.is_zero()) {
    reader.fail("denominator", "must not be zero (all coefficients are 0)");
  }
  if (channel.denominator.degree() > kMaxTransferFunctionDegree) {
    reader.fail("denominator",
                "degree " + std::to_string(channel.denominator.degree()) + " is above " +
                    std::to_string(kMaxTransferFunctionDegree) +
                    ": the roots of polynomials of such degree are lost to rounding (Wilkinson); "
                    "give the system in state space (form = \"state_space\")");
  }
  if (!channel.is_proper()) {
    reader.fail("numerator", "improper transfer function: numerator degree " +
                                 std::to_string(channel.numerator.degree()) +
                                 " exceeds denominator degree " +
                                 std::to_string(channel.denominator.degree()) +
                                 " (coefficients are in descending powers of s)");
  }
  return channel;
}

// A transfer function that no realization reproduces (coefficients over hundreds of decades: the
// staircase cannot tell its dynamics from rounding) is refused here, where the table is known.
lti::TransferFunction realizable(const TableReader& tf, lti::TransferFunction g) {
  const lti::StateSpace ss = lti::to_state_space(g);
  const double mismatch = lti::realization_mismatch(g, ss);
  if (!(mismatch <= lti::kMaxRealizationMismatch)) {
    tf.fail_table(
        "no state-space realization reproduces this transfer function in double "
        "precision (the realization of order " +
        std::to_string(ss.num_states()) + " is off by " + numerics::shortest_decimal(mismatch) +
        " relative): its coefficients span too many decades; scale the variables "
        "(time in ms, lengths in mm) or give the system in state space");
  }
  return g;
}

lti::TransferFunction read_transfer_function(const TableReader& tf) {
  if (!tf.has("channel")) {
    // Several names without channels is most likely a MIMO system missing its channels.
    for (const std::string_view key : {"inputs", "outputs"}) {
      if (const auto names = tf.optional_string_array(key); names && names->size() > 1) {
        tf.fail(key, "lists " + std::to_string(names->size()) + " names: a system with several " +
                         "inputs or outputs gives its channels as [[" + tf.path_of("channel") +
                         "]] entries");
      }
    }
    const lti::RationalFunction g = read_rational(tf);
    auto inputs = read_names(tf, "inputs", 1, "input");
    auto outputs = read_names(tf, "outputs", 1, "output");
    try {
      return realizable(tf, lti::TransferFunction(g.numerator, g.denominator,
                                                  inputs.empty() ? "u1" : inputs.front(),
                                                  outputs.empty() ? "y1" : outputs.front()));
    } catch (const std::invalid_argument& error) {
      tf.fail_table(std::string("not a valid transfer function: ") + error.what());
    }
  }

  for (const std::string_view key : {"numerator", "denominator"}) {
    if (tf.has(key)) {
      tf.fail(key, "not allowed next to [[" + tf.path_of("channel") +
                       "]] entries: give each channel its own numerator and denominator");
    }
  }
  const auto inputs = tf.require_string_array("inputs");
  const auto outputs = tf.require_string_array("outputs");
  if (inputs.empty()) tf.fail("inputs", "must list at least one input");
  if (outputs.empty()) tf.fail("outputs", "must list at least one output");
  read_names(tf, "inputs", static_cast<Eigen::Index>(inputs.size()), "input");
  read_names(tf, "outputs", static_cast<Eigen::Index>(outputs.size()), "output");
  const std::vector<std::string_view> input_choices(inputs.begin(), inputs.end());
  const std::vector<std::string_view> output_choices(outputs.begin(), outputs.end());

  // Unlisted channels are zero: numerator 0 over denominator 1.
  std::vector<std::vector<lti::RationalFunction>> channels(
      outputs.size(), std::vector<lti::RationalFunction>(inputs.size()));
  std::vector<std::vector<int>> given_at_line(outputs.size(), std::vector<int>(inputs.size(), 0));
  const auto entries = tf.table_array("channel");
  if (entries.empty())
    tf.fail("channel", "must hold at least one [[" + tf.path_of("channel") + "]]");
  for (const auto& entry : entries) {
    const std::size_t row = entry.require_choice("output", output_choices);
    const std::size_t column = entry.require_choice("input", input_choices);
    if (const int line = given_at_line[row][column]; line != 0) {
      entry.fail("output", "the channel from \"" + inputs[column] + "\" to \"" + outputs[row] +
                               "\" is already given (line " + std::to_string(line) + ")");
    }
    given_at_line[row][column] = std::max(1, entry.line_of("output"));
    channels[row][column] = read_rational(entry);
  }
  try {
    return realizable(tf, lti::TransferFunction(std::move(channels), inputs, outputs));
  } catch (const std::invalid_argument& error) {
    tf.fail_table(std::string("not a valid transfer function: ") + error.what());
  }
}

models::LtiModel build_model(TomlDocument& document, std::span<const Override> overrides) {
  apply_overrides(document, overrides);
  const TableReader root(document);
  const TableReader system = root.require_table("system");
  std::string name = system.require_string("name");
  if (name.empty()) system.fail("name", "must not be empty");
  std::string description = system.string_or("description", "");
  const Form form = system.require_enum<Form>(
      "form", {{"state_space", Form::kStateSpace}, {"transfer_function", Form::kTransferFunction}});

  // The table of the other form would only be reported as an unknown key; say why instead.
  const std::string_view used = form == Form::kStateSpace ? "state_space" : "transfer_function";
  const std::string_view other = form == Form::kStateSpace ? "transfer_function" : "state_space";
  if (const toml::node* unused = document.root().get(other)) {
    throw InputError(document.source_name(), static_cast<int>(unused->source().begin.line),
                     std::string(other), "",
                     "not used: system.form = \"" + std::string(used) +
                         "\" (a file describes the system one way only)");
  }

  std::vector<std::string> applied;
  for (const auto& override_ : overrides) applied.push_back(override_.text());
  models::LtiModel model{
      std::move(name), std::move(description), document.source_name(), std::move(applied),
      form == Form::kStateSpace
          ? std::variant<lti::StateSpace, lti::TransferFunction>(
                read_state_space(root.require_table("state_space")))
          : std::variant<lti::StateSpace, lti::TransferFunction>(
                read_transfer_function(root.require_table("transfer_function")))};
  root.finish();
  return model;
}

}  // namespace

models::LtiModel read_lti_file(const std::filesystem::path& path,
                               std::span<const Override> overrides) {
  TomlDocument document = TomlDocument::from_file(path);
  return build_model(document, overrides);
}

namespace {

// toml++ would format the tables for us but rounds doubles to its own precision; the matrices
// are written by hand (internal::toml_matrix, shortest round-trip digits) so that a controller
// read back is bit-for-bit the one synthesized.
std::string quoted(const std::string& text) {
  std::string q = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') q += '\\';
    if (c == '\n') {
      q += "\\n";
      continue;
    }
    q += c;
  }
  q += '"';
  return q;
}

std::string matrix_text(const Eigen::MatrixXd& m) {
  return internal::toml_matrix(m, "\n  ", "\n]");
}

std::string names_text(const std::vector<std::string>& names) {
  std::string t = "[";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) t += ", ";
    t += quoted(names[i]);
  }
  return t + "]";
}

}  // namespace

std::string format_lti_file(const lti::StateSpace& sys, const std::string& name,
                            const std::string& description, const std::string& header) {
  if (name.empty()) throw std::invalid_argument("format_lti_file: the system needs a name");
  if (sys.num_states() == 0) {
    throw std::invalid_argument("format_lti_file: a system file needs at least one state");
  }
  std::string t;
  std::size_t start = 0;
  while (!header.empty() && start <= header.size()) {
    const std::size_t end = std::min(header.find('\n', start), header.size());
    t += "# ";
    t += header.substr(start, end - start);
    t += "\n";
    start = end + 1;
  }
  if (!header.empty()) t += "\n";
  t += "[system]\nname = " + quoted(name) + "\n";
  if (!description.empty()) t += "description = " + quoted(description) + "\n";
  t += "form = \"state_space\"\n\n[state_space]\n";
  t += "states = " + names_text(sys.state_names()) + "\n";
  t += "inputs = " + names_text(sys.input_names()) + "\n";
  t += "outputs = " + names_text(sys.output_names()) + "\n";
  t += "a = " + matrix_text(sys.a()) + "\n";
  t += "b = " + matrix_text(sys.b()) + "\n";
  t += "c = " + matrix_text(sys.c()) + "\n";
  t += "d = " + matrix_text(sys.d()) + "\n";
  return t;
}

models::LtiModel parse_lti_text(std::string_view toml_text, std::string source_name,
                                std::span<const Override> overrides) {
  TomlDocument document = TomlDocument::from_text(toml_text, std::move(source_name));
  return build_model(document, overrides);
}

}  // namespace ambra::io
