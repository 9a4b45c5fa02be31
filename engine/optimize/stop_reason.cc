#include "engine/optimize/stop_reason.h"

#include "engine/optimize/number_text.h"

namespace buckle::study {

std::string stop_reason_text(const std::string& r, long long evaluations, const OptimizeDefinition& o) {
  if (r == "MAXEVAL_REACHED") return "stopped after max_evaluations = " + std::to_string(o.max_evaluations);
  if (r == "XTOL_REACHED") return "converged: x_tolerance = " + number_text(o.x_tolerance) + " reached";
  if (r == "MAXTIME_REACHED") return "stopped after max_time_s = " + number_text(o.max_time_s);
  if (r == "interrupted")
    return "interrupted after " + std::to_string(evaluations) + (evaluations == 1 ? " evaluation" : " evaluations");
  if (r == "ROUNDOFF_LIMITED") return "stopped: rounding errors prevent further progress (NLopt ROUNDOFF_LIMITED)";
  // Powell's methods (BOBYQA, COBYLA) end with SUCCESS when their trust region has shrunk to
  // the radius NLopt derives from xtol_rel.
  if (r == "SUCCESS" && o.x_tolerance > 0)
    return "converged: x_tolerance = " + number_text(o.x_tolerance) + " reached (NLopt SUCCESS)";
  if (r == "SUCCESS" || r == "FTOL_REACHED") return "converged (NLopt " + r + ")";
  return "stopped (NLopt " + r + ")";
}

}  // namespace buckle::study
