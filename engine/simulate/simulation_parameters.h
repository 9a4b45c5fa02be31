#pragma once
// [simulation] table: how the ramp is integrated and when the beam counts as lost. The load
// ramp itself is [load] (load_ramp.h) and the sample rate is the controller's
// (controller.sample_rate_Hz): the plant is advanced by its exact zero-order-hold map over one
// controller sample, so there is no integration step to choose. What the ramp approximates
// is the load frozen per segment (load_segment.h: the plant sees a staircase instead of the
// ramp; the automatic segment, load_segment_N = 0, lasts at most one period of the first mode
// and spans at most 5 N, which keeps the passive F at 0.5 mm within 0.05 N of the 1 ms
// segments' at any rate up to 1000 N/s; a positive load_segment_N fixes the segment, halve it to
// check convergence) and the interpolation of the exact maps in F (family_tolerance; integrator =
// "exact_direct" computes every segment's map by its own matrix exponential instead).

#include "engine/model/field_visitor.h"

namespace buckle::simulate {

enum class Integrator {
  exact,         // exact ZOH per sample; [E G] from the Chebyshev family in F (plant_family.h)
  exact_direct,  // exact ZOH with one expm per load segment (reference; slow)
};

enum class FailureCriterion {
  deflection,  // midspan |(v, w)| above model.admissible_deflection_m, or a non-finite state
  none,        // only a non-finite state (or |r_c| > 1 m) stops the ramp
};

struct SimulationParameters {
  Integrator integrator = Integrator::exact;
  double load_segment_N = 0.0;   // the plant's load is frozen per segment, at its midpoint;
                                 // 0 = automatic: min(5 N, rate / f_1) (load_segment.h)
  int decimation = 10;           // keep every k-th sample in the trace
  FailureCriterion criterion = FailureCriterion::deflection;
  double family_tolerance = 1e-7;   // relative accuracy of the interpolated [E G]
  // The ramp tracks the stacks' strokes (peak_stroke_m): two more outputs per plane in the lifted
  // maps (the extension ends' displacements), 13-17 % of a ramp's time (README). A stroke limit
  // (controller.actuator.stroke_limit_m > 0) implies it.
  bool track_stroke = false;

  void validate() const;  // InvalidParameter naming simulation.*

  template <class V>
  void visit(V& v) {
    v.choice("integrator", integrator,
             {{"exact", Integrator::exact}, {"exact_direct", Integrator::exact_direct}},
             "plant time integration");
    v.number("load_segment_N", load_segment_N, "N",
             "load step over which the plant load is frozen; 0 = automatic: at most one period of the "
             "first mode (ramp rate / f_1) and 5 N");
    v.integer("decimation", decimation, "1", "trace keeps every k-th sample");
    v.choice("criterion", criterion,
             {{"deflection", FailureCriterion::deflection}, {"none", FailureCriterion::none}},
             "failure criterion");
    v.number("family_tolerance", family_tolerance, "1", "relative accuracy of the plant interpolant");
    v.flag("track_stroke", track_stroke,
           "track the stacks' strokes in the ramp (peak_stroke_m); implied by controller.actuator.stroke_limit_m");
  }
};

}  // namespace buckle::simulate
