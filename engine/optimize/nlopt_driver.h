#pragma once
// Maximises a function of bounded variables with a derivative-free NLopt algorithm chosen by
// name: the NLopt part of `buckle optimize` (optimizer.h), free of any study or file.
//
// Scaling. A variable with log_scale = true is searched in x = log10(value) (bounds
// [log10 low, log10 high], so low must be > 0), otherwise x = value. The objective always sees
// the physical values value = 10^x (log) or x (linear), in the order of `variables`.
//
// Algorithms. Any LN_* or GN_* name of derivative_free_algorithms() (study/optimize_definition.h),
// e.g. LN_BOBYQA, LN_COBYLA, LN_NELDERMEAD, LN_SBPLX, GN_DIRECT_L, GN_CRS2_LM, GN_ISRES. The
// multi-level single-linkage methods (names containing "MLSL", e.g. GN_MLSL_LDS) run
// `local_algorithm` from their start points, each local search with the same x_tolerance and
// at most max(10, max_evaluations / 10) evaluations. Global methods (GN_*) sample the whole
// box: every bound must be finite.
//
// Stop rules. The search ends after exactly max_evaluations objective evaluations (NLopt's own
// count, and a forced stop at that count, which also bounds MLSL's local searches), after
// max_time_s seconds of wall time (0 = no limit; NLopt checks between evaluations), when a
// step changes every scaled variable by less than x_tolerance relative (0 = off; NLopt's
// xtol_rel, not used by every algorithm), or when `stop()` returns true after an evaluation
// (Ctrl-C: runner/interrupt.h). stop() is asked after every evaluation short of the budget and once
// more when a forced stop has ended the search (so an interrupt that arrives with the last
// evaluation still reads "interrupted"). After a forced stop the objective is not called again.
//
// Repeatability. NLopt's random generator (global to the process) is seeded with `seed` at
// the start of every maximize(): the same problem, seed and objective give the same sequence
// of evaluated points. Not thread-safe: run one maximize() at a time.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace buckle::study {

struct NloptVariable {
  double low = 0, high = 0;  // physical bounds, low < high (> 0 on a log scale)
  double start = 0;          // physical starting value inside [low, high]
  bool log_scale = false;    // search in log10(value)
};

struct NloptProblem {
  std::string algorithm = "LN_BOBYQA";
  std::string local_algorithm = "LN_BOBYQA";  // names containing MLSL only
  std::vector<NloptVariable> variables;
  int max_evaluations = 100;                   // >= 1
  double max_time_s = 0;                       // 0 = no limit
  double x_tolerance = 0;                      // relative, on the scaled variables; 0 = off
  unsigned long seed = 1;
};

struct NloptOutcome {
  // NLopt's result name (SUCCESS, XTOL_REACHED, MAXTIME_REACHED, ...), "MAXEVAL_REACHED" when
  // the budget ended the search, "ROUNDOFF_LIMITED", or "interrupted" when stop() ended it.
  std::string result;
  int evaluations = 0;
  // The best evaluation (largest finite objective; the first of equal ones); index -1 and
  // empty values if no evaluation returned a finite objective.
  int best_index = -1;
  std::vector<double> best_values;  // physical
  double best_objective = 0;
};

// The function maximised: physical values in the order of NloptProblem::variables.
using NloptObjective = std::function<double(const std::vector<double>& physical_values)>;
// Asked after every evaluation; true stops the search (the best so far is kept).
using NloptStop = std::function<bool()>;

// The problem refused before the search: unknown algorithm name (the message lists the valid
// ones), no variables, inverted or non-finite bounds, a log scale with a bound <= 0, a start
// outside the bounds, max_evaluations < 1.
class NloptInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Runs the search. Throws NloptInputError for a refused problem, std::invalid_argument when
// NLopt refuses to run the algorithm on it (e.g. too few variables), and rethrows whatever
// the objective or stop() threw (the search ends there).
NloptOutcome maximize(const NloptProblem& problem, const NloptObjective& objective, const NloptStop& stop = {});

// Scaled (search-space) coordinate of a physical value and back.
double to_search(const NloptVariable& v, double value);
double from_search(const NloptVariable& v, double x);

}  // namespace buckle::study
