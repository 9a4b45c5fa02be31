#pragma once
// Gain schedule (paper §3.2 and §4.2): gains designed at constant axial loads (paper: 0 to
// 3500 N in steps of 500 N) and switched during the ramp whenever the measured load has moved
// by one switch step (paper: 5 N).
//
// The gain in force at a measured load F is evaluated at the switch load
//   F_s = switch_step * floor(F / switch_step)
// by the switching rule: `interpolate` (linear between the neighbouring design loads, clamped
// at the ends), `nearest`, `below` (last design load <= F_s, the first below that), or
// `recompute` (a fresh CARE at F_s, cached). The default is `interpolate`: the paper updates
// the gain every 5 N from matrices designed 500 N apart, which is only meaningful if the gain
// between design loads is interpolated.
//
// The controller acts on strain-space filter states z = [y; dy/dt; integral y] (12), so the
// gain carries the modal filter q_m = (C_0 Phi)^-1 y of eq. (26):
//   u = -K [q; dq; x_i] = -K blkdiag(T, T, T) z = -G z,   T = (C_0 Phi)^-1
// G is what the schedule interpolates; with a load-dependent modal basis T changes with the
// design load too, and working in strain space keeps the filter states continuous across
// switches.

#include <map>
#include <memory>
#include <stdexcept>
#include <vector>

#include "engine/control/controller_parameters.h"
#include "engine/control/integral_lqr.h"
#include "engine/control/modal_model.h"

namespace buckle::control {

// A design that cannot be used (CARE failure, singular modal filter): the message says why.
class DesignFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SchedulePoint {
  double load_N = 0;
  ReducedModel reduced;        // at this point's basis load
  LqrDesign design;
  Matrix4 modal_filter;        // T = (C_0 Phi)^-1
  double modal_filter_condition = 0;  // 2-norm condition number of C_0 Phi
  Gain strain_gain;            // G = K blkdiag(T, T, T)
};

// The basis load F_b used for a design at load F (controller.modal_basis).
double basis_load_for(const ModalBasisParameters& basis, double design_load_N, double F_cr_N);

// One design point: basis, reduction, CARE, modal filter. Throws DesignFailure.
SchedulePoint design_point(const DesignPlant& plant, const ControllerParameters& parameters,
                           double load_N);
// The same on a given reduced model (which must be the one at basis_load_for(load_N)): modal
// filter and CARE only. Throws DesignFailure.
SchedulePoint design_point_on(ReducedModel reduced, const ControllerParameters& parameters,
                              double load_N);

// Where the gain in force jumps: for the rules with a piecewise-constant gain (`below`:
// at every design load after the first; `nearest`: half way between neighbouring design
// loads) the last switch load F_s that still uses the old gain, ascending. Empty for
// `interpolate` and `recompute`, whose gain is continuous in F up to the switch-step
// quantisation. The stability scan visits these loads: with a constant gain the loop
// degrades as F grows, so the end of each constant-gain interval is where it fails first.
std::vector<double> loads_before_gain_jumps(const ScheduleParameters& schedule);

class GainSchedule {
 public:
  // Designs every point of parameters.schedule.design_loads_N (throws DesignFailure).
  GainSchedule(std::shared_ptr<const DesignPlant> plant, const ControllerParameters& parameters);

  const std::vector<SchedulePoint>& points() const { return points_; }
  const DesignPlant& plant() const { return *plant_; }
  double switch_load(double measured_load_N) const;  // F_s

  // Strain-space gain G [4 x 12] in force at the measured load (rule + quantisation).
  const Gain& strain_gain(double measured_load_N);

 private:
  std::shared_ptr<const DesignPlant> plant_;
  ControllerParameters parameters_;
  std::vector<SchedulePoint> points_;
  std::map<long long, Gain> cache_;  // by switch-step index
};

}  // namespace buckle::control
