// buckle design [STUDY] [--json [--matrices]]: the controller design on the study's design model.
//
// JSON (SI units, unit in the key name;
// docs/ARCHITECTURE.md#interfaces-that-scripts-and-tests-rely-on):
//   kind                    "lqr" | "integral_lqr"
//   F_cr_N                  critical load of the design FE model (eq. 25)
//   F_cr_reduced_N          critical load of the reduced model of the first design point
//   modal_filter_condition  2-norm condition number of C_0 Phi of the first design point
//   state_order, input_order  names of the 12 states of eq. (17) and the 4 inputs of eq. (4)
//   schedule[]              per design load (controller.schedule.design_loads_N):
//     load_N, basis_load_N, F_cr_reduced_N, care_relative_residual, care_condition_estimate,
//     modal_filter_condition, K [4 x 12] (u = -K x, eq. 22-23, rows input_order, columns
//     state_order; kind = lqr: integral columns zero), closed_loop_poles (eig(A - B K) of the
//     reduced model, [{re, im}], sorted by real then imaginary part)
//   with --matrices, per schedule point also the matrices the CARE (eq. 24) was solved with:
//     A, B, Q, R. For integral_lqr A [12 x 12] and B [12 x 4] of eq. (19), Q [12 x 12], R [4 x 4];
//     for lqr the 8-state design of eq. (14): A [8 x 8], B [8 x 4], Q [8 x 8], R [4 x 4].
//     (tests/control/octave/paper_gains_reference.sh solves them independently.)
// Matrices are arrays of rows. Exit 2 for bad input, including a design that cannot be made
// (controller.kind = "none", a basis load at or above F_cr, a singular modal filter, a CARE
// failure): the message says why.

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/cli/study_arguments.h"
#include "engine/control/controller_kinds.h"
#include "engine/control/integral_lqr.h"
#include "engine/model/invalid_parameter.h"
#include "engine/evaluation/evaluate.h"
#include "engine/study/study_file_error.h"
#include "engine/study/study_parser.h"

namespace buckle::cli {
namespace {

struct DesignOptions {
  StudyArguments study;
  bool json = false;
  bool matrices = false;
};

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(number_or_null(m(i, j)));
    rows.push_back(row);
  }
  return rows;
}

std::vector<std::complex<double>> sorted_poles(const Eigen::VectorXcd& poles) {
  std::vector<std::complex<double>> v(poles.data(), poles.data() + poles.size());
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return v;
}

// The CARE data of one design point, exactly as design_lqr() (integral_lqr.cc) forms them.
void add_matrices(nlohmann::json& point, const control::SchedulePoint& p,
                  const control::ControllerParameters& c) {
  const control::AugmentedSystem s = control::augment(p.reduced, p.load_N);
  const control::Matrix12 Q = control::state_weight_matrix(c.q);
  const int n = static_cast<int>(p.design.care.K.cols());  // 8 (lqr) or 12 (integral_lqr)
  point["A"] = matrix_json(s.A.topLeftCorner(n, n));
  point["B"] = matrix_json(s.B.topRows(n));
  point["Q"] = matrix_json(Q.topLeftCorner(n, n));
  point["R"] = matrix_json(control::input_weight_matrix(c.r));
}

// The schedule, with every reason it cannot be designed reported as bad input of the study
// (file, and line:column where the key is set in the file).
std::shared_ptr<control::GainSchedule> design_schedule(const study::StudyDefinition& s,
                                                       const study::EvaluationInput& in) {
  try {
    if (!control::has_controller(in.controller))
      throw InvalidParameter("controller.kind", "\"none\"", "there is no controller to design");
    return study::build_schedule(in);
  } catch (const InvalidParameter& e) {
    throw study::StudyFileError(s.file, s.position_of_path(e.field()), e.field(), e.value(),
                                e.reason());
  } catch (const control::DesignFailure& e) {
    throw study::StudyFileError(s.file, {}, "", "", std::string("controller design failed: ") + e.what());
  }
}

int run_design(const DesignOptions& o) {
  const study::StudyDefinition s =
      load_study(o.study);
  return study::with_study_positions(s, [&] {
    const study::EvaluationInput in = study::evaluation_input(s);
    const auto schedule = design_schedule(s, in);
    nlohmann::json points = nlohmann::json::array();
    for (const control::SchedulePoint& p : schedule->points()) {
      nlohmann::json poles = nlohmann::json::array();
      for (const auto& z : sorted_poles(p.design.care.closed_loop_poles))
        poles.push_back({{"re", z.real()}, {"im", z.imag()}});
      nlohmann::json point = {{"load_N", p.load_N},
                              {"basis_load_N", p.reduced.basis_load_N},
                              {"F_cr_reduced_N", number_or_null(p.reduced.F_cr_reduced_N)},
                              {"care_relative_residual", number_or_null(p.design.care.relative_residual)},
                              {"care_condition_estimate", number_or_null(p.design.care.condition_estimate)},
                              {"modal_filter_condition", number_or_null(p.modal_filter_condition)},
                              {"K", matrix_json(p.design.K)},
                              {"closed_loop_poles", poles}};
      if (o.matrices) add_matrices(point, p, in.controller);
      points.push_back(std::move(point));
    }
    const control::SchedulePoint& first = schedule->points().front();
    if (o.json) {
      nlohmann::json j;
      j["kind"] = control::kind_name(in.controller.kind);
      j["F_cr_N"] = schedule->plant().F_cr_N;
      j["F_cr_reduced_N"] = number_or_null(first.reduced.F_cr_reduced_N);
      j["modal_filter_condition"] = number_or_null(first.modal_filter_condition);
      j["state_order"] = {"q1_y",     "q1_z",     "q2_y",          "q2_z",          "q1_dot_y",      "q1_dot_z",
                          "q2_dot_y", "q2_dot_z", "integral_q1_y", "integral_q1_z", "integral_q2_y", "integral_q2_z"};
      j["input_order"] = {"F_y_A", "F_z_A", "F_y_B", "F_z_B"};
      j["schedule"] = points;
      print_json(j);
      return int{kSuccess};
    }
    std::printf("buckle design: %s (%s)\n", s.study.name.c_str(), s.file.c_str());
    std::printf("  controller %s; design model F_cr %.1f N\n",
                std::string(control::kind_name(in.controller.kind)).c_str(),
                schedule->plant().F_cr_N);
    std::printf("  reduced model (basis F_b = %.0f N): F_cr,reduced %.1f N; modal filter cond(C_0 Phi) = %.4g\n",
                first.reduced.basis_load_N, first.reduced.F_cr_reduced_N, first.modal_filter_condition);
    std::printf("  %8s %8s %10s %10s %13s %13s %13s\n", "F [N]", "F_b [N]", "F_cr,red", "CARE res.",
                "max Re(pole)", "K q1y->F_yA", "K iq1y->F_yA");
    for (const control::SchedulePoint& p : schedule->points()) {
      double max_re = -INFINITY;
      for (const auto& z : p.design.care.closed_loop_poles) max_re = std::max(max_re, z.real());
      std::printf("  %8.1f %8.1f %10.1f %10.2e %13.4g %13.4g %13.4g\n", p.load_N, p.reduced.basis_load_N,
                  p.reduced.F_cr_reduced_N, p.design.care.relative_residual, max_re, p.design.K(0, 0),
                  p.design.K(0, 8));
    }
    std::printf("  (closed-loop poles of the reduced model [1/s]; gains in N per modal unit; --json for all)\n");
    return int{kSuccess};
  });
}

}  // namespace

Handler add_design_command(CLI::App& app) {
  auto o = std::make_shared<DesignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design",
      "Controller design on the study's design model: gains at every design load, CARE\n"
      "residuals, closed-loop poles of the reduced model, F_cr_reduced, cond(C_0 Phi).\n"
      "Example: buckle design studies/paper_baseline.toml --json");
  add_study_arguments(cmd, o->study, false, "study file (TOML)");
  CLI::Option* json = cmd->add_flag("--json", o->json, "print JSON instead of a table");
  cmd->add_flag("--matrices", o->matrices,
                "with --json: add the CARE data A, B, Q, R of every design point")
      ->needs(json);
  return [o] { return run_design(*o); };
}

}  // namespace buckle::cli
