#include "engine/simulate/truth_plant.h"

#include <algorithm>
#include <cmath>

#include "engine/simulate/load_segment.h"

namespace buckle::simulate {

LoopHardware loop_hardware(const control::ControllerParameters& c, const SimulationParameters& sim) {
  LoopHardware h;
  h.actuator_bandwidth_Hz = c.actuator.bandwidth_Hz;
  h.filter_order = c.sensor.anti_aliasing_order;
  h.filter_cutoff_Hz = c.sensor.has_anti_aliasing() ? c.sensor.anti_aliasing_cutoff_Hz : 0.0;
  h.delay_samples = c.computation_delay_samples;
  h.strokes = sim.track_stroke || c.actuator.stroke_limit_m > 0;
  return h;
}

int lift_for(double load_segment_N, double rate, double T) {
  // An automatic segment spans at most kLargestAutomaticSegment_N (load_segment.h); shorter
  // ones (slow ramps) are still whole blocks.
  const double segment_N = load_segment_N > 0 ? load_segment_N : kLargestAutomaticSegment_N;
  const double samples_per_segment = segment_N / (rate * T);
  return std::clamp(static_cast<int>(std::floor(samples_per_segment + 1e-9)), 1, 10);
}

TruthPlant build_truth_plant(std::shared_ptr<const model::StructuralModel> model, double step_s, int lift,
                             const LoopHardware& hw, double F_lo, double F_hi, double tolerance, bool with_family) {
  TruthPlant t;
  t.step_s = step_s;
  t.lift = lift;
  t.F_lo_N = F_lo;
  t.F_hi_N = F_hi;
  for (model::Plane p : {model::Plane::y, model::Plane::z}) {
    PlanarPlant& plane = t.planes[static_cast<int>(p)];
    plane = build_planar_plant(*model, p, hw.actuator_bandwidth_Hz, hw.filter_order, hw.filter_cutoff_Hz);
    plane.delay_samples = hw.delay_samples;
    plane.outputs = hw.strokes ? PlanarPlant::kOutputs : PlanarPlant::kOutputs - 2;
  }
  if (with_family) {
    t.families[0] = std::make_shared<DiscretePlantFamily>(t.planes[0], step_s, lift, F_lo, F_hi, tolerance);
    t.families[1] = model->planes_identical
                        ? t.families[0]
                        : std::make_shared<DiscretePlantFamily>(t.planes[1], step_s, lift, F_lo, F_hi, tolerance);
  }
  t.first_mode_Hz = first_mode_frequency_Hz(*model);
  t.model = std::move(model);
  return t;
}

}  // namespace buckle::simulate
