#include "engine/optimize/nlopt_driver.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>

#include "engine/study/optimize_definition.h"
#include "engine/study/suggestion.h"

namespace buckle::study {
namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) {
    if (!s.empty()) s += ", ";
    s += x;
  }
  return s;
}

nlopt::algorithm algorithm_named(const std::string& name, const char* role) {
  const std::vector<std::string> valid = derivative_free_algorithms();
  if (std::find(valid.begin(), valid.end(), name) == valid.end()) {
    std::string m = role;
    m += " \"";
    m += name;
    m += "\" is not a derivative-free NLopt algorithm";
    m += did_you_mean(name, valid);
    m += "; valid: ";
    m += join(valid);
    throw NloptInputError(m);
  }
  return static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(name.c_str()));
}

void check(const NloptProblem& p) {
  if (p.variables.empty()) throw NloptInputError("no variables to optimise");
  if (p.max_evaluations < 1) throw NloptInputError("max_evaluations must be >= 1");
  if (!(std::isfinite(p.max_time_s) && p.max_time_s >= 0)) throw NloptInputError("max_time_s must be >= 0");
  if (!(std::isfinite(p.x_tolerance) && p.x_tolerance >= 0)) throw NloptInputError("x_tolerance must be >= 0");
  for (size_t j = 0; j < p.variables.size(); ++j) {
    const NloptVariable& v = p.variables[j];
    const std::string which = "variable " + std::to_string(j) + ": ";
    if (!(std::isfinite(v.low) && std::isfinite(v.high) && v.low < v.high))
      throw NloptInputError(which + "bounds must be finite with low < high");
    if (v.log_scale && !(v.low > 0)) throw NloptInputError(which + "a log scale needs low > 0");
    if (!(v.start >= v.low && v.start <= v.high)) throw NloptInputError(which + "start lies outside [low, high]");
  }
}

struct Context {
  const NloptProblem* problem;
  const NloptObjective* objective;
  const NloptStop* stop;
  nlopt::opt* search;
  NloptOutcome* outcome;
  bool stopped = false;  // stop() ended the search
  std::exception_ptr error;
};

double evaluate(unsigned n, const double* xs, double* grad, void* data) {
  (void)grad;  // derivative-free algorithms only
  Context& c = *static_cast<Context*>(data);
  NloptOutcome& o = *c.outcome;
  if (c.error || c.stopped || o.evaluations >= c.problem->max_evaluations) {
    // A forced stop that NLopt has not acted on yet (an MLSL local search): no evaluation.
    c.search->force_stop();
    return -HUGE_VAL;
  }
  try {
    std::vector<double> values(n);
    for (unsigned j = 0; j < n; ++j) values[j] = from_search(c.problem->variables[j], xs[j]);
    const double f = (*c.objective)(values);
    if (std::isfinite(f) && (o.best_index < 0 || f > o.best_objective)) {
      o.best_index = o.evaluations;
      o.best_values = values;
      o.best_objective = f;
    }
    if (++o.evaluations >= c.problem->max_evaluations) {
      c.search->force_stop();
    } else if (*c.stop && (*c.stop)()) {
      c.stopped = true;
      c.search->force_stop();
    }
    return f;
  } catch (...) {
    c.error = std::current_exception();
    c.search->force_stop();
    return HUGE_VAL;
  }
}

}  // namespace

double to_search(const NloptVariable& v, double value) { return v.log_scale ? std::log10(value) : value; }
double from_search(const NloptVariable& v, double x) { return v.log_scale ? std::pow(10.0, x) : x; }

NloptOutcome maximize(const NloptProblem& p, const NloptObjective& objective, const NloptStop& stop) {
  const nlopt::algorithm algorithm = algorithm_named(p.algorithm, "algorithm");
  const bool multi_level = p.algorithm.find("MLSL") != std::string::npos;
  const nlopt::algorithm local_algorithm =
      multi_level ? algorithm_named(p.local_algorithm, "local algorithm") : algorithm;
  check(p);
  const size_t nv = p.variables.size();
  std::vector<double> lower(nv), upper(nv), x(nv);
  for (size_t j = 0; j < nv; ++j) {
    const NloptVariable& v = p.variables[j];
    lower[j] = to_search(v, v.low);
    upper[j] = to_search(v, v.high);
    x[j] = to_search(v, v.start);
  }

  nlopt::opt search(algorithm, static_cast<unsigned>(nv));
  nlopt::srand(p.seed);
  search.set_lower_bounds(lower);
  search.set_upper_bounds(upper);
  search.set_maxeval(p.max_evaluations);
  if (p.max_time_s > 0) search.set_maxtime(p.max_time_s);
  if (p.x_tolerance > 0) search.set_xtol_rel(p.x_tolerance);
  if (multi_level) {
    nlopt::opt local(local_algorithm, static_cast<unsigned>(nv));
    if (p.x_tolerance > 0) local.set_xtol_rel(p.x_tolerance);
    local.set_maxeval(std::max(10, p.max_evaluations / 10));
    search.set_local_optimizer(local);
  }
  NloptOutcome outcome;
  Context ctx{&p, &objective, &stop, &search, &outcome, false, nullptr};
  search.set_max_objective(evaluate, &ctx);
  double best_value = 0;
  try {
    const nlopt::result result = search.optimize(x, best_value);
    outcome.result = nlopt_result_to_string(static_cast<nlopt_result>(result));
  } catch (const nlopt::forced_stop&) {
    if (ctx.error) std::rethrow_exception(ctx.error);
    outcome.result = ctx.stopped || (stop && stop()) ? "interrupted" : "MAXEVAL_REACHED";
  } catch (const nlopt::roundoff_limited&) {
    outcome.result = "ROUNDOFF_LIMITED";
  }
  if (ctx.error) std::rethrow_exception(ctx.error);
  return outcome;
}

}  // namespace buckle::study
