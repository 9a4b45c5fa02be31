#pragma once
// Which samples keep load-deflection traces, and how many ([evaluate] traces, trace_selection),
// shared by the batch runner and merge so that both lay out and pick the same traces.
//
// traces_per_sample: the slots of one traced sample, 0 for evaluate = eigen, else one for the
// passive ramp (if run: `passive`, or no controller) plus one for the controlled ramp (if there
// is a controller).
//
// worst_rows, selection "worst": the `count` rows with status "ok" and the lowest F_max (the ramp's
// F_max_N; F_max_eigen_N where the ramp was not run), ties by position, rows without either
// last; rows that failed are never chosen. One read of the rows, keeping `count` of them. Shared by the batch runner (re-simulates them with traces after the sweep) and
// merge (takes the traces from the shards that hold them), so both pick the same samples.

#include <cstdint>
#include <vector>

#include "engine/io/results_records.h"
#include "engine/io/row_source.h"
#include "engine/study/study_definition.h"

namespace buckle::study {

int traces_per_sample(const StudyDefinition& study);

// Positions into `rows`, worst first; at most `count` (fewer if fewer rows are ok).
std::vector<int64_t> worst_rows(const io::RowSource& rows, int count);
std::vector<int64_t> worst_rows(const std::vector<io::SampleRow>& rows, int count);

}  // namespace buckle::study
