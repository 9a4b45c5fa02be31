#include "engine/study/sweep_parser.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "engine/model/invalid_parameter.h"
#include "engine/study/copula_parser.h"
#include "engine/study/parameter_paths.h"
#include "engine/study/suggestion.h"

namespace buckle::study {
namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::string fmt(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

// Reads one [[sweep.parameter]] table.
class ParameterReader {
 public:
  ParameterReader(const toml::table& t, const std::string& file, const std::string& prefix,
                  StudyDefinition& study, SweepMethod method)
      : table_(t), file_(file), prefix_(prefix), study_(study), method_(method),
        reader_(&t, prefix, file, study.positions) {}

  SweepParameter read() {
    SweepParameter p;
    p.position = position_of(table_);
    std::string path, distribution, tolerance, applies_to;
    reader_.text("path", path, "");
    const toml::node* path_node = table_.get("path");
    if (path.empty()) fail_table("needs `path = \"<study key>\"`, e.g. \"model.support_A.k_r_y\"");
    auto fields = numeric_fields(study_);
    p.path = resolve(path, *path_node, fields);
    p.unit = fields.at(p.path).unit;
    p.nominal = fields.at(p.path).get();

    if (const toml::node* tie = reader_.take("tie")) {
      const toml::array* a = tie->as_array();
      if (!a) reader_.fail(*tie, "tie", "must be an array of study keys");
      for (const toml::node& e : *a) {
        const auto s = e.value<std::string>();
        if (!s) reader_.fail(e, "tie", "must contain study keys (strings)");
        const std::string tied = resolve(*s, e, fields, "tie");
        if (fields.at(tied).unit != p.unit)
          reader_.fail(e, "tie", "has unit " + fields.at(tied).unit + ", but " + p.path + " has " + p.unit);
        p.tied.push_back(tied);
      }
    }
    reader_.text("applies_to", applies_to, "");
    if (!applies_to.empty()) {
      const toml::node& n = *table_.get("applies_to");
      if (applies_to == "truth") p.applies_to = AppliesTo::truth;
      else if (applies_to == "design") p.applies_to = AppliesTo::design;
      else if (applies_to == "both") p.applies_to = AppliesTo::both;
      else reader_.fail(n, "applies_to", "must be one of: truth, design, both");
      if (p.path.rfind("model.", 0) != 0)
        reader_.fail(n, "applies_to", "only model.* keys have separate truth and design values");
    }
    if (const toml::node* n = table_.get("nominal")) {
      double v = 0;
      reader_.number("nominal", v, "", "");
      if (!std::isfinite(v)) reader_.fail(*n, "nominal", "must be finite");
      p.nominal = v;
    }
    if (method_ == SweepMethod::grid) read_grid(p);
    else read_distribution(p);
    reader_.finish();
    return p;
  }

 private:
  [[noreturn]] void fail_table(const std::string& reason) {
    throw StudyFileError(file_, position_of(table_), prefix_.substr(0, prefix_.size() - 1), "", reason);
  }

  // The numeric field `path` names; an error names `key` (path or tie) at `where`.
  std::string resolve(const std::string& path, const toml::node& where,
                      const std::map<std::string, NumericField>& fields, const std::string& key = "path") {
    if (fields.count(path)) {
      if (path.rfind("study.", 0) == 0)
        throw StudyFileError(file_, position_of(where), prefix_ + key, "\"" + path + "\"",
                             "[study] keys cannot be swept");
      return path;
    }
    const std::vector<std::string> all = all_paths();
    if (std::find(all.begin(), all.end(), path) != all.end())
      throw StudyFileError(file_, position_of(where), prefix_ + key, "\"" + path + "\"",
                           "is not a numeric key (a sweep varies numbers only)");
    std::vector<std::string> numeric;
    for (const auto& [k, f] : fields) numeric.push_back(k);
    throw StudyFileError(file_, position_of(where), prefix_ + key, "\"" + path + "\"",
                         "unknown study key" + did_you_mean(path, numeric));
  }

  void read_grid(SweepParameter& p) {
    std::vector<double> values, lin, log;
    reader_.number_list("values", values, "", "");
    reader_.number_list("linspace", lin, "", "");
    reader_.number_list("logspace", log, "", "");
    const int given = !values.empty() + !lin.empty() + !log.empty();
    for (const char* k : {"distribution", "tolerance", "low", "high", "std", "relative_std", "mean"})
      if (const toml::node* n = table_.get(k))
        reader_.fail(*n, k, "belongs to monte_carlo / latin_hypercube / sobol_sequence sweeps; a grid takes values, linspace or "
                     "logspace");
    if (given != 1) fail_table("a grid parameter needs exactly one of values, linspace, logspace");
    if (!values.empty()) {
      p.values = values;
    } else {
      const bool is_log = !log.empty();
      const std::vector<double>& spec = is_log ? log : lin;
      const char* key = is_log ? "logspace" : "linspace";
      const toml::node& n = *table_.get(key);
      if (spec.size() != 3 || spec[2] < 1 || spec[2] != std::round(spec[2]))
        reader_.fail(n, key, "must be [start, stop, count] with an integer count >= 1");
      if (is_log && (spec[0] <= 0 || spec[1] <= 0)) reader_.fail(n, key, "start and stop must be > 0");
      // One axis above the grid's limit is above it for the whole grid; checked here, before the
      // count is converted to an integer (the fuzzer's 5e14 would not fit).
      if (spec[2] > static_cast<double>(SweepDefinition::kMaxSamples))
        reader_.fail(n, key, "count is above the limit of " + std::to_string(SweepDefinition::kMaxSamples) +
                                 " grid points");
      const int count = static_cast<int>(spec[2]);
      for (int i = 0; i < count; ++i) {
        const double t = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
        p.values.push_back(is_log ? std::exp(std::log(spec[0]) + t * (std::log(spec[1]) - std::log(spec[0])))
                                  : spec[0] + t * (spec[1] - spec[0]));
      }
    }
    for (double v : p.values)
      if (!std::isfinite(v)) fail_table("grid values must be finite");
    refuse_invalid_values(p, given_key(values, lin));
    p.description = std::to_string(p.values.size()) + " values " + fmt(p.values.front()) + " .. " +
                    fmt(p.values.back());
  }

  static const char* given_key(const std::vector<double>& values, const std::vector<double>& lin) {
    return !values.empty() ? "values" : !lin.empty() ? "linspace" : "logspace";
  }

  // Each grid value alone (set at the path and its ties of the nominal study) must give a valid
  // study: a value outside a key's range (a negative stiffness, a radius of 1e300) is refused
  // here, at the grid entry, instead of failing sample by sample at run time. Combinations of
  // axes (a gauge beyond a swept length) are still checked per sample. The checks on one value
  // are intervals (ranges, signs, a gauge on the beam) except integrality: up to kEveryValue
  // values each is checked; beyond, the smallest and the largest, and integrality of each.
  static constexpr std::size_t kEveryValue = 1000;
  void refuse_invalid_values(const SweepParameter& p, const char* key) {
    StudyDefinition trial = study_;
    const auto fields = numeric_fields(trial);
    const toml::node& where = *table_.get(key);
    std::vector<double> checked = p.values;
    if (checked.size() > kEveryValue) {
      if (fields.at(p.path).is_integer)
        for (double v : p.values)
          if (v != std::round(v)) reader_.fail(where, key, "holds " + fmt(v) + ", not an integer (" + p.path + ")");
      const auto [lo, hi] = std::minmax_element(p.values.begin(), p.values.end());
      checked = {*lo, *hi};
    }
    for (double v : checked) {
      try {
        fields.at(p.path).set(v);
        for (const std::string& t : p.tied) fields.at(t).set(v);
        trial.validate_fields();
      } catch (const InvalidParameter& e) {
        reader_.fail(where, key, "holds " + fmt(v) + ", which the study refuses: " + e.what());
      }
    }
  }

  void read_distribution(SweepParameter& p) {
    for (const char* k : {"values", "linspace", "logspace"})
      if (const toml::node* n = table_.get(k))
        reader_.fail(*n, k, "belongs to grid sweeps; monte_carlo / latin_hypercube / sobol_sequence take a distribution");
    std::string kind = "uniform", tolerance;
    reader_.text("distribution", kind, "");
    reader_.text("tolerance", tolerance, "");
    double low = NAN, high = NAN, std_abs = NAN, relative = NAN, mean = NAN;
    reader_.number("low", low, "", "");
    reader_.number("high", high, "", "");
    reader_.number("std", std_abs, "", "");
    reader_.number("relative_std", relative, "", "");
    reader_.number("mean", mean, "", "");
    const double nominal = std::isnan(mean) ? p.nominal : mean;
    DistributionSpec& d = p.distribution;
    auto node = [&](const char* k) -> const toml::node& { return *table_.get(k); };
    auto need_std = [&](const char* what) {
      if (!std::isnan(std_abs) && !std::isnan(relative))
        reader_.fail(node("relative_std"), "relative_std", "give std or relative_std, not both");
      if (std::isnan(std_abs) && std::isnan(relative))
        fail_table(std::string(what) + " needs std or relative_std");
      if (!std::isnan(std_abs) && !(std_abs >= 0)) reader_.fail(node("std"), "std", "must be >= 0");
      if (!std::isnan(relative) && !(relative >= 0))
        reader_.fail(node("relative_std"), "relative_std", "must be >= 0");
      return std::isnan(std_abs) ? relative * std::abs(nominal) : std_abs;
    };
    if (kind == "uniform") {
      d.kind = Distribution::uniform;
      if (!tolerance.empty()) {
        Tolerance t;
        if (!parse_tolerance(tolerance, t))
          reader_.fail(node("tolerance"), "tolerance", "must read like \"± 5 %\" or \"± 0.3\"");
        if (!(t.value >= 0)) reader_.fail(node("tolerance"), "tolerance", "must be >= 0");
        const double half = t.percent ? std::abs(nominal) * t.value / 100.0 : t.value;
        d.low = nominal - half;
        d.high = nominal + half;
        p.description = "uniform " + fmt(d.low) + " .. " + fmt(d.high) + " (" + fmt(nominal) + " " + trim(tolerance) + ")";
      } else if (!std::isnan(low) && !std::isnan(high)) {
        d.low = low;
        d.high = high;
        p.description = "uniform " + fmt(low) + " .. " + fmt(high);
      } else {
        fail_table("a uniform distribution needs tolerance = \"± x %\" or low and high");
      }
      if (!(d.low <= d.high)) fail_table("uniform bounds inverted: low = " + fmt(d.low) + " > high = " + fmt(d.high));
    } else if (kind == "normal" || kind == "truncated_normal") {
      d.mean = nominal;
      d.std = need_std(kind.c_str());
      if (kind == "normal") {
        d.kind = Distribution::normal;
        p.description = "normal mean " + fmt(d.mean) + ", std " + fmt(d.std);
      } else {
        d.kind = Distribution::truncated_normal;
        d.low = std::isnan(low) ? -INFINITY : low;
        d.high = std::isnan(high) ? INFINITY : high;
        if (std::isnan(low) && std::isnan(high)) fail_table("truncated_normal needs low and/or high");
        if (!(d.low < d.high)) fail_table("truncation bounds inverted: low = " + fmt(d.low) + " >= high = " + fmt(d.high));
        if (!(d.std > 0)) fail_table("truncated_normal needs std > 0");
        const double mass = truncation_mass((d.low - d.mean) / d.std, (d.high - d.mean) / d.std);
        if (!(mass > 1e-12)) fail_table("the truncation interval holds no probability mass of the normal");
        p.description = "normal mean " + fmt(d.mean) + ", std " + fmt(d.std) + " truncated to " + fmt(d.low) +
                        " .. " + fmt(d.high);
      }
    } else if (kind == "lognormal") {
      d.kind = Distribution::lognormal;
      if (!(nominal > 0)) fail_table("lognormal needs a positive nominal (mean), got " + fmt(nominal));
      const double s = need_std("lognormal");
      const double r = s / nominal;
      d.sigma_ln = std::sqrt(std::log1p(r * r));
      d.median = nominal / std::sqrt(1 + r * r);
      p.description = "lognormal mean " + fmt(nominal) + ", std " + fmt(s);
    } else {
      reader_.fail(node("distribution"), "distribution",
                   "must be one of: uniform, normal, truncated_normal, lognormal" +
                       did_you_mean(kind, {"uniform", "normal", "truncated_normal", "lognormal"}));
    }
  }

  const toml::table& table_;
  std::string file_, prefix_;
  StudyDefinition& study_;
  SweepMethod method_;
  TomlReader reader_;
};

// [sweep] bootstrap: resamples of the bootstrap intervals of the designs that estimate
// indices (sobol, morris); refused for the other methods.
void read_bootstrap(const toml::table& t, TomlReader& reader, SweepDefinition& sweep) {
  const toml::node* n = t.get("bootstrap");
  if (!n) return;
  const bool takes = sweep.method == SweepMethod::sobol || sweep.method == SweepMethod::morris;
  const auto v = n->value<int64_t>();
  if (!v || !n->is_integer()) reader.fail(*n, "bootstrap", "must be an integer");
  if (!takes) reader.fail(*n, "bootstrap", "applies to sobol and morris sweeps only (their index intervals)");
  if (*v < 0 || *v > SweepDefinition::kMaxBootstrap)
    reader.fail(*n, "bootstrap",
                "must be 0 (no intervals) .. " + std::to_string(SweepDefinition::kMaxBootstrap) + " resamples");
  sweep.bootstrap = *v;
  int marked = 0;
  reader.integer("bootstrap", marked, "", "");  // marks the key as known
}

}  // namespace

bool parse_tolerance(const std::string& text, Tolerance& out) {
  std::string s = trim(text);
  if (s.rfind("nominal", 0) == 0) s = trim(s.substr(7));
  for (const char* pm : {"±", "+/-", "+-"}) {
    if (s.rfind(pm, 0) == 0) {
      s = trim(s.substr(std::string(pm).size()));
      std::istringstream in(s);
      double v;
      if (!(in >> v)) return false;
      std::string rest;
      std::getline(in, rest);
      rest = trim(rest);
      if (rest == "%") out.percent = true;
      else if (!rest.empty()) return false;
      else out.percent = false;
      out.value = v;
      return std::isfinite(v);
    }
  }
  return false;
}

namespace {

// [[sweep.outer]] of a nested sweep: grid entries (path, values | linspace | logspace, tie,
// applies_to), read by the grid's ParameterReader. Refused on every other method.
void parse_outer(TomlReader& reader, const toml::table& t, StudyDefinition& study, SweepDefinition& sweep) {
  const toml::node* outer = reader.take("outer");
  if (sweep.method != SweepMethod::nested) {
    if (outer)
      reader.fail(*outer, "outer", std::string("belongs to nested sweeps (method = \"nested\"), not to ") +
                                       to_string(sweep.method) + " sweeps");
    return;
  }
  if (!outer)
    throw StudyFileError(study.file, position_of(t), "sweep.outer", "",
                         "a nested sweep needs [[sweep.outer]] entries (the outer grid of design keys)");
  const toml::array* a = outer->as_array();
  if (!a || a->empty()) reader.fail(*outer, "outer", "must be an array of tables: [[sweep.outer]]");
  int i = 0;
  for (const toml::node& e : *a) {
    const toml::table* pt = e.as_table();
    if (!pt) reader.fail(e, "outer", "entries must be tables: [[sweep.outer]]");
    ParameterReader pr(*pt, study.file, "sweep.outer[" + std::to_string(i++) + "].", study, SweepMethod::grid);
    sweep.outer.push_back(pr.read());
  }
}

}  // namespace

SweepDefinition parse_sweep(const toml::node* node, StudyDefinition& study) {
  SweepDefinition sweep;
  if (!node) return sweep;
  const toml::table* t = node->as_table();
  if (!t) throw StudyFileError(study.file, position_of(*node), "sweep", "", "must be a table");
  TomlReader reader(t, "sweep.", study.file, study.positions);
  std::string method = "single";
  reader.text("method", method, "");
  const std::vector<std::pair<std::string, SweepMethod>> methods = {
      {"single", SweepMethod::single},
      {"grid", SweepMethod::grid},
      {"monte_carlo", SweepMethod::monte_carlo},
      {"latin_hypercube", SweepMethod::latin_hypercube},
      {"sobol_sequence", SweepMethod::sobol_sequence},
      {"sobol", SweepMethod::sobol},
      {"morris", SweepMethod::morris},
      {"nested", SweepMethod::nested}};
  const auto known = std::find_if(methods.begin(), methods.end(), [&](const auto& m) { return m.first == method; });
  if (known == methods.end()) {
    std::vector<std::string> names;
    for (const auto& m : methods) names.push_back(m.first);
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    reader.fail(*t->get("method"), "method", "must be one of: " + list + did_you_mean(method, names));
  }
  sweep.method = known->second;
  int samples = 0;
  const toml::node* samples_node = t->get("samples");
  if (samples_node) {
    const auto v = samples_node->value<int64_t>();
    if (!v || !samples_node->is_integer()) reader.fail(*samples_node, "samples", "must be an integer");
    if (*v < 1) reader.fail(*samples_node, "samples", "must be >= 1");
    if (*v > SweepDefinition::kMaxSamples)
      reader.fail(*samples_node, "samples",
                  "is above the limit of " + std::to_string(SweepDefinition::kMaxSamples) +
                      " samples per study (split it into shards or several studies)");
    sweep.samples = *v;
  }
  reader.integer("samples", samples, "", "");  // marks the key as known
  const bool random = sweep.method == SweepMethod::monte_carlo || sweep.method == SweepMethod::latin_hypercube ||
                      sweep.method == SweepMethod::sobol_sequence || sweep.method == SweepMethod::sobol ||
                      sweep.method == SweepMethod::morris;
  const bool nested = sweep.method == SweepMethod::nested;
  if (random && !samples_node)
    throw StudyFileError(study.file, position_of(*t), "sweep.samples", "",
                         sweep.method == SweepMethod::morris
                             ? "morris sweeps need samples = <trajectories r>, r >= 2"
                             : "monte_carlo, latin_hypercube, sobol_sequence and sobol sweeps need samples = <count>");
  if (nested && !samples_node)
    throw StudyFileError(study.file, position_of(*t), "sweep.samples", "",
                         "nested sweeps need samples = <inner Monte Carlo samples per outer point>");
  if (!random && !nested && samples_node)
    reader.fail(*samples_node, "samples",
                "applies to monte_carlo, latin_hypercube, sobol_sequence and sobol only, and to morris (trajectories) "
                "and nested (inner samples)");
  if (sweep.method == SweepMethod::sobol && samples_node) {
    const long long n = sweep.samples;
    if (n < 2 || (n & (n - 1)) != 0)
      reader.fail(*samples_node, "samples",
                  "is the base size N of a sobol sweep and must be a power of two >= 2 (the Sobol points 0 .. N-1 "
                  "of a power-of-two N form a net: every elementary interval holds its share of the points)");
  }
  // morris: samples = r trajectories (r >= 2: sigma needs two effects); levels = p of the grid.
  if (sweep.method == SweepMethod::morris && sweep.samples < 2)
    reader.fail(*samples_node, "samples", "is the number of Morris trajectories r, which must be >= 2");
  if (const toml::node* levels = reader.take("levels")) {
    const auto v = levels->value<int64_t>();
    if (sweep.method != SweepMethod::morris) reader.fail(*levels, "levels", "applies to morris sweeps only");
    if (!v || !levels->is_integer() || *v < 2 || *v % 2 != 0 || *v > SweepDefinition::kMaxMorrisLevels)
      reader.fail(*levels, "levels",
                  "must be an even integer in 2 .. " + std::to_string(SweepDefinition::kMaxMorrisLevels) +
                      " (the Morris grid's levels p)");
    sweep.morris_levels = static_cast<int>(*v);
  }
  read_bootstrap(*t, reader, sweep);
  if (const toml::node* params = reader.take("parameter")) {
    const toml::array* a = params->as_array();
    if (!a) reader.fail(*params, "parameter", "must be an array of tables: [[sweep.parameter]]");
    if (sweep.method == SweepMethod::sobol &&
        2 * static_cast<long long>(a->size()) > SweepDefinition::kMaxSobolDimensions)
      throw StudyFileError(study.file, position_of(*params), "sweep.parameter", "",
                           "has " + std::to_string(a->size()) + " entries; a sobol sweep takes at most " +
                               std::to_string(SweepDefinition::kMaxSobolDimensions / 2) +
                               " (its 2P-dimensional Sobol points use Boost's Joe-Kuo direction numbers)");
    if (sweep.method == SweepMethod::sobol_sequence &&
        static_cast<long long>(a->size()) > SweepDefinition::kMaxSobolDimensions)
      throw StudyFileError(study.file, position_of(*params), "sweep.parameter", "",
                           "has " + std::to_string(a->size()) + " entries; a sobol_sequence sweep takes at most " +
                               std::to_string(SweepDefinition::kMaxSobolDimensions) +
                               " (the dimensions of Boost's Joe-Kuo direction numbers)");
    int i = 0;
    for (const toml::node& e : *a) {
      const toml::table* pt = e.as_table();
      if (!pt) reader.fail(e, "parameter", "entries must be tables: [[sweep.parameter]]");
      ParameterReader pr(*pt, study.file, "sweep.parameter[" + std::to_string(i++) + "].", study, sweep.method);
      sweep.parameters.push_back(pr.read());
    }
  }
  parse_outer(reader, *t, study, sweep);
  if (sweep.method != SweepMethod::single && sweep.parameters.empty())
    throw StudyFileError(study.file, position_of(*t), "sweep", "",
                         std::string(to_string(sweep.method)) + " sweep without [[sweep.parameter]] entries");
  if (sweep.method == SweepMethod::single && !sweep.parameters.empty())
    throw StudyFileError(study.file, position_of(*t), "sweep.method", "\"single\"",
                         "has [[sweep.parameter]] entries; use grid, monte_carlo, latin_hypercube or sobol_sequence");
  // A path may be varied once only (directly or tied).
  std::vector<std::string> seen;
  for (const auto& p : sweep.parameters)
    for (const auto& path : [&] { auto v = p.tied; v.push_back(p.path); return v; }())
      if (std::find(seen.begin(), seen.end(), path) != seen.end())
        throw StudyFileError(study.file, p.position, "sweep.parameter", "\"" + path + "\"",
                             "is varied twice (directly or through tie)");
      else
        seen.push_back(path);
  // Nested: an outer key is neither an inner key nor another outer key (directly or tied).
  std::vector<std::string> outer_seen;
  for (const auto& p : sweep.outer)
    for (const auto& path : [&] { auto v = p.tied; v.insert(v.begin(), p.path); return v; }()) {
      if (std::find(seen.begin(), seen.end(), path) != seen.end())
        throw StudyFileError(study.file, p.position, "sweep.outer", "\"" + path + "\"",
                             "is also an inner [[sweep.parameter]] key (directly or through tie); a key is either "
                             "an outer design key or an inner tolerance");
      if (std::find(outer_seen.begin(), outer_seen.end(), path) != outer_seen.end())
        throw StudyFileError(study.file, p.position, "sweep.outer", "\"" + path + "\"",
                             "is varied twice (directly or through tie)");
      outer_seen.push_back(path);
    }
  if (sweep.method == SweepMethod::morris && sweep.sample_count() > SweepDefinition::kMaxSamples)
    reader.fail(*samples_node, "samples",
                "gives " + std::to_string(sweep.samples) + " x " + std::to_string(sweep.parameters.size() + 1) +
                    " = r (P + 1) samples, above the limit of " + std::to_string(SweepDefinition::kMaxSamples));
  if ((sweep.method == SweepMethod::grid || sweep.method == SweepMethod::nested) &&
      sweep.sample_count() > SweepDefinition::kMaxSamples) {
    std::string counts;
    for (const auto& p : sweep.method == SweepMethod::nested ? sweep.outer : sweep.parameters)
      counts += (counts.empty() ? "" : " x ") + std::to_string(p.values.size());
    if (sweep.method == SweepMethod::nested)
      throw StudyFileError(study.file, position_of(*t), "sweep", "",
                           "the nested design has " + counts + " outer points x " + std::to_string(sweep.samples) +
                               " inner samples, above the limit of " + std::to_string(SweepDefinition::kMaxSamples) +
                               " samples");
    throw StudyFileError(study.file, position_of(*t), "sweep", "",
                         "the grid has " + counts + " points, above the limit of " +
                             std::to_string(SweepDefinition::kMaxSamples) + " samples");
  }
  sweep.copula = parse_copula(reader.take("copula"), sweep, study.file, study.positions);
  reader.finish();
  return sweep;
}

}  // namespace buckle::study
