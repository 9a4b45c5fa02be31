// `buckle stability`'s margins and [evaluate.margins] through the binary: the JSON keys
// (README, Margins), F_max_robust <= F_max_eigen, the per-sample outputs of `buckle run`, and
// bad keys (exit 2, the key named). The numbers are tested in tests/simulate/loop_margins_test.cc
// and plant_zeros_test.cc.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/paths.h"
#include "tests/support/temp_dir.h"

namespace buckle {
namespace {

std::string buckle() { return test::shell_quoted(test::buckle_binary()); }
std::string paper() { return test::shell_quoted(test::source_dir() + "/studies/paper_baseline.toml"); }

TEST(MarginsCli, StabilityJsonHasTheMarginsAndTheRobustLoads) {
  const test::CommandResult r = test::run_command(
      buckle() + " stability " + paper() +
          " --json --no-timing --threads 2 --set evaluate.margins.sensitivity_peak=4 --set 'evaluate.margins.gain=[0.9, 1.1]'",
      false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j.at("margins").size(), 2u);
  const double F_eigen = j.at("F_max_eigen_N").get<double>();
  EXPECT_DOUBLE_EQ(j.at("margins").at(0).at("load_N").get<double>(), F_eigen);
  EXPECT_DOUBLE_EQ(j.at("margins").at(1).at("fraction_of_F_max_eigen").get<double>(), 0.9);
  for (const nlohmann::json& load : j.at("margins")) {
    ASSERT_EQ(load.at("planes").size(), 2u);
    for (const nlohmann::json& p : load.at("planes")) {
      for (const char* key : {"plane", "spectral_radius", "loops", "sensitivity_floor", "sensitivity_peak",
                              "sensitivity_peak_frequency_Hz", "gain_margin", "extra_delay_samples",
                              "closest_higher_mode"})
        EXPECT_TRUE(p.contains(key)) << key;
      ASSERT_EQ(p.at("loops").size(), 2u);
      EXPECT_EQ(p.at("loops").at(0).at("channel"), "symmetric");
      EXPECT_EQ(p.at("loops").at(0).at("rhp_poles_per_s").size(), 1u);  // mode 1 above F_cr
      EXPECT_TRUE(p.at("loops").at(1).at("rhp_poles_per_s").empty());
      EXPECT_GT(p.at("sensitivity_floor").get<double>(), 1.0);
      EXPECT_GE(p.at("sensitivity_peak").get<double>(), p.at("sensitivity_floor").get<double>());
    }
  }
  const double F_robust = j.at("F_max_robust_N").get<double>();
  EXPECT_LE(F_robust, F_eigen);
  EXPECT_GT(j.at("robust_ceiling_N").get<double>(), j.at("F_cr_N").get<double>());
  EXPECT_EQ(j.at("robust").at("status"), "found");
  EXPECT_EQ(j.at("robust").at("required").at("gain"), nlohmann::json::parse("[0.9, 1.1]"));
  // Without margins the keys are null, and --no-margins leaves the list out.
  const test::CommandResult plain =
      test::run_command(buckle() + " stability " + paper() + " --json --no-timing --no-margins", false);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const nlohmann::json k = nlohmann::json::parse(plain.output);
  EXPECT_FALSE(k.contains("margins"));
  EXPECT_TRUE(k.at("F_max_robust_N").is_null());
  EXPECT_TRUE(k.at("robust").is_null());
}

TEST(MarginsCli, RunWritesFmaxRobustAndTheCeilingPerSample) {
  test::TempDir dir;
  const std::string out = dir.file("m.h5");
  const test::CommandResult r = test::run_command(
      buckle() + " run " + paper() + " -o " + test::shell_quoted(out) +
      " --threads 1 --set evaluate.mode=eigen --set evaluate.passive=false --set evaluate.margins.sensitivity_peak=4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const test::CommandResult csv = test::run_command(
      buckle() + " export " + test::shell_quoted(out) + " --csv --columns F_max_eigen_N,F_max_robust_N,robust_ceiling_N", false);
  ASSERT_EQ(csv.exit_code, 0) << csv.output;
  const std::string row = csv.output.substr(csv.output.find('\n') + 1);
  double eigen = NAN, robust = NAN, ceiling = NAN;
  ASSERT_EQ(std::sscanf(row.c_str(), "%lf,%lf,%lf", &eigen, &robust, &ceiling), 3) << csv.output;
  EXPECT_LE(robust, eigen);
  EXPECT_GT(ceiling, eigen);
  const test::CommandResult check = test::run_command(buckle() + " check-results " + test::shell_quoted(out));
  EXPECT_EQ(check.exit_code, 0) << check.output;
}

TEST(MarginsCli, BadKeysAreExitTwoWithTheKeyNamed) {
  const struct {
    const char* set;
    const char* key;
  } cases[] = {
      {"evaluate.margins.sensitivity_peak=-1", "evaluate.margins.sensitivity_peak"},
      {"evaluate.margins.sensitivity_peak=0.5", "evaluate.margins.sensitivity_peak"},
      {"'evaluate.margins.zeta_higher=[0.0045, 0.001]'", "evaluate.margins.zeta_higher"},
      {"'evaluate.margins.zeta_higher=[0.001]'", "evaluate.margins.zeta_higher"},
      {"'evaluate.margins.gain=[1.2, 0.8]'", "evaluate.margins.gain"},
      {"'evaluate.margins.gain=[1.1, 1.2]'", "evaluate.margins.gain"},
  };
  for (const auto& c : cases) {
    const test::CommandResult r =
        test::run_command(buckle() + " stability " + paper() + " --set " + c.set);
    EXPECT_EQ(r.exit_code, 2) << c.set << ": " << r.output;
    EXPECT_NE(r.output.find(c.key), std::string::npos) << r.output;
  }
  // The optimizer's robust_margins objective needs [evaluate.margins].
  test::TempDir dir;
  const std::string study = dir.file("o.toml");
  {
    std::FILE* f = std::fopen(study.c_str(), "w");
    std::fputs("[optimize]\nobjective = \"robust_margins\"\nmax_evaluations = 2\n[[optimize.variable]]\n"
               "path = \"controller.q.q1_y\"\nlow = 1e11\nhigh = 1e13\n", f);
    std::fclose(f);
  }
  const test::CommandResult o = test::run_command(buckle() + " show " + test::shell_quoted(study));
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("optimize.objective"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("robust_margins needs [evaluate.margins]"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace buckle
