#pragma once
// `buckle show STUDY`: the study as buckle resolved it, as TOML. Every key of every table the
// study file can set (the field lists of the parameter structs, field_visitor.h) with its
// value, and after it a comment with its unit, its one-line description and "(default)"
// where the file does not set it; then the sweep as resolved (method, sample count, per
// parameter its path, ties, what it applies to and its values or distribution in words).
// The key tables are the output of the same field lists that the study-file reader uses, so
// they cannot drift from what the reader accepts.

#include <string>

#include "engine/study/study_definition.h"

namespace buckle::study {

std::string show_study(const StudyDefinition& study);

}  // namespace buckle::study
