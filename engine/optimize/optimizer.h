#pragma once
// `buckle optimize`: tune design parameters with NLopt for the largest F_max, nominal or robust
// (study/optimize_definition.h for the [optimize] table).
//
// Objective. F_max_eigen, the stable end of a 0.5 N bracket, is piecewise constant in the
// weights, so derivative-free local methods stall on it. The objective is instead the stability
// boundary with the modulus of the crossing eigenvalue minus 1 interpolated linearly inside the
// final bracket (stability.h, F_crossing_N): it equals F_max_eigen to within the bracket and is
// continuous in the design wherever the first unstable load moves continuously — where a
// decision of the search flips (the trial load is the boundary) both brackets end there. With
// objective = "ramp" it is the ramp F_max (already continuous: the crossing of the admissible
// deflection is interpolated).
// Robust objectives aggregate it over an inner Monte Carlo of the study's [sweep] tolerances
// drawn once (common random numbers: the same truth models at every evaluation, so the
// objective does not jitter): mean, a quantile (linear interpolation) or the minimum. Inner
// samples run in parallel over the cores.
//
// Variables are optimised in log10 space for weights and frequencies (scale = "log"), linearly
// otherwise; the starting point is the study's own design. A design that cannot be evaluated
// (CARE refuses it, a singular modal filter) scores F_start with status "error"; a design whose
// loop is unstable already at the start load is a valid evaluation with objective F_start
// (status "ok": the boundary is the start load).
//
// Results: every evaluation goes to /optimization/history (flushed every few evaluations and
// on Ctrl-C, which stops the search and keeps the history and the best design so far), the
// best design to /optimization/best, and is written as a ready-to-run study file next to the
// results file (<stem>_best.toml). After the search the best design is confirmed by a ramp
// simulation on the nominal truth model (F_max_confirmed_N) and, for robust runs, by a fresh
// Monte Carlo with new samples for both the start and the best design (rows of /samples).

#include <string>
#include <vector>

#include "engine/study/study_definition.h"

namespace buckle::study {

struct OptimizeOptions {
  std::string output;      // "" = results/<study>_optimize.h5
  bool force = false;
  bool quiet = false;
  int threads = 0;         // 0 = all cores
  std::string buckle_version = "unknown";
  std::string git_commit = "unknown";
  int flush_every = 5;     // evaluations between flushes of the history
};

struct EvaluationRecord {
  std::vector<double> variables;  // physical values
  double objective = 0;           // what NLopt maximises [N]
  double F_max_N = 0;             // nominal: = objective; robust: the objective too (aggregate)
  bool ok = true;
  std::string message;
  double time_s = 0;
};

struct OptimizeReport {
  std::string output;
  std::string best_study;          // path of the written study file
  std::vector<EvaluationRecord> history;
  int best = -1;                   // index into history
  double start_objective = 0;
  double F_max_confirmed_N = 0;    // ramp F_max of the best design, nominal truth model
  double start_F_max_ramp_N = 0;   // the same for the starting design
  std::string nlopt_result;
  bool interrupted = false;
  // Robust runs: the objective's statistic on the fresh samples.
  double fresh_start = 0, fresh_best = 0;
  double wall_time_s = 0;
};

OptimizeReport run_optimization(const StudyDefinition& study, const OptimizeOptions& options);

// The study with the design variables set to `values` (ties applied).
StudyDefinition with_design(const StudyDefinition& study, const std::vector<double>& values);

// The objective of one design (the function NLopt sees, without the bookkeeping).
EvaluationRecord evaluate_design(const StudyDefinition& study, const std::vector<double>& values, int threads);

}  // namespace buckle::study
