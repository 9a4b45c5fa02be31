#pragma once
// The text `buckle run` prints on stderr when a run ends: what a user reads before opening the
// file. Per evaluated F_max output the count, mean and the file's quantiles; then what the
// plan's design adds to /summary, leading parameters first:
//   sobol   per output with used groups: the parameters ranked by total index ST_j, each with
//           ST_j, its 95 % interval and S_j (at most kHeadlineParameters of them)
//   morris  per output with counted effects: the parameters ranked by mu*, each with mu*, its
//           95 % interval and sigma (at most kHeadlineParameters)
//   nested  per summarised output: one line per outer point (its outer values, count, mean,
//           lowest quantile)
//   copula  the realised rank correlation of each coupled pair next to the requested one
// The numbers are the file's /summary; parameter names are the file's columns.

#include <cstddef>
#include <string>
#include <vector>

#include "engine/io/results_records.h"

namespace buckle::cli {

inline constexpr std::size_t kHeadlineParameters = 5;

std::string run_headline(const io::SummaryData& summary, const std::vector<std::string>& parameter_names);

}  // namespace buckle::cli
