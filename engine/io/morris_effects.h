#pragma once
// Morris screening measures (Morris 1991; mu* of Campolongo, Cariboni & Saltelli 2007) of the
// outputs of a morris plan (sampling/morris_design.h), for /summary/morris. Pure math on rows.
//
// Elementary effect of the step s -> s + 1 of a trajectory, which changes factor j by d Delta
// in its level v (d = +1 or -1):
//   EE = (f(s + 1) - f(s)) / (d Delta)        [units of f per unit of the [0, 1] level scale]
// The factor and the direction come from the plan (DesignLayout::morris_steps, computed from the
// plan index), not from the stored parameter values: the plan defines the step, and two levels
// can give one value (a zero-width distribution), which would hide the column that changed.
// An effect counts only where both rows are completed with status ok and a finite value of f;
// a failed or missing row drops the (at most two) effects of its steps, and `count` says how
// many remained. With a --samples limit the last trajectory is partial: its whole steps count.
//
// Per parameter j, over its n = count effects e_1 .. e_n (trajectory order):
//   mu = (1/n) sum e_k,  mu* = (1/n) sum |e_k|,  sigma = sqrt(sum (e_k - mu)^2 / (n - 1))
//   (mu, mu* NaN if n = 0; sigma NaN if n < 2).
// Interval of mu*: B bootstrap replicates (B = `bootstrap`; none if B = 0: NaN). Replicate b
// draws T trajectories with replacement from the T of the plan (index = draw mod T, draws
// from std::mt19937_64 seeded with the key DesignLayout::morris_bootstrap_key + q for the q-th
// output of morris_quantities(), the same draws for every parameter) and takes mu* over the
// effects of the drawn trajectories (with multiplicity; a replicate without an effect of j
// gives none for j). The interval is the 2.5 % and 97.5 % quantile of the replicates
// (numpy.quantile 'linear'); NaN if no replicate has a value. Cost O(B T P) per output.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/io/design_layout.h"
#include "engine/io/results_records.h"
#include "engine/io/row_source.h"

namespace buckle::io {

inline constexpr double kMorrisIntervalLow = 0.025, kMorrisIntervalHigh = 0.975;

// (f_after - f_before) / (direction delta).
double elementary_effect(double f_before, double f_after, int direction, double delta);

// The measures of one output from its effects, effects[t * n_parameters + j] = the effect of
// factor j in trajectory t (NaN: none), t = 0 .. T-1.
MorrisQuantity morris_measures(const std::vector<double>& effects, std::size_t n_parameters, int64_t bootstrap,
                               uint64_t bootstrap_key);

// The effects table of one output: values[i] = f at plan index i (NaN where it does not count),
// i = 0 .. plan rows - 1, T = ceil(rows / (P + 1)) trajectories.
std::vector<double> morris_effects(const std::vector<double>& values, const DesignLayout& design);

// /summary/morris of the rows of a morris plan (design.kind == morris; rows bucketed by their
// plan index, so a shard's or a merged file's rows in any order).
MorrisSummary morris_summary(const RowSource& rows, const DesignLayout& design);

}  // namespace buckle::io
