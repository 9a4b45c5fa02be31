// buckle design [STUDY] [--json [--matrices]]: the controller design on the study's design model.
//
// JSON (study::design_json, evaluation/command_reports.h; SI units, unit in the key name;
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
#include <cstdio>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/cli/study_arguments.h"
#include "engine/control/controller_kinds.h"
#include "engine/evaluation/command_reports.h"
#include "engine/evaluation/evaluate.h"
#include "engine/study/study_parser.h"

namespace buckle::cli {
namespace {

struct DesignOptions {
  StudyArguments study;
  bool json = false;
  bool matrices = false;
};

int run_design(const DesignOptions& o) {
  const study::StudyDefinition s =
      load_study(o.study);
  return study::with_study_positions(s, [&] {
    const study::EvaluationInput in = study::evaluation_input(s);
    const auto schedule = study::design_schedule(s, in);
    const control::SchedulePoint& first = schedule->points().front();
    if (o.json) {
      print_json(study::design_json(in, *schedule, o.matrices));
      return int{kSuccess};
    }
    std::printf("buckle design: %s (%s)\n", s.study.name.c_str(), s.file.c_str());
    std::printf("  controller %s; design model F_cr %.1f N\n",
                std::string(control::kind_name(in.controller.kind)).c_str(),
                schedule->plant().F_cr_N);
    std::printf("  reduced model (basis F_b = %.0f N): F_cr,reduced %.1f N; modal filter cond(C_0 Phi) = %.4g\n",
                first.reduced.basis_load_N, first.reduced.F_cr_reduced_N, first.modal_filter_condition);
    if (first.lqg) {
      const control::LqgPlaneReport& r0 = first.lqg->planes[0];
      std::printf("  integral LQG: %d modes per plane, %d design-model states (+1 integrator) per plane\n", r0.modes,
                  r0.model_states);
      std::printf("  %8s %8s %5s %10s %10s %10s %10s %10s %13s\n", "F [N]", "F_b [N]", "plane", "LQR res.",
                  "rho(LQR)", "KF res.", "rho(KF)", "rho(loop)", "K x_i->F_A");
      for (const control::SchedulePoint& p : schedule->points())
        for (int plane = 0; plane < 2; ++plane) {
          const control::LqgPlaneReport& r = p.lqg->planes[plane];
          std::printf("  %8.1f %8.1f %5s %10.2e %10.6f %10.2e %10.6f %10.6f %13.4g\n", p.load_N,
                      p.reduced.basis_load_N, plane == 0 ? "y" : "z", r.lqr.relative_residual, r.lqr.spectral_radius,
                      r.kalman.relative_residual, r.kalman.spectral_radius, r.loop_spectral_radius,
                      r.K(0, r.model_states));
        }
      std::printf("  (DARE residuals and spectral radii of the LQR, the Kalman filter and the design model closed\n"
                  "   by the law; --json for the gains, --json --matrices for the design model)\n");
      return int{kSuccess};
    }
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
