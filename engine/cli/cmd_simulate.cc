// buckle simulate [STUDY] [--json] [-o FILE.h5] [--force]: one passive and one controlled ramp
// simulation of the study's nominal truth model (no sweep), optionally with its traces written
// as a results file of kind "single".

#include <chrono>
#include <cstdio>
#include <string>

#include "buckle_version.h"
#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/cli/study_arguments.h"
#include "engine/control/controller_kinds.h"
#include "engine/evaluation/command_reports.h"
#include "engine/runner/batch_runner.h"
#include "engine/study/study_parser.h"

namespace buckle::cli {
namespace {

struct SimulateOptions {
  StudyArguments study;
  bool json = false;
  bool no_timing = false;
  bool force = false;
  std::string output;
};

int run_simulate(const SimulateOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  // One nominal sample, ramps only (the stability boundary is `buckle stability`).
  const study::StudyDefinition s = study::simulation_study(load_study(o.study), !o.output.empty());
  return study::with_study_positions(s, [&] {
    const study::SampleOutcome r = study::simulate_nominal(s, !o.output.empty());
    if (!o.output.empty()) {
      study::RunOptions ro;
      ro.output = o.output;
      ro.force = o.force;
      ro.buckle_version = BUCKLE_VERSION;
      ro.git_commit = BUCKLE_GIT_COMMIT;
      study::write_single_result(s, r, ro);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool controlled = control::has_controller(s.controller);
    if (o.json) {
      print_json(study::simulate_json(r), !o.no_timing);
      return int{kSuccess};
    }
    std::printf("buckle simulate: %s\n", s.study.name.c_str());
    std::printf("  F_cr (truth model)        %8.1f N                 paper 3206 N\n", r.F_cr_N);
    std::printf("  passive F at %.2f mm      %8.1f N = %.3f F_cr     paper 2858 N = 0.89 F_cr  (%s)\n",
                s.model.admissible_deflection_m * 1e3, r.F_adm_passive_N, r.F_adm_passive_N / r.F_cr_N,
                r.passive_outcome.c_str());
    if (controlled)
      std::printf("  controlled F_max          %8.1f N = %.3f F_cr     paper 3360 N = 1.05 F_cr  (%s)\n", r.F_max_N,
                  r.F_max_N / r.F_cr_N, r.ramp_outcome.c_str());
    std::printf("  %lld samples of the %s ramp, %.2f s%s%s\n", r.ramp_steps, controlled ? "controlled" : "passive",
                wall, o.output.empty() ? "" : ", traces in ", o.output.c_str());
    return int{kSuccess};
  });
}

}  // namespace

Handler add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "One passive and one controlled ramp simulation of the study's truth model (sweeps are\n"
      "ignored: that is `buckle run`). JSON keys: the per-sample outputs of a results file's\n"
      "/samples (F_cr_N, F_adm_passive_N, F_max_N, F_max_over_F_cr, ramp_outcome, wall_time_s,\n"
      "...; null: not evaluated), passive_status, status (= ramp_outcome) and steps.\n"
      "Example: buckle simulate studies/paper_baseline.toml --json -o results/baseline_traces.h5");
  add_study_arguments(cmd, o->study, false, "study file (TOML)");
  cmd->add_flag("--json", o->json, "print JSON instead of a table");
  cmd->add_flag("--no-timing", o->no_timing, kNoTimingHelp);
  cmd->add_option("-o,--output", o->output, "write the row and both traces as a results file (HDF5)")->check(non_empty_path());
  cmd->add_flag("--force", o->force, "overwrite an existing results file");
  return [o] { return run_simulate(*o); };
}

}  // namespace buckle::cli
