#pragma once
// Reads [optimize] with its [[optimize.variable]] array (optimize_definition.h), resolving
// paths against the study's numeric keys and checking names against NLopt's list. Throws
// StudyFileError with file, line:column, key and value.

#include <toml++/toml.h>

#include "engine/study/optimize_definition.h"
#include "engine/study/study_definition.h"

namespace buckle::study {

OptimizeDefinition parse_optimize(const toml::node* node, StudyDefinition& study);

}  // namespace buckle::study
