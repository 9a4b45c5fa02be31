#pragma once
// What /summary needs to know about a sample plan beyond its rows (io/summary.h): which plan
// indices form a Saltelli group or a Morris trajectory, and how a nested design's plan indices
// split into outer points and inner samples. Built from the plan by study::design_layout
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
#include <vector>

namespace buckle::io {

enum class DesignKind { independent, saltelli, morris, nested };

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
  int morris_levels = 0;               // morris: grid levels p in the unit cube
  long long bootstrap = 0;             // saltelli, morris: resamples of the bootstrap intervals
  uint64_t seed = 0;                   // the study seed: the bootstrap's streams
  CopulaLayout copula;                 // [sweep.copula], any kind
};

}  // namespace buckle::io
