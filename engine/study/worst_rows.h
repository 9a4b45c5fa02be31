#pragma once
// Trace selection "worst" ([evaluate] trace_selection): which rows of a results file keep their
// load-deflection traces. The `count` rows with status "ok" and the lowest F_max (the ramp's
// F_max_N; F_max_eigen_N where the ramp was not run), ties by position; rows that failed are
// never chosen. Shared by the batch runner (re-simulates them with traces after the sweep) and
// merge (takes the traces from the shards that hold them), so both pick the same samples.

#include <cstdint>
#include <vector>

#include "engine/io/results_records.h"

namespace buckle::study {

// Positions into `rows`, worst first; at most `count` (fewer if fewer rows are ok).
std::vector<int64_t> worst_rows(const std::vector<io::SampleRow>& rows, int count);

}  // namespace buckle::study
