#include "engine/simulate/truth_plant.h"

#include <algorithm>
#include <cmath>

namespace buckle::simulate {

int lift_for(double load_segment_N, double rate, double T) {
  const double samples_per_segment = load_segment_N / (rate * T);
  return std::clamp(static_cast<int>(std::floor(samples_per_segment + 1e-9)), 1, 10);
}

TruthPlant build_truth_plant(std::shared_ptr<const model::StructuralModel> model, double step_s, int lift,
                             double f_a, double F_lo, double F_hi, double tolerance, bool with_family) {
  TruthPlant t;
  t.step_s = step_s;
  t.lift = lift;
  t.F_lo_N = F_lo;
  t.F_hi_N = F_hi;
  for (model::Plane p : {model::Plane::y, model::Plane::z})
    t.planes[static_cast<int>(p)] = build_planar_plant(*model, p, f_a);
  if (with_family) {
    t.families[0] = std::make_shared<DiscretePlantFamily>(t.planes[0], step_s, lift, F_lo, F_hi, tolerance);
    t.families[1] = model->planes_identical
                        ? t.families[0]
                        : std::make_shared<DiscretePlantFamily>(t.planes[1], step_s, lift, F_lo, F_hi, tolerance);
  }
  t.model = std::move(model);
  return t;
}

}  // namespace buckle::simulate
