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
// A --samples N override keeps the first N samples (grid: in plan order; Monte Carlo: the first
// N streams, identical to a full run's first N; LHS: a fresh N-sample hypercube).

#include <cstdint>
#include <string>
#include <vector>

#include "engine/study/sweep_definition.h"

namespace buckle::study {

struct SamplePlan {
  SweepMethod method = SweepMethod::single;
  std::vector<std::string> names;   // primary paths, one per varied parameter (columns)
  std::vector<std::string> units;
  long long samples = 1;
  std::vector<double> values;       // [samples x names.size()], row-major
  std::vector<uint64_t> seeds;      // [samples] stream key of each sample

  double value(long long sample, size_t parameter) const {
    return values[static_cast<size_t>(sample) * names.size() + parameter];
  }
};

// limit > 0 overrides the sample count (see above). Throws StudyFileError-free
// std::invalid_argument only on internal misuse; the sweep was validated when parsed.
SamplePlan build_plan(const SweepDefinition& sweep, uint64_t seed, long long limit = 0);

}  // namespace buckle::study
