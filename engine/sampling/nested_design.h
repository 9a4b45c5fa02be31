#pragma once
// The index arithmetic of a nested design ([sweep] method = "nested"): an outer grid of design
// keys ([[sweep.outer]]) times an inner Monte Carlo of tolerances ([[sweep.parameter]],
// `samples` per outer point).
//
// Plan index i (0 <= i < samples x n_outer) is
//   inner sample k = i / n_outer,   outer point o = i % n_outer,
// so the outer points vary fastest: the first m n_outer rows (a partial run, `--samples N`)
// cover every outer point with m inner samples. The outer point o is a grid point in grid
// order (sampling.h: the last outer key varying fastest). The inner values of sample k are
// those of monte_carlo row k with the same study seed (common random numbers: every outer
// point sees the same tolerances, and the inner columns equal a monte_carlo study of the inner
// parameters), and the plan's seed(i) is that inner sample's stream key,
// RandomStream(study seed, k).key(), so whatever the evaluation draws is common to the outer
// points too.

#include <cstddef>
#include <vector>

#include "engine/study/sweep_definition.h"

namespace buckle::study {

struct NestedIndex {
  long long inner = 0;  // k: the inner Monte Carlo sample
  long long outer = 0;  // o: the outer grid point
};

// Points of the outer grid: the product of the outer value counts (1 for no outer entries).
long long outer_point_count(const std::vector<SweepParameter>& outer);

// i -> (k, o) for a design of `outer_points` >= 1 outer points; i >= 0.
NestedIndex nested_index(long long i, long long outer_points);

// The plan index of (k, o): k n_outer + o.
long long nested_plan_index(NestedIndex at, long long outer_points);

// Value of outer key j at outer grid point o (the last key varying fastest).
double outer_value(const std::vector<SweepParameter>& outer, long long o, std::size_t j);

}  // namespace buckle::study
