#include "ambra/io/input_error.hpp"

#include <gtest/gtest.h>

namespace ambra::io {
namespace {

TEST(IoInputError, FormatsFileLineFieldValueExpectation) {
  const InputError error("examples/x.toml", 12, "bearing.kC", "-220", "must be > 0 [N/A]");
  EXPECT_STREQ(error.what(), "examples/x.toml:12: bearing.kC = -220: must be > 0 [N/A]");
  EXPECT_EQ(error.file(), "examples/x.toml");
  EXPECT_EQ(error.line(), 12);
  EXPECT_EQ(error.field(), "bearing.kC");
  EXPECT_EQ(error.value(), "-220");
  EXPECT_EQ(error.expectation(), "must be > 0 [N/A]");
}

TEST(IoInputError, LeavesOutUnknownParts) {
  EXPECT_STREQ(InputError("f.toml", 0, "system", "", "missing").what(), "f.toml: system: missing");
  EXPECT_STREQ(InputError("f.toml", 3, "", "", "not valid TOML").what(),
               "f.toml:3: not valid TOML");
  EXPECT_STREQ(InputError("", 0, "", "", "bad").what(), "bad");
}

TEST(IoInputError, IsARuntimeError) {
  // Front ends that only know std::runtime_error still get the full message.
  try {
    throw InputError("f.toml", 1, "a", "1", "must be 2");
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "f.toml:1: a = 1: must be 2");
  }
}

}  // namespace
}  // namespace ambra::io
