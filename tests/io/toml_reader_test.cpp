#include "ambra/io/toml_reader.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/expect_input_error.hpp"

namespace ambra::io {
namespace {

using testing::capture_input_error;
using testing::data_path;
using testing::expect_contains;
using testing::expect_located;

enum class Sensor { kEddyCurrent, kInductive };

class IoTomlReader : public ::testing::Test {
 protected:
  TomlDocument document = TomlDocument::from_file(data_path("reader_bearing.toml"));
  TableReader root{document};
  TableReader bearing = root.require_table("bearing");
  TableReader rotor = root.require_table("rotor");
};

TEST_F(IoTomlReader, NegativeWherePositiveRequiredNamesFileLineAndField) {
  const auto error = capture_input_error([&] { bearing.require_positive("kC", "N/A"); });
  expect_located(error, "reader_bearing.toml", 5, "bearing.kC");
  // The value prints in shortest form (-220.0 as -220), the unit in brackets.
  EXPECT_EQ(error.value(), "-220");
  EXPECT_EQ(error.expectation(), "must be > 0 [N/A]");
}

TEST_F(IoTomlReader, PositiveCheckOnTheDedicatedFixture) {
  const TomlDocument doc = TomlDocument::from_file(data_path("bad_negative_kc.toml"));
  const TableReader reader(doc);
  const auto error =
      capture_input_error([&] { reader.require_table("bearing").require_positive("kC", "N/A"); });
  expect_located(error, "bad_negative_kc.toml", 5, "bearing.kC");
  EXPECT_TRUE(std::string(error.what())
                  .ends_with("bad_negative_kc.toml:5: bearing.kC = -220: "
                             "must be > 0 [N/A]"))
      << error.what();
}

TEST_F(IoTomlReader, ReadsNumbersIntegersStringsAndEnums) {
  // A TOML integer is a valid number: kI = 70 reads as 70.0.
  EXPECT_EQ(bearing.require_positive("kI", "m/(A s^2)"), 70.0);
  EXPECT_EQ(bearing.require_number("mass_kg", "kg", NumberRange::Closed(0.1, 0.2)), 0.1315);
  EXPECT_EQ(bearing.number_or("missing_but_optional", 1.5, "-"), 1.5);
  EXPECT_EQ(rotor.require_integer("count", 1, 10), 3);
  EXPECT_EQ(root.require_string("title"), "reader test");
  EXPECT_EQ(bearing.require_enum<Sensor>("sensor", {{"eddy_current", Sensor::kEddyCurrent},
                                                    {"inductive", Sensor::kInductive}}),
            Sensor::kEddyCurrent);
  EXPECT_EQ(bearing.enum_or<Sensor>("other_sensor", Sensor::kInductive,
                                    {{"eddy_current", Sensor::kEddyCurrent}}),
            Sensor::kInductive);
  EXPECT_EQ(bearing.require_number_array("gains", "-"), (std::vector<double>{1.0, 2.0, 3.5}));
}

TEST_F(IoTomlReader, RangeChecksSayWhatIsAllowed) {
  auto error = capture_input_error(
      [&] { bearing.require_number("mass_kg", "kg", NumberRange::Closed(0.0, 0.1)); });
  expect_located(error, "reader_bearing.toml", 7, "bearing.mass_kg");
  EXPECT_EQ(error.expectation(), "must be in [0, 0.1] [kg]");
  error = capture_input_error([&] { rotor.require_integer("count", 4, 8); });
  EXPECT_EQ(error.expectation(), "must be an integer in [4, 8]");
}

TEST_F(IoTomlReader, WrongTypesAreNamed) {
  auto error = capture_input_error([&] { bearing.require_number("sensor", "N/A"); });
  expect_located(error, "reader_bearing.toml", 8, "bearing.sensor");
  EXPECT_EQ(error.value(), "\"eddy_current\"");
  EXPECT_EQ(error.expectation(), "must be a number [N/A], not a string");
  // 3.0 is a float in TOML; integers are not silently rounded from floats.
  error = capture_input_error([&] { rotor.require_integer("rounded"); });
  expect_located(error, "reader_bearing.toml", 17, "rotor.rounded");
  expect_contains(error.expectation(), "must be an integer, not a floating-point number");
  error = capture_input_error([&] { root.require_table("title"); });
  expect_located(error, "reader_bearing.toml", 2, "title");
  error = capture_input_error([&] { bearing.require_string("kI"); });
  EXPECT_EQ(error.expectation(), "must be a string, not an integer");
}

TEST_F(IoTomlReader, NonFiniteNumbersAreRejected) {
  const auto error = capture_input_error([&] { rotor.require_number("level", "m"); });
  expect_located(error, "reader_bearing.toml", 18, "rotor.level");
  EXPECT_EQ(error.value(), "inf");
  EXPECT_EQ(error.expectation(), "must be finite [m]");
}

// A NaN where a positive number is wanted is "not finite", not "not > 0".
TEST(IoTomlReaderNonFinite, NanAndInfinityAreNotFiniteWhateverTheRange) {
  for (const char* literal : {"nan", "-nan", "inf", "-inf"}) {
    const TomlDocument document =
        TomlDocument::from_text(std::string("x = ") + literal + "\n", "nan.toml");
    const TableReader root(document);
    const auto error = capture_input_error([&] { (void)root.require_positive("x", "m"); });
    expect_located(error, "nan.toml", 1, "x");
    EXPECT_EQ(error.expectation(), "must be finite [m]") << literal;
  }
}

TEST_F(IoTomlReader, UnlistedEnumValueListsTheChoicesAndTheClosest) {
  const auto error = capture_input_error([&] {
    bearing.require_enum<Sensor>(
        "sensor", {{"eddy_currents", Sensor::kEddyCurrent}, {"inductive", Sensor::kInductive}});
  });
  expect_located(error, "reader_bearing.toml", 8, "bearing.sensor");
  EXPECT_EQ(error.expectation(),
            "must be one of \"eddy_currents\", \"inductive\" (did you mean \"eddy_currents\"?)");
}

TEST_F(IoTomlReader, ReadsRectangularMatrices) {
  const Eigen::MatrixXd k = rotor.require_matrix("stiffness", "N/m");
  ASSERT_EQ(k.rows(), 2);
  ASSERT_EQ(k.cols(), 2);
  EXPECT_EQ(k(0, 1), 2.0);
  EXPECT_EQ(k(1, 0), 3.0);
}

TEST_F(IoTomlReader, RaggedMatrixPointsAtTheShortRow) {
  const auto error = capture_input_error([&] { rotor.require_matrix("ragged", "N/m"); });
  // The short row starts on line 14, one line below the key.
  expect_located(error, "reader_bearing.toml", 14, "rotor.ragged[1]");
  EXPECT_EQ(error.expectation(),
            "rows must all have the same length: row 0 has 2 entries, row 1 has 1");
}

TEST_F(IoTomlReader, FlatArrayIsNotAMatrix) {
  const auto error = capture_input_error([&] { rotor.require_matrix("flat", ""); });
  expect_located(error, "reader_bearing.toml", 15, "rotor.flat[0]");
  expect_contains(error.expectation(), "a single row is written [[1, ...]]");
}

TEST_F(IoTomlReader, ArrayElementErrorsNameTheElement) {
  const auto error = capture_input_error(
      [&] { bearing.require_number_array("gains", "-", NumberRange::Closed(0.0, 3.0)); });
  expect_located(error, "reader_bearing.toml", 9, "bearing.gains[2]");
  EXPECT_EQ(error.value(), "3.5");
}

TEST_F(IoTomlReader, MissingKeyNamesTheTableLineAndSuggestsANearMiss) {
  auto error = capture_input_error([&] { bearing.require_positive("kc", "N/A"); });
  // Absent keys are located at their table's header, [bearing] on line 4.
  expect_located(error, "reader_bearing.toml", 4, "bearing.kc");
  expect_contains(error.expectation(), "missing; required: a number [N/A]");
  expect_contains(error.expectation(), "instead of 'kC' (line 5)");
  error = capture_input_error([&] { root.require_table("stator"); });
  // The top level has no header line.
  expect_located(error, "reader_bearing.toml", 0, "stator");
}

TEST_F(IoTomlReader, FinishRejectsKeysNobodyAskedFor) {
  bearing.require_number("kC", "N/A");
  bearing.require_number("kI", "N/A");
  bearing.optional_number("mass", "kg");  // absent: still an allowed key
  // Unread: title, 3 keys of [bearing], all 6 of [rotor]; the first by line is title (line 2).
  const auto error = capture_input_error([&] { root.finish(); });
  expect_located(error, "reader_bearing.toml", 2, "title");
  EXPECT_EQ(error.expectation(),
            "unknown key (allowed at the top level: bearing, rotor) and 9 more unknown keys");
}

TEST_F(IoTomlReader, FinishSuggestsTheClosestAllowedKey) {
  root.require_string("title");
  bearing.require_number("kC", "N/A");
  bearing.require_number("kI", "N/A");
  bearing.optional_number("mass", "kg");
  bearing.require_string("sensor");
  bearing.require_number_array("gains", "");
  for (const auto* key : {"stiffness", "ragged", "flat", "count", "rounded", "level"}) {
    EXPECT_TRUE(rotor.has(key));
  }
  const auto error = capture_input_error([&] { root.finish(); });
  expect_located(error, "reader_bearing.toml", 7, "bearing.mass_kg");
  EXPECT_EQ(error.expectation(), "unknown key (allowed in [bearing]: kC, kI, mass, sensor, gains)");
}

TEST(IoTomlReaderText, FinishPassesWhenEverythingWasRead) {
  const TomlDocument doc = TomlDocument::from_text("a = 1\n[t]\nb = 2\n", "mem.toml");
  const TableReader root(doc);
  EXPECT_EQ(root.require_integer("a"), 1);
  EXPECT_EQ(root.require_table("t").require_integer("b"), 2);
  EXPECT_NO_THROW(root.finish());
}

TEST(IoTomlReaderText, UnknownTableIsReportedAtItsHeader) {
  const TomlDocument doc = TomlDocument::from_text("a = 1\n\n[tabel]\nb = 2\n", "mem.toml");
  const TableReader root(doc);
  root.require_integer("a");
  root.optional_table("table");
  const auto error = capture_input_error([&] { root.finish(); });
  expect_located(error, "mem.toml", 3, "tabel");
  expect_contains(error.expectation(), "did you mean 'table'?");
}

TEST(IoTomlReaderText, TableArraysGiveIndexedPaths) {
  const TomlDocument doc =
      TomlDocument::from_text("[[ch]]\nx = 1.0\n\n[[ch]]\nx = -1.0\ny = 2\n", "mem.toml");
  const TableReader root(doc);
  const auto channels = root.table_array("ch");
  ASSERT_EQ(channels.size(), 2U);
  EXPECT_EQ(channels[0].require_positive("x", "s"), 1.0);
  auto error = capture_input_error([&] { channels[1].require_positive("x", "s"); });
  expect_located(error, "mem.toml", 5, "ch[1].x");
  error = capture_input_error([&] { root.finish(); });
  expect_located(error, "mem.toml", 6, "ch[1].y");
  EXPECT_TRUE(root.table_array("absent").empty());
}

TEST(IoTomlReaderText, SyntaxErrorsCarryTheLine) {
  const auto error = capture_input_error(
      [] { (void)TomlDocument::from_text("a = 1\nb = [1,\n2\nc = 3\n", "mem.toml"); });
  EXPECT_EQ(error.file(), "mem.toml");
  // toml++ notices the missing ']' when it reaches 'c' on line 4.
  EXPECT_EQ(error.line(), 4);
  expect_contains(error.what(), "not valid TOML");
}

TEST(IoTomlReaderText, UnreadableFileIsAnInputError) {
  const auto error =
      capture_input_error([] { (void)TomlDocument::from_file("/nonexistent/ambra/x.toml"); });
  EXPECT_EQ(error.file(), "/nonexistent/ambra/x.toml");
  expect_contains(error.what(), "cannot open");
}

TEST(IoTomlReaderHelpers, FormatsValuesForMessages) {
  const TomlDocument doc = TomlDocument::from_text(
      "f = -220.0\ng = 1e-300\ni = 7\ns = 'a\"b'\nb = true\n"
      "long = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22]\n",
      "mem.toml");
  const auto& t = doc.root();
  EXPECT_EQ(format_toml_value(*t.get("f")), "-220");
  EXPECT_EQ(format_toml_value(*t.get("g")), "1e-300");
  EXPECT_EQ(format_toml_value(*t.get("i")), "7");
  EXPECT_EQ(format_toml_value(*t.get("s")), "\"a\\\"b\"");
  EXPECT_EQ(format_toml_value(*t.get("b")), "true");
  const std::string long_text = format_toml_value(*t.get("long"));
  EXPECT_LE(long_text.size(), 60U);
  EXPECT_TRUE(long_text.ends_with("...")) << long_text;
}

TEST(IoTomlReaderHelpers, CloseMatchesRankCaseOnlyDifferencesFirst) {
  EXPECT_EQ(close_matches("kc", {"kI", "kC", "mass"}), (std::vector<std::string>{"kC", "kI"}));
  EXPECT_TRUE(close_matches("stiffness", {"a", "b"}).empty());
  EXPECT_TRUE(close_matches("a", {"b"}).empty());  // one letter off of one letter is no hint
}

TEST(IoTomlReaderHelpers, NumberRangeDescriptions) {
  EXPECT_EQ(NumberRange::Positive().describe(), "must be > 0");
  EXPECT_EQ(NumberRange::NonNegative().describe(), "must be >= 0");
  EXPECT_EQ(NumberRange::Closed(0.0, 1.0).describe(), "must be in [0, 1]");
  EXPECT_EQ(NumberRange::Any().describe(), "must be finite");
  EXPECT_FALSE(NumberRange::Positive().contains(0.0));
  EXPECT_TRUE(NumberRange::NonNegative().contains(0.0));
  EXPECT_FALSE(NumberRange::Any().contains(std::nan("")));
}

TEST(IoTomlReaderHelpers, CoefficientAndMagnitudeWindows) {
  const NumberRange coefficient = NumberRange::Coefficient();
  EXPECT_TRUE(coefficient.contains(0.0));
  EXPECT_TRUE(coefficient.contains(-1e150));
  EXPECT_TRUE(coefficient.contains(1e-150));
  EXPECT_FALSE(coefficient.contains(1e-320));  // subnormal
  EXPECT_FALSE(coefficient.contains(5e-324));
  EXPECT_FALSE(coefficient.contains(-1e151));
  EXPECT_FALSE(coefficient.contains(1e308));
  EXPECT_EQ(coefficient.describe(), "must be 0 or have a magnitude in [1e-150, 1e+150]");
  const NumberRange time = NumberRange::ZeroOrBetween(1e-12, 1e6);
  EXPECT_TRUE(time.contains(0.0));
  EXPECT_TRUE(time.contains(0.15));
  EXPECT_FALSE(time.contains(1e-300));
  EXPECT_FALSE(time.contains(-1.0));
  EXPECT_EQ(time.describe(), "must be 0 or in [1e-12, 1e+06]");
  const NumberRange gain = NumberRange::Magnitude(1e-9, 1e9);
  EXPECT_FALSE(gain.contains(0.0));
  EXPECT_TRUE(gain.contains(-2.0));
  EXPECT_EQ(gain.describe(), "must have a magnitude in [1e-09, 1e+09]");
}

TEST(IoTomlReaderText, RangeRefusalNamesTheRange) {
  const TomlDocument doc = TomlDocument::from_text("[t]\nden = [1e-320, 1.0]\n", "mem.toml");
  const TableReader root(doc);
  const TableReader t = root.require_table("t");
  const auto error = capture_input_error(
      [&] { (void)t.require_number_array("den", "-", NumberRange::Coefficient()); });
  expect_located(error, "mem.toml", 2, "t.den[0]");
  expect_contains(error.what(), "[1e-150, 1e+150]");
}

TEST(IoTomlReaderText, ControlCharactersInStringsAreRefused) {
  const TomlDocument doc = TomlDocument::from_text(
      "name = \"bad\\u001b[31mred\"\nnames = [\"ok\", \"cr\\r\"]\nc1 = \"x\\u0085\"\n"
      "fine = \"Lantto et al. compressor (paper 000) \u00e9\"\n",
      "mem.toml");
  const TableReader root(doc);
  const auto escape = capture_input_error([&] { (void)root.require_string("name"); });
  expect_located(escape, "mem.toml", 1, "name");
  expect_contains(escape.what(), "control characters (U+001B at byte 3)");
  // The message itself shows the character escaped: nothing raw reaches the terminal.
  expect_contains(escape.what(), "\"bad\\u001B[31mred\"");
  EXPECT_EQ(std::string(escape.what()).find('\x1b'), std::string::npos);
  const auto element = capture_input_error([&] { (void)root.require_string_array("names"); });
  expect_located(element, "mem.toml", 2, "names[1]");
  const auto c1 = capture_input_error([&] { (void)root.require_string("c1"); });
  expect_contains(c1.what(), "U+0085");
  EXPECT_EQ(root.require_string("fine"), "Lantto et al. compressor (paper 000) \u00e9");
}

TEST(IoTomlReaderText, OnlyRegularFilesOfBoundedSizeAreRead) {
  const auto directory =
      capture_input_error([] { (void)TomlDocument::from_file(AMBRA_SOURCE_DIR "/examples"); });
  expect_contains(directory.what(), "is a directory");
  // A device is refused before it is opened: /dev/zero would otherwise be read without end.
  const auto device = capture_input_error([] { (void)TomlDocument::from_file("/dev/zero"); });
  expect_contains(device.what(), "/dev/zero: not a regular file");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ambra_reader_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path fifo = dir / "fifo.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Would block forever if it were opened.
  const auto pipe = capture_input_error([&] { (void)TomlDocument::from_file(fifo); });
  expect_contains(pipe.what(), "not a regular file");
  const std::filesystem::path big = dir / "big.toml";
  {
    std::ofstream out(big, std::ios::binary);
    const std::string line(1023, '#');
    for (std::uintmax_t i = 0; i <= TomlDocument::kMaxFileBytes / 1024; ++i) out << line << '\n';
  }
  const auto large = capture_input_error([&] { (void)TomlDocument::from_file(big); });
  expect_contains(large.what(), "larger than 16 MiB");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ambra::io
