#include "ambra/io/robustness_report.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ambra::io {
namespace {

TEST(RobustnessReport, TableNamesEveryMethodAndItsNumbers) {
  analysis::RobustnessComparison r;
  r.machine = "test rotor";
  r.speed_rpm = 50000.0;
  r.full_set = {0.5, 1.5, 0.9, 1.1};
  r.methods = {{"regions", "", 0.49538, 2.2344, 0.91003, 0.137, true},
               {"exact", "", 0.49538, 2.2349, 0.91003, 2.98, false}};
  r.mu_mixed_full.peak_upper = 1.0988;
  r.mu_mixed_full.peak_upper_frequency_hz = 10.477;
  r.mu_mixed_full.margin = 1.0 / 1.0988;
  const std::string text = format_robustness_summary({r});
  EXPECT_NE(text.find("test rotor at 50000 1/min"), std::string::npos) << text;
  EXPECT_NE(text.find("regions             0.49538   2.2344    0.91003"), std::string::npos)
      << text;
  EXPECT_NE(text.find("(search, not a guarantee)"), std::string::npos) << text;
  EXPECT_NE(text.find("peak 1.0988 at 10.477 Hz"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
}

}  // namespace
}  // namespace ambra::io
