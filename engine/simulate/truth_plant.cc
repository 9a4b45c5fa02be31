#include "engine/simulate/truth_plant.h"

namespace buckle::simulate {

TruthPlant build_truth_plant(std::shared_ptr<const model::StructuralModel> model, double step_s,
                             double f_a, double F_lo, double F_hi, double tolerance, bool with_family) {
  TruthPlant t;
  t.step_s = step_s;
  t.F_lo_N = F_lo;
  t.F_hi_N = F_hi;
  for (model::Plane p : {model::Plane::y, model::Plane::z})
    t.planes[static_cast<int>(p)] = build_planar_plant(*model, p, f_a);
  if (with_family) {
    t.families[0] = std::make_shared<DiscretePlantFamily>(t.planes[0], step_s, F_lo, F_hi, tolerance);
    t.families[1] = model->planes_identical
                        ? t.families[0]
                        : std::make_shared<DiscretePlantFamily>(t.planes[1], step_s, F_lo, F_hi, tolerance);
  }
  t.model = std::move(model);
  return t;
}

}  // namespace buckle::simulate
