#include "engine/evaluation/nominal.h"

#include "engine/control/controller_kinds.h"
#include "engine/model/model_summary.h"
#include "engine/evaluation/evaluate.h"

namespace buckle::study {

io::NominalInfo nominal_info(const StudyDefinition& study) {
  return with_study_positions(study, [&] {
    io::NominalInfo n;
    const model::ModelSummary s = model::summarize_model(model::assemble_fe_model(study.model), study.imperfection);
    n.F_cr_N = s.F_cr_N;
    n.F_adm_static_N = s.F_adm_static_N;
    n.admissible_deflection_m = s.admissible_deflection_m;
    n.buckling_loads_N = s.buckling_loads_N;
    for (const auto& m : s.modes) {
      n.natural_frequencies_Hz.push_back(m.frequency_Hz);
      n.damping_ratios.push_back(m.damping_ratio);
    }
    if (control::has_controller(study.controller)) {
      const auto schedule = build_schedule(evaluation_input(study));
      n.F_cr_reduced_N = schedule->points().back().reduced.F_cr_reduced_N;
      for (const control::SchedulePoint& p : schedule->points()) {
        n.gain_schedule.design_loads_N.push_back(p.load_N);
        n.gain_schedule.basis_load_N.push_back(p.reduced.basis_load_N);
        std::array<double, 48> K{};
        if (p.lqg) {
          // integral_lqg has no 4 x 12 modal gain and no CARE: NaN (its report is buckle design's).
          K.fill(io::kNotEvaluated);
          n.gain_schedule.K.push_back(K);
          n.gain_schedule.care_relative_residual.push_back(io::kNotEvaluated);
          continue;
        }
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 12; ++j) K[i * 12 + j] = p.design.K(i, j);
        n.gain_schedule.K.push_back(K);
        n.gain_schedule.care_relative_residual.push_back(p.design.care.relative_residual);
      }
    }
    return n;
  });
}

}  // namespace buckle::study
