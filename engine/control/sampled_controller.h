#pragma once
// The digital controller of Fig. 3 as it runs at the sample rate: per sample k, with the law in
// force at the measured load (gain_schedule.h, linear_controller.h), per plane p the law's
// blocks in series from y_p = [eps_gauge1, eps_gauge2]_p,
//   out_j = C_j x_j + D_j in_j,   x_j <- A_j x_j + B_j in_j,   in_j+1 = out_j,   u_p = out_last
// then the output stage (output_stage.h: stack saturation, if configured) over both planes.
// Every sum runs in index order (the state's terms, then the input's) over the non-zero
// entries only, so a block with one non-zero per row costs and rounds like the scalar
// recursion it stands for; the two planes (laws of the same block sizes) are summed side by
// side. The terms are collected once per pair of laws the schedule blends (gain_schedule.h,
// scheduled_law: once per interval between design loads) and re-weighted at each switch step.
// The returned forces are held over the next sample interval (zero-order hold). Actuator
// bandwidth is hardware and lives in the plant (simulate/), not here.
//
// Units: strains [-], loads and forces [N].

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <vector>

#include "engine/control/controller_parameters.h"
#include "engine/control/gain_schedule.h"
#include "engine/control/output_stage.h"

namespace buckle::control {

class SampledController {
 public:
  // `schedule` may be null: no controller (kind "none"), every command is zero.
  SampledController(const ControllerParameters& parameters, std::shared_ptr<GainSchedule> schedule);

  // Starts from a measurement that has been constant for all time at the measured load: each
  // plane's start state of the law in force there (linear_controller.h, start_state).
  void reset(const Eigen::Vector4d& initial_strain, double measured_load_N);

  // One sample: strains y = [eps_y1, eps_z1, eps_y2, eps_z2], measured axial load [N]. Returns
  // u = [F_y,A, F_z,A, F_y,B, F_z,B] to hold until the next sample. Without a reset before, the
  // controller starts from the zero state.
  Eigen::Vector4d step(const Eigen::Vector4d& strain, double measured_load_N);

  // Plane p's controller state (the composed law's state order) after the last step or reset.
  Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<2>> state(int plane) const {
    return {slots_.empty() ? nullptr : slots_.front().data() + plane, states_};
  }

 private:
  // The law of both planes as one list of terms, row by row in block order (within a block
  // grouped by the rows' number of terms), over one array of
  // slot pairs (y plane, z plane): [states | y | each block's output | the states' next values].
  // A term is in the list where either plane's entry (of either law the schedule blends) is
  // non-zero: adding an exact 0 leaves a sum as it is, so both planes are summed at once, in
  // index order.
  struct Term {
    int source;
    Eigen::Array2d coefficient;  // y plane, z plane
  };
  // Rows of one block with the same number of terms, consecutive: rows [begin, end) of
  // targets_, their terms consecutive in terms_, `count` per row.
  struct Group {
    int count, begin, end;
  };
  // A term of a block that differs between the two blended laws: its coefficient is
  // (1 - w) a + w b in the planes where the block differs, a in the others, entry by entry as
  // `interpolate` (linear_controller.h) forms it.
  struct Blend {
    int term;
    Eigen::Array2d a, b;
    bool mix[2];
  };
  void compile(const ScheduledLaw& law);
  void blend(double w);
  void switch_to(double measured_load_N);

  std::shared_ptr<GainSchedule> schedule_;
  OutputStage output_;
  ScheduledLaw compiled_;                 // the law the terms are of
  double compiled_switch_load_ = NAN;     // and the switch load it is in force at
  int states_ = 0, output_slot_ = 0, next_slot_ = 0;
  std::vector<Eigen::Array2d> slots_;
  std::vector<Group> groups_;
  std::vector<int> targets_;  // the slot each row writes
  std::vector<Term> terms_;
  std::vector<Blend> blends_;
};

}  // namespace buckle::control
