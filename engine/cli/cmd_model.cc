// buckle model [STUDY] [--json]: summary of the study's nominal truth model.

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "engine/cli/cli_common.h"
#include "engine/cli/commands.h"
#include "engine/model/model_summary.h"
#include "engine/study/study_definition.h"

namespace buckle::cli {
namespace {

struct ModelOptions {
  std::string study_path;
  bool json = false;
};

nlohmann::json summary_json(const model::ModelSummary& s) {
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
  j["F_cr_reduced_N"] = nullptr;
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

void print_table(const study::StudyDefinition& study, const model::ModelSummary& s) {
  std::printf("buckle model: %s (%s)\n", study.study.name.c_str(), study.file.c_str());
  std::printf("  nodes, DOFs              %d, %d\n", s.nodes, s.dofs);
  std::printf("  F_cr                     %.1f N          (paper: 3206 N)\n", s.F_cr_N);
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
      o.study_path.empty() ? study::default_study() : study::parse_study_file(o.study_path);
  const model::FeModel fe = model::assemble_fe_model(study.model);
  const model::ModelSummary s = model::summarize_model(fe, study.imperfection);
  if (o.json)
    print_json(summary_json(s));
  else
    print_table(study, s);
  return kSuccess;
}

}  // namespace

Handler add_model_command(CLI::App& app) {
  auto o = std::make_shared<ModelOptions>();
  CLI::App* cmd = app.add_subcommand(
      "model",
      "Model summary of the study's nominal truth model: F_cr, buckling loads, natural\n"
      "frequencies, damping check, F_adm,static (paper defaults without a study file).\n"
      "Example: buckle model studies/paper_baseline.toml --json");
  cmd->add_option("STUDY", o->study_path, "study file (TOML)")->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "print JSON (keys of DESIGN.md §3) instead of a table");
  return [o] { return run_model(*o); };
}

}  // namespace buckle::cli
