#pragma once
// The numbers `buckle model` reports for a truth model, in one struct so that the CLI (JSON /
// table) and the results file (/nominal) report the same thing
// (docs/ARCHITECTURE.md#interfaces-that-scripts-and-tests-rely-on).

#include <vector>

#include "engine/model/damping.h"
#include "engine/model/fe_model.h"

namespace buckle::model {

struct ModeEntry {
  double frequency_Hz = 0;
  double damping_ratio = 0;  // of the damping model in use
  Plane plane = Plane::y;
  int plane_mode = 0;        // 1-based mode number within its plane
};

struct ModelSummary {
  int nodes = 0;
  int dofs = 0;
  double F_cr_N = 0;
  std::vector<double> buckling_loads_N;  // lowest 3, planes merged
  std::vector<ModeEntry> modes;          // lowest 6, planes merged, ascending
  DampingModel damping_model = DampingModel::modal;
  RayleighCheck rayleigh;                // the Rayleigh fit examined on plane y
  double F_adm_static_N = 0;
  bool F_adm_reached = true;
  double admissible_deflection_m = 0;
};

// Throws InvalidParameter (model.damping.model) if the study asks for a Rayleigh model that
// gives negative damping without allow_negative.
ModelSummary summarize_model(const FeModel& model, const ImperfectionParameters& imperfection,
                             int buckling_count = 3, int mode_count = 6);

}  // namespace buckle::model
