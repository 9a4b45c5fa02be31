#include "engine/control/output_stage.h"

#include "engine/control/actuators.h"

namespace buckle::control {

Eigen::Vector4d OutputStage::apply(const Eigen::Vector4d& u) const {
  if (is_identity()) return u;
  Eigen::Vector4d out;
  out.head<2>() = saturate_support_force(u.head<2>(), stack_force_limit_N, first_stack_angle_deg);
  out.tail<2>() = saturate_support_force(u.tail<2>(), stack_force_limit_N, first_stack_angle_deg);
  return out;
}

}  // namespace buckle::control
