// Tests of `buckle stability` (engine/cli/cmd_stability.cc) through the binary: the JSON keys
// (docs/ARCHITECTURE.md#interfaces-that-scripts-and-tests-rely-on), that --threads (the scan's
// spectra in parallel) changes no number, and the README's F_max_eigen.
// The numbers themselves are tested in tests/simulate/stability_test.cc.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/paths.h"

namespace buckle {
namespace {

nlohmann::json stability_json(const std::string& args) {
  const test::CommandResult r = test::run_command(
      test::shell_quoted(test::buckle_binary()) + " stability " +
          test::shell_quoted(test::source_dir() + "/studies/paper_baseline.toml") + " --json " + args,
      false);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output);
}

TEST(StabilityCli, ThreadsChangeNoNumber) {
  const nlohmann::json one = stability_json("--threads 1"), two = stability_json("--threads 2");
  for (const char* key : {"F_cr_N", "F_max_eigen_N", "F_max_eigen_over_F_cr", "status", "evaluations"})
    EXPECT_EQ(one.at(key), two.at(key)) << key;
  for (const char* key : {"load_N", "frequency_Hz", "growth_rate_per_s", "structural_mode", "kind"})
    EXPECT_EQ(one.at("unstable_mode").at(key), two.at("unstable_mode").at(key)) << key;
  EXPECT_EQ(one.at("status"), "found");
  // A regression pin of the README's 3710 N = 1.157 F_cr, controlled mode 1 at 19 Hz (the
  // default design), to the digits stated: `buckle stability studies/paper_baseline.toml --json`
  // at 7749719 printed F_max_eigen_N = 3709.8409970656976, F_max_eigen_over_F_cr =
  // 1.157079043319603, frequency_Hz = 19.28086279629687.
  EXPECT_NEAR(one.at("F_max_eigen_N").get<double>(), 3710.0, 0.5);
  EXPECT_NEAR(one.at("F_max_eigen_over_F_cr").get<double>(), 1.157, 0.0005);
  EXPECT_EQ(one.at("unstable_mode").at("kind"), "controlled mode 1");
  EXPECT_NEAR(one.at("unstable_mode").at("frequency_Hz").get<double>(), 19.0, 0.5);
  // And to 1e-9 relative of that run: the controller's law and the loop matrix may reassociate
  // their products (assembled from the composed law, the loop matrix gives
  // 3709.8409970657767 N, 2e-14 relative), not change the analysis.
  EXPECT_NEAR(one.at("F_max_eigen_N").get<double>(), 3709.8409970656976, 1e-9 * 3709.84);
}

// --no-timing drops wall_time_s, so that two runs' JSON is the same text (stability and
// simulate here; run and optimize share the flag and print_json).
TEST(StabilityCli, NoTimingGivesOutputsThatDiff) {
  const auto text = [](const std::string& command) {
    const test::CommandResult r = test::run_command(
        test::shell_quoted(test::buckle_binary()) + " " + command + " " +
            test::shell_quoted(test::source_dir() + "/studies/paper_baseline.toml") + " --json --no-timing",
        false);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r.output;
  };
  for (const char* command : {"stability", "simulate"}) {
    const std::string a = text(command), b = text(command);
    EXPECT_EQ(a, b) << command;
    EXPECT_EQ(a.find("wall_time_s"), std::string::npos) << command << ":\n" << a;
    EXPECT_FALSE(nlohmann::json::parse(a).empty()) << command;
  }
  EXPECT_TRUE(stability_json("").contains("wall_time_s"));  // without the flag: timed
}

TEST(StabilityCli, ZeroThreadsIsBadInput) {
  const test::CommandResult r = test::run_command(
      test::shell_quoted(test::buckle_binary()) + " stability --threads 0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--threads"), std::string::npos) << r.output;
}

// The realistic-loop keys refuse impossible values with the key named and exit code 2; the
// continuous-time analysis refuses a computation delay (it has no finite-dimensional form).
TEST(StabilityCli, ImpossibleLoopHardwareIsBadInputNamingTheKey) {
  const std::string study = test::shell_quoted(test::source_dir() + "/studies/paper_baseline.toml");
  const struct {
    const char* set;
    const char* key;
  } cases[] = {
      {"controller.computation_delay_samples=-1", "controller.computation_delay_samples"},
      // 5 N at 1000 N/s is 5 ms = 50 samples: a delay of 60 samples outlasts a switch step.
      {"controller.computation_delay_samples=60", "switching interval"},
      {"controller.sensor.anti_aliasing_order=9", "controller.sensor.anti_aliasing_order"},
      {"controller.sensor.anti_aliasing_order=2", "controller.sensor.anti_aliasing_cutoff_Hz"},
      {"controller.sensor.strain_noise_std=-1e-6", "controller.sensor.strain_noise_std"},
      {"controller.sensor.adc_bits=40", "controller.sensor.adc_bits"},
      {"controller.actuator.stroke_limit_m=-1", "controller.actuator.stroke_limit_m"},
  };
  for (const auto& c : cases) {
    const test::CommandResult r = test::run_command(
        test::shell_quoted(test::buckle_binary()) + " stability " + study + " --set " + c.set);
    EXPECT_EQ(r.exit_code, 2) << c.set << ": " << r.output;
    EXPECT_NE(r.output.find(c.key), std::string::npos) << c.set << ": " << r.output;
  }
  const test::CommandResult r = test::run_command(test::shell_quoted(test::buckle_binary()) + " stability " + study +
                                                      " --continuous --set controller.computation_delay_samples=1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("computation_delay_samples"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace buckle

namespace buckle {
namespace {

// studies/lqg_delay.toml (integral LQG, one-sample delay, zeta_higher 0.2 %): the realistic
// loop holds the beam at least to 1.5 F_cr, and the paper's default controller in the same
// loop does not reach F_cr (README, "A controller for the realistic loop").
TEST(StabilityCli, LqgDelayStudyHoldsBeyondOnePointFiveFcr) {
  const std::string study = test::shell_quoted(test::source_dir() + "/studies/lqg_delay.toml");
  const test::CommandResult r =
      test::run_command(test::shell_quoted(test::buckle_binary()) + " stability " + study + " --json", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j.at("status"), "found");
  EXPECT_GE(j.at("F_max_eigen_over_F_cr").get<double>(), 1.5);
  const test::CommandResult paper = test::run_command(
      test::shell_quoted(test::buckle_binary()) + " stability " + study +
          " --json --set controller.kind=integral_lqr --set load.end_N=5000",
      false);
  ASSERT_EQ(paper.exit_code, 0) << paper.output;
  EXPECT_LT(nlohmann::json::parse(paper.output).at("F_max_eigen_over_F_cr").get<double>(), 1.0);
}

// studies/beyond_paper.toml: the same design with gauge noise, a 16-bit ADC and stack force
// and stroke limits: the frozen-load boundary and the ramp (which sees the noise and the limits)
// both hold the beam beyond 1.5 F_cr, and the stacks stay within their limits.
TEST(StabilityCli, BeyondPaperStudyHoldsTheNoisyLimitedLoopBeyondOnePointFiveFcr) {
  const std::string study = test::shell_quoted(test::source_dir() + "/studies/beyond_paper.toml");
  const test::CommandResult eigen = test::run_command(
      test::shell_quoted(test::buckle_binary()) + " stability " + study + " --json --no-margins", false);
  ASSERT_EQ(eigen.exit_code, 0) << eigen.output;
  EXPECT_GE(nlohmann::json::parse(eigen.output).at("F_max_eigen_over_F_cr").get<double>(), 1.5);
  const test::CommandResult ramp = test::run_command(
      test::shell_quoted(test::buckle_binary()) + " simulate " + study + " --json --no-timing", false);
  ASSERT_EQ(ramp.exit_code, 0) << ramp.output;
  const nlohmann::json j = nlohmann::json::parse(ramp.output);
  const nlohmann::json& o = j.contains("outputs") ? j.at("outputs") : j;
  EXPECT_EQ(o.at("ramp_outcome"), "deflection_limit_reached");
  EXPECT_GE(o.at("F_max_N").get<double>(), 1.5 * o.at("F_cr_N").get<double>());
  EXPECT_LE(o.at("peak_stack_force_N").get<double>(), 500.0);
  EXPECT_LE(o.at("peak_stroke_m").get<double>(), 3e-5);
}

}  // namespace
}  // namespace buckle
