#pragma once
// Every numeric key of a study file addressed by its path ("model.support_A.k_r_y",
// "imperfection.angle_deg", "controller.q.q1_y", ...), built from the same field lists that the
// TOML reader uses (field_visitor.h), so a sweep can vary any number the file can set.

#include <map>
#include <string>
#include <vector>

#include "engine/study/study_definition.h"

namespace buckle::study {

struct NumericField {
  std::string path;
  std::string unit;
  bool is_integer = false;
  double* real = nullptr;  // set for real fields
  int* integer = nullptr;  // set for integer fields

  double get() const { return real ? *real : static_cast<double>(*integer); }
  void set(double value) const;  // integers: must be integral, else InvalidParameter
};

// The numeric fields of `study` (pointers into it; valid while it lives), by path.
std::map<std::string, NumericField> numeric_fields(StudyDefinition& study);

// All numeric paths of a default study, sorted (for messages and "did you mean").
std::vector<std::string> numeric_paths();

// All paths of any type (for telling "not numeric" from "unknown").
std::vector<std::string> all_paths();

}  // namespace buckle::study
