#include "engine/evaluation/evaluate.h"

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
  return simulate::build_truth_plant(model, step, truth_lift(in, use), simulate::loop_hardware(in.controller, in.simulation), in.load.start_N,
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
  s.actuator = in.controller.actuator;
  s.sensor = in.controller.sensor;
  return s;
}

}  // namespace buckle::study
