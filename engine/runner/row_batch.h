#pragma once
// Given parameter rows of a study evaluated in parallel, in memory (no results file): the
// Python module's buckle.evaluate() (python/). Each row holds values of the study's sweep
// parameters in column order (SamplePlan::names, i.e. [[sweep.parameter]] order) and is
// evaluated exactly as `buckle run` evaluates a plan row with those values
// (study::evaluate_values, a shared PlantCache, OpenMP over rows with dynamic scheduling), so
// every output is bit for bit the one the results file holds for the same values.

#include <atomic>
#include <cstddef>
#include <vector>

#include "engine/evaluation/sample_evaluation.h"
#include "engine/study/study_definition.h"

namespace buckle::study {

struct RowBatch {
  std::vector<SampleOutcome> outcomes;  // one per row, in row order
  std::vector<char> evaluated;          // 0: left out because `stop` was set
  bool stopped = false;                 // some rows were left out
};

// rows: [n x P] row-major, P = study.sweep.columns().size(). threads >= 1. Rows not yet begun
// when `stop` becomes true are left out; `done` (if given) counts the rows finished. The study
// must be valid (parsed); a row's own problems (values a model refuses, a failed design) are
// that row's error outcome, as in a sweep.
RowBatch evaluate_rows(const StudyDefinition& study, const std::vector<double>& rows, std::size_t columns,
                       int threads, const std::atomic<bool>& stop, std::atomic<long long>* done = nullptr);

}  // namespace buckle::study
