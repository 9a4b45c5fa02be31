#include "engine/runner/row_batch.h"

#include <omp.h>

#include <stdexcept>
#include <string>

namespace buckle::study {

RowBatch evaluate_rows(const StudyDefinition& study, const std::vector<double>& rows, std::size_t columns,
                       int threads, const std::atomic<bool>& stop, std::atomic<long long>* done) {
  if (columns != study.sweep.columns().size())
    throw std::invalid_argument("evaluate_rows: " + std::to_string(columns) + " columns for " +
                                std::to_string(study.sweep.columns().size()) + " sweep parameters");
  if (columns == 0 ? !rows.empty() : rows.size() % columns != 0)
    throw std::invalid_argument("evaluate_rows: " + std::to_string(rows.size()) + " values are not rows of " +
                                std::to_string(columns));
  if (threads < 1) throw std::invalid_argument("evaluate_rows: threads must be >= 1");
  // A study without sweep parameters has one row per requested evaluation only if rows is
  // given as zero-width: not meaningful, so it has none.
  const long long n = columns == 0 ? 0 : static_cast<long long>(rows.size() / columns);
  RowBatch batch;
  batch.outcomes.resize(static_cast<std::size_t>(n));
  batch.evaluated.assign(static_cast<std::size_t>(n), 0);
  PlantCache cache;  // as the batch runner's: rows sharing a truth model or a design share it
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long long i = 0; i < n; ++i) {
    if (stop.load(std::memory_order_relaxed)) continue;
    const auto first = rows.begin() + static_cast<std::ptrdiff_t>(i * static_cast<long long>(columns));
    const std::vector<double> values(first, first + static_cast<std::ptrdiff_t>(columns));
    SampleOutcome outcome = evaluate_values(study, values, false, &cache);
    outcome.index = i;
    batch.outcomes[static_cast<std::size_t>(i)] = std::move(outcome);
    batch.evaluated[static_cast<std::size_t>(i)] = 1;
    if (done) done->fetch_add(1, std::memory_order_relaxed);
  }
  for (const char e : batch.evaluated)
    if (!e) batch.stopped = true;
  return batch;
}

}  // namespace buckle::study
