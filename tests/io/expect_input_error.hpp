#pragma once

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "ambra/io/input_error.hpp"

namespace ambra::testing {

inline std::string data_path(const std::string& name) {
  return std::string(AMBRA_SOURCE_DIR) + "/tests/data/" + name;
}

/// The InputError that `action` throws; a test failure (and an empty error) when it throws none.
template <typename Action>
io::InputError capture_input_error(Action&& action) {
  try {
    std::forward<Action>(action)();
  } catch (const io::InputError& error) {
    return error;
  }
  ADD_FAILURE() << "expected an InputError";
  return io::InputError("", 0, "", "", "");
}

/// The message locates the problem as `file:line: field`, in the error's fields and in what().
inline void expect_located(const io::InputError& error, const std::string& file_suffix, int line,
                           const std::string& field) {
  const std::string what = error.what();
  EXPECT_TRUE(error.file().ends_with(file_suffix)) << error.file();
  EXPECT_EQ(error.line(), line) << what;
  EXPECT_EQ(error.field(), field) << what;
  // Appended piecewise: `":" + std::to_string(line)` trips GCC 12's false -Wrestrict at -O3.
  std::string location = file_suffix;
  if (line > 0) {
    location += ':';
    location += std::to_string(line);
  }
  location += ": ";
  location += field;
  EXPECT_NE(what.find(location), std::string::npos) << what;
}

inline void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

}  // namespace ambra::testing
