#pragma once
// Command-line overrides of study keys: `--set key=value` (repeatable), validated like the
// file. `key` is a dotted study path (model.support_A.k_r_y), `value` TOML (200, 1e14, "lqr",
// [1, 2], true); a value that is not TOML is taken as a string (--set study.name=trial).
//
// The overrides replace (or add) keys in the parsed study table before it is read, so every
// check of the reader applies to them; an error on an overridden key names the override
// ("--set model.support_A.k_r_y=-5: model.support_A.k_r_y = -5: ...") instead of a file line.
// Keys inside arrays of tables ([[sweep.parameter]]) cannot be overridden.
//
// Results files store the overrides verbatim next to the study text (/study_overrides); the
// study hash covers both (io/study_hash.h).

#include <string>
#include <toml++/toml.h>
#include <vector>

#include "engine/study/toml_reader.h"

namespace buckle::study {

// Where an error on an overridden key points: the override itself.
std::string override_source(const std::string& argument);

// Applies the overrides in order (a later one wins) to `root` and records each overridden key
// path in `positions` with override_source() as its source. Throws StudyFileError for an
// argument that is not key=value, or whose key runs through a value that is not a table.
void apply_overrides(toml::table& root, const std::vector<std::string>& arguments, PositionMap& positions);

// Every key the overrides set, with its value as TOML text (study/toml_reader.h node_text), in
// the order given; a key set twice appears once, with its last value. For writing a study
// file that holds the overrides (optimize's best study). Throws as apply_overrides does.
struct OverriddenKey {
  std::string path;
  std::string value_text;
};
std::vector<OverriddenKey> overridden_keys(const std::vector<std::string>& arguments);

}  // namespace buckle::study
