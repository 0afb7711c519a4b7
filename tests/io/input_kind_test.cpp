#include "ambra/io/input_kind.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace ambra::io {
namespace {

std::string write_temporary(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(IoInputKind, TellsBearingFilesFromMachineFiles) {
  const std::string root = AMBRA_SOURCE_DIR;
  EXPECT_EQ(detect_input_kind(root + "/examples/mbc500.toml"), InputKind::kLevitationBearing);
  EXPECT_EQ(detect_input_kind(root + "/examples/lantto-compressor.toml"), InputKind::kRotorMachine);
}

TEST(IoInputKind, LeavesBrokenFilesToTheMachineReader) {
  // Unreadable, unparsable or neither kind: the machine reader gives the precise message.
  EXPECT_EQ(detect_input_kind("/nonexistent/ambra.toml"), InputKind::kRotorMachine);
  EXPECT_EQ(detect_input_kind(write_temporary("ambra_kind_syntax.toml", "[bearing\n")),
            InputKind::kRotorMachine);
  EXPECT_EQ(detect_input_kind(write_temporary("ambra_kind_both.toml", "[bearing]\n[rotor]\n")),
            InputKind::kRotorMachine);
  EXPECT_EQ(detect_input_kind(write_temporary("ambra_kind_bearing.toml", "[bearing]\nR = 1\n")),
            InputKind::kLevitationBearing);
}

}  // namespace
}  // namespace ambra::io
