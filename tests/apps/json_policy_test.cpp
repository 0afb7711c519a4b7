// Every command's --json on the bundled examples keeps docs/output-formats.md, "Numbers that are
// not finite": no NaN or Infinity token in the text, no number that is not finite, no string
// "nan". A failure names the command line and the JSON path of each offender. The options are
// the cheapest each command has (coarse grids, one speed, short runs): the point is the writers,
// whose numbers the other tests check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "support/example_files.hpp"
#include "support/run_cli.hpp"

namespace {

using ambra::testing::kCompressorFile;
using ambra::testing::kExamplesDir;
using ambra::testing::kMbc500File;

using ambra::testing::run_cli;
namespace fs = std::filesystem;

struct Frame {
  bool object = false;
  bool expecting_key = false;
  std::string key;
  std::size_t index = 0;
};

std::string path_of(const std::vector<Frame>& frames) {
  std::string path = "$";
  for (const Frame& f : frames) {
    path += f.object ? "." + f.key : "[" + std::to_string(f.index) + "]";
  }
  return path;
}

bool is_bare_word(const std::string& token) {
  return token == "true" || token == "false" || token == "null";
}

bool is_finite_number(const std::string& token) {
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && std::isfinite(v) &&
         token.find_first_of("nNiI") == std::string::npos;
}

// The raw text, outside string literals: every token is a finite number or true/false/null.
// nlohmann::json would refuse NaN and Infinity, so this scan names them (and their path) itself.
void scan_text(const std::string& text, std::vector<std::string>& offenders) {
  std::vector<Frame> frames;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '{' || c == '[') {
      frames.push_back({c == '{', c == '{', "", 0});
      ++i;
    } else if (c == '}' || c == ']') {
      if (!frames.empty()) frames.pop_back();
      ++i;
    } else if (c == ',') {
      if (!frames.empty()) {
        if (frames.back().object) {
          frames.back().expecting_key = true;
        } else {
          ++frames.back().index;
        }
      }
      ++i;
    } else if (c == ':') {
      if (!frames.empty()) frames.back().expecting_key = false;
      ++i;
    } else if (c == '"') {
      std::string value;
      for (++i; i < text.size() && text[i] != '"'; ++i) {
        if (text[i] == '\\' && i + 1 < text.size()) ++i;
        value += text[i];
      }
      ++i;
      if (!frames.empty() && frames.back().object && frames.back().expecting_key) {
        frames.back().key = value;
      }
    } else {
      std::string token;
      while (i < text.size() && std::string(",:]} \t\r\n").find(text[i]) == std::string::npos) {
        token += text[i++];
      }
      if (!is_bare_word(token) && !is_finite_number(token)) {
        offenders.push_back(path_of(frames) + ": token " + token);
      }
    }
  }
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The parsed document: every number finite, no string standing for NaN or spelling an infinity
// other than "inf" and "-inf".
void walk(const nlohmann::json& j, const std::string& path, std::vector<std::string>& offenders) {
  if (j.is_number_float()) {
    if (!std::isfinite(j.get<double>())) offenders.push_back(path + ": number not finite");
  } else if (j.is_string()) {
    const std::string s = lower(j.get<std::string>());
    for (const char* bad : {"nan", "-nan", "+nan", "infinity", "-infinity", "+infinity", "+inf"}) {
      if (s == bad) offenders.push_back(path + ": string \"" + j.get<std::string>() + "\"");
    }
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      walk(it.value(), path + "." + it.key(), offenders);
  } else if (j.is_array()) {
    for (std::size_t k = 0; k < j.size(); ++k) {
      walk(j[k], path + "[" + std::to_string(k) + "]", offenders);
    }
  }
}

struct Command {
  std::string name;  ///< the test's name
  std::vector<std::string> args;
  bool writes_folder = false;  ///< gets --out with a scratch folder
};

std::string command_line(const Command& c) {
  std::string line = "ambra";
  for (const auto& a : c.args) line += " " + a;
  return line;
}

// gtest prints the parameter of a failed test with this (not as bytes).
void PrintTo(const Command& c, std::ostream* os) { *os << command_line(c); }

std::vector<Command> commands() {
  std::vector<Command> list;
  std::vector<fs::path> systems;
  for (const auto& entry : fs::directory_iterator(kExamplesDir + "lti")) {
    if (entry.path().extension() == ".toml") systems.push_back(entry.path());
  }
  std::sort(systems.begin(), systems.end());
  for (const fs::path& p : systems) {
    std::string name = "lti_" + p.stem().string();
    std::replace_if(
        name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
    list.push_back({name, {"lti", p.string(), "--json"}});
  }
  list.push_back({"limits", {"limits", kMbc500File, "--json"}});
  list.push_back({"limits_theorems",
                  {"limits", kMbc500File, "--wc", "1000", "--rho", "0.5", "--k", "2", "--json"}});
  list.push_back({"poles", {"poles", kCompressorFile, "--speed", "50000", "--json"}});
  list.push_back({"campbell", {"campbell", kCompressorFile, "--speeds", "3", "--json"}});
  list.push_back({"loci", {"loci", kCompressorFile, "--points", "40", "--json"}});
  list.push_back({"sensitivity", {"sensitivity", kCompressorFile, "--points", "40", "--json"}});
  list.push_back({"nyquist", {"nyquist", kCompressorFile, "--speed", "0", "--json"}});
  list.push_back(
      {"robustness", {"robustness", kCompressorFile, "--speed", "0", "--points", "20", "--json"}});
  list.push_back({"magnetics", {"magnetics", kCompressorFile, "--json"}});
  list.push_back(
      {"simulate", {"simulate", kCompressorFile, "--gain", "1", "--duration", "0.01", "--json"}});
  list.push_back(
      {"synthesize", {"synthesize", kMbc500File, "--config", "PM", "--minimize", "S", "--json"}});
  // The report always writes its folder; the bearing's is the cheap one (the machine's runs every
  // analysis above again).
  list.push_back({"report", {"report", kMbc500File, "--json"}, true});
  return list;
}

// The checks find what they look for, with its path: a bare NaN and Infinity (which nlohmann would
// not parse), a number too large for a double, and "nan" as a string.
TEST(JsonPolicyCheck, NamesThePathOfEveryOffender) {
  std::vector<std::string> offenders;
  scan_text(R"({"a": [1, NaN], "b": {"c": -Infinity, "d": "x, NaN: y"}, "e": 1e999, "f": null})",
            offenders);
  EXPECT_EQ(offenders, (std::vector<std::string>{"$.a[1]: token NaN", "$.b.c: token -Infinity",
                                                 "$.e: token 1e999"}));
  offenders.clear();
  walk(nlohmann::json::parse(R"({"a": [0.5, {"b": "nan"}], "c": "inf", "d": "resonance"})"), "$",
       offenders);
  EXPECT_EQ(offenders, std::vector<std::string>{"$.a[1].b: string \"nan\""});
}

class JsonPolicy : public ::testing::TestWithParam<Command> {};

TEST_P(JsonPolicy, NoNumberThatIsNotFiniteAndNoNaNString) {
  Command c = GetParam();
  if (c.writes_folder) {
    c.args.insert(c.args.end(),
                  {"--out", (ambra::testing::scratch_dir() / ("json_policy_" + c.name)).string()});
  }
  const auto run = run_cli(c.args);
  ASSERT_EQ(run.exit_code, 0) << command_line(c) << "\n" << run.err;
  std::vector<std::string> offenders;
  scan_text(run.out, offenders);
  if (offenders.empty()) {
    const nlohmann::json j = nlohmann::json::parse(run.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << command_line(c) << ": not valid JSON";
    walk(j, "$", offenders);
  }
  std::string list;
  for (const auto& o : offenders) list += "\n  " + o;
  EXPECT_TRUE(offenders.empty()) << command_line(c) << ":" << list;
}

INSTANTIATE_TEST_SUITE_P(EveryCommand, JsonPolicy, ::testing::ValuesIn(commands()),
                         [](const ::testing::TestParamInfo<Command>& p) { return p.param.name; });

}  // namespace
