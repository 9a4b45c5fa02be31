#pragma once
// /nominal of a results file: the nominal truth model's summary and the nominal design's gain
// schedule, computed once per run.

#include "engine/io/results_records.h"
#include "engine/study/study_definition.h"

namespace buckle::study {

// Throws StudyFileError for values the models refuse (positions from the study).
io::NominalInfo nominal_info(const StudyDefinition& study);

}  // namespace buckle::study
