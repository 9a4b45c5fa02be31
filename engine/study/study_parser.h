#pragma once
// A study file (TOML) read into a StudyDefinition (study_definition.h): every table that
// visit() names through the TomlReader, then validate(), then [sweep] (sweep_parser.h; its
// tolerances refer to the validated nominal values) and [optimize] (optimize_parser.h).
// Unknown keys, wrong types and invalid values are StudyFileErrors with file, line:column,
// key and value.

#include <string>

#include "engine/study/study_definition.h"

namespace buckle::study {

// Parses and validates. Throws StudyFileError (syntax errors, unknown keys, wrong types,
// invalid values) and std::runtime_error if the file cannot be read.
StudyDefinition parse_study_text(const std::string& text, const std::string& file_name);
StudyDefinition parse_study_file(const std::string& path);

}  // namespace buckle::study
