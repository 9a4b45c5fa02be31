#pragma once
// Values whose stored form differs between results layout versions (results_schema.h,
// kCurrentResultsVersion; the "versions" convention of results_schema/results.v2.json).
// buckle works with the current names; a file of an older version is read and resumed with
// its own names, translated here at the file boundary.
//
//   /samples/ramp_outcome, the normal end of a ramp (the admissible deflection reached):
//     version 1 "failed_deflection", version 2 "deflection_limit_reached".

#include <cstdint>
#include <string>

namespace buckle::io {

// The name the current version uses for a value `stored` in a file of `version`.
std::string ramp_outcome_from_file(int64_t version, const std::string& stored);
// The name a file of `version` stores for the current name `current`.
std::string ramp_outcome_for_file(int64_t version, const std::string& current);

}  // namespace buckle::io
