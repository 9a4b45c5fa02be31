#pragma once
// The sample plan of a study: which values every varied parameter takes in every sample.
//
// Order ("plan order", the index of a sample):
//   single           one sample, the nominal study
//   grid             cartesian product, the LAST parameter varying fastest (row-major, like
//                    nested loops in the order the parameters are written)
//   monte_carlo      sample i draws u_ij from its own stream RandomStream(seed, i), draw j for
//                    parameter j, and maps it through the parameter's inverse CDF
//   latin_hypercube  per parameter j the n strata [k/n, (k+1)/n) are assigned to samples by a
//                    permutation pi_j drawn from RandomStream(seed, 2^62 + j) (Fisher-Yates);
//                    sample i takes u_ij = (pi_j(i) + v_ij) / n with v_ij from its own stream
//   sobol_sequence   quasi-random: u_ij is coordinate j of point i + 1 of the unscrambled Sobol
//                    sequence x_0 = 0, x_1 = (1/2, ..., 1/2), x_2, ... (Gray-code order, Joe-Kuo
//                    new-joe-kuo-6.21201 direction numbers: boost::random::sobol, the table SciPy's
//                    qmc.Sobol(scramble=False) uses too; SciPy's random(n + 1)[1:]). The all-zero
//                    x_0 is skipped: u = 0 maps to -inf for unbounded distributions, and every
//                    later point has all coordinates in (0, 1). Boost's engine starts at x_1, so
//                    sample i is engine.seed(i). u_ij goes through the parameter's inverse CDF as
//                    for monte_carlo. The values depend on i only (no seed); at most
//                    kMaxSobolDimensions parameters. The sample's own stream (seed(i)) still
//                    comes from the study seed, as for the other methods.
//   sobol            a Saltelli design (saltelli_design.h): plan index i is group i / (P + 2),
//                    role i % (P + 2): A_k, B_k, then A_k with column j from B_k; A and B are the
//                    halves of the scrambled points 0 .. N-1 of a 2P-dimensional Sobol sequence
//   nested           plan index i = inner sample k = i / n_outer at outer point o = i % n_outer
//                    (nested_design.h): columns outer (the grid point o, in grid order) then
//                    inner (monte_carlo row k of the same seed: common random numbers across the
//                    outer points); seed(i) = RandomStream(seed, k).key(), the inner sample's
//                    key, so that what the evaluation draws is common to the outer points too
//   morris           Morris elementary-effects trajectories (morris_design.h): sample i is point
//                    i % (P + 1) of trajectory i / (P + 1), each trajectory drawn from its own
//                    stream RandomStream(seed, kMorrisTrajectoryStream + t); u_ij =
//                    (level + 1/2) / p through the parameter's inverse CDF
// With [sweep.copula] the u of the copula's parameters pass through the Gaussian copula before
// their inverse CDFs (gaussian_copula.h); value(i, j) of such a parameter computes the sample's
// whole row.
// A --samples N override keeps the first N samples (grid: in plan order; Monte Carlo: the first
// N streams, identical to a full run's first N; LHS: a fresh N-sample hypercube; Sobol: the first
// N points; sobol and morris: the first N plan rows, at most N (P + 2) resp. r (P + 1), like a
// grid; nested: the first N plan rows, every outer point with about N / n_outer inner samples).
//
// Memory: single, grid, Monte Carlo, Sobol and nested plans store nothing per sample (Sobol: 64 direction
// numbers per parameter); a sample's values and
// stream key are computed when asked for (a grid index decomposed into its value positions, a
// Monte Carlo sample's draws replayed from its counter-based stream: a few ns per draw), so a
// sweep's memory does not grow with its sample count. Only a Latin hypercube keeps its n x P
// values: its permutations couple all samples.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/io/design_layout.h"
#include "engine/study/sweep_definition.h"

namespace buckle::study {

struct SobolSequence;   // the Boost engine of a sobol_sequence plan (sampling.cc)
struct SaltelliDesign;  // method sobol (saltelli_design.h)
struct MorrisDesign;    // method morris (morris_design.h)
struct GaussianCopula;  // [sweep.copula] (gaussian_copula.h)

class SamplePlan {
 public:
  SweepMethod method = SweepMethod::single;
  std::vector<std::string> names;   // primary paths, one per varied parameter (columns)
  std::vector<std::string> units;
  long long samples = 1;

  // Value of `parameter` (column) in sample `sample` (0 <= sample < samples).
  double value(long long sample, size_t parameter) const;
  // All parameters of one sample, in column order.
  std::vector<double> row(long long sample) const;
  // Stream key of the sample: RandomStream(study seed, sample).key().
  uint64_t seed(long long sample) const;
  // Doubles the plan holds per sample (0 except for a Latin hypercube), for tests.
  size_t stored_values() const { return stored_.size(); }

 private:
  friend SamplePlan build_plan(const SweepDefinition& sweep, uint64_t seed, long long limit);
  uint64_t study_seed_ = 0;
  std::vector<SweepParameter> parameters_;  // grid values and distributions
  std::vector<double> stored_;              // latin_hypercube: [samples x P], row-major
  std::shared_ptr<const SobolSequence> sobol_;  // sobol_sequence: the engine at x_1, copied per query
  std::shared_ptr<const SaltelliDesign> saltelli_;
  std::shared_ptr<const MorrisDesign> morris_;
  std::shared_ptr<const GaussianCopula> copula_;
  std::vector<SweepParameter> outer_;  // nested: the outer grid
  long long bootstrap_ = 0;
  int morris_levels_ = 0;
  // The inner parameters' (parameters_) values of monte_carlo sample k: draw j of the stream
  // RandomStream(study seed, k) through parameter j's inverse CDF (after the Gaussian copula, if
  // the study has one). Method monte_carlo's rows and a nested design's inner values (common
  // random numbers) both come from here.
  std::vector<double> monte_carlo_row(long long k) const;

 public:
  // What /summary needs to know of the plan's structure (io/design_layout.h).
  io::DesignLayout design_layout() const;
};

// limit > 0 overrides the sample count (see above). The sweep was validated when parsed.
SamplePlan build_plan(const SweepDefinition& sweep, uint64_t seed, long long limit = 0);

// The sample count of build_plan(sweep, seed, limit) without building it (a --samples limit
// caps a grid at its size and sets a random sweep's).
long long plan_size(const SweepDefinition& sweep, long long limit);

}  // namespace buckle::study
