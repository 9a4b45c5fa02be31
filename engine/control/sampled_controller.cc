#include "engine/control/sampled_controller.h"

#include "engine/control/actuators.h"

namespace buckle::control {

SampledController::SampledController(const ControllerParameters& p, std::shared_ptr<GainSchedule> schedule)
    : parameters_(p),
      schedule_(std::move(schedule)),
      differentiator_(highpass_differentiator_discrete(p.highpass_cutoff_Hz, p.sample_rate_Hz)),
      integrator_(integrator_discrete(p.sample_rate_Hz)),
      use_lowpass_(p.command_lowpass_Hz > 0) {
  if (use_lowpass_) lowpass_ = lowpass_discrete(p.command_lowpass_Hz, p.sample_rate_Hz);
}

void SampledController::reset(const Eigen::Vector4d& y0) {
  for (int i = 0; i < 4; ++i) x_diff_(i) = differentiator_.steady_state(y0(i));
  x_int_.setZero();
  x_lp_.setZero();
  z_.setZero();
}

Eigen::Vector4d SampledController::step(const Eigen::Vector4d& y, double F) {
  if (parameters_.kind == ControllerKind::none || !schedule_) return Eigen::Vector4d::Zero();
  const FirstOrderSection& hp = differentiator_;
  const FirstOrderSection& in = integrator_;
  for (int i = 0; i < 4; ++i) {
    z_(i) = y(i);
    z_(4 + i) = hp.c * x_diff_(i) + hp.d * y(i);
    z_(8 + i) = in.c * x_int_(i) + in.d * y(i);
    x_diff_(i) = hp.a * x_diff_(i) + hp.b * y(i);
    x_int_(i) = in.a * x_int_(i) + in.b * y(i);
  }
  Eigen::Vector4d u = -(schedule_->strain_gain(F) * z_);
  if (use_lowpass_) {
    for (int i = 0; i < 4; ++i) {
      const double out = lowpass_.c * x_lp_(i) + lowpass_.d * u(i);
      x_lp_(i) = lowpass_.a * x_lp_(i) + lowpass_.b * u(i);
      u(i) = out;
    }
  }
  const double limit = parameters_.actuator.stack_force_limit_N;
  if (limit > 0) {
    const double a1 = parameters_.actuator.first_stack_angle_deg;
    u.head<2>() = saturate_support_force(u.head<2>(), limit, a1);
    u.tail<2>() = saturate_support_force(u.tail<2>(), limit, a1);
  }
  return u;
}

}  // namespace buckle::control
