#pragma once
// The plain records of the results file (layout v2: results_schema/results.v2.json and its
// README). The study layer converts its results into these; io knows nothing of control,
// simulate or study. SI units, unit in the name; NaN (kNotEvaluated) = "not evaluated". The
// per-sample outputs are declared once, in sample_outputs.h.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/design_layout.h"
#include "engine/io/sample_outputs.h"
#include "engine/io/spearman_interval.h"

namespace buckle::io {

// Byte lengths of the fixed-length (NUL-padded, UTF-8) string datasets and rewritable string
// attributes. Enum values, names and units longer than their length are refused (exception);
// messages are cut at a UTF-8 boundary to kMessageLength bytes ending in "...".
inline constexpr std::size_t kEnumLength = 32;      // status, outcomes, trace kind
inline constexpr std::size_t kUnitLength = 32;      // parameter_units
inline constexpr std::size_t kNameLength = 128;     // parameter_names, optimization variable names
inline constexpr std::size_t kMessageLength = 256;  // samples/message

// Root attributes (+ the dataset /study_text).
struct RootInfo {
  std::string buckle_version;
  std::string git_commit;
  std::string created_utc;             // ISO 8601 UTC "2025-01-31T12:00:00Z"; create() fills it if empty
  std::string study_name;
  std::string study_kind = "single";   // single | grid | monte_carlo | latin_hypercube | optimization
  std::string study_file;              // as given on the command line ("" for built-in defaults)
  std::string study_text;              // the whole study file; stored as the dataset /study_text
  std::vector<std::string> study_overrides;  // --set key=value, in order (/study_overrides;
                                       // none in a version 1 file); no line breaks
  std::string study_hash;              // study_hash(study_text, study_overrides) (study_hash.h):
                                       // create() computes it (a non-empty value that differs
                                       // is refused)
  int64_t schema_version = 0;          // of a file read; create() writes kCurrentResultsVersion
  int64_t seed = 0;
  std::string evaluate = "ramp";       // ramp | eigen | both
  int64_t shard_index = 1;             // 1-based K of N (1/1 for a full run)
  int64_t shard_count = 1;
  int64_t n_samples = 0;               // samples in the whole study (all shards)
};

// /nominal/gain_schedule (all empty for a passive study).
struct GainScheduleInfo {
  std::vector<double> design_loads_N;          // [n_d]
  std::vector<double> basis_load_N;            // [n_d]
  std::vector<std::array<double, 48>> K;       // [n_d], each the 4 x 12 gain row-major: K[d][i*12 + j]
  std::vector<double> care_relative_residual;  // [n_d]
};

// /nominal: nominal truth model and nominal design.
struct NominalInfo {
  double F_cr_N = kNotEvaluated;
  double F_cr_reduced_N = kNotEvaluated;        // NaN for a passive study
  double F_adm_static_N = kNotEvaluated;
  double admissible_deflection_m = kNotEvaluated;
  std::vector<double> natural_frequencies_Hz;   // [n_modes] (6 by default)
  std::vector<double> buckling_loads_N;         // [n_buckling_loads] (3 by default)
  std::vector<double> damping_ratios;           // [n_modes]
  GainScheduleInfo gain_schedule;
};

// One row of /samples: the sample's bookkeeping and its outputs (sample_outputs.h).
struct SampleRow : SampleOutputs {
  int64_t index = -1;                  // global sample index in the study's plan
  uint64_t seed = 0;
  std::vector<double> parameters;      // [n_parameters], units /samples/parameter_units
  std::string status = "pending";      // ok | error | pending
  std::string message;                 // cut to kMessageLength bytes when written
};

// One trace slot. All columns have the same length (rows); write_trace keeps the first
// `trace_capacity` rows. read_trace gives an unused slot (sample_index -1, no rows) unless all
// three header attributes are set (sample_index >= 0, kind, length > 0): a kill during the
// flush that writes them can commit some and not the others (results_schema/README.md).
struct TraceData {
  int64_t sample_index = -1;           // -1: unused slot
  std::string kind;                    // controlled | passive ("" if unused)
  std::vector<double> t_s, F_x_N, v_c_m, w_c_m;
  std::vector<std::array<double, 4>> u_N;     // F_y,A F_z,A F_y,B F_z,B
  std::vector<std::array<double, 4>> strain;  // eps_y1 eps_z1 eps_y2 eps_z2 (dimensionless)
};

// Statistics of one quantity (summary.h says how they are computed).
struct QuantityStats {
  int64_t count = 0;                   // finite values of ok rows the statistics are over
  double mean = kNotEvaluated;
  double std = kNotEvaluated;          // sample standard deviation (divisor count - 1)
  double min = kNotEvaluated;
  double max = kNotEvaluated;
  std::vector<double> quantile_levels; // [q] probabilities
  std::vector<double> quantiles;       // [q] numpy 'linear'
};

// One summarised output (sample_outputs.h, Summary::statistics): /summary/<name>/, its
// Spearman correlations /summary/<spearman>, the number of rows each is over
// /summary/<spearman>_n and their 95 % intervals /summary/<spearman>_ci (spearman_interval.h).
// spearman_n and spearman_ci are empty when read from a file that predates them (version 1, or
// version 2 written before they were added).
struct SummarisedQuantity {
  std::string name;                    // the output, e.g. F_max_N
  QuantityStats stats;
  std::vector<double> spearman;        // [n_parameters]
  std::vector<int64_t> spearman_n;     // [n_parameters] ok rows where parameter and output are finite
  std::vector<SpearmanInterval> spearman_ci;  // [n_parameters] (low, high), Fisher z
};

// One output's Sobol indices (/summary/sobol/<name>/, io/sobol_indices.h): per parameter the
// first-order (Saltelli 2010) and total (Jansen 1999) index and their 95 % bootstrap
// percentile intervals (NaN without bootstrap), over the complete groups of the Saltelli design.
struct SobolQuantity {
  std::string name;                               // the output, e.g. F_max_eigen_N
  std::vector<double> first_order;                // [n_parameters]
  std::vector<double> total;                      // [n_parameters]
  std::vector<std::array<double, 2>> first_order_ci;  // [n_parameters] (low, high)
  std::vector<std::array<double, 2>> total_ci;        // [n_parameters] (low, high)
  int64_t groups_used = 0;     // groups whose P + 2 rows are all ok with a finite value
  int64_t groups_dropped = 0;  // groups with a completed row that is not (failed or not finite)
};

// /summary/sobol: present for a sobol sweep (method = "sobol").
struct SobolData {
  int64_t base_size = 0;   // N, the design's groups
  int64_t bootstrap = 0;   // resamples of the intervals (0: none)
  std::vector<SobolQuantity> quantities;  // the evaluated outputs, FileLayout::sobol_quantities order
};

// /summary/nested (method nested, nested_summary.h): per outer point o of the outer grid
// (grid order), over the rows of that point: its outer values, n_error, and per summarised
// output the statistics of summary.h (count = ok rows with a finite value).
struct NestedQuantity {
  std::string name;                    // the output, e.g. F_max_N
  std::vector<QuantityStats> points;   // [n_outer_points]
};
struct NestedSummary {
  std::size_t n_outer_parameters = 0;
  std::vector<double> outer_values;    // [n_outer_points x n_outer_parameters] row-major
  std::vector<int64_t> n_error;        // [n_outer_points] completed rows with status error
  std::vector<NestedQuantity> quantities;  // summarised_outputs() order
  std::size_t points() const { return n_error.size(); }
};

// /summary/morris/<quantity>: the Morris screening measures of one output per parameter
// (morris_effects.h says how they are computed).
struct MorrisQuantity {
  std::string name;                    // F_max_N | F_max_eigen_N | F_adm_passive_N
  std::vector<double> mu;              // [n_parameters] mean elementary effect
  std::vector<double> mu_star;         // [n_parameters] mean |elementary effect|
  std::vector<double> sigma;           // [n_parameters] sample std of the effects (divisor count - 1)
  std::vector<int64_t> count;          // [n_parameters] effects they are over
  std::vector<std::array<double, 2>> mu_star_ci;  // [n_parameters] (low, high): bootstrap 95 % percentile interval of mu_star
};

// /summary/morris (method morris only).
struct MorrisSummary {
  int64_t levels = 0;                  // p
  int64_t trajectories = 0;            // trajectories of the plan, whole or partial (ceil(rows / (P + 1)))
  int64_t bootstrap = 0;               // resamples of the intervals (0: none, the intervals NaN)
  std::vector<MorrisQuantity> quantities;  // morris_quantities() order
};

// The outputs /summary/morris describes.
inline const std::vector<std::string>& morris_quantities() {
  static const std::vector<std::string> names = {"F_max_N", "F_max_eigen_N", "F_adm_passive_N"};
  return names;
}

// /summary/copula of a plan with a Gaussian copula (summary.h says how it is computed).
struct CopulaSummary {
  CopulaLayout layout;                            // the columns and the requested and normal matrices
  std::vector<double> realised_rank_correlation;  // [k x k] row-major, Spearman of the columns' values
  int64_t n = 0;                                  // the completed rows it is over
};

// /summary.
struct SummaryData {
  int64_t n_completed = 0;
  int64_t n_ok = 0;
  int64_t n_error = 0;
  std::vector<SummarisedQuantity> quantities = empty_quantities();  // summarised_outputs() order
  std::optional<SobolData> sobol;  // a sobol sweep's indices (summary.h)
  std::optional<NestedSummary> nested;  // /summary/nested: a nested design's files only
  std::optional<MorrisSummary> morris;  // /summary/morris: a morris study's screening measures
  std::optional<CopulaSummary> copula;  // /summary/copula (plans with [sweep.copula] only)
  // The quantity of output `name`; throws std::out_of_range if it is not summarised.
  SummarisedQuantity& at(std::string_view name) { return quantities.at(summarised_position(name)); }
  const SummarisedQuantity& at(std::string_view name) const { return quantities.at(summarised_position(name)); }

  static std::vector<SummarisedQuantity> empty_quantities() {
    std::vector<SummarisedQuantity> q;
    for (const std::string& name : summarised_outputs()) q.push_back({name, {}, {}, {}, {}});
    return q;
  }
};

// One row of /optimization/history.
struct OptimizationEntry {
  std::vector<double> variables;       // [n_optimization_variables]
  double objective = kNotEvaluated;
  double F_max_N = kNotEvaluated;
  std::string status = "pending";      // ok | error | pending
  double time_s = kNotEvaluated;
};

// /optimization/best.
struct OptimizationBest {
  std::vector<double> variables;       // [n_optimization_variables]
  double F_max_N = kNotEvaluated;
  double F_max_confirmed_N = kNotEvaluated;
  double objective = kNotEvaluated;
};

// Which sample each row of a file holds, as arithmetic: row p holds sample first + p * step (a
// shard K of N: first K - 1, step N; a whole study: 0, 1). first < 0: not given. A rule instead
// of a list, so that creating a file keeps nothing per row in memory.
struct SampleIndexRule {
  int64_t first = -1;
  int64_t step = 1;
  bool given() const { return first >= 0; }
  int64_t at(int64_t row) const { return first + row * step; }
  // Rows whose sample is below n_samples, i.e. the rows a file of a plan of n_samples holds:
  // ceil((n_samples - first) / step), 0 if n_samples <= first.
  int64_t rows_below(int64_t n_samples) const {
    return n_samples > first ? (n_samples - first + step - 1) / step : 0;
  }
};

// The rule of shard K of N (shard_index K, shard_count N; 1/1 for a whole study): samples
// K - 1, K - 1 + N, K - 1 + 2 N, ... (i mod N = K - 1).
inline SampleIndexRule shard_index_rule(int64_t shard_index, int64_t shard_count) {
  return {shard_index - 1, shard_count};
}

// Sizes of everything pre-allocated at creation.
struct FileLayout {
  int64_t n_samples_in_file = 0;                 // rows of /samples
  std::vector<std::string> parameter_names;      // [p] study paths, <= kNameLength bytes
  std::vector<std::string> parameter_units;      // [p] <= kUnitLength bytes
  // [p] truth | design | both | "" (not a model.* key), /samples/parameter_applies_to; empty:
  // "" for every column (and so read from a version 1 file).
  std::vector<std::string> parameter_applies_to;
  int n_trace_slots = 0;
  int64_t trace_capacity = 0;                    // rows per slot
  std::vector<double> quantile_levels = {0.05, 0.25, 0.5, 0.75, 0.95};
  int optimization_capacity = 0;                 // 0: no /optimization group
  bool morris_summary = false;                   // /summary/morris (a morris study)
  std::vector<std::string> optimization_variable_names;
  // Optional: the global sample index of each row, written at creation (resume then knows
  // which sample a pending row is). Not given: /samples/index stays -1 until write_row sets it.
  // When given, write_row refuses a row whose index differs.
  SampleIndexRule sample_index;
  // A sobol sweep: the outputs /summary/sobol holds indices of (sobol_indices.h); empty: no
  // /summary/sobol group.
  std::vector<std::string> sobol_quantities;
  // A nested design's outer grid (/summary/nested, dimensions n_outer_points and
  // n_outer_parameters); 0 points: no /summary/nested group.
  int64_t nested_outer_points = 0;
  int64_t nested_outer_parameters = 0;
  // /summary/copula, written at creation (columns index parameter_names); none: no such group.
  CopulaLayout copula;
};

}  // namespace buckle::io
