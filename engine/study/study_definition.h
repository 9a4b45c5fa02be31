#pragma once
// A study file (TOML) parsed and validated: every table of the study file with its defaults
// (docs/ARCHITECTURE.md#interfaces-that-scripts-and-tests-rely-on).
//
//   [study]         name, description, seed, output
//   [model]         BeamColumnParameters (incl. [model.support_A], [model.support_B],
//                   [model.damping])
//   [imperfection]  force_N, angle_deg
//   [load]          start_N, end_N, ramp_rate_N_per_s
//   [controller]    ControllerParameters (incl. q, r, schedule, modal_basis, actuator)
//   [simulation]    SimulationParameters
//   [evaluate]      EvaluateParameters (sweep_definition.h)
//   [sweep]         SweepDefinition (sweep_definition.h, read by sweep_parser.h) Keys absent from the file keep the paper's values.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/control/controller_parameters.h"
#include "engine/model/beam_column_parameters.h"
#include "engine/model/invalid_parameter.h"
#include "engine/simulate/load_ramp.h"
#include "engine/simulate/simulation_parameters.h"
#include "engine/study/optimize_definition.h"
#include "engine/study/sweep_definition.h"
#include "engine/study/toml_reader.h"

namespace buckle::study {

struct StudyInfo {
  std::string name = "unnamed";
  std::string description;
  int seed = 1;
  std::string output;  // default results path ("" = derived from the study file name)

  template <class Visitor>
  void visit(Visitor& v) {
    v.text("name", name, "study name (used in plot titles and result files)");
    v.text("description", description, "free text");
    v.integer("seed", seed, "1", "root seed of every random stream of the study");
    v.text("output", output, "default results file");
  }
};

struct StudyDefinition {
  std::string file = "(defaults)";  // where it came from, for messages
  std::string text;                 // the study text as read (stored in results files)
  std::vector<std::string> overrides;  // --set key=value arguments applied to it, in order
                                       // (study_overrides.h; stored next to the text)
  PositionMap positions;            // key path -> where the file sets it

  StudyInfo study;
  model::BeamColumnParameters model;
  model::ImperfectionParameters imperfection;
  simulate::LoadRamp load;
  control::ControllerParameters controller;
  simulate::SimulationParameters simulation;
  EvaluateParameters evaluate;
  SweepDefinition sweep;  // [sweep]: parsed by sweep_parser.h, not through visit()
  OptimizeDefinition optimize;  // [optimize]: parsed by optimize_parser.h

  template <class Visitor>
  void visit(Visitor& v) {
    v.table("study", [&](auto& s) { study.visit(s); });
    v.table("model", [&](auto& s) { model.visit(s); });
    v.table("imperfection", [&](auto& s) { imperfection.visit(s); });
    v.table("load", [&](auto& s) { load.visit(s); });
    v.table("controller", [&](auto& s) { controller.visit(s); });
    v.table("simulation", [&](auto& s) { simulation.visit(s); });
    v.table("evaluate", [&](auto& s) { evaluate.visit(s); });
  }

  // Runs every validate(); an InvalidParameter becomes a StudyFileError at the position where
  // the file sets that key (or the enclosing table).
  void validate() const;
  // The same checks, throwing the InvalidParameter itself (for a caller that locates it
  // elsewhere, e.g. at a sweep entry).
  void validate_fields() const;

  // Position of a key path in the file (the key, else its nearest enclosing table, else 0:0).
  SourcePosition position_of_path(const std::string& path) const;

  // The same error located in this study file (at the key the field names).
  StudyFileError located(const InvalidParameter& e) const;
};

// Runs fn(); an InvalidParameter it throws (a model that refuses the study's values, found only
// when it is built, e.g. a Rayleigh fit with negative damping) comes out as a StudyFileError at
// the key's position in the study file.
template <class Fn>
auto with_study_positions(const StudyDefinition& study, Fn&& fn) -> decltype(fn()) {
  try {
    return fn();
  } catch (const InvalidParameter& e) {
    throw study.located(e);
  }
}

// Read from a TOML study file by parse_study_text / parse_study_file (study_parser.h).

// The paper's defaults, validated (for `buckle model` without a file).
StudyDefinition default_study();

}  // namespace buckle::study
