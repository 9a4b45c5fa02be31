#pragma once
// /summary/nested of a nested design (sampling/nested_design.h): the statistics of every
// summarised output (F_max_N, F_max_eigen_N) per outer point, over that point's inner samples.
//
// Plan index i belongs to outer point o = i % outer_points (design_layout.h); a row's plan
// index is its /samples/index (DesignBlock::index), so the rows of a shard, whose indices are
// scattered, and of a partial run fall into their points too. Per point o:
//   outer_values   the point's values of the outer keys (design.outer_values, grid order)
//   n_error        completed rows of o with status error
//   per output     count = ok rows of o with a finite value, mean, std (divisor count - 1),
//                  min, max and the quantiles at the file's levels: summary.h's describe_values
//                  (numpy.quantile 'linear'), i.e. the headline statistics restricted to o.
// The rows are read once, a block at a time; memory: one double per counted row and output.

#include <vector>

#include "engine/io/design_layout.h"
#include "engine/io/results_records.h"
#include "engine/io/row_source.h"

namespace buckle::io {

// summary.h's describe_values, passed in by summarize() (which calls this), so that this pair
// does not include summary.h.
using DescribeValues = QuantityStats (*)(const std::vector<double>& values, const std::vector<double>& levels);

// design.kind must be nested with outer_points >= 1 and outer_values of outer_points x
// n_outer_parameters entries (std::invalid_argument otherwise). A row whose plan index is
// negative (not committed) does not count.
NestedSummary summarize_nested(const RowSource& rows, const std::vector<double>& quantile_levels,
                               const DesignLayout& design, DescribeValues describe);

}  // namespace buckle::io
