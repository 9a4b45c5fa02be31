#include "engine/model/model_summary.h"

#include <algorithm>
#include <numbers>

#include "engine/model/buckling.h"
#include "engine/model/invalid_parameter.h"
#include "engine/model/modal_analysis.h"

namespace buckle::model {

ModelSummary summarize_model(const FeModel& fe, const ImperfectionParameters& imp,
                             int buckling_count, int mode_count) {
  ModelSummary s;
  s.nodes = fe.nodes;
  s.dofs = fe.dofs;
  const Eigen::VectorXd loads = buckling_loads_N(fe, buckling_count);
  s.buckling_loads_N.assign(loads.data(), loads.data() + loads.size());
  s.F_cr_N = loads(0);
  const DampingParameters& damping = fe.parameters.damping;
  s.damping_model = damping.model;
  for (Plane p : {Plane::y, Plane::z}) {
    const PlaneModel plane = extract_plane(fe, p);
    const RayleighCheck check = check_rayleigh(plane, damping);
    if (p == Plane::y) s.rayleigh = check;
    if (damping.model == DampingModel::rayleigh && check.negative_modes > 0 && !damping.allow_negative)
      damping_matrix(plane, damping);  // throws the refusal with its explanation
    const PlaneModes modes = plane_modes(plane, mode_count);
    const Eigen::VectorXd z = damping_ratios(damping, check.fit, modes.omega_rad_per_s);
    for (int j = 0; j < mode_count; ++j)
      s.modes.push_back({modes.omega_rad_per_s(j) / (2 * std::numbers::pi), z(j), p, j + 1});
  }
  std::stable_sort(s.modes.begin(), s.modes.end(),
                   [](const ModeEntry& a, const ModeEntry& b) { return a.frequency_Hz < b.frequency_Hz; });
  s.modes.resize(mode_count);
  const AdmissibleLoad adm = admissible_static_load(fe, imp);
  s.F_adm_static_N = adm.F_N;
  s.F_adm_reached = adm.reached;
  s.admissible_deflection_m = fe.parameters.admissible_deflection_m;
  return s;
}

}  // namespace buckle::model
