#pragma once
// Statistics of the completed rows of a results file for /summary (pure math, no HDF5).
//
// For each summarised output (sample_outputs.h, Summary::statistics: F_max_N, F_max_eigen_N),
// over the rows with status "ok" and a finite value of that quantity:
//   count, mean, std = sample standard deviation (divisor count - 1; NaN if count < 2),
//   min, max, and quantiles at the given levels by linear interpolation between order
//   statistics, numpy.quantile's default method 'linear' (Hyndman & Fan 1996, type 7):
//     sorted x_0 <= ... <= x_{n-1},  h = (n - 1) p,  Q(p) = x_floor(h) + (h - floor(h)) (x_floor(h)+1 - x_floor(h))
//   (NaN if count = 0). The mean and the sum of squared deviations are summed in sorted order.
// Spearman rank correlation of each parameter column with the quantity, over the ok rows where
// both are finite: the Pearson correlation of their ranks, ties getting the average of the ranks
// they span (scipy.stats.spearmanr). NaN if fewer than 2 such rows or either rank column is
// constant. The number of those rows (spearman_n) and the coefficient's 95 % confidence
// interval over them (spearman_ci: Fisher z, se = sqrt(1.06 / (n - 3)), spearman_interval.h;
// NaN if n < 4 or the coefficient is NaN).
// n_completed = the completed rows, n_ok / n_error count status.
// A Saltelli design (design.kind == saltelli, method sobol) adds the Sobol indices of its
// quantities (SummaryData::sobol, io/sobol_summary.h).
// A design with a copula (design.copula, design_layout.h) adds /summary/copula: the realised
// Spearman rank correlation matrix of its k columns over every completed row (ok and error: the
// inputs were drawn either way), ties by average ranks as above, the diagonal 1 (NaN for a
// constant column, as off the diagonal), all NaN if fewer than 2 rows; and the rows' count.
//
// The rows are read a block at a time (row_source.h): once for the quantities, then once per
// parameter the blocks that hold a row that counts. Each column that counts is sorted in memory
// (std::sort of (value, row) records; equal values, -0.0 and 0.0 among them, in row order).
// Memory peaks in a parameter's pass: the parameter and the quantities where it is finite, one
// sorted column (16 bytes a row) and the rank columns; measured, about 54 bytes per counted row
// when one quantity counts and 77 when both do (bench/summary_memory.cc). Cost: O(n log n) per
// quantity and per parameter.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/io/design_layout.h"
#include "engine/io/results_records.h"
#include "engine/io/row_source.h"
#include "engine/io/spearman_interval.h"

namespace buckle::io {

// Throws std::invalid_argument if a level is outside [0, 1].
// `design`: the plan's structure; a Saltelli, Morris or nested design adds its part of /summary.
SummaryData summarize(const RowSource& rows, const std::vector<double>& quantile_levels,
                      const DesignLayout& design = {});
// The same for a list of completed rows (all of them count). Throws std::invalid_argument if a
// row has a parameter count other than n_parameters or a level is outside [0, 1].
SummaryData summarize(const std::vector<SampleRow>& rows, std::size_t n_parameters,
                      const std::vector<double>& quantile_levels, const DesignLayout& design = {});

// The pieces, for tests and other callers; they run the same sorts as summarize().
QuantityStats describe_values(const std::vector<double>& values, const std::vector<double>& quantile_levels);
double quantile_linear(const std::vector<double>& sorted, double level);  // sorted ascending, non-empty
std::vector<double> average_ranks(const std::vector<double>& values);  // 1-based
double spearman(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace buckle::io
