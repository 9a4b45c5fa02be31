// buckle simulate [STUDY] [--json] [-o FILE.h5]: one passive and one controlled ramp simulation.

#include <chrono>
#include <cstdio>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/study/evaluate.h"

namespace buckle::cli {
namespace {

struct SimulateOptions {
  std::string study_path;
  bool json = false;
  std::string output;
};

int run_simulate(const SimulateOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const study::StudyDefinition s =
      o.study_path.empty() ? study::default_study() : study::parse_study_file(o.study_path);
  return study::with_study_positions(s, [&] {
    const study::EvaluationInput in = study::evaluation_input(s);
    const simulate::TruthPlant truth = study::build_truth(in);
    const study::RampOutcome r = study::run_ramps(in, truth, {});
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const simulate::RampResult& main = r.controlled ? *r.controlled : *r.passive;
    nlohmann::json j;
    j["F_cr_N"] = r.F_cr_N;
    j["F_adm_passive_N"] = r.passive ? number_or_null(r.passive->F_max_N) : nlohmann::json();
    j["passive_status"] = r.passive ? simulate::to_string(r.passive->status) : "not_run";
    j["F_max_N"] = main.F_max_N;
    j["F_max_over_F_cr"] = main.F_max_N / r.F_cr_N;
    j["status"] = simulate::to_string(main.status);
    j["steps"] = main.steps;
    j["wall_time_s"] = wall;
    if (o.json) {
      print_json(j);
    } else {
      std::printf("buckle simulate: %s\n", s.study.name.c_str());
      std::printf("  F_cr (truth model)        %8.1f N            paper 3206 N\n", r.F_cr_N);
      if (r.passive)
        std::printf("  passive F at %.2f mm      %8.1f N = %.3f F_cr  paper 2858 N = 0.89 F_cr  (%s)\n",
                    in.truth.admissible_deflection_m * 1e3, r.passive->F_max_N, r.passive->F_max_N / r.F_cr_N,
                    simulate::to_string(r.passive->status));
      if (r.controlled)
        std::printf("  controlled F_max          %8.1f N = %.3f F_cr  paper 3360 N = 1.05 F_cr  (%s)\n",
                    r.controlled->F_max_N, r.controlled->F_max_N / r.F_cr_N,
                    simulate::to_string(r.controlled->status));
      std::printf("  %lld samples, %.3f s\n", main.steps, wall);
    }
    return int{kSuccess};
  });
}

}  // namespace

Handler add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "One passive and one controlled ramp simulation of the study's truth model.\n"
      "Example: buckle simulate studies/paper_baseline.toml --json");
  cmd->add_option("STUDY", o->study_path, "study file (TOML)")->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "print JSON instead of a table");
  cmd->add_option("-o,--output", o->output, "write the traces to an HDF5 file");
  return [o] { return run_simulate(*o); };
}

}  // namespace buckle::cli
