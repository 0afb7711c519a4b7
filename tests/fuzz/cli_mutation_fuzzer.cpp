// ambra_fuzz: a deterministic mutation fuzzer of the ambra program (issue 19).
//
// Mutant i of seed s is a function of (s, i) alone: one of the bundled examples, mutated as a
// hostile user would (a number replaced by an extreme or special value, scaled, negated; a line
// deleted, duplicated or swapped; a value of another type; a control character in a string; the
// file cut short), or a `--set` assignment, or an option value, then run through one of the
// commands that take that file. Every run must end with
//   exit 0   and one parseable JSON document whose verdicts agree with the numbers it lists
//            (a stability verdict with the listed poles, eigenvalues with the Nyquist count),
//   exit 2   and one `ambra: error: ...` line, nothing on stdout, and no --out folder left, or
//   exit 3   (inconclusive: the analysis ran but could not decide) with a JSON document that
//            says which check disagreed,
// within the time-out, without a signal. Anything else is a failure, kept with its reproducer
// (the mutated file and the command line) under WORK/failures/<i>/.
//
// Usage: ambra_fuzz --ambra PATH --examples DIR --work DIR [--seconds S] [--mutants N]
//                   [--first I] [--seed S] [--jobs J] [--timeout T]
// Runs mutants first, first+1, ... until N are done or S seconds have passed (whichever comes
// first); exit status 0 when no mutant failed, 1 otherwise, 2 for bad arguments.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

struct FuzzOptions {
  std::string ambra;
  fs::path examples;
  fs::path work;
  double seconds = 60.0;
  long mutants = -1;  // no bound: until `seconds`
  long first = 0;
  std::uint64_t seed = 19;
  int jobs = 2;
  double timeout_s = 30.0;
};

// SplitMix64 (Steele, Lea, Flood, OOPSLA 2014): decorrelates the per-mutant seeds (seed, i).
std::uint64_t split_mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class MutantRandom {
 public:
  explicit MutantRandom(std::uint64_t seed) : engine_(seed) {}
  std::size_t below(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(engine_);
  }
  bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(engine_) < p; }
  template <typename T>
  const T& pick(const std::vector<T>& items) {
    return items[below(items.size())];
  }

 private:
  std::mt19937_64 engine_;
};

// Values a hostile user types: the ends of the double range, subnormals, the special values the
// TOML reader must refuse, and ordinary magnitudes of the wrong size.
const std::vector<std::string>& special_numbers() {
  static const std::vector<std::string> values = {"0",
                                                  "0.0",
                                                  "-0.0",
                                                  "1",
                                                  "-1",
                                                  "2",
                                                  "1e300",
                                                  "-1e300",
                                                  "1e-300",
                                                  "-1e-300",
                                                  "5e-324",
                                                  "2.2250738585072014e-308",
                                                  "1.7976931348623157e308",
                                                  "-1.7976931348623157e308",
                                                  "nan",
                                                  "inf",
                                                  "-inf",
                                                  "9223372036854775807",
                                                  "-9223372036854775808",
                                                  "1e20",
                                                  "1e-20",
                                                  "1e6",
                                                  "1e-6",
                                                  "1e10",
                                                  "1e-10",
                                                  "0.5",
                                                  "100000"};
  return values;
}

const std::vector<std::string>& wrong_type_values() {
  static const std::vector<std::string> values = {"\"text\"",     "true",      "[1.0]", "[]",
                                                  "[[1.0, 2.0]]", "{ a = 1 }", "\"\""};
  return values;
}

// --------------------------------------------------------------------------------------------
// The text of a TOML file as lines, with the positions of its numeric literals.

struct NumberToken {
  std::size_t line = 0;
  std::size_t begin = 0;
  std::size_t length = 0;
};

bool is_number_char(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '.' || c == 'e' || c == 'E' ||
         c == '+' || c == '-' || c == '_';
}

std::vector<NumberToken> find_numbers(const std::vector<std::string>& lines) {
  std::vector<NumberToken> tokens;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const std::string& text = lines[l];
    std::size_t start = 0;
    const std::size_t first = text.find_first_not_of(" \t");
    if (first == std::string::npos || (text[first] == '[' && text.find('=') == std::string::npos))
      continue;  // blank line or a table header
    const std::size_t equals = text.find('=');
    if (equals != std::string::npos && text.find('"') > equals) start = equals + 1;
    bool in_string = false;
    for (std::size_t i = start; i < text.size(); ++i) {
      const char c = text[i];
      if (c == '"') in_string = !in_string;
      if (in_string) continue;
      if (c == '#') break;
      const bool starts = std::isdigit(static_cast<unsigned char>(c)) != 0 ||
                          ((c == '-' || c == '+') && i + 1 < text.size() &&
                           std::isdigit(static_cast<unsigned char>(text[i + 1])) != 0);
      const bool word_boundary =
          i == 0 || !(std::isalnum(static_cast<unsigned char>(text[i - 1])) != 0 ||
                      text[i - 1] == '_' || text[i - 1] == '.');
      if (!starts || !word_boundary) continue;
      std::size_t j = i + 1;
      while (j < text.size() && is_number_char(text[j])) {
        if ((text[j] == '+' || text[j] == '-') && text[j - 1] != 'e' && text[j - 1] != 'E') break;
        ++j;
      }
      tokens.push_back({l, i, j - i});
      i = j - 1;
    }
  }
  return tokens;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

// The `--set` paths of a file's scalar numbers: header prefix (with [i] for the i-th entry of an
// array of tables) plus key.
std::vector<std::string> scalar_paths(const std::vector<std::string>& lines) {
  std::vector<std::string> paths;
  std::map<std::string, int> array_counts;
  std::string prefix;
  for (const std::string& raw : lines) {
    const std::size_t first = raw.find_first_not_of(" \t");
    if (first == std::string::npos || raw[first] == '#') continue;
    const std::string line = raw.substr(first);
    if (line.rfind("[[", 0) == 0) {
      const std::string name = line.substr(2, line.find("]]") - 2);
      const int index = array_counts[name]++;
      prefix = name + "[" + std::to_string(index) + "].";
      continue;
    }
    if (line[0] == '[') {
      std::string name = line.substr(1, line.find(']') - 1);
      // [bearings.magnetics] after [[bearings]]: the table of the last array entry.
      for (const auto& [array, count] : array_counts) {
        if (name.rfind(array + ".", 0) == 0) {
          name = array + "[" + std::to_string(count - 1) + "]" + name.substr(array.size());
        }
      }
      prefix = name + ".";
      continue;
    }
    const std::size_t equals = line.find('=');
    if (equals == std::string::npos) continue;
    std::string key = line.substr(0, equals);
    key.erase(key.find_last_not_of(" \t") + 1);
    std::string value = line.substr(equals + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    if (!value.empty() && (std::isdigit(static_cast<unsigned char>(value[0])) != 0 ||
                           value[0] == '-' || value[0] == '+')) {
      paths.push_back(prefix + key);
    }
  }
  return paths;
}

// --------------------------------------------------------------------------------------------
// What each bundled file is run through. "FILE" and "OUT" are replaced per run.

struct OptionValue {
  std::string name;
  std::vector<std::string> values;  // besides special_numbers()
};

struct FuzzTarget {
  std::string file;  // relative to the examples folder
  std::vector<std::vector<std::string>> commands;
  std::vector<OptionValue> options;
  std::vector<std::string> extra_set_paths;  // matrix entries the scalar scan cannot see
};

std::vector<FuzzTarget> fuzz_targets() {
  const std::vector<std::vector<std::string>> lti = {{"lti", "FILE", "--json"},
                                                     {"lti", "FILE", "--json", "--out", "OUT"}};
  const std::vector<std::vector<std::string>> machine = {
      {"poles", "FILE", "--json"},
      {"poles", "FILE", "--json", "--speed", "30000"},
      {"campbell", "FILE", "--json", "--speeds", "5"},
      {"loci", "FILE", "--json", "--points", "60"},
      {"sensitivity", "FILE", "--json", "--points", "60"},
      {"nyquist", "FILE", "--json", "--points", "60"},
      {"poles", "FILE", "--json", "--out", "OUT"},
      {"magnetics", "FILE", "--json"},
      {"simulate", "FILE", "--json", "--scenario", "step", "--duration", "0.02", "--gain", "1"}};
  const std::vector<OptionValue> machine_options = {
      {"--speed", {"50000", "0", "-50000"}},
      {"--fmin", {"0.001", "3000"}},
      {"--fmax", {"1e5", "0.5"}},
      {"--points", {"2", "20000", "1000000", "0", "-1", "abc"}},
      {"--speeds", {"2", "1000", "100000", "1"}},
      {"--max-speed", {"0", "50000", "1e9"}},
      {"--break", {"sensor-output", "nowhere"}},
      {"--duration", {"0.001", "1e9"}},
      {"--gain", {"0.1", "10", "1e9"}},
      {"--format", {"png", "both", "gif"}}};
  const std::vector<std::string> lti_matrix = {
      "state_space.a[0][0]", "state_space.a[0][1]", "state_space.a[1][0]", "state_space.a[1][1]",
      "state_space.b[0][0]", "state_space.c[0][0]", "state_space.d[0][0]"};
  return {
      {"lti/mbc500_pd_loop.toml", lti, {}, lti_matrix},
      {"lti/mbc500_position_plant.toml", lti, {}, {}},
      {"lti/rosenbrock_2x2.toml", lti, {}, lti_matrix},
      {"mbc500.toml",
       {{"limits", "FILE", "--json"},
        {"limits", "FILE", "--json", "--wc", "1000"},
        {"limits", "FILE", "--json", "--out", "OUT"}},
       {{"--wc", {"100", "1e5"}}, {"--rho", {"0.5", "1.5"}}, {"--k", {"1", "2", "3", "1000"}}},
       {"limits.box.R[0]", "limits.box.G0[1]", "limits.surfaces.wc_rad_s[0]",
        "limits.surfaces.wc_rad_s[1]", "limits.gamma_sweep[0]"}},
      {"lantto-compressor.toml",
       machine,
       machine_options,
       {"rotor.M[0][0]", "rotor.K[2][2]", "rotor.G[1][1]", "rotor.Bb[0][0]", "rotor.Cs[1][1]",
        "controller.coupling[0][1]", "uncertainty.bearing_gain[0]", "uncertainty.sensor_gain[1]",
        "sensors.gains[0]"}},
      {"lantto-compressor-redesign.toml", machine, machine_options, {}},
      {"beam-compressor.toml",
       {{"rotor", "FILE", "--json"},
        {"rotor", "FILE", "--json", "--out", "OUT"},
        {"rotor", "FILE", "--json", "--campbell", "--speeds", "5"},
        {"rotor", "FILE", "--json", "--speed", "30000", "--max-frequency", "2000"},
        {"poles", "FILE", "--json"},
        {"poles", "FILE", "--json", "--speed", "50000"},
        {"campbell", "FILE", "--json", "--speeds", "5"},
        {"loci", "FILE", "--json", "--points", "60"}},
       {{"--modes", {"1", "1000", "0", "1e9"}},
        {"--speed", {"50000", "0"}},
        {"--speeds", {"2", "1"}},
        {"--points", {"2", "0"}},
        {"--max-frequency", {"1", "1e7", "0", "-5"}},
        {"--max-speed", {"1", "1e7", "0"}}},
       {"rotor.shaft[3].outer_diameter_m", "rotor.supports[0].k_xx", "rotor.supports[1].c_yy",
        "rotor.supports[0].k_xy", "rotor.supports[1].position_m",
        "rotor.shaft[6].outer_diameter_left_m", "rotor.modes.bending",
        "rotor.modes.damping_ratios[0]", "rotor.mesh.max_element_length_m",
        "bearings[0].position_m", "sensors.positions_m[1]", "materials[0].nu",
        "rotor.disks[0].polar_inertia_kg_m2"}},
  };
}

// --------------------------------------------------------------------------------------------
// One mutant.

struct Mutant {
  long index = 0;
  std::string target_file;             // the example it came from
  std::string text;                    // the (possibly mutated) file
  std::vector<std::string> arguments;  // with FILE and OUT still symbolic
  std::string description;             // what was mutated
  bool uses_out = false;
};

std::string mutate_text(const std::string& original, MutantRandom& random,
                        std::string& description) {
  std::vector<std::string> lines = split_lines(original);
  const int edits = 1 + static_cast<int>(random.below(3));
  for (int e = 0; e < edits; ++e) {
    const std::vector<NumberToken> numbers = find_numbers(lines);
    const std::size_t kind = random.below(10);
    if (kind <= 4 && !numbers.empty()) {
      const NumberToken& token = random.pick(numbers);
      std::string& line = lines[token.line];
      const std::string old_value = line.substr(token.begin, token.length);
      std::string value;
      if (kind <= 2) {
        value = random.pick(special_numbers());
      } else if (kind == 3) {
        static const std::vector<double> factors = {10.0,       0.1, -1.0, 1e3, 1e-3,
                                                    1.0 + 1e-9, 2.0, 0.5,  1e6, 1e-6};
        char* end = nullptr;
        const double x = std::strtod(old_value.c_str(), &end);
        std::ostringstream out;
        out.precision(17);
        out << x * random.pick(factors);
        value = out.str();
        if (value.find_first_of(".eEn") == std::string::npos) value += ".0";
      } else {
        value = random.pick(wrong_type_values());
      }
      description +=
          "line " + std::to_string(token.line + 1) + ": " + old_value + " -> " + value + "; ";
      line.replace(token.begin, token.length, value);
    } else if (kind == 5 && lines.size() > 1) {
      const std::size_t l = random.below(lines.size());
      description += "line " + std::to_string(l + 1) + " deleted; ";
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(l));
    } else if (kind == 6 && !lines.empty()) {
      const std::size_t l = random.below(lines.size());
      description += "line " + std::to_string(l + 1) + " duplicated; ";
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(l), lines[l]);
    } else if (kind == 7 && lines.size() > 1) {
      const std::size_t a = random.below(lines.size());
      const std::size_t b = random.below(lines.size());
      description +=
          "lines " + std::to_string(a + 1) + " and " + std::to_string(b + 1) + " swapped; ";
      std::swap(lines[a], lines[b]);
    } else if (kind == 8) {
      // A control character (escape, bell, carriage return) inside the first string of a line.
      std::vector<std::size_t> with_strings;
      for (std::size_t l = 0; l < lines.size(); ++l) {
        const std::size_t q = lines[l].find('"');
        if (q != std::string::npos && lines[l].find('#') > q) with_strings.push_back(l);
      }
      if (!with_strings.empty()) {
        static const std::vector<std::string> controls = {"\\u001b[31m", "\\u0007", "\\r",
                                                          "\\u0000", "\\n"};
        const std::size_t l = random.pick(with_strings);
        const std::string control = random.pick(controls);
        lines[l].insert(lines[l].find('"') + 1, control);
        description += "line " + std::to_string(l + 1) + ": control character " + control + "; ";
      }
    } else if (!lines.empty()) {
      const std::size_t keep = random.below(lines.size());
      description += "cut after line " + std::to_string(keep) + "; ";
      lines.resize(keep);
    }
  }
  return join_lines(lines);
}

Mutant make_mutant(long index, std::uint64_t seed, const std::vector<FuzzTarget>& targets,
                   const std::map<std::string, std::string>& texts) {
  MutantRandom random(split_mix(seed ^ split_mix(static_cast<std::uint64_t>(index))));
  const FuzzTarget& target = targets[random.below(targets.size())];
  Mutant mutant;
  mutant.index = index;
  mutant.target_file = target.file;
  mutant.text = texts.at(target.file);
  mutant.arguments = random.pick(target.commands);
  const std::size_t kind = random.below(20);
  if (kind < 11) {
    mutant.text = mutate_text(mutant.text, random, mutant.description);
  } else if (kind < 16) {
    std::vector<std::string> paths = scalar_paths(split_lines(mutant.text));
    paths.insert(paths.end(), target.extra_set_paths.begin(), target.extra_set_paths.end());
    const int count = 1 + static_cast<int>(random.below(2));
    for (int c = 0; c < count && !paths.empty(); ++c) {
      const std::string value =
          random.chance(0.8) ? random.pick(special_numbers()) : random.pick(wrong_type_values());
      const std::string assignment = random.pick(paths) + "=" + value;
      mutant.arguments.insert(mutant.arguments.begin() + 2, {"--set", assignment});
      mutant.description += "--set " + assignment + "; ";
    }
  } else if (!target.options.empty()) {
    const OptionValue& option = random.pick(target.options);
    const std::string value = random.chance(0.5) || option.values.empty()
                                  ? random.pick(special_numbers())
                                  : random.pick(option.values);
    auto existing = std::find(mutant.arguments.begin(), mutant.arguments.end(), option.name);
    if (existing != mutant.arguments.end() && existing + 1 != mutant.arguments.end()) {
      *(existing + 1) = value;
    } else {
      mutant.arguments.insert(mutant.arguments.end(), {option.name, value});
    }
    mutant.description += option.name + " " + value + "; ";
  } else {
    mutant.text = mutate_text(mutant.text, random, mutant.description);
  }
  mutant.uses_out =
      std::find(mutant.arguments.begin(), mutant.arguments.end(), "OUT") != mutant.arguments.end();
  return mutant;
}

// --------------------------------------------------------------------------------------------
// Checks of a finished run.

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool has_control_character(const std::string& text) {
  return std::any_of(text.begin(), text.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u < 0x20 && c != '\n' && c != '\t') || u == 0x7f;
  });
}

// Real parts of a JSON array of roots ({"real_rad_s": ...}); nullopt when it is not one.
std::optional<std::vector<double>> real_parts(const nlohmann::json& roots) {
  if (!roots.is_array()) return std::nullopt;
  std::vector<double> parts;
  for (const nlohmann::json& root : roots) {
    if (!root.is_object() || !root.contains("real_rad_s")) return std::nullopt;
    parts.push_back(root["real_rad_s"].is_number() ? root["real_rad_s"].get<double>()
                                                   : std::nan(""));
  }
  return parts;
}

// Walks the document: every root carries numbers (no NaN written as null), and every boolean
// verdict "<x>stable" agrees with its sibling list "<x>poles": true only if every listed pole has
// Re < 0, false only if one has Re >= 0.
void check_document(const nlohmann::json& node, const std::string& path,
                    std::vector<std::string>& problems) {
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) {
      if ((key == "real_rad_s" || key == "imag_rad_s") && !value.is_number()) {
        problems.push_back(path + "." + key + " is " + value.dump() + ", not a number");
      }
      const std::size_t at = key.rfind("stable");
      if (value.is_boolean() && at != std::string::npos && at + 6 == key.size()) {
        const std::string sibling = key.substr(0, at) + "poles";
        if (node.contains(sibling)) {
          if (const auto parts = real_parts(node[sibling])) {
            const bool all_left =
                std::all_of(parts->begin(), parts->end(), [](double re) { return re < 0.0; });
            if (value.get<bool>() && !all_left) {
              problems.push_back(path + "." + key + " is true but " + path + "." + sibling +
                                 " lists a pole with Re >= 0");
            }
            // A pole within the band of the axis is "marginal": not stable, though its
            // computed real part may be -1e-17.
            const std::string verdict = key.substr(0, at) + "stability";
            const bool marginal = node.contains(verdict) && node[verdict] == "marginal";
            if (!value.get<bool>() && all_left && !parts->empty() && !marginal) {
              problems.push_back(path + "." + key + " is false but every pole in " + path + "." +
                                 sibling + " has Re < 0");
            }
          }
        }
      }
      check_document(value, path + "." + key, problems);
    }
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      check_document(node[i], path + "[" + std::to_string(i) + "]", problems);
    }
  }
}

// True when the document says that one of its checks disagreed (eigenvalues against Nyquist).
bool says_inconclusive(const nlohmann::json& node) {
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) {
      if (key == "consistent_with_poles" && value.is_boolean() && !value.get<bool>()) return true;
      if (key == "verdict" && value.is_string() && value.get<std::string>() == "inconclusive")
        return true;
      if (says_inconclusive(value)) return true;
    }
  } else if (node.is_array()) {
    for (const nlohmann::json& item : node) {
      if (says_inconclusive(item)) return true;
    }
  }
  return false;
}

struct RunResult {
  bool timed_out = false;
  int status = 0;  // waitpid status
  double seconds = 0.0;
};

// The verdict on one run: empty when it kept the promise, otherwise the failure class and why.
std::pair<std::string, std::string> judge(const Mutant& mutant, const RunResult& run,
                                          const fs::path& slot) {
  if (run.timed_out) return {"time-out", "no answer within the time-out"};
  if (WIFSIGNALED(run.status)) {
    return {"signal", "killed by signal " + std::to_string(WTERMSIG(run.status))};
  }
  const int code = WEXITSTATUS(run.status);
  const std::string out = read_file(slot / "stdout");
  const std::string err = read_file(slot / "stderr");
  const fs::path out_dir = slot / "out";
  if (code == 1) return {"internal error", err.substr(0, 300)};
  if (code == 2) {
    std::vector<std::string> lines;
    for (const std::string& line : split_lines(err)) {
      if (!line.empty()) lines.push_back(line);
    }
    if (lines.empty() || lines.back().rfind("ambra: error: ", 0) != 0) {
      return {"bad message", "exit 2 without an 'ambra: error:' line: " + err.substr(0, 300)};
    }
    if (has_control_character(lines.back())) {
      return {"bad message", "the error line carries a control character"};
    }
    if (!out.empty()) return {"bad message", "exit 2 with output on stdout"};
    if (mutant.uses_out && fs::exists(out_dir) && !fs::is_empty(out_dir)) {
      return {"half-written output", "exit 2 left files in the --out folder"};
    }
    return {};
  }
  if (code != 0 && code != 3) return {"exit status", "exit " + std::to_string(code)};
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(out);
  } catch (const std::exception& error) {
    return {"bad JSON", std::string("stdout is not one JSON document: ") + error.what()};
  }
  std::vector<std::string> problems;
  check_document(document, "", problems);
  if (!problems.empty()) return {"inconsistent verdict", problems.front()};
  const bool inconclusive = says_inconclusive(document);
  if (code == 0 && inconclusive) {
    return {"inconsistent verdict", "exit 0 although the document says a check disagreed"};
  }
  if (code == 3 && !inconclusive) {
    return {"exit status", "exit 3 (inconclusive) but the document names no failed check"};
  }
  if (mutant.uses_out && !fs::exists(out_dir / "summary.txt")) {
    return {"half-written output", "--out folder without summary.txt"};
  }
  return {};
}

// --------------------------------------------------------------------------------------------
// Running the program.

struct Running {
  pid_t pid = -1;
  Mutant mutant;
  fs::path slot;
  Clock::time_point start;
};

std::vector<std::string> concrete_arguments(const Mutant& mutant, const fs::path& slot) {
  std::vector<std::string> args = mutant.arguments;
  for (std::string& a : args) {
    if (a == "FILE") a = (slot / fs::path(mutant.target_file).filename()).string();
    if (a == "OUT") a = (slot / "out").string();
  }
  return args;
}

pid_t start_run(const FuzzOptions& options, const Mutant& mutant, const fs::path& slot) {
  fs::remove_all(slot);
  fs::create_directories(slot);
  {
    std::ofstream file(slot / fs::path(mutant.target_file).filename(), std::ios::binary);
    file << mutant.text;
  }
  std::vector<std::string> args = concrete_arguments(mutant, slot);
  args.insert(args.begin(), options.ambra);
  const std::string out_path = (slot / "stdout").string();
  const std::string err_path = (slot / "stderr").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    // 4 GiB of address space: a run that reads or allocates without bound fails here (as
    // std::bad_alloc, an internal error) instead of taking the machine down.
    const rlimit memory{4UL << 30, 4UL << 30};
    ::setrlimit(RLIMIT_AS, &memory);
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

void keep_failure(const FuzzOptions& options, const Running& run, const std::string& kind,
                  const std::string& why) {
  const fs::path dir = options.work / "failures" / std::to_string(run.mutant.index);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string name = fs::path(run.mutant.target_file).filename().string();
  fs::copy_file(run.slot / name, dir / name);
  for (const char* file : {"stdout", "stderr"}) {
    if (fs::exists(run.slot / file)) fs::copy_file(run.slot / file, dir / file);
  }
  std::ofstream command(dir / "command.sh");
  command << "# mutant " << run.mutant.index << " of seed " << options.seed << " ("
          << run.mutant.target_file << "): " << run.mutant.description << "\n# " << kind << ": "
          << why << "\n"
          << shell_quote(options.ambra);
  for (std::string a : run.mutant.arguments) {
    if (a == "FILE") a = name;
    if (a == "OUT") a = "out";
    command << ' ' << shell_quote(a);
  }
  command << '\n';
}

int fuzz(const FuzzOptions& options) {
  const std::vector<FuzzTarget> targets = fuzz_targets();
  std::map<std::string, std::string> texts;
  for (const FuzzTarget& target : targets) {
    const fs::path path = options.examples / target.file;
    if (!fs::is_regular_file(path)) {
      std::cerr << "ambra_fuzz: missing example " << path << '\n';
      return 2;
    }
    texts[target.file] = read_file(path);
  }
  fs::create_directories(options.work);
  fs::remove_all(options.work / "failures");

  const Clock::time_point begin = Clock::now();
  const auto budget = std::chrono::duration<double>(options.seconds);
  const auto timeout = std::chrono::duration<double>(options.timeout_s);
  std::vector<std::optional<Running>> slots(static_cast<std::size_t>(options.jobs));
  long next = options.first;
  long done = 0;
  std::map<std::string, long> outcomes;
  std::map<std::string, long> failures;
  std::vector<std::string> failure_lines;
  Clock::time_point last_progress = begin;
  double slowest = 0.0;
  long slowest_index = -1;
  auto more = [&] {
    return (options.mutants < 0 || next < options.first + options.mutants) &&
           Clock::now() - begin < budget;
  };
  for (;;) {
    bool any_running = false;
    for (std::size_t s = 0; s < slots.size(); ++s) {
      std::optional<Running>& slot = slots[s];
      if (!slot && more()) {
        Running run;
        run.mutant = make_mutant(next++, options.seed, targets, texts);
        run.slot = options.work / ("slot" + std::to_string(s));
        run.start = Clock::now();
        run.pid = start_run(options, run.mutant, run.slot);
        slot = std::move(run);
      }
      if (!slot) continue;
      any_running = true;
      int status = 0;
      RunResult result;
      const pid_t waited = ::waitpid(slot->pid, &status, WNOHANG);
      const bool late = Clock::now() - slot->start > timeout;
      if (waited == 0 && !late) continue;
      if (waited == 0) {
        ::kill(-slot->pid, SIGKILL);
        ::kill(slot->pid, SIGKILL);
        ::waitpid(slot->pid, &status, 0);
        result.timed_out = true;
      }
      result.status = status;
      result.seconds = std::chrono::duration<double>(Clock::now() - slot->start).count();
      if (result.seconds > slowest) {
        slowest = result.seconds;
        slowest_index = slot->mutant.index;
      }
      const auto [kind, why] = judge(slot->mutant, result, slot->slot);
      ++done;
      if (kind.empty()) {
        ++outcomes[WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status)) : "?"];
      } else {
        ++failures[kind];
        keep_failure(options, *slot, kind, why);
        if (failure_lines.size() < 40) {
          failure_lines.push_back("  mutant " + std::to_string(slot->mutant.index) + " (" +
                                  slot->mutant.target_file + ", " + slot->mutant.arguments[0] +
                                  "): " + kind + ": " + why.substr(0, 160) + "  [" +
                                  slot->mutant.description + "]");
        }
      }
      slot.reset();
    }
    if (!any_running && !more()) break;
    // Progress on stderr every 10 s, for long runs.
    if (Clock::now() - last_progress > std::chrono::seconds(10)) {
      last_progress = Clock::now();
      const double so_far = std::chrono::duration<double>(last_progress - begin).count();
      long failed_so_far = 0;
      for (const auto& [kind, count] : failures) failed_so_far += count;
      std::cerr << "ambra_fuzz: " << done << " mutants in " << static_cast<long>(so_far) << " s ("
                << static_cast<long>(static_cast<double>(done) / so_far) << "/s), " << failed_so_far
                << " failed\n";
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  long failed = 0;
  for (const auto& [kind, count] : failures) failed += count;
  const double elapsed = std::chrono::duration<double>(Clock::now() - begin).count();
  std::cout << "ambra_fuzz: seed " << options.seed << ", mutants " << options.first << ".."
            << options.first + done - 1 << " (" << done << " runs in " << elapsed << " s, "
            << options.jobs << " at a time; slowest " << slowest << " s, mutant " << slowest_index
            << ")\n  kept the promise:";
  for (const auto& [kind, count] : outcomes) std::cout << ' ' << kind << " x" << count;
  std::cout << "\n  failed: " << failed;
  for (const auto& [kind, count] : failures) std::cout << "; " << kind << " x" << count;
  std::cout << '\n';
  for (const std::string& line : failure_lines) std::cout << line << '\n';
  if (failed > 0) {
    std::cout << "  reproducers: " << (options.work / "failures").string()
              << "/<mutant>/command.sh\n";
  }
  return failed == 0 ? 0 : 1;
}

std::optional<FuzzOptions> parse_arguments(int argc, char** argv) {
  FuzzOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) return std::nullopt;
    const std::string value = argv[++i];
    try {
      if (flag == "--ambra") {
        options.ambra = value;
      } else if (flag == "--examples") {
        options.examples = value;
      } else if (flag == "--work") {
        options.work = value;
      } else if (flag == "--seconds") {
        options.seconds = std::stod(value);
      } else if (flag == "--mutants") {
        options.mutants = std::stol(value);
      } else if (flag == "--first") {
        options.first = std::stol(value);
      } else if (flag == "--seed") {
        options.seed = std::stoull(value);
      } else if (flag == "--jobs") {
        options.jobs = std::stoi(value);
      } else if (flag == "--timeout") {
        options.timeout_s = std::stod(value);
      } else {
        return std::nullopt;
      }
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  if (options.ambra.empty() || options.examples.empty() || options.work.empty() ||
      options.jobs < 1 || !(options.seconds > 0.0) || !(options.timeout_s > 0.0)) {
    return std::nullopt;
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<FuzzOptions> options = parse_arguments(argc, argv);
  if (!options) {
    std::cerr << "usage: ambra_fuzz --ambra PATH --examples DIR --work DIR [--seconds S] "
                 "[--mutants N] [--first I] [--seed S] [--jobs J] [--timeout T]\n";
    return 2;
  }
  return fuzz(*options);
}
