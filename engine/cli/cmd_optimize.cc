// buckle optimize STUDY [-o FILE.h5] [--resume] [--threads N] [--force] [--quiet] [--json]: tune the
// controller weights (or any design key of [optimize]) for the largest F_max with NLopt.

#include <cstdio>
#include <string>

#include "buckle_version.h"
#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/cli/study_arguments.h"
#include "engine/parallel/mpi_session.h"
#include "engine/optimize/optimizer.h"
#include "engine/study/study_parser.h"

namespace buckle::cli {
namespace {

struct OptimizeCommandOptions {
  StudyArguments study;
  bool json = false;
  bool no_timing = false;
  study::OptimizeOptions run;
};

int run(OptimizeCommandOptions& o) {
  o.run.buckle_version = BUCKLE_VERSION;
  o.run.git_commit = BUCKLE_GIT_COMMIT;
  const study::StudyDefinition s = load_study(o.study);
  return study::with_study_positions(s, [&] {
    const study::OptimizeReport r = study::run_optimization(s, o.run);
    if (parallel::rank() != 0) return int{kSuccess};  // MPI: rank 0 reports (main agrees the code)
    const study::EvaluationRecord& best = r.history[r.best];
    const bool robust = s.optimize.robust != study::RobustMeasure::none;
    nlohmann::json j;
    j["output"] = r.output;
    j["best_study"] = r.best_study;
    j["evaluations"] = r.history.size();
    j["evaluations_from_file"] = r.evaluations_from_file;
    j["restarted_with"] = r.restarted_with.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.restarted_with);
    j["result"] = r.nlopt_result;
    j["stop_reason"] = r.stop_reason;
    j["start_objective_N"] = r.start_objective;
    j["best_objective_N"] = best.objective;
    j["confirmed"] = r.confirmed;
    j["F_max_confirmed_N"] = number_or_null(r.F_max_confirmed_N);
    j["start_F_max_ramp_N"] = number_or_null(r.start_F_max_ramp_N);
    nlohmann::json vars = nlohmann::json::object();
    for (size_t k = 0; k < s.optimize.variables.size(); ++k) vars[s.optimize.variables[k].path] = best.variables[k];
    j["best_variables"] = vars;
    if (robust) {
      j["fresh_start_N"] = number_or_null(r.fresh_start);
      j["fresh_best_N"] = number_or_null(r.fresh_best);
    }
    j["interrupted"] = r.interrupted;
    j["wall_time_s"] = r.wall_time_s;
    if (o.json) {
      print_json(j, !o.no_timing);
    } else {
      std::printf("buckle optimize: %s (%s, %zu evaluations): %s\n", s.study.name.c_str(), s.optimize.algorithm.c_str(),
                  r.history.size(), r.stop_reason.c_str());
      if (o.run.resume)
        std::printf("  resumed        %lld evaluations from the file%s\n", r.evaluations_from_file,
                    r.restarted_with.empty() ? "; the search had ended"
                                             : ("; " + r.restarted_with + " restarted at the best of them").c_str());
      std::printf("  objective      start %.1f N  ->  best %.1f N\n", r.start_objective, best.objective);
      if (r.confirmed) {
        std::printf("  ramp F_max     start %.1f N  ->  best %.1f N (confirming ramp, nominal truth model)\n",
                    r.start_F_max_ramp_N, r.F_max_confirmed_N);
        if (robust)
          std::printf("  fresh samples  start %.1f N  ->  best %.1f N (the objective's statistic on new samples)\n",
                      r.fresh_start, r.fresh_best);
      } else {
        std::printf("  not confirmed  (interrupted; `buckle optimize %s -o %s --resume` continues)\n",
                    study_arguments_text(o.study).c_str(), r.output.c_str());
      }
      for (size_t k = 0; k < s.optimize.variables.size(); ++k)
        std::printf("  %-34s %.6g (start %.6g)\n", s.optimize.variables[k].path.c_str(), best.variables[k],
                    s.optimize.variables[k].start);
      std::printf("  results %s, best design %s, %.1f s\n", r.output.c_str(), r.best_study.c_str(), r.wall_time_s);
    }
    return r.interrupted ? int{kInterrupted} : int{kSuccess};
  });
}

}  // namespace

Handler add_optimize_command(CLI::App& app) {
  auto o = std::make_shared<OptimizeCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "optimize",
      "Tune design parameters ([optimize] table: variables, bounds, NLopt algorithm, nominal or\n"
      "robust objective) for the largest F_max. Writes /optimization to the results file (every\n"
      "evaluation as it is made) and the best design as <results stem>_best.toml (the study file\n"
      "with the tuned values replaced). Ctrl-C stops after the evaluation in progress and writes\n"
      "the best design unconfirmed (exit 130); a second Ctrl-C stops at once, the file keeps every\n"
      "finished evaluation. --resume continues in the same file: the evaluations there are kept\n"
      "and count towards max_evaluations; NLopt's state cannot be restored, so the local method\n"
      "restarts from the best design so far (a global method's local_algorithm does); a search\n"
      "that had ended is only confirmed.\n"
      "Example: buckle optimize studies/optimize_q.toml -o results/optimize_q.h5\n"
      "         buckle optimize studies/optimize_q.toml -o results/optimize_q.h5 --resume");
  add_study_arguments(cmd, o->study, true, "study file (TOML) with an [optimize] table");
  cmd->add_option("-o,--output", o->run.output, "results file (default results/<study name>_optimize.h5)")->check(non_empty_path());
  cmd->add_option("--threads", o->run.threads,
                  "threads for the inner samples of a robust objective, or for the stability scan of a "
                  "nominal eigen objective (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--resume", o->run.resume,
                "continue an interrupted optimization in its results file (the same study text; refused "
                "otherwise)");
  cmd->add_flag("--force", o->run.force, "overwrite an existing results file");
  cmd->add_flag("--quiet", o->run.quiet, "no progress line");
  cmd->add_flag("--json", o->json, "print the outcome as JSON");
  cmd->add_flag("--no-timing", o->no_timing, kNoTimingHelp);
  return [o] { return run(*o); };
}

}  // namespace buckle::cli
