// buckle model [STUDY] [--json]: summary of the study's nominal truth model.

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/cli/study_arguments.h"
#include "engine/control/modal_model.h"
#include "engine/evaluation/command_reports.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"

namespace buckle::cli {
namespace {

struct ModelOptions {
  StudyArguments study;
  bool json = false;
};

void print_table(const study::StudyDefinition& study, const study::ModelReport& report) {
  const model::ModelSummary& s = report.summary;
  std::printf("buckle model: %s (%s)\n", study.study.name.c_str(), study.file.c_str());
  std::printf("  nodes, DOFs              %d, %d\n", s.nodes, s.dofs);
  std::printf("  F_cr                     %.1f N          (paper: 3206 N)\n", s.F_cr_N);
  if (std::isfinite(report.F_cr_reduced_N))
    std::printf("  F_cr of reduced model    %.1f N          (controller's 2-mode model, basis: %s)\n",
                report.F_cr_reduced_N,
                study.controller.modal_basis.mode == control::BasisMode::unloaded ? "unloaded" : "loaded");
  std::printf("  buckling loads           ");
  for (size_t k = 0; k < s.buckling_loads_N.size(); ++k)
    std::printf("%s%.1f", k ? ", " : "", s.buckling_loads_N[k]);
  std::printf(" N\n  natural frequencies      ");
  for (size_t k = 0; k < s.modes.size(); ++k) std::printf("%s%.1f", k ? ", " : "", s.modes[k].frequency_Hz);
  std::printf(" Hz\n  damping ratios (%s)    ",
              s.damping_model == model::DampingModel::modal ? "modal" : "Rayleigh");
  for (size_t k = 0; k < s.modes.size(); ++k) std::printf("%s%.4f", k ? ", " : "", s.modes[k].damping_ratio);
  std::printf("\n  check: %s\n", s.rayleigh.describe().c_str());
  std::printf("  F_adm,static (%.2f mm)   %.1f N = %.3f F_cr   (paper, slow ramp: 2858 N)\n",
              s.admissible_deflection_m * 1e3, s.F_adm_static_N, s.F_adm_static_N / s.F_cr_N);
}

int run_model(const ModelOptions& o) {
  const study::StudyDefinition study =
      load_study(o.study);
  const study::ModelReport report = study::model_report(study);
  if (o.json)
    print_json(study::model_json(report));
  else
    print_table(study, report);
  return int{kSuccess};
}

}  // namespace

Handler add_model_command(CLI::App& app) {
  auto o = std::make_shared<ModelOptions>();
  CLI::App* cmd = app.add_subcommand(
      "model",
      "Model summary of the study's nominal truth model: F_cr, buckling loads, natural\n"
      "frequencies, damping check, F_adm,static (paper defaults without a study file).\n"
      "Example: buckle model studies/paper_baseline.toml --json");
  add_study_arguments(cmd, o->study, false, "study file (TOML)");
  cmd->add_flag("--json", o->json, "print JSON instead of a table");
  return [o] { return run_model(*o); };
}

}  // namespace buckle::cli
