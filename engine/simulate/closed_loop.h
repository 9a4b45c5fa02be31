#pragma once
// Closed-loop ramp simulation of the imperfect beam-column (paper §4.2, Fig. 3 and 4) on the
// full FE truth model (all 4N DOFs, eq. 8).
//
// Per controller sample k (period T = 1 / controller.sample_rate_Hz), t_k = k T:
//   F_k = F_start + rate t_k                     measured axial load (exact load cell)
//   y_k = C_0 r_k,  r_c = (v_c, w_c)_k           strains and midspan deflection of the truth
//   failure if |r_c| > admissible (criterion) or the state is not finite
//   u_k = controller(y_k, F_k)                   sampled controller (or 0: passive)
//   x_{k+1} = E(F_seg) x_k + G(F_seg) (u_k, F_imp)   exact ZOH per plane
// evaluated block-wise: the state is advanced S samples at a time and the outputs in between
// come from the lifted maps (plant_family.h), which is the same recursion re-associated.
// F_seg is the midpoint load of the load segment holding the block; a segment is a whole
// number of blocks, round(dF / (rate T S)) >= 1, dF = min(5 N, rate / f_1) (at most one period
// of the first mode) or the explicit load_segment_N (load_segment.h). The beam starts in static
// equilibrium at F_start under F_imp with u = 0; the controller starts in the state its law
// gives for that constant measurement (linear_controller.h).
//
// F_max is the load at the first exceedance, interpolated linearly in |r_c| between the last
// sample below and the first above; status `held` if the ramp end is reached (F_max is then
// the end load, a lower bound). With a stroke limit (controller.actuator.stroke_limit_m) a stack
// stroke above it ends the ramp as well (status stroke_limit_reached, F_max interpolated in
// the stroke likewise).
//
// The controller reads y_k through the ADC (control/gauge_readout.h: noise, quantisation;
// the identity by default); the failure test and the trace use the strains themselves. Its
// start state is that of the noise-free start measurement (the beam at rest since t = -inf,
// where the noise averages out).
//
// Memory: O(1) in the ramp length; traces are streamed to an optional sink, decimated.

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/control/controller_parameters.h"
#include "engine/control/sampled_controller.h"
#include "engine/model/beam_column_parameters.h"
#include "engine/simulate/load_ramp.h"
#include "engine/simulate/simulation_parameters.h"
#include "engine/simulate/truth_plant.h"

namespace buckle::simulate {

enum class RampStatus { held, deflection_limit_reached, stroke_limit_reached, failed_nonfinite };
const char* to_string(RampStatus s);

struct TraceSample {
  double t_s = 0, F_N = 0;
  double v_c_m = 0, w_c_m = 0;  // midspan deflection (node n_c)
  Eigen::Vector4d u_N = Eigen::Vector4d::Zero();     // [F_y,A, F_z,A, F_y,B, F_z,B]
  Eigen::Vector4d strain = Eigen::Vector4d::Zero();  // [eps_y1, eps_z1, eps_y2, eps_z2]
};
using TraceSink = std::function<void(const TraceSample&)>;

struct RampResult {
  RampStatus status = RampStatus::held;
  double F_max_N = 0;           // load at first exceedance (or end load if held)
  double t_end_s = 0;
  long long steps = 0;          // controller samples simulated
  double max_deflection_m = 0;  // largest |r_c| seen before failure
  // Largest stack force |f_i| commanded (after the output stage's limit; actuators.h) and
  // largest stack stroke |e_i . r_ext| over both supports and every sample up to the end or the
  // failure sample [N], [m]; the stroke is NaN unless the truth plant tracks it
  // (LoopHardware::strokes: simulation.track_stroke or a stroke limit).
  double peak_stack_force_N = 0;
  double peak_stroke_m = 0;
  double wall_time_s = 0;
  std::string message;
};

struct RampSetup {
  LoadRamp ramp;
  model::ImperfectionParameters imperfection;
  double admissible_deflection_m = 0.5e-3;
  double sample_period_s = 1e-4;
  SimulationParameters simulation;
  // The stack geometry and stroke limit (controller.actuator) and the ADC (controller.sensor:
  // noise and quantisation of the controller's input, control/gauge_readout.h) with the key of
  // the sample's noise stream.
  control::ActuatorParameters actuator;
  control::SensorParameters sensor;
  uint64_t noise_key = 0;
};

// Runs the ramp. `controller` null = passive. `trace` may be empty; it receives every
// `decimation`-th sample and the failure sample.
RampResult simulate_ramp(const TruthPlant& truth, control::SampledController* controller,
                         const RampSetup& setup, const TraceSink& trace = {});

// Several variants of one ramp (same truth plant and setup; e.g. passive and controlled) in one
// pass over the load: the lifted maps of each load segment are interpolated once for all of
// them (the memory-bound half of the loop, plant_family.h), and each variant stops on its own.
// Every result, trace included, is bit-for-bit what simulate_ramp gives for that variant alone
// (the same operations on the same maps); wall_time_s is the time from the start of the pass
// to the end of that variant, so it includes the work on the others up to then.
struct RampVariant {
  control::SampledController* controller = nullptr;  // null = passive
  TraceSink trace;
};
std::vector<RampResult> simulate_ramps(const TruthPlant& truth, const std::vector<RampVariant>& variants,
                                       const RampSetup& setup);

}  // namespace buckle::simulate
