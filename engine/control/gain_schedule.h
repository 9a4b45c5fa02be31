#pragma once
// Gain schedule (paper §3.2 and §4.2): controllers designed at constant axial loads (paper: 0
// to 3500 N in steps of 500 N, schedule_point.h) and switched during the ramp whenever the
// measured load has moved by one switch step (paper: 5 N).
//
// The controller in force at a measured load F is the law at the switch load
//   F_s = switch_step * floor(F / switch_step)
// by the switching rule: `interpolate` (entry by entry between the laws of the neighbouring
// design loads, clamped at the ends: linear_controller.h), `nearest`, `below` (last design load
// <= F_s, the first below that), or `recompute` (a fresh design at F_s, cached). The default is
// `interpolate`: the paper updates the gain every 5 N from matrices designed 500 N apart, which
// is only meaningful if the law between design loads is interpolated. For the LQR kinds every
// law is affine in the strain-space gain G (lqr_controller.h), so interpolating the laws is the
// law of the interpolated G.
//
// Both consumers take the laws from here: the ramp's sampled controller (sampled_controller.h,
// discrete, through `scheduled_law`) and the frozen-load stability analysis
// (simulate/stability.h, either domain, through `controller`).

#include <map>
#include <memory>
#include <vector>

#include "engine/control/controller_kinds.h"
#include "engine/control/controller_parameters.h"
#include "engine/control/design_failure.h"
#include "engine/control/linear_controller.h"
#include "engine/control/schedule_point.h"

namespace buckle::control {

// Where the law in force jumps: for the rules with a piecewise-constant law (`below`: at every
// design load after the first; `nearest`: half way between neighbouring design loads) the last
// switch load F_s that still uses the old law, ascending. Empty for `interpolate` and
// `recompute`, whose law is continuous in F up to the switch-step quantisation. The stability
// scan visits these loads: with a constant law the loop degrades as F grows, so the end of each
// constant-law interval is where it fails first.
std::vector<double> loads_before_gain_jumps(const ScheduleParameters& schedule);

// The law in force at a switch load as the schedule composes it: interpolate(*a, *b, w)
// (linear_controller.h), or *a itself where b is null (the rules other than `interpolate`, and
// `interpolate` clamped at the ends). The pointers stay valid for the schedule's lifetime.
struct ScheduledLaw {
  const LinearController* a = nullptr;
  const LinearController* b = nullptr;
  double w = 0;
  double load_N = 0;  // the switch load F_s
};

class GainSchedule {
 public:
  // Designs every point of parameters.schedule.design_loads_N (throws DesignFailure).
  GainSchedule(std::shared_ptr<const DesignPlant> plant, const ControllerParameters& parameters);

  const std::vector<SchedulePoint>& points() const { return points_; }
  const DesignPlant& plant() const { return *plant_; }
  double switch_load(double measured_load_N) const;  // F_s

  // The law in force at the measured load (rule + quantisation), cached by switch step: the
  // reference stays valid for the schedule's lifetime. Not thread-safe (the cache); a parallel
  // reader looks its loads up first.
  const LinearController& controller(double measured_load_N, TimeDomain domain = TimeDomain::discrete);

  // The same law as its ingredients, without building it: a stepper that keeps the two laws
  // it blends in a compiled form only re-weights them from one switch step to the next.
  // controller(F, domain) is, for every F, the law this describes. Not thread-safe (the designs
  // of `recompute` are cached).
  ScheduledLaw scheduled_law(double measured_load_N, TimeDomain domain = TimeDomain::discrete);

 private:
  std::shared_ptr<const DesignPlant> plant_;
  ControllerParameters parameters_;
  std::vector<SchedulePoint> points_;
  std::map<long long, SchedulePoint> recomputed_;   // `recompute`: the design at each switch step
  std::map<long long, LinearController> cache_[2];  // by domain, then switch-step index
};

}  // namespace buckle::control
