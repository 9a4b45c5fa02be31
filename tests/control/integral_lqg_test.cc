#include "engine/control/integral_lqg.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/control/controller_kinds.h"
#include "engine/control/design_failure.h"
#include "engine/control/gain_schedule.h"
#include "engine/control/linear_controller.h"
#include "engine/model/invalid_parameter.h"
#include "tests/control/control_test_support.h"

namespace buckle::control {
namespace {

using test_support::paper_plant;

ControllerParameters lqg_parameters(int modes, double delay, double lag_Hz, int filter_order) {
  ControllerParameters p;
  p.kind = ControllerKind::integral_lqg;
  p.lqg.modes = modes;
  p.computation_delay_samples = delay;
  p.actuator.bandwidth_Hz = lag_Hz;
  p.sensor.anti_aliasing_order = filter_order;
  p.sensor.anti_aliasing_cutoff_Hz = filter_order > 0 ? 2000.0 : 0.0;
  p.schedule.design_loads_N = {0.0, 2500.0, 5000.0};
  p.modal_basis.mode = BasisMode::fixed;
  p.modal_basis.load_N = 1500.0;
  return p;
}

// The full FE plane's static strain per support force at load F, computed on its own.
Eigen::Matrix2d fe_static_gain(int plane, double F) {
  const model::PlaneModel& pl = paper_plant()->planes[plane];
  const Eigen::MatrixXd K = Eigen::MatrixXd(pl.K_e) - F * Eigen::MatrixXd(pl.K_g);
  return pl.C * K.partialPivLu().solve(pl.B);
}

TEST(IntegralLqg, DesignModelHasTheExactStaticGainWithEveryHardwareOption) {
  // The static correction makes the discrete model's DC gain H (I - Phi)^-1 Gamma the FE model's,
  // through lag, filter (unit DC gain) and delay buffers alike; without it (k modes only) it is not.
  for (const auto& [delay, lag, filter] : {std::tuple{0.0, 0.0, 0}, std::tuple{1.0, 0.0, 0}, std::tuple{1.5, 0.0, 0},
                                           std::tuple{1.0, 800.0, 0}, std::tuple{1.0, 0.0, 2}, std::tuple{0.4, 500.0, 3}}) {
    const ControllerParameters p = lqg_parameters(3, delay, lag, filter);
    for (const double F : {1000.0, 4500.0}) {
      const LqgPlaneReport r = lqg_design_model(*paper_plant(), 0, p, F, 1500.0);
      const int n = r.model_states;
      const Eigen::MatrixXd dc =
          r.H * (Eigen::MatrixXd::Identity(n, n) - r.Phi).partialPivLu().solve(r.Gamma);
      const Eigen::Matrix2d exact = fe_static_gain(0, F);
      EXPECT_LT((dc - exact).norm(), 1e-8 * exact.norm()) << "delay " << delay << " lag " << lag << " F " << F;
      EXPECT_GT((dc - r.static_correction - exact).norm(), 1e-4 * exact.norm());  // the correction matters
    }
  }
}

TEST(IntegralLqg, StateOrderCountsModesHardwareAndBuffers) {
  EXPECT_EQ(lqg_design_model(*paper_plant(), 0, lqg_parameters(2, 0.0, 0.0, 0), 0.0, 0.0).model_states, 4 + 2);
  EXPECT_EQ(lqg_design_model(*paper_plant(), 0, lqg_parameters(4, 1.0, 0.0, 0), 0.0, 0.0).model_states, 8 + 4);
  EXPECT_EQ(lqg_design_model(*paper_plant(), 0, lqg_parameters(4, 1.5, 0.0, 0), 0.0, 0.0).model_states, 8 + 4);
  EXPECT_EQ(lqg_design_model(*paper_plant(), 0, lqg_parameters(6, 1.0, 300.0, 2), 0.0, 0.0).model_states,
            12 + 2 + 4 + 2);
}

// The current estimator stepped from its equations (integral_lqg.h), not from the law's matrices.
struct Estimator {
  const LqgPlaneReport& r;
  double T;
  Eigen::VectorXd zbar;
  double xi = 0;
  Eigen::Vector2d step(const Eigen::Vector2d& y) {
    const int nz = r.model_states;
    const Eigen::VectorXd zhat = zbar + r.L * (y - r.H * zbar);
    const Eigen::Vector2d u = -r.K.leftCols(nz) * zhat - r.K.col(nz) * xi;
    zbar = r.Phi * zhat + r.Gamma * u;
    xi += T * (r.integral_row * y)(0);
    return u;
  }
};

TEST(IntegralLqg, LawIsTheCurrentEstimatorWithIntegralAction) {
  const ControllerParameters p = lqg_parameters(4, 1.0, 0.0, 2);
  const SchedulePoint s = design_point(*paper_plant(), p, 4000.0);
  ASSERT_TRUE(s.lqg.has_value());
  EXPECT_FALSE(s.has_continuous);
  for (int plane = 0; plane < 2; ++plane) {
    const LqgPlaneReport& r = s.lqg->planes[plane];
    const StateSpace law = composed(s.discrete.planes[plane]);
    ASSERT_EQ(law.states(), r.model_states + 1);
    Estimator e{r, 1.0 / p.sample_rate_Hz, Eigen::VectorXd::Zero(r.model_states)};
    Eigen::VectorXd x = Eigen::VectorXd::Zero(law.states());
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0.0, 1e-5);
    double worst = 0, scale = 0;
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector2d y(g(rng), g(rng));
      const Eigen::Vector2d u_ref = e.step(y);
      const Eigen::Vector2d u = law.C * x + law.D * y;
      x = law.A * x + law.B * y;
      worst = std::max(worst, (u - u_ref).cwiseAbs().maxCoeff());
      scale = std::max(scale, u_ref.cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-10 * scale);
    EXPECT_LT(r.loop_spectral_radius, 1.0);
    EXPECT_LT(r.lqr.relative_residual, 1e-10);
    EXPECT_LT(r.kalman.relative_residual, 1e-10);
  }
}

TEST(IntegralLqg, StartStateIsTheEstimatorsRestForAConstantStrain) {
  // zbar0 = Phi (N zbar0 + L y0): the prediction from the current estimate with zero commands
  // reproduces itself, and the integrator starts at rest.
  const ControllerParameters p = lqg_parameters(3, 1.0, 0.0, 0);
  const SchedulePoint s = design_point(*paper_plant(), p, 2500.0);
  const LqgPlaneReport& r = s.lqg->planes[0];
  const Eigen::Vector2d y0(3e-5, 2.5e-5);
  const Eigen::VectorXd x0 = start_state(s.discrete.planes[0], y0);
  const int nz = r.model_states;
  const Eigen::VectorXd zbar0 = x0.head(nz);
  const Eigen::VectorXd zhat0 = zbar0 + r.L * (y0 - r.H * zbar0);
  EXPECT_LT((r.Phi * zhat0 - zbar0).norm(), 1e-10 * zbar0.norm());
  EXPECT_EQ(x0(nz), 0.0);
  EXPECT_GT(zbar0.norm(), 0.0);
}

TEST(IntegralLqg, EveryLoadHasTheSameStateOrderAndTheScheduleInterpolates) {
  const ControllerParameters p = lqg_parameters(4, 1.0, 0.0, 0);
  GainSchedule schedule(paper_plant(), p);
  const int n = schedule.points().front().discrete.planes[0].states();
  for (const SchedulePoint& s : schedule.points()) EXPECT_EQ(s.discrete.planes[0].states(), n);
  const LinearController& mid = schedule.controller(1250.0);
  const LinearController& a = schedule.points()[0].discrete;
  const LinearController& b = schedule.points()[1].discrete;
  const Eigen::MatrixXd expect = 0.5 * (a.planes[0].blocks[0].D + b.planes[0].blocks[0].D);
  EXPECT_LT((mid.planes[0].blocks[0].D - expect).norm(), 1e-12 * expect.norm());
  EXPECT_THROW(schedule.controller(1250.0, TimeDomain::continuous), DesignFailure);
}

TEST(IntegralLqg, RefusesImpossibleKeysNamingThem) {
  ControllerParameters p = lqg_parameters(4, 1.0, 0.0, 0);
  for (const int modes : {1, 9}) {
    p.lqg.modes = modes;
    try {
      p.validate();
      FAIL() << "modes " << modes;
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.field(), "controller.lqg.modes");
    }
  }
  p.lqg.modes = 4;
  p.lqg.process_noise_std = -1.0;
  try {
    p.validate();
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "controller.lqg.process_noise_std");
  }
  p.lqg.process_noise_std = 1.0;
  p.lqg.measurement_noise_std = 0.0;
  try {
    p.validate();
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "controller.lqg.measurement_noise_std");
  }
  // More modes than a coarse model's plane has (7 nodes: 14 DOFs per plane; the design's own
  // check, past the key's range).
  model::BeamColumnParameters coarse;
  coarse.nodes = 7;
  const model::StructuralModel small = model::build_structural_model(coarse);
  ControllerParameters q = lqg_parameters(13, 0.0, 0.0, 0);
  q.modal_basis.mode = BasisMode::unloaded;
  try {
    design_point(small, q, 0.0);
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.field(), "controller.lqg.modes");
  }
}

}  // namespace
}  // namespace buckle::control
