#pragma once
// A study file (TOML) read into a StudyDefinition (study_definition.h): every table that
// visit() names through the TomlReader, then validate(), then [sweep] (sweep_parser.h; its
// tolerances refer to the validated nominal values) and [optimize] (optimize_parser.h).
// Unknown keys, wrong types and invalid values are StudyFileErrors with file, line:column,
// key and value. Command-line overrides (--set key=value) are applied to the table before it
// is read (study_overrides.h).

#include <string>
#include <vector>

#include "engine/study/study_definition.h"

namespace buckle::study {

// Parses, applies the `--set` overrides (study_overrides.h; kept in StudyDefinition::overrides)
// and validates. Throws StudyFileError (syntax errors, unknown keys, wrong types, invalid
// values, a file that cannot be read).
StudyDefinition parse_study_text(const std::string& text, const std::string& file_name,
                                 const std::vector<std::string>& overrides = {});
// `path` "-" reads the study from standard input (file name kStandardInput in messages).
StudyDefinition parse_study_file(const std::string& path, const std::vector<std::string>& overrides = {});

inline constexpr const char* kStandardInput = "<stdin>";

}  // namespace buckle::study
