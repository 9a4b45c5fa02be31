// buckle model [STUDY] [--json]: summary of the study's nominal truth model.

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/cli/study_arguments.h"
#include "engine/control/controller_kinds.h"
#include "engine/model/invalid_parameter.h"
#include "engine/control/gain_schedule.h"
#include "engine/control/modal_model.h"
#include "engine/model/model_summary.h"
#include "engine/model/structural_model.h"
#include "engine/study/study_definition.h"
#include "engine/study/study_parser.h"

namespace buckle::cli {
namespace {

struct ModelOptions {
  StudyArguments study;
  bool json = false;
};

// F_cr of the controller's reduced model (control/modal_model.h) for the study's modal basis,
// at the basis of the highest design load (where it matters: the gains beyond F_cr). Null for
// a passive study.
nlohmann::json reduced_critical_load(const study::StudyDefinition& study) {
  if (!control::has_controller(study.controller)) return nullptr;
  const model::StructuralModel design = model::build_structural_model(study.model);
  const double F_top = study.controller.schedule.design_loads_N.back();
  const double F_b = control::basis_load_for(study.controller.modal_basis, F_top, design.F_cr_N);
  return control::reduce(design, control::compute_modal_basis(design, F_b)).F_cr_reduced_N;
}

nlohmann::json summary_json(const model::ModelSummary& s, const nlohmann::json& F_cr_reduced) {
  nlohmann::json freqs = nlohmann::json::array(), ratios = nlohmann::json::array();
  for (const auto& m : s.modes) {
    freqs.push_back(m.frequency_Hz);
    ratios.push_back(m.damping_ratio);
  }
  const double zero = s.rayleigh.zero_crossing_rad_per_s;
  nlohmann::json j;
  j["nodes"] = s.nodes;
  j["dofs"] = s.dofs;
  j["F_cr_N"] = s.F_cr_N;
  j["buckling_loads_N"] = s.buckling_loads_N;
  j["natural_frequencies_Hz"] = freqs;
  j["F_cr_reduced_N"] = F_cr_reduced;
  j["damping"] = {
      {"model", s.damping_model == model::DampingModel::modal ? "modal" : "rayleigh"},
      {"rayleigh_alpha_per_s", s.rayleigh.fit.alpha_per_s},
      {"rayleigh_beta_s", s.rayleigh.fit.beta_s},
      {"modal_damping_ratios", ratios},
      {"rayleigh_negative_modes", s.rayleigh.negative_modes},
      {"rayleigh_zero_crossing_Hz", number_or_null(zero > 0 ? zero / (2 * std::numbers::pi) : NAN)},
  };
  j["F_adm_static_N"] = s.F_adm_static_N;
  j["admissible_deflection_m"] = s.admissible_deflection_m;
  return j;
}

void print_table(const study::StudyDefinition& study, const model::ModelSummary& s,
                 const nlohmann::json& F_cr_reduced) {
  std::printf("buckle model: %s (%s)\n", study.study.name.c_str(), study.file.c_str());
  std::printf("  nodes, DOFs              %d, %d\n", s.nodes, s.dofs);
  std::printf("  F_cr                     %.1f N          (paper: 3206 N)\n", s.F_cr_N);
  if (!F_cr_reduced.is_null())
    std::printf("  F_cr of reduced model    %.1f N          (controller's 2-mode model, basis: %s)\n",
                F_cr_reduced.get<double>(),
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
  // A refusal found only while analysing the model (e.g. a Rayleigh fit with negative modal
  // damping, model.damping.model) is still bad input: reported where the file sets the key.
  return study::with_study_positions(study, [&] {
    const model::ModelSummary s = model::summarize_model(model::assemble_fe_model(study.model), study.imperfection);
    const nlohmann::json F_cr_reduced = reduced_critical_load(study);
    if (o.json)
      print_json(summary_json(s, F_cr_reduced));
    else
      print_table(study, s, F_cr_reduced);
    return int{kSuccess};
  });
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
