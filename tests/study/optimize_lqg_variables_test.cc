// [optimize] variables on the integral LQG kind's keys (controller.lqg.*): its weights and
// noise levels are design variables on a log scale by default, like controller.q.*; its
// integer mode count is refused (NLopt varies keys continuously), naming the key.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "engine/study/study_file_error.h"
#include "engine/study/study_parser.h"

namespace buckle::study {
namespace {

std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::string study(const std::string& path, double low, double high) {
  return "[controller]\nkind = \"integral_lqg\"\n[optimize]\nalgorithm = \"LN_BOBYQA\"\nmax_evaluations = 3\n"
         "[[optimize.variable]]\npath = \"" + path + "\"\nlow = " + number(low) + "\nhigh = " +
         number(high) + "\n";
}

TEST(OptimizeLqgVariables, WeightsAndNoiseAreLogScaledDesignVariables) {
  for (const char* path : {"controller.lqg.q1", "controller.lqg.integral_q1", "controller.lqg.process_noise_std",
                           "controller.lqg.measurement_noise_std"}) {
    const StudyDefinition s = parse_study_text(study(path, 1e-8, 1e18), "lqg.toml");
    ASSERT_EQ(s.optimize.variables.size(), 1u);
    EXPECT_EQ(s.optimize.variables[0].path, path);
    EXPECT_TRUE(s.optimize.variables[0].log_scale) << path;
  }
}

TEST(OptimizeLqgVariables, TheModeCountIsRefusedNamingIt) {
  try {
    parse_study_text(study("controller.lqg.modes", 2, 8), "lqg.toml");
    FAIL();
  } catch (const StudyFileError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.lqg.modes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("integer"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace buckle::study
