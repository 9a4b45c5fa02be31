#pragma once
// Reads [sweep] (with its [[sweep.parameter]] array) into a SweepDefinition, resolving every
// path against the study's numeric keys (parameter_paths.h) and every tolerance against the
// study's nominal value. Throws StudyFileError with file, line:column, key and value.

#include <toml++/toml.h>

#include "engine/study/study_definition.h"
#include "engine/study/sweep_definition.h"

namespace buckle::study {

// `node` is the [sweep] table (may be null: method single). `study` holds the nominal values.
SweepDefinition parse_sweep(const toml::node* node, StudyDefinition& study);

// "± 5 %", "+- 5%", "+/-0.3", "nominal ± 5 %" -> (value, is_percent); nullopt if malformed.
struct Tolerance {
  double value = 0;
  bool percent = false;
};
bool parse_tolerance(const std::string& text, Tolerance& out);

}  // namespace buckle::study
