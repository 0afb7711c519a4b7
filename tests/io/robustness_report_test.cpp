#include "ambra/io/robustness_report.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace ambra::io {
namespace {

TEST(RobustnessReport, TableNamesEveryMethodAndItsNumbers) {
  analysis::RobustnessComparison r;
  r.machine = "test rotor";
  r.speed_rpm = 50000.0;
  r.full_set = {0.5, 1.5, 0.9, 1.1};
  r.methods = {{"regions", "", 0.49538, 2.2344, 0.91003, 0.137, true},
               {"worst_case_search", "", 0.49538, 2.2349, 0.91003, 2.98, false}};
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

TEST(RobustnessReport, FilesHoldTheTableAndOneMuFigurePerSpeed) {
  analysis::RobustnessComparison r;
  r.machine = "test rotor";
  r.methods = {{"gershgorin", "", 1.0, 1.0, 0.0, 0.003, true},
               {"regions", "", 0.45, 2.55, 1.0, 0.1, true}};
  r.mu_mixed_full.points = {{1.0, 0.0, 0.5}, {10.0, 0.3, 0.99}};
  r.mu_mixed_full.peak_upper = 1.2;
  r.mu_mixed_full.peak_lower = 1.19;
  r.mu_mixed_full.peak_lower_frequency_hz = 10.4;
  analysis::RobustnessComparison top = r;
  top.speed_rpm = 50000.0;
  const auto files = render_robustness_figures({r, top});
  ASSERT_EQ(files.size(), 5u);
  EXPECT_EQ(files[0].name, "robustness_methods.csv");
  // A method that fails the nominal loop has no interval.
  EXPECT_NE(files[0].content.find("0,gershgorin,none,none,0,"), std::string::npos)
      << files[0].content;
  EXPECT_EQ(files[1].name, "0rpm_mu.svg");
  EXPECT_EQ(files[2].name, "0rpm_mu.csv");
  EXPECT_EQ(files[3].name, "50000rpm_mu.svg");
  // The μ axis reaches above the peak and shows μ = 1; the zero lower bound is not drawn.
  EXPECT_NE(files[1].content.find("data-y-max=\"1.32\""), std::string::npos);
  EXPECT_NE(
      files[1].content.find("data-label=\"fixed-frequency lower bound\" data-kind=\"markers\" "
                            "data-points=\"1\""),
      std::string::npos);
  EXPECT_EQ(files[2].content, "frequency_hz,mu_upper,mu_lower\n1,0.5,0\n10,0.99,0.3\n");
}

// Every method's interval and time are JSON numbers (the check of
// tests/analysis/robustness_test.cpp on the computed comparison, here on one made by hand), and
// an infinite margin (no lower bound of μ above 0) is "inf", not null.
TEST(RobustnessReport, JsonCarriesEveryMethodAndWritesAnInfiniteMarginAsInf) {
  analysis::RobustnessComparison r;
  r.machine = "test rotor";
  r.speed_rpm = 50000.0;
  r.full_set = {0.5, 1.5, 0.9, 1.1};
  for (const char* name : {"gershgorin", "regions", "structured_regions", "mu_complex", "mu_mixed",
                           "worst_case_search"}) {
    r.methods.push_back({name, "", 0.5, 2.2, 0.9, 0.1, true});
  }
  r.mu_mixed_full.points = {{1.0, 0.0, 0.5}};
  r.mu_mixed_full.peak_upper = 1.1;
  r.mu_mixed_full.margin = 1.0 / 1.1;
  r.mu_mixed_full.solve_limited_bounds = 3;
  r.mu_lower_margin = std::numeric_limits<double>::infinity();
  const nlohmann::json j = to_json(r);
  for (const char* name : {"gershgorin", "regions", "structured_regions", "mu_complex", "mu_mixed",
                           "worst_case_search"}) {
    for (const char* key : {"lower", "upper", "seconds"}) {
      EXPECT_TRUE(j["methods"][name][key].is_number()) << name << "." << key;
    }
  }
  EXPECT_EQ(j["mu_lower_bound_margin"], "inf");
  EXPECT_FALSE(j["mu_mixed_full_set"].contains("points"));
  EXPECT_EQ(j["mu_mixed_full_set"]["solve_limited_bounds"].get<int>(), 3);
  EXPECT_FALSE(j["mu_mixed_full_set"].contains("destabilizing_pole"));
  EXPECT_EQ(to_json(r.mu_mixed_full)["points"].size(), 1u);
}

}  // namespace
}  // namespace ambra::io
