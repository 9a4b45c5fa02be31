#pragma once
// "Evaluate one design": from parameter sets to F_max. Used by `buckle simulate`, `buckle
// stability`, the batch runner and the optimizer.
//
// Two parameter sets travel through every evaluation (DESIGN.md §1): the *truth* model (what
// the simulation integrates) and the *design* model (what the controller is designed on). For
// a single study both are the study's [model]; sweeps make them differ.

#include <memory>
#include <optional>

#include "engine/control/gain_schedule.h"
#include "engine/control/sampled_controller.h"
#include "engine/model/structural_model.h"
#include "engine/simulate/closed_loop.h"
#include "engine/simulate/truth_plant.h"
#include "engine/study/study_definition.h"

namespace buckle::study {

struct EvaluationInput {
  model::BeamColumnParameters truth;
  model::BeamColumnParameters design;
  model::ImperfectionParameters imperfection;
  simulate::LoadRamp load;
  control::ControllerParameters controller;
  simulate::SimulationParameters simulation;
};

EvaluationInput evaluation_input(const StudyDefinition& study);

// The truth plant (planar plants + discretisation families) of an input.
simulate::TruthPlant build_truth(const EvaluationInput& in);

// The gain schedule on the design model (throws control::DesignFailure).
std::shared_ptr<control::GainSchedule> build_schedule(const EvaluationInput& in);

simulate::RampSetup ramp_setup(const EvaluationInput& in);

struct RampOutcome {
  double F_cr_N = 0;                         // truth model
  std::optional<simulate::RampResult> passive;
  std::optional<simulate::RampResult> controlled;
};

struct RampOptions {
  bool passive = true;
  bool controlled = true;
  simulate::TraceSink passive_trace;
  simulate::TraceSink controlled_trace;
};

RampOutcome run_ramps(const EvaluationInput& in, const simulate::TruthPlant& truth,
                      const RampOptions& options);

}  // namespace buckle::study
