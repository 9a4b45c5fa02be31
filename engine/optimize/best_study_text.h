#pragma once
// The best design of `buckle optimize` as a study file: the original study file's text with
// only the tuned values replaced, so that its comments, key order, spacing and every untouched
// line stay as they were (byte for byte).
//
// How. The text is parsed with toml++, whose nodes know their source region (line and column,
// 1-based, columns in code points). A tuned key present in the file gets the text of its value
// (the region of the value node, on one line) replaced; the rest of that line (key, spacing, a
// trailing comment) is kept. A tuned key absent from the file is added:
//  - in its table when the file has that table: after the last line of the table's own keys
//    (`key = value` under a [table] header; `sub.key = value` when the table is made of dotted
//    keys, under the header that holds them; `, key = value` before the `}` of an inline table);
//  - otherwise as a new table appended at the end of the file ([controller.q] followed by its
//    tuned keys, in the order given), unless an inline or dotted table on the way holds it.
// Numbers are written as number_text.h does (1e14, 1.25e12, 187.25), floats always as TOML
// floats, integer keys as integers; each value reads back as the same double. The result is
// parsed again and every tuned key checked (an always-on check: std::logic_error otherwise).

#include <string>
#include <utility>
#include <vector>

#include "engine/study/study_definition.h"

namespace buckle::study {

// One key to set: its dotted study path (e.g. "controller.q.q1_y"), the value and whether the
// study key is an integer.
struct TunedKey {
  TunedKey(std::string key_path, double key_value, bool is_integer)
      : path(std::move(key_path)), value(key_value), integer(is_integer) {}
  // A key whose value is given as TOML text (a --set override: "\"lqr\"", "[1, 2]", 200).
  static TunedKey with_text(std::string key_path, std::string text) {
    TunedKey k(std::move(key_path), 0, false);
    k.value_text = std::move(text);
    return k;
  }
  std::string path;
  double value = 0;
  bool integer = false;
  std::string value_text;  // non-empty: the value as this TOML text instead of value/integer
};

// `text` (the study file `file`, named in parse errors) with every key of `keys` set.
std::string text_with_values(const std::string& text, const std::string& file, const std::vector<TunedKey>& keys);

// The study's own text with its --set overrides (StudyDefinition::overrides) and its design
// variables set to `values` (ties applied: every tied key gets its variable's value; a tuned key
// wins over an override of it), so that the file alone is the tuned study; headed by `comment`'s lines as TOML comments ("# ...") and a
// blank line.
std::string study_text_with(const StudyDefinition& study, const std::vector<double>& values,
                            const std::string& comment);

}  // namespace buckle::study
