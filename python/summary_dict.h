#pragma once
// A results file's /summary as a Python dict (buckle.read_results()["summary"]), with the file's
// names: n_completed, n_ok, n_error; per summarised output {count, mean, std, min, max,
// quantile_levels, quantiles, spearman, spearman_n, spearman_ci [P, 2]}; and where the file has
// them the design's groups:
//   sobol   {base_size, bootstrap, <output>: {first_order, total, first_order_ci [P, 2],
//           total_ci [P, 2], groups_used, groups_dropped}}
//   morris  {levels, trajectories, bootstrap, <output>: {mu, mu_star, sigma, count,
//           mu_star_ci [P, 2]}}
//   nested  {outer_values [points, outer keys], n_error, <output>: {count, mean, std, min, max,
//           quantiles [points, q]}}
//   copula  {columns, rank_correlation, normal_correlation, realised_rank_correlation [k, k],
//           realised_n}
// NumPy arrays for every list of numbers.

#include <pybind11/pybind11.h>

#include "engine/io/results_records.h"

namespace buckle::python {

pybind11::dict summary_dict(const io::SummaryData& summary);

}  // namespace buckle::python
