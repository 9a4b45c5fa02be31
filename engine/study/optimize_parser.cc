#include "engine/study/optimize_parser.h"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/study/parameter_paths.h"
#include "engine/study/suggestion.h"

namespace buckle::study {
namespace {

bool default_log(const std::string& path) {
  return path.rfind("controller.q.", 0) == 0 || path.rfind("controller.r.", 0) == 0 ||
         path.rfind("controller.lqg.", 0) == 0 ||
         (path.size() > 3 && path.compare(path.size() - 3, 3, "_Hz") == 0);
}

// Keys of the structure and the test (model.*, imperfection.*, load.*) are not design choices.
bool design_key(const std::string& path) {
  return path.rfind("model.", 0) != 0 && path.rfind("imperfection.", 0) != 0 && path.rfind("load.", 0) != 0;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Why a robust objective cannot take its inner samples from a sweep of this method; nullptr if
// it can (monte_carlo, latin_hypercube).
const char* robust_refusal(SweepMethod method) {
  switch (method) {
    // The confirmation draws fresh samples with another seed; a Sobol' sequence ignores the
    // seed, so its fresh samples would be the inner ones again.
    case SweepMethod::sobol_sequence:
      return "needs independent fresh samples for its confirmation, which a sobol_sequence sweep (the same points "
             "for every seed) cannot give: use [sweep] method = \"monte_carlo\" or \"latin_hypercube\"";
    // A Saltelli design is not a sample of the inputs' distribution (its AB rows repeat the A
    // rows but for one column): a robust measure over it would weight those rows P + 2 times.
    case SweepMethod::sobol:
      return "needs a sample of the tolerances' distribution; a sobol sweep is a Saltelli design for sensitivity "
             "indices (groups of rows that differ in one column): use [sweep] method = \"monte_carlo\" or "
             "\"latin_hypercube\"";
    // A nested sweep's outer keys are design keys of their own: the robust objective takes its
    // inner samples from a plain tolerance Monte Carlo over the [[sweep.parameter]] entries.
    case SweepMethod::nested:
      return "takes its inner samples from a tolerance sweep; a nested sweep has outer design keys ([[sweep.outer]]) "
             "as well: use [sweep] method = \"monte_carlo\" with the [[sweep.parameter]] entries alone";
    // A Morris plan is a screening design on a level grid, not samples of the input distributions.
    case SweepMethod::morris:
      return "needs samples of the tolerances' distributions, which a morris sweep (one-at-a-time steps on a level "
             "grid) does not give: use [sweep] method = \"monte_carlo\" or \"latin_hypercube\"";
    default: return nullptr;
  }
}

}  // namespace

OptimizeDefinition parse_optimize(const toml::node* node, StudyDefinition& study) {
  OptimizeDefinition d;
  if (!node) return d;
  d.present = true;
  const toml::table* t = node->as_table();
  if (!t) throw StudyFileError(study.file, position_of(*node), "optimize", "", "must be a table");
  TomlReader r(t, "optimize.", study.file, study.positions);
  std::string objective = "eigen", robust = "none";
  r.text("algorithm", d.algorithm, "");
  r.text("local_algorithm", d.local_algorithm, "");
  r.text("objective", objective, "");
  r.text("robust", robust, "");
  r.number("quantile", d.quantile, "", "");
  r.integer("inner_samples", d.inner_samples, "", "");
  r.integer("fresh_samples", d.fresh_samples, "", "");
  r.integer("max_evaluations", d.max_evaluations, "", "");
  r.number("max_time_s", d.max_time_s, "", "");
  r.number("x_tolerance", d.x_tolerance, "", "");
  r.integer("seed", d.seed, "", "");
  const std::vector<std::string> algorithms = derivative_free_algorithms();
  for (const char* key : {"algorithm", "local_algorithm"}) {
    const std::string& name = std::string(key) == "algorithm" ? d.algorithm : d.local_algorithm;
    if (std::find(algorithms.begin(), algorithms.end(), name) == algorithms.end()) {
      const toml::node* n = t->get(key);
      const std::string reason = "is not a derivative-free NLopt algorithm" + did_you_mean(name, algorithms) +
                                 "; valid: " + join(algorithms);
      if (n) r.fail(*n, key, reason);
      throw StudyFileError(study.file, position_of(*t), std::string("optimize.") + key, "\"" + name + "\"", reason);
    }
  }
  if (objective == "eigen") d.objective = OptimizeObjective::eigen;
  else if (objective == "ramp") d.objective = OptimizeObjective::ramp;
  else if (objective == "robust_margins") d.objective = OptimizeObjective::robust_margins;
  else r.fail(*t->get("objective"), "objective", "must be eigen, ramp or robust_margins");
  if (d.objective == OptimizeObjective::robust_margins && !study.evaluate.margins.enabled())
    r.fail(*t->get("objective"), "objective",
           "robust_margins needs [evaluate.margins] (sensitivity_peak, zeta_higher or gain) to be set");
  if (robust == "none") d.robust = RobustMeasure::none;
  else if (robust == "mean") d.robust = RobustMeasure::mean;
  else if (robust == "quantile") d.robust = RobustMeasure::quantile;
  else if (robust == "min") d.robust = RobustMeasure::min;
  else r.fail(*t->get("robust"), "robust", "must be one of: none, mean, quantile, min");
  auto check = [&](const char* key, bool ok, const std::string& reason) {
    if (ok) return;
    const toml::node* n = t->get(key);
    if (n) r.fail(*n, key, reason);
    throw StudyFileError(study.file, position_of(*t), std::string("optimize.") + key, "", reason);
  };
  check("quantile", std::isfinite(d.quantile) && d.quantile > 0 && d.quantile < 1, "must be in (0, 1)");
  check("inner_samples", d.inner_samples >= 1 && d.inner_samples <= 100000, "must be in 1..100000");
  check("fresh_samples", d.fresh_samples >= 1 && d.fresh_samples <= 100000, "must be in 1..100000");
  check("max_evaluations", d.max_evaluations >= 1 && d.max_evaluations <= 1000000,
        "must be >= 1 (a zero budget optimises nothing)");
  check("max_time_s", std::isfinite(d.max_time_s) && d.max_time_s >= 0, "must be >= 0 (0 = no limit)");
  check("x_tolerance", std::isfinite(d.x_tolerance) && d.x_tolerance >= 0, "must be >= 0");
  if (d.robust != RobustMeasure::none && study.sweep.parameters.empty())
    check("robust", false,
          "needs tolerances to be robust against: add [sweep] method = \"monte_carlo\" with [[sweep.parameter]] entries");
  if (d.robust != RobustMeasure::none)
    if (const char* reason = robust_refusal(study.sweep.method)) check("robust", false, reason);

  const toml::node* vars = r.take("variable");
  if (!vars) throw StudyFileError(study.file, position_of(*t), "optimize.variable", "", "needs [[optimize.variable]] entries");
  const toml::array* a = vars->as_array();
  if (!a || a->empty()) r.fail(*vars, "variable", "must be an array of tables: [[optimize.variable]]");
  auto fields = numeric_fields(study);
  std::vector<std::string> numeric;
  for (const auto& [k, f] : fields) numeric.push_back(k);
  const std::vector<std::string> every = all_paths();
  std::set<std::string> used;  // paths set by the variables so far (with their ties)
  int i = 0;
  for (const toml::node& e : *a) {
    const toml::table* vt = e.as_table();
    if (!vt) r.fail(e, "variable", "entries must be tables: [[optimize.variable]]");
    const std::string prefix = "optimize.variable[" + std::to_string(i++) + "].";
    TomlReader vr(vt, prefix, study.file, study.positions);
    OptimizeVariable v;
    v.position = position_of(*vt);
    std::string scale;
    double low = NAN, high = NAN;
    vr.text("path", v.path, "");
    vr.number("low", low, "", "");
    vr.number("high", high, "", "");
    vr.text("scale", scale, "");
    auto resolve = [&](const std::string& p, const toml::node& where, const char* key) {
      if (fields.count(p)) return p;
      const bool exists = std::find(every.begin(), every.end(), p) != every.end();
      throw StudyFileError(study.file, position_of(where), prefix + key, "\"" + p + "\"",
                           exists ? "is not a numeric key (only numbers can be optimised)"
                                  : "unknown study key" + did_you_mean(p, numeric));
    };
    if (v.path.empty()) throw StudyFileError(study.file, v.position, prefix + "path", "", "is required");
    v.path = resolve(v.path, *vt->get("path"), "path");
    if (used.count(v.path)) vr.fail(*vt->get("path"), "path", "is already optimised (or tied) by an earlier variable");
    if (!design_key(v.path))
      vr.fail(*vt->get("path"), "path",
              "is a property of the structure or the test, not of the design; optimise controller.* keys");
    if (fields.count(v.path) && fields.at(v.path).is_integer)
      vr.fail(*vt->get("path"), "path",
              "is an integer key; NLopt varies keys continuously: compare its values with a grid sweep");
    used.insert(v.path);
    if (const toml::node* tie = vr.take("tie")) {
      const toml::array* ta = tie->as_array();
      if (!ta) vr.fail(*tie, "tie", "must be an array of study keys");
      for (const toml::node& te : *ta) {
        const auto s = te.value<std::string>();
        if (!s) vr.fail(te, "tie", "must contain study keys (strings)");
        v.tied.push_back(resolve(*s, te, "tie"));
        if (!design_key(v.tied.back()))
          vr.fail(te, "tie", "is a property of the structure or the test, not of the design; tie controller.* keys");
      }
    }
    // Each key is set by one variable only (else the later one silently wins).
    for (const std::string& p : v.tied)
      if (!used.insert(p).second) vr.fail(*vt->get("tie"), "tie", "\"" + p + "\" is already optimised");
    v.unit = fields.at(v.path).unit;
    v.start = fields.at(v.path).get();
    v.log_scale = scale.empty() ? default_log(v.path) : scale == "log";
    if (!scale.empty() && scale != "log" && scale != "linear") vr.fail(*vt->get("scale"), "scale", "must be log or linear");
    if (std::isnan(low) || std::isnan(high))
      throw StudyFileError(study.file, v.position, prefix + "low", "", "low and high bounds are required");
    if (!std::isfinite(low)) vr.fail(*vt->get("low"), "low", "must be finite");
    if (!std::isfinite(high)) vr.fail(*vt->get("high"), "high", "must be finite");
    if (!(low < high)) vr.fail(*vt->get("high"), "high", "must be greater than low = " + std::to_string(low) + " (bounds inverted)");
    if (v.log_scale && !(low > 0)) vr.fail(*vt->get("low"), "low", "must be > 0 on a log scale");
    v.low = low;
    v.high = high;
    if (!(v.start >= low && v.start <= high))
      throw StudyFileError(study.file, v.position, prefix + "path", "\"" + v.path + "\"",
                           "the study's own value " + std::to_string(v.start) +
                               " (the starting point) lies outside [low, high]");
    vr.finish();
    d.variables.push_back(v);
  }
  r.finish();
  return d;
}

}  // namespace buckle::study
