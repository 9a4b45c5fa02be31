#pragma once
// The /samples row of one evaluated sample (results_records.h): the batch runner's rows and the
// optimizer's confirmation rows are the same conversion. F_max_over_F_cr = F_max_N / F_cr_N
// (NaN where either is not evaluated); status "ok" | "error"; every other field is copied.

#include "engine/io/results_records.h"
#include "engine/study/sample_evaluation.h"

namespace buckle::study {

io::SampleRow to_sample_row(const SampleOutcome& outcome);

}  // namespace buckle::study
