#include "engine/study/evaluate.h"

#include "engine/control/controller_kinds.h"
#include <optional>
#include <vector>

namespace buckle::study {

EvaluationInput evaluation_input(const StudyDefinition& s) {
  return {s.model, s.model, s.imperfection, s.load, s.controller, s.simulation};
}

int truth_lift(const EvaluationInput& in, TruthUse use) {
  if (use == TruthUse::frozen_load) return 1;
  return simulate::lift_for(in.simulation.load_segment_N, in.load.ramp_rate_N_per_s, 1.0 / in.controller.sample_rate_Hz);
}

simulate::TruthPlant build_truth(const EvaluationInput& in, TruthUse use) {
  auto model = std::make_shared<const model::StructuralModel>(model::build_structural_model(in.truth));
  const double step = 1.0 / in.controller.sample_rate_Hz;
  return simulate::build_truth_plant(model, step, truth_lift(in, use), in.controller.actuator.bandwidth_Hz, in.load.start_N,
                                     in.load.end_N, in.simulation.family_tolerance,
                                     in.simulation.integrator == simulate::Integrator::exact);
}

std::shared_ptr<control::GainSchedule> build_schedule(const EvaluationInput& in) {
  auto design = std::make_shared<const model::StructuralModel>(model::build_structural_model(in.design));
  return std::make_shared<control::GainSchedule>(design, in.controller);
}

simulate::RampSetup ramp_setup(const EvaluationInput& in) {
  simulate::RampSetup s;
  s.ramp = in.load;
  s.imperfection = in.imperfection;
  s.admissible_deflection_m = in.truth.admissible_deflection_m;
  s.sample_period_s = 1.0 / in.controller.sample_rate_Hz;
  s.simulation = in.simulation;
  return s;
}

RampOutcome run_ramps(const EvaluationInput& in, const simulate::TruthPlant& truth,
                      const RampOptions& options) {
  RampOutcome out;
  out.F_cr_N = truth.model->F_cr_N;
  const simulate::RampSetup setup = ramp_setup(in);
  const bool controlled = options.controlled && control::has_controller(in.controller);
  std::optional<control::SampledController> controller;
  std::vector<simulate::RampVariant> variants;
  if (options.passive) variants.push_back({nullptr, options.passive_trace});
  if (controlled) {
    controller.emplace(in.controller, build_schedule(in));
    variants.push_back({&*controller, options.controlled_trace});
  }
  // One pass over the load for both (closed_loop.h): each result is what it would be alone.
  const std::vector<simulate::RampResult> results = simulate::simulate_ramps(truth, variants, setup);
  if (options.passive) out.passive = results.front();
  if (controlled) out.controlled = results.back();
  return out;
}

}  // namespace buckle::study
