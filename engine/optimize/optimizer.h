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
// Results: every evaluation is committed to /optimization/history as soon as it is made (the
// row, the best so far, a flush), and whenever the best changes the best design is written as
// a ready-to-run study file next to the results file (<stem>_best.toml: the study's own text
// with the tuned values replaced, best_study_text.h; by a rename, so the path never holds half
// a file). When the search ends, /optimization/result says why (NLopt's result name or
// "interrupted"); the best design is then confirmed by a ramp simulation on the nominal truth
// model (F_max_confirmed_N) and, for robust runs, by a fresh Monte Carlo with new samples for
// both the start and the best design (rows of /samples, flushed as they are computed).
//
// Ctrl-C (runner/interrupt.h). The first stops the search after the evaluation in progress
// (which is recorded), or the confirmation after the samples in progress; the best study file
// is written and the run ends with interrupted = true, without confirming. A second Ctrl-C
// ends the process at once: the file holds every evaluation finished before it (valid for
// check-results), and the best study file the best of them.
//
// Resume (options.resume, `buckle optimize --resume`; optimization_resume.h says which files
// are refused). NLopt's state cannot be stored, so the search is restarted: the evaluations in
// the file are kept and count towards max_evaluations (max_time_s counts their time_s), and a
// local algorithm (LN_*) starts again from the best design so far (its first evaluation is
// that design again); a global one (GN_*) is not repeated: local_algorithm runs from the best
// design instead. A search that had ended (/optimization/result is not "interrupted" or
// "not_ended", or its budget is used up) is not continued: the run only confirms. Confirmation
// rows already in the file for the same design are read back instead of computed again.

#include <cmath>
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
  bool resume = false;     // continue the history in `output` (see above)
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
  double F_max_confirmed_N = NAN;  // ramp F_max of the best design, nominal truth model
  double start_F_max_ramp_N = NAN; // the same for the starting design
  std::string nlopt_result;        // NLopt's result name or "interrupted" (/optimization/result)
  std::string stop_reason;         // the same in words (stop_reason.h)
  long long evaluations_from_file = 0;  // resume: evaluations read back from the file
  std::string restarted_with;      // resume: the algorithm restarted at the best design ("" if none)
  bool confirmed = false;          // the confirmation ran to its end (the numbers below are set)
  bool interrupted = false;        // Ctrl-C stopped the search or the confirmation
  // Robust runs: the objective's statistic on the fresh samples.
  double fresh_start = NAN, fresh_best = NAN;
  double wall_time_s = 0;
};

OptimizeReport run_optimization(const StudyDefinition& study, const OptimizeOptions& options);

// The study with the design variables set to `values` (ties applied).
StudyDefinition with_design(const StudyDefinition& study, const std::vector<double>& values);

// The objective of one design (the function NLopt sees, without the bookkeeping).
EvaluationRecord evaluate_design(const StudyDefinition& study, const std::vector<double>& values, int threads);

}  // namespace buckle::study
