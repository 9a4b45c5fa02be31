// `buckle simulate` through the binary: the JSON keys
// (docs/ARCHITECTURE.md#interfaces-that-scripts-and-tests-rely-on) and the README's table of
// what the demo prints (`buckle simulate studies/paper_baseline.toml`), to the digits it states.
// The physics behind the numbers is tested in tests/simulate and tests/model.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "engine/io/sample_outputs.h"
#include "tests/support/paths.h"

namespace buckle {
namespace {

TEST(SimulateCli, PaperBaselineGivesTheReadmeNumbers) {
  const test::CommandResult r = test::run_command(
      test::shell_quoted(test::buckle_binary()) + " simulate " +
          test::shell_quoted(test::source_dir() + "/studies/paper_baseline.toml") + " --json",
      false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  // The keys the CLI documents (docs/ARCHITECTURE.md), then every per-sample output of the
  // results file under its dataset name (io/sample_outputs.h), and nothing else.
  std::set<std::string> expected{"F_cr_N", "F_adm_passive_N", "passive_status", "F_max_N", "F_max_over_F_cr",
                                 "status", "steps", "wall_time_s", "buckle_version", "schema"};
  for (const io::OutputDeclaration& d : io::sample_output_list()) expected.insert(std::string(d.info.name));
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(j["passive_status"], "deflection_limit_reached");
  EXPECT_EQ(j["status"], "deflection_limit_reached");
  EXPECT_EQ(j["schema"], "buckle-simulate/2");  // version 2: the normal end is no longer "failed_deflection"
  const double F_cr = j["F_cr_N"].get<double>(), F_adm = j["F_adm_passive_N"].get<double>();
  const double F_max = j["F_max_N"].get<double>();
  // Regression pins of the README's table, to the digits it states: F_cr 3206.2 N, passive load
  // at 0.5 mm 2860.1 N = 0.892 F_cr, controlled ramp F_max 4006 N = 1.249 F_cr. This command at
  // 7749719 printed F_cr_N = 3206.2122449494423, F_adm_passive_N = 2860.096590664081, F_max_N =
  // 4006.145947352462, F_max_over_F_cr = 1.2494949308683816.
  EXPECT_NEAR(F_cr, 3206.2, 0.05);
  EXPECT_NEAR(F_adm, 2860.1, 0.05);
  EXPECT_NEAR(F_adm / F_cr, 0.892, 0.0005);
  EXPECT_NEAR(F_max, 4006.0, 0.5);
  EXPECT_NEAR(j["F_max_over_F_cr"].get<double>(), 1.249, 0.0005);
  // And to 1e-9 relative of that run (the current code gives the same bits): the controller's
  // law may not change its arithmetic unnoticed.
  EXPECT_NEAR(F_max, 4006.145947352462, 1e-9 * 4006.15);
  // The comparison with the paper the README makes: F_cr (3206 N) and the passive load (2858 N)
  // reproduce to 0.1 %; the controlled F_max is above the paper's 3360 N = 1.05 F_cr.
  EXPECT_NEAR(F_cr, 3206.0, 0.001 * 3206.0);
  EXPECT_NEAR(F_adm, 2858.0, 0.001 * 2858.0);
  EXPECT_GE(F_max, 1.05 * F_cr);
}

}  // namespace
}  // namespace buckle
