#pragma once
// [optimize] of a study file: tune design parameters (controller weights, filter cutoffs, the
// modal basis load, ...) for the largest F_max with NLopt.
//
//   [optimize]
//   algorithm = "LN_BOBYQA"       # any derivative-free NLopt algorithm (LN_*, GN_*), by name
//   local_algorithm = "LN_BOBYQA" # for GN_MLSL / GN_MLSL_LDS (and AUGLAG-style wrappers)
//   objective = "eigen"           # eigen: F_max_eigen (fast) | ramp: ramp F_max | robust_margins:
//                                 # F_max_robust of [evaluate.margins] (which must be set)
//   robust = "none"               # none | mean | quantile | min over an inner Monte Carlo of
//                                 # the study's [sweep] tolerances (common random numbers)
//   quantile = 0.05               # robust = quantile
//   inner_samples = 32            # robust: size of the inner Monte Carlo
//   fresh_samples = 64            # robust: size of the fresh confirmation Monte Carlo
//   max_evaluations = 300         # stop rules: evaluation count, wall time, tolerance
//   max_time_s = 0                # 0 = no time limit
//   x_tolerance = 1e-4            # relative tolerance on the (scaled) variables, 0 = off
//   seed = 1                      # NLopt's random seed and the inner Monte Carlo's seed
//
//   [[optimize.variable]]
//   path = "controller.q.q1_y"    # a numeric study key that the design depends on
//   low = 1e10                    # bounds in the key's unit
//   high = 1e14
//   scale = "log"                 # log (log10 space; default for weights and *_Hz keys) | linear
//   tie = ["controller.q.q1_z"]   # keys that take the same value
// The starting point is the study's own value of each path.

#include <string>
#include <vector>

#include "engine/study/study_file_error.h"

namespace buckle::study {

enum class OptimizeObjective { eigen, ramp, robust_margins };
enum class RobustMeasure { none, mean, quantile, min };

struct OptimizeVariable {
  std::string path;
  std::vector<std::string> tied;
  std::string unit;
  double low = 0, high = 0;
  bool log_scale = false;
  double start = 0;
  SourcePosition position;
};

struct OptimizeDefinition {
  bool present = false;
  std::string algorithm = "LN_BOBYQA";
  std::string local_algorithm = "LN_BOBYQA";
  OptimizeObjective objective = OptimizeObjective::eigen;
  RobustMeasure robust = RobustMeasure::none;
  double quantile = 0.05;
  int inner_samples = 32;
  int fresh_samples = 64;
  int max_evaluations = 300;
  double max_time_s = 0;
  double x_tolerance = 1e-4;
  int seed = 1;
  std::vector<OptimizeVariable> variables;
};

// Derivative-free NLopt algorithm names (LN_*, GN_*), for messages.
std::vector<std::string> derivative_free_algorithms();

}  // namespace buckle::study
