// Tests of the sampled controller (engine/control/sampled_controller.h), which steps the
// schedule's linear laws: against the chain of Fig. 3 written out channel by channel from the
// filter sections of measurement.h (Tustin differentiator and trapezoidal integrator on the
// strains, u = -G(F_s) z with the interpolated strain-space gain, command low-pass, then
// saturation per support), which shares no code with the laws' realisation (lqr_controller.h).

#include "engine/control/sampled_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "engine/control/actuators.h"
#include "engine/control/measurement.h"
#include "tests/control/control_test_support.h"

namespace buckle::control {
namespace {

using Vector12 = Eigen::Matrix<double, 12, 1>;

std::shared_ptr<GainSchedule> schedule_for(const ControllerParameters& p) {
  return std::make_shared<GainSchedule>(test_support::paper_plant(), p);
}

// Strains of a few microstrain, different per channel, varying in time.
Eigen::Vector4d strain_at(int k) {
  const double t = k * 1e-4;
  return Eigen::Vector4d(3e-6 * std::sin(2 * std::numbers::pi * 40 * t) + 1e-6,
                         -2e-6 * std::cos(2 * std::numbers::pi * 25 * t),
                         1.5e-6 * std::sin(2 * std::numbers::pi * 90 * t), 4e-7 + 1e-7 * k * 1e-3);
}

// The strain-space gain in force at F under the default rule (interpolate at the switch load
// F_s = 5 N floor(F / 5 N), clamped), from the schedule's design points.
Gain gain_in_force(const GainSchedule& s, double F) {
  const double F_s = s.switch_load(F);
  const auto& pts = s.points();
  if (F_s <= pts.front().load_N) return pts.front().strain_gain;
  if (F_s >= pts.back().load_N) return pts.back().strain_gain;
  size_t hi = 0;
  while (pts[hi].load_N <= F_s) ++hi;
  const double w = (F_s - pts[hi - 1].load_N) / (pts[hi].load_N - pts[hi - 1].load_N);
  return (1.0 - w) * pts[hi - 1].strain_gain + w * pts[hi].strain_gain;
}

// Fig. 3 per channel: z = [y; dy/dt estimate; integral y], u_c = -G z, the low-pass per
// support channel, then (optionally) saturation per support.
struct ReferenceChain {
  FirstOrderSection hp, in, lp;
  bool integral = true, lowpass = true;
  Eigen::Vector4d w = Eigen::Vector4d::Zero(), s = Eigen::Vector4d::Zero(), l = Eigen::Vector4d::Zero();
  Vector12 z = Vector12::Zero();

  explicit ReferenceChain(const ControllerParameters& p)
      : hp(highpass_differentiator_discrete(p.highpass_cutoff_Hz, p.sample_rate_Hz)),
        in(integrator_discrete(p.sample_rate_Hz)),
        lp(p.command_lowpass_Hz > 0 ? lowpass_discrete(p.command_lowpass_Hz, p.sample_rate_Hz) : FirstOrderSection{}),
        integral(p.kind == ControllerKind::integral_lqr),
        lowpass(p.command_lowpass_Hz > 0) {}

  void reset(const Eigen::Vector4d& y0) {
    for (int i = 0; i < 4; ++i) w(i) = hp.steady_state(y0(i));
    s.setZero();
    l.setZero();
  }
  // The command before the output stage.
  Eigen::Vector4d step(const Eigen::Vector4d& y, const Gain& G) {
    for (int i = 0; i < 4; ++i) {
      z(i) = y(i);
      z(4 + i) = hp.c * w(i) + hp.d * y(i);
      z(8 + i) = integral ? in.c * s(i) + in.d * y(i) : 0.0;
      w(i) = hp.a * w(i) + hp.b * y(i);
      s(i) = in.a * s(i) + in.b * y(i);
    }
    Eigen::Vector4d u = -(G * z);
    if (lowpass)
      for (int i = 0; i < 4; ++i) {
        const double out = lp.c * l(i) + lp.d * u(i);
        l(i) = lp.a * l(i) + lp.b * u(i);
        u(i) = out;
      }
    return u;
  }
};

Eigen::Vector4d saturated(const Eigen::Vector4d& u, double limit, double angle_deg) {
  Eigen::Vector4d out;
  out.head<2>() = saturate_support_force(u.head<2>(), limit, angle_deg);
  out.tail<2>() = saturate_support_force(u.tail<2>(), limit, angle_deg);
  return out;
}

TEST(SampledController, WithoutAScheduleCommandsNothing) {
  ControllerParameters p;
  p.kind = ControllerKind::none;
  SampledController c(p, nullptr);
  c.reset(strain_at(0), 0.0);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(c.step(strain_at(k), 1000.0), Eigen::Vector4d::Zero());
}

// The stepped laws against the written-out chain for each controller structure (integral LQR
// with and without the command low-pass, LQR without integral action), over a varying signal
// and a load ramp that crosses switch steps and design loads (980 .. 1080 N). Rounding of the
// two association orders: 1e-12 of the largest command of the run.
TEST(SampledController, StepsTheChainOfFig3) {
  for (const int variant : {0, 1, 2}) {
    ControllerParameters p;
    if (variant == 1) p.command_lowpass_Hz = 0.0;
    if (variant == 2) p.kind = ControllerKind::lqr;
    SCOPED_TRACE("variant " + std::to_string(variant));
    const auto schedule = schedule_for(p);
    SampledController c(p, schedule);
    ReferenceChain ref(p);
    c.reset(strain_at(0), 980.0);
    ref.reset(strain_at(0));
    std::vector<Eigen::Vector4d> got, expected;
    double largest = 0;
    for (int k = 0; k < 2000; ++k) {
      const double F = 980.0 + 0.05 * k;
      got.push_back(c.step(strain_at(k), F));
      expected.push_back(ref.step(strain_at(k), gain_in_force(*schedule, F)));
      largest = std::max(largest, expected.back().cwiseAbs().maxCoeff());
    }
    ASSERT_GT(largest, 0.0);
    for (size_t k = 0; k < got.size(); ++k)
      ASSERT_LE((got[k] - expected[k]).cwiseAbs().maxCoeff(), 1e-12 * largest) << "k = " << k;
  }
}

// After reset(y0) a constant strain y0, without low-pass: zero rate (the differentiator starts
// at its steady state) and a trapezoidal integral from rest, T (k + 1/2) y0, so per plane
// u_k = -(G_y + T (k + 1/2) G_i) y0 with G's proportional and integral blocks (1e-12 of |u|).
TEST(SampledController, ConstantStrainGivesZeroRateAndALinearIntegral) {
  ControllerParameters p;
  p.command_lowpass_Hz = 0.0;
  const auto schedule = schedule_for(p);
  SampledController c(p, schedule);
  const Eigen::Vector4d y0(2e-6, -1e-6, 5e-7, 3e-6);
  c.reset(y0, 500.0);
  const double T = 1.0 / p.sample_rate_Hz;
  const Gain& G = schedule->points()[1].strain_gain;  // 500 N, a design load
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector4d u = c.step(y0, 500.0);
    const Eigen::Vector4d expected = -(G.leftCols<4>() + T * (k + 0.5) * G.rightCols<4>()) * y0;
    ASSERT_LE((u - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff()) << "k = " << k;
  }
}

// The output stage follows the low-pass (sampled_controller.h): saturation acts on the filtered
// command, per support. Limit at 20 % of the largest filtered command so that saturation is
// active; the reverse order (saturate, then filter) gives a visibly different command, so the
// check discriminates. And the stacks' limit holds for every command.
TEST(SampledController, LowpassThenSaturationInThatOrder) {
  ControllerParameters p;
  const auto schedule = schedule_for(p);
  const double F = 1500.0;
  const int steps = 600;
  double largest = 0.0;
  {
    SampledController dry(p, schedule);
    dry.reset(strain_at(0), F);
    for (int k = 0; k < steps; ++k) largest = std::max(largest, dry.step(strain_at(k), F).cwiseAbs().maxCoeff());
  }
  ASSERT_GT(largest, 0.0);
  p.actuator.stack_force_limit_N = 0.2 * largest;
  p.actuator.first_stack_angle_deg = 17.0;
  const double limit = p.actuator.stack_force_limit_N;
  SampledController c(p, schedule);
  c.reset(strain_at(0), F);
  ReferenceChain ref(p), reverse(p);
  ref.reset(strain_at(0));
  reverse.reset(strain_at(0));
  reverse.lowpass = false;  // its filter is applied after the saturation, below
  const FirstOrderSection lp = lowpass_discrete(p.command_lowpass_Hz, p.sample_rate_Hz);
  Eigen::Vector4d x_reverse = Eigen::Vector4d::Zero();
  const Gain G = gain_in_force(*schedule, F);
  int active = 0;
  double reverse_difference = 0.0;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector4d u = c.step(strain_at(k), F);
    const Eigen::Vector4d filtered = ref.step(strain_at(k), G);
    const Eigen::Vector4d expected = saturated(filtered, limit, 17.0);
    ASSERT_LE((u - expected).cwiseAbs().maxCoeff(), 1e-12 * largest) << "k = " << k;
    if ((expected - filtered).cwiseAbs().maxCoeff() > 1e-6 * limit) ++active;
    const Eigen::Vector4d sat = saturated(reverse.step(strain_at(k), G), limit, 17.0);
    Eigen::Vector4d other;
    for (int i = 0; i < 4; ++i) {
      other(i) = lp.c * x_reverse(i) + lp.d * sat(i);
      x_reverse(i) = lp.a * x_reverse(i) + lp.b * sat(i);
    }
    reverse_difference = std::max(reverse_difference, (other - u).cwiseAbs().maxCoeff());
    for (int s = 0; s < 2; ++s)
      EXPECT_LE(stack_forces(u.segment<2>(2 * s), 17.0).cwiseAbs().maxCoeff(), limit * (1 + 1e-14));
  }
  EXPECT_GT(active, steps / 10) << "the limit must be active for the test to mean anything";
  EXPECT_GT(reverse_difference, 1e-3 * limit);
}

// Without a reset the controller starts from the zero state: the chain from zero filter states.
TEST(SampledController, WithoutAResetStartsFromTheZeroState) {
  const ControllerParameters p;
  const auto schedule = schedule_for(p);
  SampledController c(p, schedule);
  ReferenceChain ref(p);
  const Gain G = gain_in_force(*schedule, 700.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector4d expected = ref.step(strain_at(k), G);
    ASSERT_LE((c.step(strain_at(k), 700.0) - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff())
        << k;
  }
}

// reset() restarts the chain: the same inputs after a reset give the same commands.
TEST(SampledController, ResetRestartsTheChain) {
  SampledController c(ControllerParameters{}, schedule_for(ControllerParameters{}));
  Eigen::Vector4d first[20];
  c.reset(strain_at(0), 2000.0);
  for (int k = 0; k < 20; ++k) first[k] = c.step(strain_at(k), 2000.0);
  for (int k = 0; k < 100; ++k) c.step(strain_at(5 * k), 2000.0);
  c.reset(strain_at(0), 2000.0);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(c.step(strain_at(k), 2000.0), first[k]) << k;
}

}  // namespace
}  // namespace buckle::control
