// `buckle design` through the binary: the JSON interface (engine/cli/cmd_design.cc,
// docs/ARCHITECTURE.md#interfaces-that-scripts-and-tests-rely-on)
// against the same design computed in-process, and bad controller input in study files: exit
// code 2 with a one-line message naming file:line:column, the key and the value (no crash, no
// internal error). The study files are written into a fresh temporary directory.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "engine/control/gain_schedule.h"
#include "engine/control/integral_lqr.h"
#include "engine/model/structural_model.h"
#include "tests/support/paths.h"
#include "tests/support/temp_dir.h"

namespace buckle {
namespace {

namespace fs = std::filesystem;
using test::TempDir;


test::CommandResult run_design(const std::string& args, bool merge_stderr = true) {
  return test::run_command(test::shell_quoted(test::buckle_binary()) + " design " + args, merge_stderr);
}

nlohmann::json design_json(const std::string& args) {
  const test::CommandResult r = run_design(args + " --json", false);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output);
}

std::set<std::string> keys_of(const nlohmann::json& j) {
  std::set<std::string> k;
  for (const auto& [key, value] : j.items()) k.insert(key);
  return k;
}

Eigen::MatrixXd matrix_of(const nlohmann::json& rows) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.at(0).size()));
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index j = 0; j < X.cols(); ++j) X(i, j) = rows.at(i).at(j).get<double>();
  return X;
}

// The same design in-process (the paper model, default controller).
const control::DesignPlant& paper_plant() {
  static const control::DesignPlant p = model::build_structural_model(model::BeamColumnParameters{});
  return p;
}

// ---- JSON interface ----------------------------------------------------------------------

// Keys pinned (to notice any change of the interface), values checked against the in-process
// design: JSON carries doubles with 17 significant digits, so the round trip is exact and the
// same deterministic computation gives the same bits; 1e-14 relative leaves room for nothing but
// printing. CARE residual < 1e-12 and every closed-loop pole in the left half plane, at every
// design load; poles sorted by real part.
TEST(DesignCli, JsonHasTheDocumentedKeysAndValues) {
  const nlohmann::json j = design_json("");
  EXPECT_EQ(keys_of(j), (std::set<std::string>{"kind", "F_cr_N", "F_cr_reduced_N", "modal_filter_condition",
                                               "state_order", "input_order", "schedule", "buckle_version",
                                               "schema"}));
  EXPECT_EQ(j["schema"], "buckle-design/1");
  EXPECT_EQ(j["kind"], "integral_lqr");
  EXPECT_NEAR(j["F_cr_N"].get<double>(), paper_plant().F_cr_N, 1e-14 * paper_plant().F_cr_N);
  // Regression pins (as in modal_model_test.cc and gain_schedule_test.cc): `buckle design --json`
  // at 7749719 prints F_cr_N = 3206.2122449494423 (pinned to the README's 3206.2 N),
  // F_cr_reduced_N = 3291.511428421697 and modal_filter_condition = 3.2150616449256146.
  EXPECT_NEAR(j["F_cr_N"].get<double>(), 3206.2, 0.05);
  EXPECT_NEAR(j["F_cr_reduced_N"].get<double>(), 3291.5114, 5e-4);
  EXPECT_NEAR(j["modal_filter_condition"].get<double>(), 3.2150616, 1e-6);
  EXPECT_EQ(j["state_order"],
            nlohmann::json({"q1_y", "q1_z", "q2_y", "q2_z", "q1_dot_y", "q1_dot_z", "q2_dot_y", "q2_dot_z",
                            "integral_q1_y", "integral_q1_z", "integral_q2_y", "integral_q2_z"}));
  EXPECT_EQ(j["input_order"], nlohmann::json({"F_y_A", "F_z_A", "F_y_B", "F_z_B"}));
  const control::ControllerParameters p;
  const nlohmann::json& s = j["schedule"];
  ASSERT_TRUE(s.is_array());
  ASSERT_EQ(s.size(), p.schedule.design_loads_N.size());
  for (size_t k = 0; k < s.size(); ++k) {
    const nlohmann::json& pt = s[k];
    SCOPED_TRACE("schedule[" + std::to_string(k) + "]");
    EXPECT_EQ(keys_of(pt), (std::set<std::string>{"load_N", "basis_load_N", "F_cr_reduced_N",
                                                  "care_relative_residual", "care_condition_estimate",
                                                  "modal_filter_condition", "K", "closed_loop_poles"}));
    const double F = p.schedule.design_loads_N[k];
    EXPECT_EQ(pt["load_N"].get<double>(), F);
    EXPECT_EQ(pt["basis_load_N"].get<double>(), 0.0);
    EXPECT_EQ(pt["F_cr_reduced_N"].get<double>(), j["F_cr_reduced_N"].get<double>());
    EXPECT_LT(pt["care_relative_residual"].get<double>(), 1e-12);
    EXPECT_GT(pt["care_condition_estimate"].get<double>(), 0.0);
    EXPECT_EQ(pt["modal_filter_condition"].get<double>(), j["modal_filter_condition"].get<double>());
    const Eigen::MatrixXd K = matrix_of(pt["K"]);
    ASSERT_EQ(K.rows(), 4);
    ASSERT_EQ(K.cols(), 12);
    const control::SchedulePoint mine = control::design_point(paper_plant(), p, F);
    for (int c = 0; c < 12; ++c) {
      const double scale = mine.design.K.col(c).cwiseAbs().maxCoeff();
      EXPECT_LE((K.col(c) - mine.design.K.col(c)).cwiseAbs().maxCoeff(), 1e-14 * scale) << "column " << c;
    }
    const nlohmann::json& poles = pt["closed_loop_poles"];
    ASSERT_EQ(poles.size(), 12u);
    double previous = -INFINITY;
    for (const auto& z : poles) {
      EXPECT_EQ(keys_of(z), (std::set<std::string>{"re", "im"}));
      const double re = z["re"].get<double>();
      EXPECT_LT(re, 0.0);
      EXPECT_GE(re, previous) << "sorted by real part";
      previous = re;
    }
  }
}

// --matrices adds the CARE data A, B, Q, R of every point (needs --json): exactly the matrices
// of augment() / state_weight_matrix() / input_weight_matrix() (exact JSON round trip).
TEST(DesignCli, MatricesFlagExportsTheCareData) {
  const nlohmann::json j = design_json("--matrices");
  const control::ControllerParameters p;
  const control::SchedulePoint first = control::design_point(paper_plant(), p, 0.0);
  for (const nlohmann::json& pt : j["schedule"]) {
    const double F = pt["load_N"].get<double>();
    SCOPED_TRACE("F = " + std::to_string(F));
    const std::set<std::string> k = keys_of(pt);
    for (const char* name : {"A", "B", "Q", "R"}) EXPECT_EQ(k.count(name), 1u) << name;
    const control::AugmentedSystem s = control::augment(first.reduced, F);  // unloaded basis
    EXPECT_TRUE(matrix_of(pt["A"]) == Eigen::MatrixXd(s.A));
    EXPECT_TRUE(matrix_of(pt["B"]) == Eigen::MatrixXd(s.B));
    EXPECT_TRUE(matrix_of(pt["Q"]) == Eigen::MatrixXd(control::state_weight_matrix(p.q)));
    EXPECT_TRUE(matrix_of(pt["R"]) == Eigen::MatrixXd(control::input_weight_matrix(p.r)));
  }
  const test::CommandResult r = run_design("--matrices");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--json"), std::string::npos) << r.output;
}

// kind = lqr: the 8-state design, K padded with zero integral columns, 8 closed-loop poles,
// --matrices exports the 8 x 8 problem.
TEST(DesignCli, LqrStudyGivesTheEightStateDesign) {
  const TempDir dir;
  const std::string f = dir.write("lqr.toml", "[controller]\nkind = \"lqr\"\n");
  const nlohmann::json j = design_json(test::shell_quoted(f) + " --matrices");
  EXPECT_EQ(j["kind"], "lqr");
  for (const nlohmann::json& pt : j["schedule"]) {
    const Eigen::MatrixXd K = matrix_of(pt["K"]);
    EXPECT_TRUE(K.rightCols(4).isZero(0.0));
    EXPECT_GT(K.leftCols(8).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(pt["closed_loop_poles"].size(), 8u);
    EXPECT_EQ(matrix_of(pt["A"]).rows(), 8);
    EXPECT_EQ(matrix_of(pt["B"]).rows(), 8);
    EXPECT_EQ(matrix_of(pt["Q"]).rows(), 8);
    EXPECT_LT(pt["care_relative_residual"].get<double>(), 1e-12);
  }
}

// The table: exit 0 and the headline numbers.
TEST(DesignCli, TableNamesTheHeadlineNumbers) {
  const test::CommandResult r = run_design("");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("F_cr,reduced 3291.5 N"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cond(C_0 Phi) = 3.215"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3500.0"), std::string::npos) << r.output;
}

// ---- bad input ---------------------------------------------------------------------------

struct BadInput {
  const char* name;
  const char* text;
  const char* where;   // "line:column" after the file name
  const char* key;     // full key path in the message ("key = value")
  const char* reason;  // fragment of the reason
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

class DesignCliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(DesignCliBadInput, ExitsTwoWithFileLineColumnAndKey) {
  const BadInput& c = GetParam();
  const TempDir dir;
  const std::string file = dir.write(std::string(c.name) + ".toml", c.text);
  const test::CommandResult r = run_design(test::shell_quoted(file));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  const std::string head = "buckle: error: " + file + ":" + c.where + ": ";
  EXPECT_EQ(r.output.rfind(head, 0), 0u) << "expected the message to start with '" << head << "':\n"
                                         << r.output;
  EXPECT_NE(r.output.find(std::string(c.key) + " = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(c.reason), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << "one line:\n" << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    StudyFiles, DesignCliBadInput,
    ::testing::Values(
        BadInput{"negative_q_weight", "[controller.q]\nq1_y = -1.0\n", "2:8", "controller.q.q1_y",
                 "must be >= 0"},
        BadInput{"negative_integral_weight", "[controller.q]\nintegral_q2_z = -1e14\n", "2:17",
                 "controller.q.integral_q2_z", "must be >= 0"},
        BadInput{"zero_r_weight", "[controller.r]\nr_2 = 0\n", "2:7", "controller.r.r_2", "must be > 0"},
        BadInput{"highpass_above_nyquist", "[controller]\nhighpass_cutoff_Hz = 6000.0\n", "2:22",
                 "controller.highpass_cutoff_Hz", "Nyquist"},
        BadInput{"highpass_above_nyquist_of_low_rate",
                 "[controller]\nsample_rate_Hz = 1000.0\nhighpass_cutoff_Hz = 500.0\n", "3:22",
                 "controller.highpass_cutoff_Hz", "Nyquist frequency sample_rate_Hz / 2 = 500 Hz"},
        BadInput{"lowpass_at_nyquist", "[controller]\ncommand_lowpass_Hz = 5000\n", "2:22",
                 "controller.command_lowpass_Hz", "Nyquist"},
        BadInput{"empty_schedule", "[controller.schedule]\ndesign_loads_N = []\n", "2:18",
                 "controller.schedule.design_loads_N", "at least one load"},
        BadInput{"decreasing_schedule", "[controller.schedule]\ndesign_loads_N = [0, 500, 400]\n", "2:18",
                 "controller.schedule.design_loads_N", "strictly increasing"},
        BadInput{"zero_switch_step", "[controller.schedule]\nswitch_step_N = 0\n", "2:17",
                 "controller.schedule.switch_step_N", "must be > 0"},
        BadInput{"cap_fraction_one", "[controller.modal_basis]\ncap_fraction = 1.0\n", "2:16",
                 "controller.modal_basis.cap_fraction", "(0, 1)"},
        BadInput{"negative_stack_limit", "[controller.actuator]\nstack_force_limit_N = -3\n", "2:23",
                 "controller.actuator.stack_force_limit_N", "must be >= 0"},
        BadInput{"unknown_controller_key", "[controller]\nsample_rate_hz = 1e4\n", "2:1",
                 "controller.sample_rate_hz", "did you mean 'sample_rate_Hz'"},
        BadInput{"unknown_nested_key", "[controller.q]\nq1 = 1e12\n", "2:1", "controller.q.q1",
                 "unknown key"},
        BadInput{"unknown_controller_table", "[controler]\nkind = \"lqr\"\n", "1:2", "controler",
                 "did you mean 'controller'"},
        BadInput{"wrong_rule", "[controller.schedule]\nrule = \"interp\"\n", "2:8",
                 "controller.schedule.rule", "must be one of: interpolate, nearest, below, recompute"},
        BadInput{"misspelt_rule", "[controller.schedule]\nrule = \"interpolat\"\n", "2:8",
                 "controller.schedule.rule", "did you mean 'interpolate'"},
        BadInput{"wrong_kind", "[controller]\nkind = \"integral\"\n", "2:8", "controller.kind",
                 "must be one of: none, lqr, integral_lqr"},
        BadInput{"wrong_basis_mode", "[controller.modal_basis]\nmode = \"sched\"\n", "2:8",
                 "controller.modal_basis.mode", "must be one of: unloaded, fixed, schedule"},
        BadInput{"string_for_weight", "[controller.q]\nq1_y = \"1e12\"\n", "2:8", "controller.q.q1_y",
                 "must be a number"},
        // Refused by the design, not by validate(): still bad input with its position.
        BadInput{"nothing_to_design", "[controller]\nkind = \"none\"\n", "2:8", "controller.kind",
                 "no controller to design"},
        BadInput{"basis_load_above_F_cr", "[controller.modal_basis]\nmode = \"fixed\"\nload_N = 4000.0\n",
                 "3:10", "controller.modal_basis.load_N", "below the design model's F_cr"}),
    [](const auto& info) { return std::string(info.param.name); });

// Gauges at the curvature nodes of mode 2 (gain_schedule_test.cc) make the modal filter
// singular: exit 2, the message names the file and both gauge keys.
TEST(DesignCli, SingularModalFilterIsBadInputNamingTheGauges) {
  const Eigen::MatrixXd Phi = control::compute_modal_basis(paper_plant(), 0.0).Phi;
  auto mode2_strain = [&](double x) {
    model::BeamColumnParameters b;
    b.gauge_1_position_m = x;
    b.gauge_2_position_m = 0.3;
    return (model::assemble_fe_model(b).C_0 * Phi)(0, control::modal_index(1, model::Plane::y));
  };
  const double xa = 0.040, xb = 0.0475;  // both in beam element 3 (37.5 .. 50 mm)
  const double ca = mode2_strain(xa), cb = mode2_strain(xb);
  const double x = xa - ca * (xb - xa) / (cb - ca);
  char text[200];
  std::snprintf(text, sizeof text, "[model]\ngauge_1_position_m = %.17g\ngauge_2_position_m = %.17g\n", x,
                0.4 - x);
  const TempDir dir;
  const std::string file = dir.write("singular.toml", text);
  const test::CommandResult r = run_design(test::shell_quoted(file));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output.rfind("buckle: error: " + file + ": controller design failed: ", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("gauge_1_position_m"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gauge_2_position_m"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace buckle
