#pragma once
// The digital controller of Fig. 3 as it runs at the sample rate: per sample k
//   1. z = [y; dy/dt; integral y] from the strain channels (measurement.h: Tustin
//      differentiator and integrator, 4 channels each)
//   2. u_cmd = -G(F_s) z with the gain in force at the measured load (gain_schedule.h)
//   3. optional command low-pass f_u (4 channels)
//   4. per support, saturation to the stack force limit (actuators.h)
// The returned forces are held over the next sample interval (zero-order hold). Actuator
// bandwidth is hardware and lives in the plant (simulate/), not here.
//
// Units: strains [-], loads and forces [N].

#include <Eigen/Dense>
#include <memory>

#include "engine/control/controller_parameters.h"
#include "engine/control/gain_schedule.h"
#include "engine/control/measurement.h"

namespace buckle::control {

class SampledController {
 public:
  // `schedule` may be null for ControllerKind::none.
  SampledController(const ControllerParameters& parameters, std::shared_ptr<GainSchedule> schedule);

  // Starts from a measurement that has been constant for all time: the differentiator is at
  // its steady state (zero output), integrals and command filter at zero.
  void reset(const Eigen::Vector4d& initial_strain);

  // One sample: strains y = [eps_y1, eps_z1, eps_y2, eps_z2], measured axial load [N]. Returns
  // u = [F_y,A, F_z,A, F_y,B, F_z,B] to hold until the next sample.
  Eigen::Vector4d step(const Eigen::Vector4d& strain, double measured_load_N);

  // The 12 strain-space states of the last step (y, dy/dt estimate, integral) for traces.
  const Eigen::Matrix<double, 12, 1>& last_filter_output() const { return z_; }

  const FirstOrderSection& differentiator() const { return differentiator_; }
  const FirstOrderSection& integrator() const { return integrator_; }
  const FirstOrderSection& command_filter() const { return lowpass_; }
  bool has_command_filter() const { return use_lowpass_; }

 private:
  ControllerParameters parameters_;
  std::shared_ptr<GainSchedule> schedule_;
  FirstOrderSection differentiator_, integrator_, lowpass_;
  bool use_lowpass_ = false;
  Eigen::Vector4d x_diff_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d x_int_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d x_lp_ = Eigen::Vector4d::Zero();
  Eigen::Matrix<double, 12, 1> z_ = Eigen::Matrix<double, 12, 1>::Zero();
};

}  // namespace buckle::control
