#pragma once
// [sweep] and [evaluate] of a study file.
//
//   [sweep]
//   method = "grid"            # single | grid | monte_carlo | latin_hypercube | sobol_sequence
//                              # | sobol (Sobol indices) | morris (screening) | nested (outer x inner)
//   samples = 1000             # monte_carlo, latin_hypercube, sobol_sequence: samples;
//                              # sobol: base size N (plan: N (P + 2) rows); morris: trajectories r
//                              # (plan: r (P + 1) rows); nested: inner samples per outer point
//   levels = 4                 # morris: levels p of the grid (even, >= 2)
//   bootstrap = 1000           # sobol, morris: resamples of the indices' 95 % intervals
//                              # (0: none; at most kMaxBootstrap); refused for other methods
//                              # sobol: samples must be a power of two >= 2, 2P <= 3667
//
//   [[sweep.parameter]]        # one entry per varied study key
//   path = "model.support_A.k_r_y"      # any numeric key of the file
//   # grid: one of
//   values = [100.0, 150.0, 192.4]
//   linspace = [start, stop, count]
//   logspace = [start, stop, count]     # start, stop are values (> 0), not exponents
//   # monte_carlo / latin_hypercube / sobol_sequence: a distribution around the nominal (the study's value of
//   # `path`, or `nominal = ...`):
//   distribution = "uniform"            # uniform | normal | truncated_normal | lognormal
//   tolerance = "± 5 %"                 # uniform: nominal ± 5 % (or "± 0.3" in the key's unit)
//   low = ..., high = ...               # uniform bounds; truncated_normal truncation bounds
//   std = ... | relative_std = 0.02     # normal, truncated_normal, lognormal
//   tie = ["model.support_A.k_r_z"]     # keys that take the same value (symmetric studies)
//   applies_to = "truth"                # model.* keys: truth (default) | design | both
//
// What a sample changes: by default a model.* tolerance changes the *truth* model only and the
// controller stays designed on the nominal model (a robustness study); `applies_to = "both"`
// redesigns the controller on the perturbed model, "design" perturbs only the design model.
// Keys outside [model] (imperfection, load, controller, simulation) apply to the one
// evaluation they belong to.
//
//   [evaluate]
//   mode = "ramp"      # ramp | eigen | both: F_max from the ramp, F_max_eigen, or both
//   passive = true     # also run the passive ramp (F_adm_passive)
//   traces = 1         # keep load-deflection traces of this many samples
//   trace_selection = "first"   # first (the first samples in plan order) | worst (lowest F_max)
//   [evaluate.margins]          # MarginParameters below

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "engine/model/field_visitor.h"
#include "engine/study/distributions.h"
#include "engine/study/study_file_error.h"
#include "engine/study/toml_reader.h"

namespace buckle::study {

enum class SweepMethod { single, grid, monte_carlo, latin_hypercube, sobol_sequence, sobol, morris, nested };
enum class AppliesTo { truth, design, both };

struct SweepParameter {
  std::string path;
  std::vector<std::string> tied;   // further paths that receive the same value
  std::string unit;
  AppliesTo applies_to = AppliesTo::truth;
  std::vector<double> values;      // grid
  DistributionSpec distribution;   // monte_carlo / latin_hypercube / sobol_sequence
  double nominal = 0;
  std::string description;         // e.g. "uniform 182.8 .. 202.0 (192.4 ± 5 %)"
  SourcePosition position;
};

// [sweep.copula]: a Gaussian copula over some of the distribution parameters (their inputs
// become dependent; the marginals stay as given, Nataf transform in sampling/).
struct CopulaSpec {
  std::vector<std::size_t> columns;        // positions in SweepDefinition::parameters
  std::vector<double> rank_correlation;    // requested Spearman matrix, k x k row-major
  std::vector<double> normal_correlation;  // the copula's matrix R_ij = 2 sin(pi rho_S,ij / 6)
  SourcePosition position;
};

struct SweepDefinition {
  SweepMethod method = SweepMethod::single;
  long long samples = 1;                   // see the table above, per method
  std::vector<SweepParameter> parameters;  // nested: the inner parameters (distributions)
  std::vector<SweepParameter> outer;       // nested: the outer design keys (grid values)
  int morris_levels = 4;                   // morris: levels of the grid in the unit cube
  long long bootstrap = 1000;              // sobol, morris: resamples of the bootstrap intervals
  std::optional<CopulaSpec> copula;        // monte_carlo, latin_hypercube, sobol_sequence, nested

  // The varied keys in the order of the results file's columns: outer (nested) then parameters.
  std::vector<SweepParameter> columns() const;

  static constexpr long long kMaxSamples = 10'000'000;
  // Parameters of a sobol_sequence sweep: the dimensions of Boost's Joe-Kuo table.
  static constexpr long long kMaxSobolDimensions = 3667;
  // levels of a morris sweep: even, 2 .. kMaxMorrisLevels; bootstrap (sobol, morris): 0 .. kMaxBootstrap
  // (each resample re-runs the estimators).
  static constexpr long long kMaxMorrisLevels = 1000;
  static constexpr long long kMaxBootstrap = 100'000;

  // Number of samples of the plan (grid: product of the value counts).
  long long sample_count() const;
};

const char* to_string(SweepMethod m);
const char* to_string(AppliesTo a);  // "truth" | "design" | "both", as in the study file
// What a results file stores for the parameter (/samples/parameter_applies_to): to_string of
// its applies_to for a model.* key, "" for other keys (they have one value for both models).
std::string applies_to_column(const SweepParameter& p);

enum class EvaluateMode { ramp, eigen, both };

// [evaluate.margins]: margins the frozen-load loop must keep (simulate/loop_margins.h). Set,
// they add F_max_robust_N (the largest load up to which the loop is stable and meets all of
// them) and, with a sensitivity peak, robust_ceiling_N (the load at which the sensitivity floor
// of the plant's RHP poles and zeros alone reaches the peak) to every sample.
//   sensitivity_peak = 4.0        # max ||S_i||_inf at the plant input; 0 = none; else > 1
//   zeta_higher = [0.001, 0.0045] # the loop must also hold with model.damping.zeta_higher at both ends
//   gain = [0.8, 1.25]            # ... and for every input gain in [lo, hi] (0 < lo <= 1 <= hi)
struct MarginParameters {
  double sensitivity_peak = 0.0;
  std::vector<double> zeta_higher;
  std::vector<double> gain;

  bool enabled() const { return sensitivity_peak > 0 || !zeta_higher.empty() || !gain.empty(); }
  void validate() const;

  template <class V>
  void visit(V& v) {
    v.number("sensitivity_peak", sensitivity_peak, "1", "max sensitivity peak at the plant input, 0 = none");
    v.number_list("zeta_higher", zeta_higher, "1", "[lo, hi]: zeta_higher range the loop must hold for");
    v.number_list("gain", gain, "1", "[lo, hi]: input gain range the loop must hold for");
  }
};
enum class TraceSelection { first, worst };

struct EvaluateParameters {
  EvaluateMode mode = EvaluateMode::ramp;
  bool passive = true;
  int traces = 0;
  TraceSelection trace_selection = TraceSelection::first;
  double eigen_scan_step_N = 500.0;
  double eigen_tolerance_N = 0.5;
  MarginParameters margins;

  void validate() const;

  template <class V>
  void visit(V& v) {
    v.choice("mode", mode,
             {{"ramp", EvaluateMode::ramp}, {"eigen", EvaluateMode::eigen}, {"both", EvaluateMode::both}},
             "what F_max is computed from");
    v.flag("passive", passive, "also run the passive ramp");
    v.integer("traces", traces, "1", "keep traces of this many samples");
    v.choice("trace_selection", trace_selection,
             {{"first", TraceSelection::first}, {"worst", TraceSelection::worst}}, "which samples keep traces");
    v.number("eigen_scan_step_N", eigen_scan_step_N, "N", "load step of the stability scan");
    v.number("eigen_tolerance_N", eigen_tolerance_N, "N", "width of the final bracket of F_max_eigen");
    v.table("margins", [&](auto& s) { margins.visit(s); });
  }
};

}  // namespace buckle::study
