#pragma once
// "Evaluate one design": from parameter sets to F_max. Used by `buckle simulate`, `buckle
// stability`, the batch runner and the optimizer.
//
// Two parameter sets travel through every evaluation: the *truth* model (what the simulation
// integrates) and the *design* model (what the controller is designed on). For a single study
// both are the study's [model]; sweeps make them differ
// (docs/ARCHITECTURE.md#truth-and-design-models).

#include <memory>

#include "engine/control/gain_schedule.h"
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

// What a truth plant is built for. A ramp advances the state `lift` samples per block with the
// family's lifted maps (plant_family.h), and those decide the family's node count (9 for the
// paper's 0-4000 N ramps, lifted over 10 samples); the frozen-load analysis (stability.h) reads
// only the single-step maps [E G], which reach the same tolerance with fewer nodes (5 there)
// and need no lifting: lift 1. `both` studies build the ramp's plant and use it for both.
enum class TruthUse { ramp, frozen_load };

// Samples per lifted block of the truth plant for `use` (lift_for(...) for a ramp, else 1).
int truth_lift(const EvaluationInput& in, TruthUse use);

// The truth plant (planar plants + discretisation families) of an input.
simulate::TruthPlant build_truth(const EvaluationInput& in, TruthUse use = TruthUse::ramp);

// The gain schedule on the design model (throws control::DesignFailure).
std::shared_ptr<control::GainSchedule> build_schedule(const EvaluationInput& in);

simulate::RampSetup ramp_setup(const EvaluationInput& in);

}  // namespace buckle::study
