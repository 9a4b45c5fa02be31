#pragma once
// [evaluate.margins] of one evaluation (study/sweep_definition.h, MarginParameters): F_max_robust
// and the robust ceiling (simulate/loop_margins.h) for an evaluation input, its truth plant and
// its gain schedule.
//
// The margins are checked on the truth plant and, for `zeta_higher = [lo, hi]`, on the truth
// plants with model.damping.zeta_higher = lo and = hi (built here for the frozen-load analysis).
// The ceiling is searched from 1.001 F_cr to 4 F_cr of the truth model in steps of 0.05 F_cr
// (at F_cr itself A is singular and its rounding puts a zero next to the pole at ~1e-6 1/s), then
// narrowed to evaluate.eigen_tolerance_N; a floor below the peak all the way gives that end.
// tau of the floor = (controller.computation_delay_samples + 1/2) / controller.sample_rate_Hz.

#include <optional>

#include "engine/control/gain_schedule.h"
#include "engine/evaluation/evaluate.h"
#include "engine/simulate/loop_margins.h"
#include "engine/study/sweep_definition.h"

namespace buckle::study {

struct RobustMargins {
  std::optional<simulate::RobustBoundary> boundary;  // with a controller
  std::optional<simulate::RobustCeiling> ceiling;    // with a sensitivity_peak
};

// The required margins as the search takes them.
simulate::MarginRequirements margin_requirements(const MarginParameters& margins);

// `schedule` may be null (passive: no F_max_robust). Margins must be enabled().
RobustMargins robust_margins(const EvaluationInput& in, const simulate::TruthPlant& truth,
                             control::GainSchedule* schedule, const EvaluateParameters& evaluate);

// The search range of the ceiling: [1.001 F_cr, 4 F_cr] in steps of 0.05 F_cr.
inline constexpr double kCeilingStartOverFcr = 1.001;
inline constexpr double kCeilingRangeOverFcr = 4.0;
inline constexpr double kCeilingStepOverFcr = 0.05;

}  // namespace buckle::study
