// `buckle model` through the binary: the JSON interface
// (docs/ARCHITECTURE.md#interfaces-that-scripts-and-tests-rely-on) and bad input. Every
// bad study file must exit with code 2 and a one-line message naming file:line:column, the key
// and the value; none may crash (signal / exit >= 128) or report an internal error (exit 3).
// The bad study files are written into a fresh temporary directory by the test.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <unistd.h>

#include "engine/model/buckling.h"
#include "engine/model/fe_model.h"
#include "tests/support/paths.h"
#include "tests/support/temp_dir.h"

namespace buckle {
namespace {

namespace fs = std::filesystem;
using test::TempDir;


test::CommandResult run_model(const std::string& args) {
  return test::run_command(test::shell_quoted(test::buckle_binary()) + " model " + args);
}

// ---- JSON interface ----------------------------------------------------------------------

TEST(ModelCli, JsonHasExactlyTheDocumentedKeys) {
  const test::CommandResult r = test::run_command(test::shell_quoted(test::buckle_binary()) + " model --json", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  const std::set<std::string> expected = {"nodes",          "dofs",           "F_cr_N",
                                          "buckling_loads_N", "natural_frequencies_Hz", "F_cr_reduced_N",
                                          "damping",        "F_adm_static_N", "admissible_deflection_m",
                                          "buckle_version", "schema"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(j["schema"], "buckle-model/1");  // every JSON object names the program and its layout
  EXPECT_EQ(j["nodes"], 35);
  EXPECT_EQ(j["dofs"], 140);
  ASSERT_TRUE(j["buckling_loads_N"].is_array());
  EXPECT_EQ(j["buckling_loads_N"].size(), 3u);
  ASSERT_TRUE(j["natural_frequencies_Hz"].is_array());
  EXPECT_EQ(j["natural_frequencies_Hz"].size(), 6u);
  EXPECT_TRUE(j["F_cr_reduced_N"].is_null() || j["F_cr_reduced_N"].is_number());
  // damping: the six documented keys (the model, the Rayleigh fit, the lowest modal ratios, and
  // the Rayleigh check's negative-mode count and zero crossing), pinned here to notice any change
  // of the interface.
  const nlohmann::json& d = j["damping"];
  ASSERT_TRUE(d.is_object());
  std::set<std::string> dkeys;
  for (const auto& [k, v] : d.items()) dkeys.insert(k);
  EXPECT_EQ(dkeys, (std::set<std::string>{"model", "rayleigh_alpha_per_s", "rayleigh_beta_s", "modal_damping_ratios",
                                          "rayleigh_negative_modes", "rayleigh_zero_crossing_Hz"}));
  EXPECT_EQ(d["model"], "modal");
  EXPECT_EQ(d["modal_damping_ratios"].size(), 6u);
  EXPECT_LT(d["rayleigh_beta_s"].get<double>(), 0.0);
  // Values: the same computation in-process (deterministic; JSON prints 17 significant digits,
  // so the round trip is exact up to the last bit): 1e-14 relative.
  const model::FeModel fe = model::assemble_fe_model(model::BeamColumnParameters{});
  const double F_cr = model::critical_load_N(fe);
  EXPECT_NEAR(j["F_cr_N"].get<double>(), F_cr, 1e-14 * F_cr);
  EXPECT_NEAR(j["F_cr_N"].get<double>(), 3206.0, 0.5);  // paper, 4 digits
  EXPECT_NEAR(j["F_adm_static_N"].get<double>(), 2858.0, 0.001 * 2858.0);  // paper, the README's 0.1 %
  EXPECT_EQ(j["admissible_deflection_m"].get<double>(), 0.5e-3);
}

TEST(ModelCli, StudyFileChangesTheModel) {
  const TempDir dir;
  const std::string f = dir.write("n67.toml", "[model]\nnodes = 67\n");
  const test::CommandResult r = test::run_command(test::shell_quoted(test::buckle_binary()) + " model " + test::shell_quoted(f) + " --json", false);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["nodes"], 67);
  EXPECT_EQ(j["dofs"], 268);
  // h^4 convergence (buckling_test): N = 67 is 1.2e-6 relative below N = 35. A regression pin:
  // F_cr_N = 3206.208409704355 from `buckle model n67.toml --json` (this file) at 7749719.
  EXPECT_NEAR(j["F_cr_N"].get<double>(), 3206.2084, 1e-3);
  // An empty study file is valid and gives the paper defaults (the positive control for the
  // bad-input cases below).
  const std::string empty = dir.write("empty.toml", "# nothing\n");
  const test::CommandResult e = run_model(test::shell_quoted(empty));
  EXPECT_EQ(e.exit_code, 0) << e.output;
  EXPECT_NE(e.output.find("F_cr"), std::string::npos) << e.output;
}

// ---- bad input ---------------------------------------------------------------------------

struct BadInput {
  const char* name;
  const char* text;
  const char* where;   // "line:column" expected after the file name
  const char* key;     // full key path in the message
  const char* reason;  // fragment of the reason
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

class ModelCliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(ModelCliBadInput, ExitsTwoWithFileLineColumnAndKey) {
  const BadInput& c = GetParam();
  const TempDir dir;
  const std::string file = dir.write(std::string(c.name) + ".toml", c.text);
  // Address space capped at 2 GB: an absurd node count that reached the allocation would make
  // buckle die with bad_alloc (exit 3) instead of being refused up front (the paper model needs < 100 MB).
  const test::CommandResult r =
      test::run_command("ulimit -v 2000000; " + test::shell_quoted(test::buckle_binary()) + " model " + test::shell_quoted(file));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_GE(r.exit_code, 0) << "killed by a signal";
  EXPECT_LT(r.exit_code, 128) << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  const std::string head = "buckle: error: " + file + ":" + c.where + ": ";
  EXPECT_EQ(r.output.rfind(head, 0), 0u) << "expected the message to start with '" << head << "':\n" << r.output;
  if (*c.key) {
    EXPECT_NE(r.output.find(std::string(c.key) + " = "), std::string::npos) << r.output;
  }
  EXPECT_NE(r.output.find(c.reason), std::string::npos) << r.output;
  // One line, no CHOLMOD or other library chatter.
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    StudyFiles, ModelCliBadInput,
    ::testing::Values(
        BadInput{"too_few_nodes", "[model]\nnodes = 5\n", "2:9", "model.nodes", "between 7 and 4001"},
        BadInput{"negative_nodes", "[model]\nnodes = -35\n", "2:9", "model.nodes", "between 7 and 4001"},
        BadInput{"too_many_nodes", "[model]\nnodes = 4003\n", "2:9", "model.nodes", "between 7 and 4001"},
        BadInput{"absurd_nodes", "[model]\nnodes = 2000000000\n", "2:9", "model.nodes", "between 7 and 4001"},
        BadInput{"nodes_beyond_int", "[model]\nnodes = 3000000000\n", "2:9", "model.nodes", "integer range"},
        BadInput{"even_nodes", "[model]\nnodes = 36\n", "2:9", "model.nodes", "must be odd"},
        BadInput{"zero_length", "[model]\nbeam_length_m = 0.0\n", "2:17", "model.beam_length_m", "must be > 0"},
        BadInput{"negative_length", "[model]\nextension_length_m = -7.5e-3\n", "2:22", "model.extension_length_m",
                 "must be > 0"},
        BadInput{"negative_radius", "[model]\nbeam_radius_m = -4e-3\n", "2:17", "model.beam_radius_m", "must be > 0"},
        BadInput{"zero_density", "[model]\nbeam_density_kg_per_m3 = 0\n", "2:26", "model.beam_density_kg_per_m3",
                 "must be > 0"},
        BadInput{"zero_modulus", "[model]\nextension_youngs_modulus_Pa = 0.0\n", "2:31",
                 "model.extension_youngs_modulus_Pa", "must be > 0"},
        BadInput{"negative_stiffness", "[model.support_A]\nk_l_y = -1.0\n", "2:9", "model.support_A.k_l_y",
                 "must be >= 0"},
        BadInput{"negative_rotational_stiffness", "[model.support_B]\nk_r_z = -192.4\n", "2:9",
                 "model.support_B.k_r_z", "must be >= 0"},
        BadInput{"free_structure",
                 "[model.support_A]\nk_l_y = 0\nk_p_y = 0\n[model.support_B]\nk_l_y = 0\nk_p_y = 0\n", "2:9",
                 "model.support_A.k_l_y", "free to translate"},
        BadInput{"inf_length", "[model]\nbeam_length_m = inf\n", "2:17", "model.beam_length_m", "must be finite"},
        BadInput{"nan_modulus", "[model]\nbeam_youngs_modulus_Pa = nan\n", "2:26", "model.beam_youngs_modulus_Pa",
                 "must be finite"},
        BadInput{"minus_inf_stiffness", "[model.support_B]\nk_p_z = -inf\n", "2:9", "model.support_B.k_p_z",
                 "must be finite"},
        BadInput{"gauge_outside", "[model]\ngauge_1_position_m = 0.5\n", "2:22", "model.gauge_1_position_m",
                 "must lie on the beam"},
        BadInput{"gauge_at_support", "[model]\ngauge_2_position_m = 0.0\n", "2:22", "model.gauge_2_position_m",
                 "must lie on the beam"},
        BadInput{"gauges_equal", "[model]\ngauge_1_position_m = 0.2\ngauge_2_position_m = 0.2\n", "3:22",
                 "model.gauge_2_position_m", "must differ"},
        BadInput{"zeta_out_of_range", "[model.damping]\nzeta_1 = 1.5\n", "2:10", "model.damping.zeta_1", "[0, 1)"},
        BadInput{"admissible_zero", "[model]\nadmissible_deflection_m = 0\n", "2:27", "model.admissible_deflection_m",
                 "must be > 0"},
        BadInput{"negative_imperfection", "[imperfection]\nforce_N = -2.0\n", "2:11", "imperfection.force_N",
                 "must be >= 0"},
        BadInput{"rayleigh_refused", "[model.damping]\nmodel = \"rayleigh\"\n", "2:9", "model.damping.model",
                 "negative damping"},
        BadInput{"unknown_key", "[model]\nbeam_lenght_m = 0.4\n", "2:1", "model.beam_lenght_m",
                 "did you mean 'beam_length_m'"},
        BadInput{"unknown_nested_key", "[model.support_A]\nk_r = 192.4\n", "2:1", "model.support_A.k_r", "unknown key"},
        BadInput{"unknown_table", "[modle]\nnodes = 35\n", "1:2", "modle", "did you mean 'model'"},
        BadInput{"string_for_integer", "[model]\nnodes = \"35\"\n", "2:9", "model.nodes", "must be an integer"},
        BadInput{"float_for_integer", "[model]\nnodes = 35.5\n", "2:9", "model.nodes", "must be an integer"},
        BadInput{"string_for_number", "[model]\nbeam_length_m = \"0.4\"\n", "2:17", "model.beam_length_m",
                 "must be a number"},
        BadInput{"integer_for_flag", "[model.damping]\nallow_negative = 1\n", "2:18", "model.damping.allow_negative",
                 "must be true or false"},
        BadInput{"unknown_choice", "[model.damping]\nmodel = \"rayleig\"\n", "2:9", "model.damping.model",
                 "did you mean 'rayleigh'"},
        BadInput{"value_for_table", "model = 35\n", "1:9", "model", "must be a table"},
        BadInput{"syntax_error", "[model]\nnodes = = 35\n", "2:9", "", "TOML syntax error"},
        BadInput{"duplicate_key", "[model]\nnodes = 35\nnodes = 37\n", "3:9", "", "cannot redefine existing integer 'nodes'"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(ModelCli, NonExistentFileAndBadArgumentsExitTwo) {
  const test::CommandResult missing = run_model("/nonexistent/dir/study.toml");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent/dir/study.toml"), std::string::npos) << missing.output;
  EXPECT_EQ(missing.output.find("internal error"), std::string::npos) << missing.output;
  const test::CommandResult option = run_model("--jsn");
  EXPECT_EQ(option.exit_code, 2) << option.output;
  EXPECT_NE(option.output.find("--jsn"), std::string::npos) << option.output;
}

// A misspelt command is named, with the commands there are (CLI11 alone says "A subcommand
// is required").
TEST(Cli, UnknownCommandIsNamed) {
  const test::CommandResult r = test::run_command(test::shell_quoted(test::buckle_binary()) + " modle --json");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown command 'modle'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("model, simulate, design, stability, run, optimize, check-results, merge"), std::string::npos)
      << r.output;
  const test::CommandResult none = test::run_command(test::shell_quoted(test::buckle_binary()));
  EXPECT_EQ(none.exit_code, 2) << none.output;
}

// Under --json an error is also one JSON object on stdout, with the exit code it has: an
// unknown command, an argument CLI11 refuses, a missing study file, a bad key in a study file.
TEST(Cli, ErrorsUnderJsonAreJsonOnStdout) {
  const test::TempDir dir;
  const std::string bad = dir.write("bad.toml", "[model]\nnodes = 8\n");
  for (const std::string& args : {std::string("modle --json"), std::string("model --jsn --json"),
                                  std::string("model /nonexistent/study.toml --json"),
                                  "stability " + test::shell_quoted(bad) + " --json"}) {
    const test::CommandResult r = test::run_command(test::shell_quoted(test::buckle_binary()) + " " + args + " 2>/dev/null", false);
    EXPECT_EQ(r.exit_code, 2) << args;
    const nlohmann::json j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j.at("schema"), "buckle-error/1") << args;
    EXPECT_TRUE(j.contains("buckle_version")) << args;
    EXPECT_EQ(j.at("error").at("exit_code"), 2) << args;
    EXPECT_EQ(j.at("error").at("message").get<std::string>().rfind("buckle: error: ", 0), 0u) << args;
  }
}

}  // namespace
}  // namespace buckle
