#pragma once
// The /samples row of one evaluated sample (results_records.h): the batch runner's rows and the
// optimizer's confirmation rows are the same conversion. The outputs (io/sample_outputs.h) are
// copied whole; status "ok" | "error"; index, seed, parameters and message are copied.

#include "engine/io/results_records.h"
#include "engine/evaluation/sample_evaluation.h"

namespace buckle::study {

io::SampleRow to_sample_row(const SampleOutcome& outcome);

}  // namespace buckle::study
