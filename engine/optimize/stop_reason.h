#pragma once
// Why a `buckle optimize` search ended, in words, from NLopt's result name
// (nlopt_driver.h, NloptOutcome::result) and the study's stop rules ([optimize]):
//   MAXEVAL_REACHED   "stopped after max_evaluations = 20"
//   XTOL_REACHED      "converged: x_tolerance = 1e-3 reached"
//   MAXTIME_REACHED   "stopped after max_time_s = 60"
//   interrupted       "interrupted after 7 evaluations"
//   ROUNDOFF_LIMITED  "stopped: rounding errors prevent further progress (NLopt ROUNDOFF_LIMITED)"
//   SUCCESS           "converged: x_tolerance = 1e-3 reached (NLopt SUCCESS)" (BOBYQA and
//                     COBYLA end so when their trust region has shrunk to the radius NLopt
//                     derives from xtol_rel); "converged (NLopt SUCCESS)" with x_tolerance = 0
//   FTOL_REACHED      "converged (NLopt FTOL_REACHED)"
//   any other name    "stopped (NLopt NAME)"
// `evaluations` is the number of evaluations in the history (all of them, after --resume too).
// Numbers as number_text.h writes them.

#include <string>

#include "engine/study/optimize_definition.h"

namespace buckle::study {

std::string stop_reason_text(const std::string& nlopt_result, long long evaluations, const OptimizeDefinition& o);

}  // namespace buckle::study
