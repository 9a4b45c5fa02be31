#pragma once
// The truth model as the ramp simulation and the stability analysis use it: both planes as
// planar plants (planar_plant.h) with their exact-ZOH families over the ramp's load interval
// (plant_family.h). For a symmetric truth model (planes bit-identical) the z plane shares the
// y plane's family. Built once per (truth model, sample period, actuator bandwidth, load
// interval; LoopHardware) and read-only afterwards, so samples that share the truth model can share it.

#include <array>
#include <memory>

#include "engine/control/controller_parameters.h"
#include "engine/model/structural_model.h"
#include "engine/simulate/plant_family.h"
#include "engine/simulate/planar_plant.h"
#include "engine/simulate/simulation_parameters.h"

namespace buckle::simulate {

// What a rig puts between the controller and the beam, as the truth plant carries it
// (controller.actuator.bandwidth_Hz, controller.sensor's anti-aliasing filter,
// controller.computation_delay_samples; planar_plant.h).
struct LoopHardware {
  double actuator_bandwidth_Hz = 0.0;
  int filter_order = 0;
  double filter_cutoff_Hz = 0.0;
  double delay_samples = 0.0;
  bool strokes = false;  // the sampled outputs include the extension ends (the stacks' strokes)
};

// The hardware of the controller's parameters; strokes are tracked where the simulation asks
// for them or the actuators have a stroke limit.
LoopHardware loop_hardware(const control::ControllerParameters& controller, const SimulationParameters& simulation);

struct TruthPlant {
  std::shared_ptr<const model::StructuralModel> model;
  std::array<PlanarPlant, 2> planes;
  std::array<std::shared_ptr<const DiscretePlantFamily>, 2> families;  // may be the same object
  double step_s = 0;      // sample period T
  int lift = 1;           // samples per lifted block (plant_family.h)
  double F_lo_N = 0, F_hi_N = 0;
  double first_mode_Hz = 0;  // load_segment.h: the higher of the planes' lowest natural frequencies at F = 0

  // The sampled plant's state count (continuous states + delayed commands).
  int states(int plane) const { return planes[plane].discrete_states(); }
};

// `with_family` = false builds only the continuous plants (for exact_direct or analysis).
TruthPlant build_truth_plant(std::shared_ptr<const model::StructuralModel> model, double step_s,
                             int lift, const LoopHardware& hardware, double F_lo_N, double F_hi_N,
                             double family_tolerance, bool with_family = true);

// Samples per lifted block for a ramp: at most 10, and no more than one load segment of
// load_segment_N holds (0, automatic: of its largest load, 5 N; load_segment.h).
int lift_for(double load_segment_N, double ramp_rate_N_per_s, double sample_period_s);

}  // namespace buckle::simulate
