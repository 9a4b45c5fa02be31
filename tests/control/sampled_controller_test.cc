// Tests of the sampled controller (engine/control/sampled_controller.h): the filter chain per
// sample (Tustin differentiator and trapezoidal integrator on the strains), the control law
// u = -G(F_s) z, and the documented order command low-pass -> saturation.

#include "engine/control/sampled_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "engine/control/actuators.h"
#include "tests/control/control_test_support.h"

namespace buckle::control {
namespace {

using Vector12 = Eigen::Matrix<double, 12, 1>;

std::shared_ptr<GainSchedule> default_schedule() {
  static const std::shared_ptr<GainSchedule> s =
      std::make_shared<GainSchedule>(test_support::paper_plant(), ControllerParameters{});
  return s;
}

// Strains of a few microstrain, different per channel, varying in time.
Eigen::Vector4d strain_at(int k) {
  const double t = k * 1e-4;
  return Eigen::Vector4d(3e-6 * std::sin(2 * std::numbers::pi * 40 * t) + 1e-6,
                         -2e-6 * std::cos(2 * std::numbers::pi * 25 * t),
                         1.5e-6 * std::sin(2 * std::numbers::pi * 90 * t), 4e-7 + 1e-7 * k * 1e-3);
}

TEST(SampledController, KindNoneCommandsNothing) {
  ControllerParameters p;
  p.kind = ControllerKind::none;
  SampledController without(p, nullptr), with(p, default_schedule());
  without.reset(strain_at(0));
  with.reset(strain_at(0));
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(without.step(strain_at(k), 1000.0), Eigen::Vector4d::Zero());
    EXPECT_EQ(with.step(strain_at(k), 1000.0), Eigen::Vector4d::Zero());
  }
}

TEST(SampledController, UsesTheDocumentedFilterSections) {
  ControllerParameters p;
  SampledController c(p, default_schedule());
  const FirstOrderSection hp = highpass_differentiator_discrete(p.highpass_cutoff_Hz, p.sample_rate_Hz);
  EXPECT_EQ(c.differentiator().a, hp.a);
  EXPECT_EQ(c.differentiator().d, hp.d);
  EXPECT_EQ(c.integrator().a, 1.0);
  EXPECT_EQ(c.integrator().c, 1.0 / p.sample_rate_Hz);
  ASSERT_TRUE(c.has_command_filter());
  EXPECT_EQ(c.command_filter().a, lowpass_discrete(p.command_lowpass_Hz, p.sample_rate_Hz).a);
  p.command_lowpass_Hz = 0.0;
  EXPECT_FALSE(SampledController(p, default_schedule()).has_command_filter());
}

// After reset(y0) a constant strain y0 gives zero differentiator output (its steady state,
// measurement.h; rounding 1e-13 of d y0), the proportional channel is y0, and the integral
// channel grows linearly by the trapezoidal rule from rest: z_int[k] = T (k + 1/2) y0 (the
// first sample contributes T y0 / 2, measurement_test.cc), to 1e-13 relative over 1000 steps.
TEST(SampledController, ConstantStrainGivesZeroRateAndALinearIntegral) {
  ControllerParameters p;
  SampledController c(p, default_schedule());
  const Eigen::Vector4d y0(2e-6, -1e-6, 5e-7, 3e-6);
  c.reset(y0);
  const double T = 1.0 / p.sample_rate_Hz, d = c.differentiator().d;
  for (int k = 0; k < 1000; ++k) {
    c.step(y0, 500.0);
    const Vector12& z = c.last_filter_output();
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(z(i), y0(i));
      EXPECT_NEAR(z(4 + i), 0.0, 1e-13 * std::abs(d * y0(i))) << "k = " << k;
      const double expected = T * (k + 0.5) * y0(i);
      EXPECT_NEAR(z(8 + i), expected, 1e-13 * std::abs(expected)) << "k = " << k;
    }
  }
}

// Without command filter and limit the command is exactly -G(F) z with the schedule's gain in
// force at the measured load (same shared schedule, so the same cached matrix), over a varying
// signal and a load ramp that crosses switch steps and design loads.
TEST(SampledController, CommandIsMinusStrainGainTimesFilterStates) {
  ControllerParameters p;
  p.command_lowpass_Hz = 0.0;
  auto schedule = default_schedule();
  SampledController c(p, schedule);
  c.reset(strain_at(0));
  for (int k = 0; k < 2000; ++k) {
    const double F = 980.0 + 0.05 * k;  // 980 .. 1080 N
    const Eigen::Vector4d u = c.step(strain_at(k), F);
    const Eigen::Vector4d expected = -(schedule->strain_gain(F) * c.last_filter_output());
    ASSERT_EQ(u, expected) << "k = " << k;
  }
}

// Order of the last two stages (sampled_controller.h): the low-pass acts on -G z, the
// saturation on the low-pass output, per support. Reproduced here from the public pieces
// (exact: same operations), with a limit at 20 % of the largest filtered command so that
// saturation is active; the reverse order (saturate, then filter) gives a visibly different
// command, so the check discriminates.
TEST(SampledController, LowpassThenSaturationInThatOrder) {
  ControllerParameters p;
  auto schedule = default_schedule();
  const double F = 1500.0;
  const int steps = 600;
  // Dry run without limit to find the command scale.
  double largest = 0.0;
  {
    SampledController dry(p, schedule);
    dry.reset(strain_at(0));
    for (int k = 0; k < steps; ++k)
      largest = std::max(largest, dry.step(strain_at(k), F).cwiseAbs().maxCoeff());
  }
  ASSERT_GT(largest, 0.0);
  p.actuator.stack_force_limit_N = 0.2 * largest;
  p.actuator.first_stack_angle_deg = 17.0;
  SampledController c(p, schedule);
  c.reset(strain_at(0));
  const FirstOrderSection lp = c.command_filter();
  Eigen::Vector4d x_filter = Eigen::Vector4d::Zero(), x_reverse = Eigen::Vector4d::Zero();
  int saturated = 0;
  double reverse_difference = 0.0;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector4d u = c.step(strain_at(k), F);
    const Eigen::Vector4d raw = -(schedule->strain_gain(F) * c.last_filter_output());
    Eigen::Vector4d filtered, expected;
    for (int i = 0; i < 4; ++i) {
      filtered(i) = lp.c * x_filter(i) + lp.d * raw(i);
      x_filter(i) = lp.a * x_filter(i) + lp.b * raw(i);
    }
    expected = filtered;
    expected.head<2>() = saturate_support_force(filtered.head<2>(), p.actuator.stack_force_limit_N, 17.0);
    expected.tail<2>() = saturate_support_force(filtered.tail<2>(), p.actuator.stack_force_limit_N, 17.0);
    ASSERT_EQ(u, expected) << "k = " << k;
    if (expected != filtered) ++saturated;
    // The other order.
    Eigen::Vector4d sat = raw, reverse;
    sat.head<2>() = saturate_support_force(raw.head<2>(), p.actuator.stack_force_limit_N, 17.0);
    sat.tail<2>() = saturate_support_force(raw.tail<2>(), p.actuator.stack_force_limit_N, 17.0);
    for (int i = 0; i < 4; ++i) {
      reverse(i) = lp.c * x_reverse(i) + lp.d * sat(i);
      x_reverse(i) = lp.a * x_reverse(i) + lp.b * sat(i);
    }
    reverse_difference = std::max(reverse_difference, (reverse - u).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(saturated, steps / 10) << "the limit must be active for the test to mean anything";
  EXPECT_GT(reverse_difference, 1e-3 * p.actuator.stack_force_limit_N);
  // Every command respects the limit per support.
  SampledController again(p, schedule);
  again.reset(strain_at(0));
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector4d u = again.step(strain_at(k), F);
    for (int s = 0; s < 2; ++s)
      EXPECT_LE(stack_forces(u.segment<2>(2 * s), 17.0).cwiseAbs().maxCoeff(),
                p.actuator.stack_force_limit_N * (1 + 1e-14));
  }
}

// reset() restarts the chain: the same inputs after a reset give the same commands.
TEST(SampledController, ResetRestartsTheChain) {
  SampledController c(ControllerParameters{}, default_schedule());
  Eigen::Vector4d first[20];
  c.reset(strain_at(0));
  for (int k = 0; k < 20; ++k) first[k] = c.step(strain_at(k), 2000.0);
  for (int k = 0; k < 100; ++k) c.step(strain_at(5 * k), 2000.0);
  c.reset(strain_at(0));
  for (int k = 0; k < 20; ++k) EXPECT_EQ(c.step(strain_at(k), 2000.0), first[k]) << k;
}

}  // namespace
}  // namespace buckle::control
