// buckle design [STUDY] [--json]: the controller design on the study's design model.

#include <cstdio>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/model/invalid_parameter.h"
#include "engine/study/evaluate.h"

namespace buckle::cli {
namespace {

struct DesignOptions {
  std::string study_path;
  bool json = false;
};

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

int run_design(const DesignOptions& o) {
  const study::StudyDefinition s =
      o.study_path.empty() ? study::default_study() : study::parse_study_file(o.study_path);
  const study::EvaluationInput in = study::evaluation_input(s);
  if (in.controller.kind == control::ControllerKind::none)
    throw InvalidParameter("controller.kind", "\"none\"", "there is no controller to design");
  const auto schedule = study::build_schedule(in);
  nlohmann::json points = nlohmann::json::array();
  for (const control::SchedulePoint& p : schedule->points()) {
    nlohmann::json poles = nlohmann::json::array();
    for (const auto& z : p.design.care.closed_loop_poles) poles.push_back({{"re", z.real()}, {"im", z.imag()}});
    points.push_back({{"load_N", p.load_N},
                      {"basis_load_N", p.reduced.basis_load_N},
                      {"F_cr_reduced_N", p.reduced.F_cr_reduced_N},
                      {"care_relative_residual", p.design.care.relative_residual},
                      {"care_condition_estimate", p.design.care.condition_estimate},
                      {"modal_filter_condition", p.modal_filter_condition},
                      {"K", matrix_json(p.design.K)},
                      {"closed_loop_poles", poles}});
  }
  const control::SchedulePoint& first = schedule->points().front();
  nlohmann::json j;
  j["kind"] = in.controller.kind == control::ControllerKind::lqr ? "lqr" : "integral_lqr";
  j["F_cr_N"] = schedule->plant().F_cr_N;
  j["F_cr_reduced_N"] = first.reduced.F_cr_reduced_N;
  j["modal_filter_condition"] = first.modal_filter_condition;
  j["state_order"] = {"q1_y", "q1_z", "q2_y", "q2_z", "q1_dot_y", "q1_dot_z", "q2_dot_y", "q2_dot_z",
                      "integral_q1_y", "integral_q1_z", "integral_q2_y", "integral_q2_z"};
  j["input_order"] = {"F_y_A", "F_z_A", "F_y_B", "F_z_B"};
  j["schedule"] = points;
  if (o.json) {
    print_json(j);
    return kSuccess;
  }
  std::printf("buckle design: %s\n", s.study.name.c_str());
  std::printf("  design model F_cr %.1f N; reduced model (basis F_b = %.0f N) F_cr,reduced %.1f N\n",
              schedule->plant().F_cr_N, first.reduced.basis_load_N, first.reduced.F_cr_reduced_N);
  std::printf("  modal filter: cond(C_0 Phi) = %.3g\n", first.modal_filter_condition);
  std::printf("  %8s %10s %12s %12s %14s %14s\n", "F [N]", "F_b [N]", "F_cr,red", "residual", "max Re(pole)", "K(q1y->F_yA)");
  for (const control::SchedulePoint& p : schedule->points()) {
    double max_re = -INFINITY;
    for (const auto& z : p.design.care.closed_loop_poles) max_re = std::max(max_re, z.real());
    std::printf("  %8.1f %10.1f %12.1f %12.2e %14.4g %14.4g\n", p.load_N, p.reduced.basis_load_N,
                p.reduced.F_cr_reduced_N, p.design.care.relative_residual, max_re, p.design.K(0, 0));
  }
  return kSuccess;
}

}  // namespace

Handler add_design_command(CLI::App& app) {
  auto o = std::make_shared<DesignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design",
      "Controller design on the study's design model: gains at every design load, CARE\n"
      "residuals, closed-loop poles of the reduced model, F_cr_reduced, cond(C_0 Phi).\n"
      "Example: buckle design studies/paper_baseline.toml --json");
  cmd->add_option("STUDY", o->study_path, "study file (TOML)")->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "print JSON instead of a table");
  return [o] { return run_design(*o); };
}

}  // namespace buckle::cli
