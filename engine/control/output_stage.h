#pragma once
// The controller's nonlinear output stage, after its linear law (linear_controller.h): per
// support, the commanded support force is distributed to its three piezo stacks and limited to
// the stack force limit, keeping its direction (actuators.h). It couples the planes (support
// A's force has a y and a z part). Without a limit it is the identity, and the loop is linear.
//
// Units: forces N, angles degrees.

#include <Eigen/Dense>

#include "engine/control/controller_parameters.h"

namespace buckle::control {

struct OutputStage {
  double stack_force_limit_N = 0.0;  // 0 = none (the identity)
  double first_stack_angle_deg = 0.0;

  static OutputStage from(const ActuatorParameters& actuator) {
    return {actuator.stack_force_limit_N, actuator.first_stack_angle_deg};
  }
  bool is_identity() const { return !(stack_force_limit_N > 0); }

  // u = [F_y,A, F_z,A, F_y,B, F_z,B] as commanded -> as the stacks deliver it.
  Eigen::Vector4d apply(const Eigen::Vector4d& u) const;
};

}  // namespace buckle::control
