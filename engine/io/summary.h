#pragma once
// Statistics of a set of completed sample rows for /summary (pure math, no HDF5).
//
// Over the rows with status "ok" and a finite value of the quantity (F_max_N, F_max_eigen_N):
//   count, mean, std = sample standard deviation (divisor count - 1; NaN if count < 2),
//   min, max, and quantiles at the given levels by linear interpolation between order
//   statistics, numpy.quantile's default method 'linear' (Hyndman & Fan 1996, type 7):
//     sorted x_0 <= ... <= x_{n-1},  h = (n - 1) p,  Q(p) = x_floor(h) + (h - floor(h)) (x_floor(h)+1 - x_floor(h))
//   (NaN if count = 0).
// Spearman rank correlation of each parameter column with the quantity, over the ok rows where
// both are finite: the Pearson correlation of their ranks, ties getting the average of the ranks
// they span (scipy.stats.spearmanr). NaN if fewer than 2 such rows or either rank column is
// constant.
// n_completed = the completed rows, n_ok / n_error count status.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "engine/io/results_records.h"

namespace buckle::io {

// The value of parameter column j in the row at `position` (what /samples/parameters holds
// there). A writer passes its sample plan's lookup (sampling.h), which computes the value again
// instead of keeping a copy per row.
using ParameterLookup = std::function<double(std::size_t position, std::size_t parameter)>;

// What /summary (and the trace selection "worst") reads of the rows of a results file, by row
// position: status, F_max_N and F_max_eigen_N, 17 bytes per row instead of a whole SampleRow
// (~1 KB with its strings), for writers that summarise all completed rows again during a run;
// the parameter values come from a ParameterLookup. Rows not set are not completed. Summaries
// iterate the rows by position, so they do not depend on the order in which rows were set.
class SummaryColumns {
 public:
  SummaryColumns(std::size_t rows, std::size_t n_parameters, ParameterLookup parameters);
  // Throws std::invalid_argument if the row has a parameter count other than n_parameters.
  void set(std::size_t position, const SampleRow& row);

  std::size_t rows() const { return status_.size(); }
  std::size_t n_parameters() const { return n_parameters_; }
  bool completed(std::size_t p) const { return status_[p] != kNotCompleted; }
  bool ok(std::size_t p) const { return status_[p] == kOk; }
  bool error(std::size_t p) const { return status_[p] == kError; }
  double F_max_N(std::size_t p) const { return F_max_[p]; }
  double F_max_eigen_N(std::size_t p) const { return F_max_eigen_[p]; }
  double parameter(std::size_t p, std::size_t j) const { return parameters_(p, j); }

 private:
  enum : uint8_t { kNotCompleted = 0, kOk = 1, kError = 2, kOther = 3 };
  std::size_t n_parameters_;
  ParameterLookup parameters_;
  std::vector<uint8_t> status_;
  std::vector<double> F_max_, F_max_eigen_;
};

// Throws std::invalid_argument if a level is outside [0, 1].
SummaryData summarize(const SummaryColumns& rows, const std::vector<double>& quantile_levels);
// The same for a list of completed rows (all of them count). Throws std::invalid_argument if a
// row has a parameter count other than n_parameters or a level is outside [0, 1].
SummaryData summarize(const std::vector<SampleRow>& rows, std::size_t n_parameters,
                      const std::vector<double>& quantile_levels);

// The pieces, for tests and other callers.
QuantityStats describe_values(std::vector<double> values, const std::vector<double>& quantile_levels);
double quantile_linear(const std::vector<double>& sorted, double level);  // sorted ascending, non-empty
std::vector<double> average_ranks(const std::vector<double>& values);     // 1-based ranks
double spearman(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace buckle::io
