#pragma once
// What /summary needs to know about a sample plan beyond its rows (io/summary.h): which plan
// indices form a Saltelli group or a Morris trajectory, and how a nested design's plan indices
// split into outer points and inner samples. Built by study::SamplePlan::design_layout()
// (sampling/sampling.h); io knows no study types.
//
//   independent  every row stands alone (single, grid, monte_carlo, latin_hypercube,
//                sobol_sequence): only the statistics of summary.h
//   saltelli     method sobol: plan index i is group i / (P + 2), role i % (P + 2)
//                (sampling/saltelli_design.h)
//   morris       method morris: plan index i is trajectory i / (P + 1), step i % (P + 1)
//                (sampling/morris_design.h)
//   nested       method nested: plan index i is inner sample i / n_outer of outer point
//                i % n_outer (sampling/nested_design.h)
// Independently of the kind, a [sweep.copula] (sampling/gaussian_copula.h) makes some columns
// dependent: /summary/copula records it and their realised rank correlation (copula_summary.h).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace buckle::io {

enum class DesignKind { independent, saltelli, morris, nested };

// Morris: the step s -> s + 1 of a trajectory changes `factor` (a column), its level v by
// direction * Delta (+1 or -1; sampling/morris_design.h).
struct MorrisStep {
  std::size_t factor = 0;
  int direction = 1;
};

// The Gaussian copula of a plan, as /summary/copula stores it: the results file's columns of
// its k parameters (positions in /samples/parameter_names, in the copula's order) and its two
// k x k matrices, row-major. No columns: the plan has no copula.
struct CopulaLayout {
  std::vector<std::size_t> columns;
  std::vector<double> rank_correlation;    // requested Spearman rank correlation rho_S
  std::vector<double> normal_correlation;  // the copula's R_ab = 2 sin(pi rho_S,ab / 6)
  bool present() const { return !columns.empty(); }
  bool operator==(const CopulaLayout& o) const {
    return columns == o.columns && rank_correlation == o.rank_correlation && normal_correlation == o.normal_correlation;
  }
  bool operator!=(const CopulaLayout& o) const { return !(*this == o); }
};

struct DesignLayout {
  DesignKind kind = DesignKind::independent;
  std::size_t n_parameters = 0;        // the design's varied columns (nested: the inner ones, after the outer)
  long long groups = 0;                // saltelli: base size N; morris: trajectories r; nested: inner samples
  std::size_t n_outer_parameters = 0;  // nested: the outer columns (the first ones of the file)
  long long outer_points = 0;          // nested: points of the outer grid
  std::vector<double> outer_values;    // nested: [outer_points x n_outer_parameters], grid order
  int morris_levels = 0;               // morris: grid levels p in the unit cube
  long long bootstrap = 0;             // saltelli, morris: resamples of the bootstrap intervals
  uint64_t seed = 0;                   // the study seed: the bootstrap's streams
  // saltelli: the outputs to estimate indices of (the evaluated ones, sobol_indices.h)
  std::vector<std::string> quantities;
  int64_t plan_samples = 0;            // morris: rows of the plan (r (P + 1), or a --samples limit)
  // morris: the P steps of trajectory t (from the plan, not from the rows' values)
  std::function<std::vector<MorrisStep>(long long trajectory)> morris_steps;
  uint64_t morris_bootstrap_key = 0;   // morris: seeds the bootstrap (io/morris_effects.h)
  CopulaLayout copula;                 // [sweep.copula], any kind
};

}  // namespace buckle::io
