#include "ambra/io/overrides.hpp"

#include <gtest/gtest.h>

#include "ambra/io/toml_reader.hpp"
#include "io/expect_input_error.hpp"

namespace ambra::io {
namespace {

using testing::capture_input_error;
using testing::expect_contains;
using testing::expect_located;

constexpr const char* kText = R"(title = "base"
flag = true

[bearing]
kC = 200.0
turns = 220
gains = [1.0, 2.0]

[state_space]
a = [[0.0, 1.0],
     [-4.0, -0.4]]

[[channel]]
numerator = [1.0]
)";

TomlDocument make_document() { return TomlDocument::from_text(kText, "mem.toml"); }

void apply(TomlDocument& document, const std::string& assignment) {
  const Override override_ = parse_override(assignment);
  apply_overrides(document, std::span<const Override>(&override_, 1));
}

TEST(IoOverrides, ParsesPathAndValue) {
  const Override o = parse_override(" bearing.kC = 3.5e2 ");
  EXPECT_EQ(o.path, "bearing.kC");
  EXPECT_EQ(o.value, "3.5e2");
  EXPECT_EQ(o.text(), "bearing.kC=3.5e2");
  // Only the first '=' splits: the value may contain more.
  EXPECT_EQ(parse_override("title=a=b").value, "a=b");
  EXPECT_EQ(parse_override("state_space.a[1][0]=-9").path, "state_space.a[1][0]");
}

TEST(IoOverrides, MalformedAssignmentsAreRejected) {
  for (const char* bad : {"bearing.kC", "=3", "bearing..kC=3", "bearing.kC.=3", "a[x]=1", "a[1=1",
                          "bearing.kC=", "a b=1", "\"q\".k=1"}) {
    const auto error = capture_input_error([&] { (void)parse_override(bad); });
    EXPECT_EQ(error.file(), "--set") << bad;
    expect_contains(error.what(), bad);
  }
}

TEST(IoOverrides, ReplacesAFloat) {
  TomlDocument document = make_document();
  apply(document, "bearing.kC=-220");
  const TableReader root(document);
  // An integer replacing a float becomes the float -220.0.
  ASSERT_TRUE(document.root()["bearing"]["kC"].is_floating_point());
  const auto error =
      capture_input_error([&] { root.require_table("bearing").require_positive("kC", "N/A"); });
  // Messages about a replaced value point at the line it replaced and say where it came from.
  expect_located(error, "mem.toml", 5, "bearing.kC");
  EXPECT_EQ(error.value(), "-220 (--set)");
  EXPECT_EQ(error.expectation(), "must be > 0 [N/A]");
}

TEST(IoOverrides, IntegerAcceptsIntegralFloatOnly) {
  TomlDocument document = make_document();
  apply(document, "bearing.turns=300.0");
  EXPECT_EQ(document.root()["bearing"]["turns"].value<std::int64_t>(), 300);
  const auto error = capture_input_error([&] { apply(document, "bearing.turns=2.5"); });
  expect_located(error, "mem.toml", 6, "bearing.turns");
  EXPECT_EQ(error.value(), "2.5 (--set)");
  expect_contains(error.expectation(), "must be an integer");
}

TEST(IoOverrides, TypeMustMatch) {
  TomlDocument document = make_document();
  auto error = capture_input_error([&] { apply(document, "bearing.kC=true"); });
  expect_located(error, "mem.toml", 5, "bearing.kC");
  expect_contains(error.expectation(), "must be a number");
  error = capture_input_error([&] { apply(document, "flag=1"); });
  expect_located(error, "mem.toml", 2, "flag");
  error = capture_input_error([&] { apply(document, "bearing.gains=3"); });
  expect_contains(error.expectation(), "must be an array");
  error = capture_input_error([&] { apply(document, "bearing.kC=abc"); });
  expect_contains(error.expectation(), "is not a TOML value");
}

TEST(IoOverrides, StringsMayBeBareOrQuoted) {
  TomlDocument document = make_document();
  apply(document, "title=plain words");
  EXPECT_EQ(document.root()["title"].value<std::string>(), "plain words");
  apply(document, "title=\"quoted\"");
  EXPECT_EQ(document.root()["title"].value<std::string>(), "quoted");
  // A number where a string was is taken as text, not refused.
  apply(document, "title=42");
  EXPECT_EQ(document.root()["title"].value<std::string>(), "42");
}

TEST(IoOverrides, ReplacesArraysAndArrayElements) {
  TomlDocument document = make_document();
  apply(document, "bearing.gains=[5, 6, 7]");
  EXPECT_EQ(document.root()["bearing"]["gains"].as_array()->size(), 3U);
  apply(document, "state_space.a[1][0]=-9");
  EXPECT_EQ(document.root()["state_space"]["a"][1][0].value<double>(), -9.0);
  // Still a float: the integer -9 took the type of -4.0.
  EXPECT_TRUE(document.root()["state_space"]["a"][1][0].is_floating_point());
  apply(document, "channel[0].numerator=[2.0, 1.0]");
  EXPECT_EQ(document.root()["channel"][0]["numerator"].as_array()->size(), 2U);
  EXPECT_EQ(document.overridden_line("state_space.a[1][0]"), 11);
  EXPECT_EQ(document.overridden_line("channel[0].numerator[1]"), 14);
  EXPECT_FALSE(document.overridden_line("state_space.a[1][1]").has_value());
  EXPECT_FALSE(document.overridden_line("bearing.gainsx").has_value());
}

TEST(IoOverrides, UnknownKeyListsCloseAndAllKeys) {
  TomlDocument document = make_document();
  const auto error = capture_input_error([&] { apply(document, "bearing.kc=1"); });
  expect_located(error, "mem.toml", 4, "bearing.kc");
  expect_contains(error.expectation(), "did you mean 'bearing.kC'?");
  expect_contains(error.expectation(), "keys in [bearing]: gains, kC, turns");
  const auto top = capture_input_error([&] { apply(document, "bearings.kC=1"); });
  expect_located(top, "mem.toml", 0, "bearings");
  expect_contains(top.expectation(), "did you mean 'bearing'?");
}

TEST(IoOverrides, IndexAndShapeErrors) {
  TomlDocument document = make_document();
  auto error = capture_input_error([&] { apply(document, "state_space.a[2][0]=1"); });
  expect_located(error, "mem.toml", 10, "state_space.a[2]");
  expect_contains(error.expectation(), "has 2 elements");
  error = capture_input_error([&] { apply(document, "bearing.kC[0]=1"); });
  expect_contains(error.expectation(), "not an array");
  error = capture_input_error([&] { apply(document, "state_space.a.x=1"); });
  expect_contains(error.expectation(), "index it as state_space.a[0]");
  error = capture_input_error([&] { apply(document, "bearing=1"); });
  expect_located(error, "mem.toml", 4, "bearing");
  expect_contains(error.expectation(), "is a table");
}

TEST(IoOverrides, AppliesInOrder) {
  TomlDocument document = make_document();
  const std::vector<Override> overrides = {parse_override("bearing.kC=1"),
                                           parse_override("bearing.kC=2")};
  apply_overrides(document, overrides);
  EXPECT_EQ(document.root()["bearing"]["kC"].value<double>(), 2.0);
  // The second override still reports the line of the original value.
  EXPECT_EQ(document.overridden_line("bearing.kC"), 5);
}

}  // namespace
}  // namespace ambra::io
