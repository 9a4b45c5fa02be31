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

// Every key of those tables as a Markdown table (`buckle show --keys-markdown`; the README's
// study-key table, which tests/scripts/test_readme_keys.py keeps equal to it): a header row,
// then one row per key in the order `buckle show` prints them,
//   | `model.support_A.k_r_y` | `192.4` | N m/rad | rotational spring stiffness on phi_y ... |
// key = the full dotted path (also the path a sweep varies), default = the value the reader
// gives when the file does not set the key (as TOML), unit as the field list states it ("1"
// dimensionless, empty for flags, text and choices), the one-line description (choices:
// followed by their names). A "|" inside a cell is escaped as "\|". [sweep] and [optimize] are
// not field lists and not in the table.
std::string study_keys_markdown();

}  // namespace buckle::study
