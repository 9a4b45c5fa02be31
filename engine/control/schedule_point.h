#pragma once
// One designed controller of the gain schedule (paper §3.2, §4.2): the controller at one design
// load, as the two linear laws the loops use (linear_controller.h) and the design's report
// (reduced model, LQR gain and CARE diagnostics, modal filter for the LQR kinds; the LQG
// report for integral_lqg; `buckle design` and /nominal print them). controller_kinds.h designs it for the configured kind.
//
// The LQR kinds act on strain-space filter states z = [y; dy/dt; integral y] (12), so the gain
// carries the modal filter q_m = (C_0 Phi)^-1 y of eq. (26):
//   u = -K [q; dq; x_i] = -K blkdiag(T, T, T) z = -G z,   T = (C_0 Phi)^-1
// With a load-dependent modal basis T changes with the design load too; working in strain space
// keeps the filter states continuous across switches.

#include <optional>

#include "engine/control/integral_lqr.h"
#include "engine/control/lqg_report.h"
#include "engine/control/linear_controller.h"
#include "engine/control/modal_model.h"

namespace buckle::control {

struct SchedulePoint {
  double load_N = 0;
  ReducedModel reduced;               // at this point's basis load
  LqrDesign design;                   // K [4 x 12] (eq. 23) and the CARE's report
  Matrix4 modal_filter;               // T = (C_0 Phi)^-1
  double modal_filter_condition = 0;  // 2-norm condition number of C_0 Phi
  Gain strain_gain;                   // G = K blkdiag(T, T, T)  [4 x 12]
  LinearController discrete;          // the law at the sample rate
  LinearController continuous;        // its continuous analysis form (if has_continuous)
  // False for a kind designed in discrete time only (integral_lqg): `continuous` is then
  // empty and the continuous-domain analysis refuses the design (gain_schedule.h).
  bool has_continuous = true;
  std::optional<LqgReport> lqg;       // what integral_lqg designed (integral_lqg.h)

  const LinearController& law(TimeDomain domain) const {
    return domain == TimeDomain::discrete ? discrete : continuous;
  }
};

}  // namespace buckle::control
