#pragma once
// `buckle optimize --resume`: the results file of an earlier run of the same study, checked
// and opened for writing, and its history read back (optimizer.h says how the search goes on).
//
// Refused with a RunInputError that names the file (exit 2): no file at the path; a file that
// check-results rejects (io/check_results.h; a file another process writes is refused by its
// lock); a results file that is not an optimization's (root study_kind); a file of another
// study (the SHA-256 of the study text, root study_hash, differs: a changed key, value or
// comment); a layout that does not fit the study (the design variables, the history's capacity
// max_evaluations, the confirmation rows).

#include <string>
#include <vector>

#include "engine/io/results_file.h"
#include "engine/study/study_definition.h"

namespace buckle::study {

io::ResultsFile open_optimization_for_resume(const StudyDefinition& study, const std::string& path,
                                             const io::FileLayout& expected);

// The committed history entries 0 .. optimization_length() - 1.
std::vector<io::OptimizationEntry> read_history(const io::ResultsFile& file);

}  // namespace buckle::study
