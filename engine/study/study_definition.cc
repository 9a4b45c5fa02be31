#include "engine/study/study_definition.h"

#include "engine/control/controller_parameters.h"
#include "engine/model/invalid_parameter.h"

namespace buckle::study {

SourcePosition StudyDefinition::position_of_path(const std::string& path) const {
  std::string p = path;
  while (!p.empty()) {
    if (auto it = positions.find(p); it != positions.end()) return it->second;
    const auto dot = p.rfind('.');
    if (dot == std::string::npos) break;
    p.resize(dot);
  }
  return {};
}

StudyFileError StudyDefinition::located(const InvalidParameter& e) const {
  return StudyFileError(file, position_of_path(e.field()), e.field(), e.value(), e.reason());
}

void StudyDefinition::validate_fields() const {
  model.validate();
  imperfection.validate();
  load.validate();
  controller.validate();
  simulation.validate();
  evaluate.validate();
  // The command computed at one switch step must reach the stacks before the next switch: a
  // delay longer than the schedule's switching interval (switch_step_N / ramp rate) would act
  // with a law two switches old.
  const double delay_s = controller.computation_delay_samples / controller.sample_rate_Hz;
  const double interval_s = controller.schedule.switch_step_N / load.ramp_rate_N_per_s;
  if (controller.kind != control::ControllerKind::none && delay_s > interval_s)
    throw InvalidParameter("controller.computation_delay_samples", format_value(controller.computation_delay_samples),
                           "is longer than the schedule's switching interval switch_step_N / ramp_rate_N_per_s = " +
                               format_value(interval_s * controller.sample_rate_Hz) + " samples");
  if (!evaluate.margins.zeta_higher.empty() && model.damping.model != model::DampingModel::modal)
    throw InvalidParameter("evaluate.margins.zeta_higher", "[...]", "needs model.damping.model = \"modal\" (zeta_higher is a modal damping ratio)");
}

void StudyDefinition::validate() const {
  try {
    validate_fields();
  } catch (const InvalidParameter& e) {
    throw located(e);
  }
}

StudyDefinition default_study() {
  StudyDefinition s;
  s.study.name = "paper_defaults";
  s.validate();
  return s;
}

}  // namespace buckle::study
