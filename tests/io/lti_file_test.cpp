#include "ambra/io/lti_file.hpp"

#include <gtest/gtest.h>

#include "io/expect_input_error.hpp"

namespace ambra::io {
namespace {

using testing::capture_input_error;
using testing::data_path;
using testing::expect_contains;
using testing::expect_located;

InputError bad_file_error(const std::string& name) {
  return capture_input_error([&] { (void)read_lti_file(data_path(name)); });
}

TEST(IoLtiFile, ReadsAStateSpaceSystem) {
  const models::LtiModel model = read_lti_file(data_path("ss_oscillator.toml"));
  EXPECT_EQ(model.name, "oscillator");
  EXPECT_EQ(model.description, "second-order lightly damped oscillator");
  EXPECT_TRUE(model.source.ends_with("ss_oscillator.toml"));
  ASSERT_TRUE(std::holds_alternative<lti::StateSpace>(model.system));
  const auto& ss = std::get<lti::StateSpace>(model.system);
  Eigen::MatrixXd a(2, 2);
  a << 0.0, 1.0, -4.0, -0.4;
  EXPECT_EQ(ss.a(), a);
  EXPECT_EQ(ss.b(), (Eigen::MatrixXd(2, 1) << 0.0, 4.0).finished());
  EXPECT_EQ(ss.c(), (Eigen::MatrixXd(1, 2) << 1.0, 0.0).finished());
  // d is optional and defaults to zeros of the right shape.
  EXPECT_EQ(ss.d(), Eigen::MatrixXd::Zero(1, 1));
  EXPECT_EQ(ss.input_names(), std::vector<std::string>{"force"});
  EXPECT_EQ(ss.output_names(), std::vector<std::string>{"position"});
}

TEST(IoLtiFile, ReadsASisoTransferFunction) {
  const models::LtiModel model = read_lti_file(data_path("tf_first_order.toml"));
  ASSERT_TRUE(std::holds_alternative<lti::TransferFunction>(model.system));
  const auto& g = std::get<lti::TransferFunction>(model.system);
  ASSERT_TRUE(g.is_siso());
  EXPECT_EQ(g.channel(0, 0).numerator.coefficients(), std::vector<double>{2.0});
  EXPECT_EQ(g.channel(0, 0).denominator.coefficients(), (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(model.description, "");
}

TEST(IoLtiFile, UnlistedMimoChannelsAreZero) {
  const models::LtiModel model = read_lti_file(data_path("tf_mimo_partial.toml"));
  const auto& g = std::get<lti::TransferFunction>(model.system);
  ASSERT_EQ(g.num_outputs(), 2);
  ASSERT_EQ(g.num_inputs(), 2);
  EXPECT_TRUE(g.channel(0, 0).numerator.is_zero());
  EXPECT_TRUE(g.channel(1, 1).numerator.is_zero());
  // Leading zero coefficients are dropped: [0, 5] is the constant 5.
  EXPECT_EQ(g.channel(1, 0).numerator.coefficients(), std::vector<double>{5.0});
  // The order of output/input keys in a channel does not matter.
  EXPECT_EQ(g.channel(0, 1).denominator.coefficients(), (std::vector<double>{1.0, 4.0, 8.0}));
  EXPECT_EQ(g.input_names(), (std::vector<std::string>{"u1", "u2"}));
}

TEST(IoLtiFile, BundledExamplesAllRead) {
  for (const char* name :
       {"mbc500_pd_loop.toml", "mbc500_position_plant.toml", "rosenbrock_2x2.toml"}) {
    EXPECT_NO_THROW((void)read_lti_file(std::string(AMBRA_SOURCE_DIR) + "/examples/lti/" + name))
        << name;
  }
}

TEST(IoLtiFile, OverridesApplyBeforeValidation) {
  const std::vector<Override> overrides = {parse_override("state_space.a[1][0]=-9"),
                                           parse_override("system.name=renamed")};
  const models::LtiModel model = read_lti_file(data_path("ss_oscillator.toml"), overrides);
  EXPECT_EQ(std::get<lti::StateSpace>(model.system).a()(1, 0), -9.0);
  EXPECT_EQ(model.name, "renamed");
  EXPECT_EQ(model.overrides,
            (std::vector<std::string>{"state_space.a[1][0]=-9", "system.name=renamed"}));
}

TEST(IoLtiFile, MissingField) {
  const auto error = bad_file_error("bad_missing_field.toml");
  // b is absent: the message points at the [state_space] header (line 5).
  expect_located(error, "bad_missing_field.toml", 5, "state_space.b");
  expect_contains(error.expectation(), "missing; required: a matrix");
}

TEST(IoLtiFile, WrongType) {
  const auto error = bad_file_error("bad_wrong_type.toml");
  expect_located(error, "bad_wrong_type.toml", 6, "state_space.a");
  expect_contains(error.expectation(), "not a string");
}

TEST(IoLtiFile, NonSquareA) {
  const auto error = bad_file_error("bad_nonsquare_a.toml");
  expect_located(error, "bad_nonsquare_a.toml", 6, "state_space.a");
  EXPECT_EQ(error.expectation(), "must be square (n×n), but is 2×3");
}

TEST(IoLtiFile, DimensionMismatch) {
  const auto error = bad_file_error("bad_dimension_mismatch.toml");
  expect_located(error, "bad_dimension_mismatch.toml", 7, "state_space.b");
  EXPECT_EQ(error.expectation(), "must have 2 rows (as many as a has), but has 3");
}

TEST(IoLtiFile, UnknownKey) {
  const auto error = bad_file_error("bad_unknown_key.toml");
  expect_located(error, "bad_unknown_key.toml", 9, "state_space.dd");
  expect_contains(error.expectation(), "unknown key; did you mean 'd'?");
  expect_contains(error.expectation(), "allowed in [state_space]: a, b, c, d, inputs, outputs");
}

TEST(IoLtiFile, UnknownTable) {
  const auto error = bad_file_error("bad_unknown_table.toml");
  expect_located(error, "bad_unknown_table.toml", 10, "state_spaces");
  expect_contains(error.expectation(), "did you mean 'state_space'?");
}

TEST(IoLtiFile, NonFiniteEntry) {
  const auto error = bad_file_error("bad_nonfinite.toml");
  // The offending entry is on the continuation line of the matrix.
  expect_located(error, "bad_nonfinite.toml", 7, "state_space.a[1][0]");
  EXPECT_EQ(error.value(), "nan");
  EXPECT_EQ(error.expectation(), "must be finite");
}

TEST(IoLtiFile, ZeroDenominator) {
  const auto error = bad_file_error("bad_zero_denominator.toml");
  expect_located(error, "bad_zero_denominator.toml", 7, "transfer_function.denominator");
  expect_contains(error.expectation(), "must not be zero");
}

TEST(IoLtiFile, ImproperTransferFunction) {
  const auto error = bad_file_error("bad_improper.toml");
  expect_located(error, "bad_improper.toml", 6, "transfer_function.numerator");
  expect_contains(error.expectation(),
                  "improper transfer function: numerator degree 2 exceeds denominator degree 1");
}

TEST(IoLtiFile, UnrealizableTransferFunction) {
  const auto error = bad_file_error("bad_unrealizable.toml");
  expect_located(error, "bad_unrealizable.toml", 5, "transfer_function");
  expect_contains(error.expectation(), "no state-space realization reproduces");
  expect_contains(error.expectation(), "the realization of order 0 is off by 1 relative");
}

TEST(IoLtiFile, DuplicateChannel) {
  const auto error = bad_file_error("bad_duplicate_channel.toml");
  expect_located(error, "bad_duplicate_channel.toml", 16, "transfer_function.channel[1].output");
  expect_contains(error.expectation(), "already given (line 10)");
}

TEST(IoLtiFile, SyntaxError) {
  const auto error = bad_file_error("bad_syntax.toml");
  EXPECT_TRUE(error.file().ends_with("bad_syntax.toml"));
  // The unclosed outer array of a is noticed at 'b' on line 8.
  EXPECT_EQ(error.line(), 8);
  expect_contains(error.what(), "not valid TOML");
}

// Checks that need no fixture of their own: each edits a valid file's text.
class IoLtiFileText : public ::testing::Test {
 protected:
  static constexpr const char* kHead = "[system]\nname = \"t\"\nform = \"state_space\"\n";
  static InputError error_of(const std::string& body) {
    return capture_input_error([&] { (void)parse_lti_text(kHead + body, "mem.toml"); });
  }
};

TEST_F(IoLtiFileText, EntriesAndCoefficientsHaveAWindow) {
  const auto huge = error_of("[state_space]\na = [[-1.0]]\nb = [[1e300]]\nc = [[1.0]]\n");
  expect_located(huge, "mem.toml", 6, "state_space.b[0][0]");
  expect_contains(huge.expectation(), "must be 0 or have a magnitude in [1e-150, 1e+150]");
  const auto tiny =
      error_of("[state_space]\na = [[-1.0]]\nb = [[1.0]]\nc = [[1.0]]\nd = [[5e-324]]\n");
  expect_located(tiny, "mem.toml", 8, "state_space.d[0][0]");
  const auto denominator = capture_input_error([] {
    (void)parse_lti_text(
        "[system]\nname = \"t\"\nform = \"transfer_function\"\n[transfer_function]\n"
        "numerator = [1.0]\ndenominator = [1e-320, 1.0]\n",
        "mem.toml");
  });
  expect_located(denominator, "mem.toml", 6, "transfer_function.denominator[0]");
  expect_contains(denominator.expectation(), "[1e-150, 1e+150]");
}

TEST_F(IoLtiFileText, ControlCharactersInNamesAreRefused) {
  const auto error = capture_input_error([] {
    (void)parse_lti_text(
        "[system]\nname = \"t\\u001b[2J\"\nform = \"state_space\"\n[state_space]\n"
        "a = [[-1.0]]\nb = [[1.0]]\nc = [[1.0]]\n",
        "mem.toml");
  });
  expect_located(error, "mem.toml", 2, "system.name");
  expect_contains(error.expectation(), "control characters");
  const auto input =
      error_of("[state_space]\na = [[-1.0]]\nb = [[1.0]]\nc = [[1.0]]\ninputs = [\"u\\r\"]\n");
  expect_located(input, "mem.toml", 8, "state_space.inputs[0]");
}

TEST(IoLtiFile, DirectoriesAndDevicesAreNotSystemFiles) {
  const auto directory =
      capture_input_error([] { (void)read_lti_file(AMBRA_SOURCE_DIR "/tests/data"); });
  expect_contains(directory.what(), "is a directory");
  const auto device = capture_input_error([] { (void)read_lti_file("/dev/zero"); });
  expect_contains(device.what(), "not a regular file");
}

TEST_F(IoLtiFileText, CColumnsMustMatchA) {
  const auto error = error_of("[state_space]\na = [[-1.0]]\nb = [[1.0]]\nc = [[1.0, 2.0]]\n");
  expect_located(error, "mem.toml", 7, "state_space.c");
  expect_contains(error.expectation(), "must have 1 column");
}

TEST_F(IoLtiFileText, DMustBeOutputsByInputs) {
  const auto error =
      error_of("[state_space]\na = [[-1.0]]\nb = [[1.0, 2.0]]\nc = [[1.0]]\nd = [[0.0]]\n");
  expect_located(error, "mem.toml", 8, "state_space.d");
  expect_contains(error.expectation(), "must be 1×2");
}

TEST_F(IoLtiFileText, NameListsMustFitAndBeDistinct) {
  auto error =
      error_of("[state_space]\na = [[-1.0]]\nb = [[1.0]]\nc = [[1.0]]\ninputs = [\"u\", \"v\"]\n");
  expect_located(error, "mem.toml", 8, "state_space.inputs");
  expect_contains(error.expectation(), "must list 1 input");
  error = error_of(
      "[state_space]\na = [[-1.0, 0.0], [0.0, -2.0]]\nb = [[1.0], [1.0]]\nc = [[1.0, 1.0]]\n"
      "states = [\"x\", \"x\"]\n");
  expect_contains(error.expectation(), "\"x\" appears twice");
}

TEST_F(IoLtiFileText, MissingSystemTableAndBadForm) {
  auto error = capture_input_error([] { (void)parse_lti_text("[state_space]\n", "mem.toml"); });
  expect_located(error, "mem.toml", 0, "system");
  error = capture_input_error(
      [] { (void)parse_lti_text("[system]\nname = \"t\"\nform = \"ss\"\n", "mem.toml"); });
  expect_located(error, "mem.toml", 3, "system.form");
  expect_contains(error.expectation(), "must be one of \"state_space\", \"transfer_function\"");
}

TEST_F(IoLtiFileText, BothFormsAreRefused) {
  const auto error = error_of(
      "[state_space]\na = [[-1.0]]\nb = [[1.0]]\nc = [[1.0]]\n\n[transfer_function]\n"
      "numerator = [1.0]\ndenominator = [1.0, 1.0]\n");
  expect_located(error, "mem.toml", 9, "transfer_function");
  expect_contains(error.expectation(), "not used");
}

TEST_F(IoLtiFileText, MimoChannelMustNameListedSignals) {
  const std::string head = "[system]\nname = \"t\"\nform = \"transfer_function\"\n";
  const auto error = capture_input_error([&] {
    (void)parse_lti_text(head +
                             "[transfer_function]\ninputs = [\"u\"]\noutputs = [\"y\"]\n"
                             "[[transfer_function.channel]]\noutput = \"y\"\ninput = \"w\"\n"
                             "numerator = [1.0]\ndenominator = [1.0]\n",
                         "mem.toml");
  });
  expect_located(error, "mem.toml", 9, "transfer_function.channel[0].input");
  expect_contains(error.expectation(), "must be one of \"u\"");
}

TEST_F(IoLtiFileText, SeveralNamesWithoutChannelsAskForChannels) {
  const std::string head = "[system]\nname = \"t\"\nform = \"transfer_function\"\n";
  const auto error = capture_input_error([&] {
    (void)parse_lti_text(head +
                             "[transfer_function]\ninputs = [\"u1\", \"u2\"]\n"
                             "numerator = [1.0]\ndenominator = [1.0]\n",
                         "mem.toml");
  });
  expect_located(error, "mem.toml", 5, "transfer_function.inputs");
  expect_contains(error.expectation(), "[[transfer_function.channel]]");
}

TEST_F(IoLtiFileText, MimoRefusesTopLevelCoefficients) {
  const std::string head = "[system]\nname = \"t\"\nform = \"transfer_function\"\n";
  const auto error = capture_input_error([&] {
    (void)parse_lti_text(head +
                             "[transfer_function]\ninputs = [\"u\"]\noutputs = [\"y\"]\n"
                             "numerator = [1.0]\n"
                             "[[transfer_function.channel]]\noutput = \"y\"\ninput = \"u\"\n"
                             "numerator = [1.0]\ndenominator = [1.0]\n",
                         "mem.toml");
  });
  expect_located(error, "mem.toml", 7, "transfer_function.numerator");
}

// Written and read back: the same matrices bit for bit (shortest round-trip formatting), the
// same names, and integers-looking values still read as floats.
TEST(IoLtiFile, FormattedFileReadsBackExactly) {
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2), d(1, 1);
  a << 0.0, 1.0, -2.0, -0.1 / 3.0;
  b << 1e-150, 7.0;  // the smallest magnitude a file may hold (docs/machine-files.md)
  c << 3.0e12, -1.0 / 7.0;
  d << 2.0;
  const lti::StateSpace sys(a, b, c, d, {"in \"quoted\""}, {"out"}, {"x", "v"});
  const std::string text = format_lti_file(sys, "round-trip", "a \\ test", "first line\nsecond");
  EXPECT_EQ(text.rfind("# first line\n# second\n", 0), 0u) << text;
  const models::LtiModel model = parse_lti_text(text, "written.toml");
  EXPECT_EQ(model.name, "round-trip");
  EXPECT_EQ(model.description, "a \\ test");
  const auto& back = std::get<lti::StateSpace>(model.system);
  EXPECT_EQ(back.a(), a);
  EXPECT_EQ(back.b(), b);
  EXPECT_EQ(back.c(), c);
  EXPECT_EQ(back.d(), d);
  EXPECT_EQ(back.input_names(), sys.input_names());
  EXPECT_EQ(back.state_names(), sys.state_names());
  EXPECT_THROW(format_lti_file(sys, "", ""), std::invalid_argument);
}

}  // namespace
}  // namespace ambra::io
