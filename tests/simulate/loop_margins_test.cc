// Margins of the sampled frozen-load loop (engine/simulate/loop_margins.h): the sensitivity
// peak against the closed loop's own transfer function, the gain interval and the extra delay
// against the loop's stability just inside and outside them, and F_max_robust and the robust
// ceiling against their definitions.

#include "engine/simulate/loop_margins.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/simulate/simulate_test_support.h"

namespace buckle::simulate {
namespace {
using namespace test_support;
using cd = std::complex<double>;

struct Loop {
  RampCase c;
  const TruthPlant* truth = nullptr;
  std::shared_ptr<control::GainSchedule> schedule;
};

Loop paper_loop(double delay_samples = 0.0) {
  Loop l;
  l.c = controlled_case();
  l.c.controller.computation_delay_samples = delay_samples;
  l.truth = &truth_plant(l.c);
  l.schedule = schedule(l.c);
  return l;
}

// S_i from the closed loop alone: an input disturbance d enters u = K y + d, so
// S_i(z) = I + [D_c C, C_c] (zI - L)^-1 [G; 0] with L the loop matrix.
Eigen::Matrix2cd closed_loop_sensitivity(const LoopParts& p, double theta) {
  const Eigen::MatrixXd L = scaled_loop_matrix(p, 1.0);
  const int n = static_cast<int>(p.E.rows()), N = static_cast<int>(L.rows());
  Eigen::MatrixXd Bd = Eigen::MatrixXd::Zero(N, 2);
  Bd.topRows(n) = p.G;
  Eigen::MatrixXd Cu(2, N);
  Cu << p.law.D * p.C, p.law.C;
  const cd z = std::polar(1.0, theta);
  const Eigen::MatrixXcd R = z * Eigen::MatrixXcd::Identity(N, N) - L.cast<cd>();
  return Eigen::Matrix2cd::Identity() + Cu.cast<cd>() * R.partialPivLu().solve(Bd.cast<cd>());
}

double sigma_max(const Eigen::Matrix2cd& S) { return Eigen::JacobiSVD<Eigen::Matrix2cd>(S).singularValues()(0); }

TEST(LoopMargins, SensitivityPeakAgreesWithTheClosedLoopAndBoundsEveryFrequency) {
  const Loop l = paper_loop();
  const double T = l.truth->step_s;
  const LoopParts p = loop_parts(*l.truth, *l.schedule, 3300.0, 0);
  const SensitivityPeak peak = input_sensitivity_peak(p, T);
  ASSERT_GT(peak.peak, 1.0);
  const double theta_peak = 2 * std::numbers::pi * peak.frequency_Hz * T;
  // At the peak, the closed loop's own transfer function gives the same value.
  EXPECT_NEAR(sigma_max(closed_loop_sensitivity(p, theta_peak)), peak.peak, 1e-8 * peak.peak);
  EXPECT_NEAR(sigma_max(input_sensitivity_direct(p, theta_peak)), peak.peak, 1e-8 * peak.peak);
  // Nowhere on a fine independent grid (and near the peak) is it larger.
  for (int k = 1; k <= 400; ++k) {
    const double theta = std::numbers::pi * k / 400.0;
    EXPECT_LE(sigma_max(closed_loop_sensitivity(p, theta)), peak.peak * (1 + 1e-9)) << theta;
  }
  for (double d : {-1e-4, -1e-5, 1e-5, 1e-4})
    EXPECT_LE(sigma_max(closed_loop_sensitivity(p, theta_peak + d)), peak.peak * (1 + 1e-9)) << d;
  // Stopping early: a value above the threshold, a lower bound of the peak.
  const SensitivityPeak early = input_sensitivity_peak(p, T, 0.5 * peak.peak);
  EXPECT_GT(early.peak, 0.5 * peak.peak);
  EXPECT_LE(early.peak, peak.peak);
  EXPECT_LT(early.evaluations, peak.evaluations);
}

TEST(LoopMargins, GainIntervalEndsAreStableAndJustOutsideUnstable) {
  const Loop l = paper_loop();
  const LoopParts p = loop_parts(*l.truth, *l.schedule, 3300.0, 0);
  const GainInterval g = gain_margin_interval(p);
  ASSERT_TRUE(std::isfinite(g.lo) && std::isfinite(g.hi));
  EXPECT_GT(g.lo, 0.0);  // above F_cr the open loop is unstable
  EXPECT_LT(g.lo, 1.0);
  EXPECT_GT(g.hi, 1.0);
  EXPECT_LT(spectral_radius(scaled_loop_matrix(p, g.lo)), 1.0);
  EXPECT_LT(spectral_radius(scaled_loop_matrix(p, g.hi)), 1.0);
  EXPECT_GT(spectral_radius(scaled_loop_matrix(p, g.lo * (1 - 2e-3))), 1.0);
  EXPECT_GT(spectral_radius(scaled_loop_matrix(p, g.hi * (1 + 2e-3))), 1.0);
  // Below F_cr the open loop is stable: g_lo = 0.
  const LoopParts below = loop_parts(*l.truth, *l.schedule, 2000.0, 0);
  EXPECT_EQ(gain_margin_interval(below).lo, 0.0);
}

TEST(LoopMargins, ExtraDelayIsTheSmallestDestabilisingOne) {
  const Loop l = paper_loop();
  const double F = 3300.0, T = l.truth->step_s;
  const PlanarPlant& plant = l.truth->planes[0];
  const control::StateSpace law = control::composed(l.schedule->controller(F).planes[0]);
  const double d = extra_delay_tolerated(plant, law, F, T);
  ASSERT_TRUE(std::isfinite(d));
  ASSERT_GT(d, 0.0);
  // The loop with the plant's delay set to d (stable) and d + 0.006 samples (unstable), built as
  // the ramp and stability.h build it (discretize_exact with the delay).
  auto radius = [&](double delay) {
    PlanarPlant q = plant;
    q.delay_samples = delay;
    const DiscretePlant dp = discretize_exact(q, F, T);
    LoopParts p;
    p.E = dp.E;
    p.G = dp.G.leftCols(2);
    p.C = q.discrete_outputs().topRows(2);
    p.law = law;
    return spectral_radius(scaled_loop_matrix(p, 1.0));
  };
  EXPECT_LT(radius(d), 1.0);
  EXPECT_GT(radius(d + 0.006), 1.0);
  for (double x = 0.1; x < d; x += 0.1) EXPECT_LT(radius(x), 1.0) << x;
}

TEST(LoopMargins, ClosestHigherModeIsAStructuralModeAboveTheSecond) {
  const Loop l = paper_loop();
  const LoopParts p = loop_parts(*l.truth, *l.schedule, 3300.0, 0);
  const HigherModeProximity h = closest_higher_mode(*l.truth, p, 0, l.truth->step_s);
  EXPECT_GE(h.mode, 3);
  EXPECT_GT(h.frequency_Hz, 100.0);
  EXPECT_LT(h.modulus, 1.0);
  EXPECT_DOUBLE_EQ(h.distance, 1.0 - h.modulus);
  // It is an eigenvalue of the loop, and no complex loop eigenvalue outside the controller's
  // integrators is as close to the circle... at least its modulus is below the spectral radius.
  EXPECT_LE(h.modulus, spectral_radius(scaled_loop_matrix(p, 1.0)));
}

TEST(LoopMargins, FmaxRobustMeetsTheMarginsAndFailsJustAbove) {
  const Loop l = paper_loop();
  MarginRequirements r;
  r.sensitivity_peak = 4.0;
  r.gain_lo = 0.9;
  r.gain_hi = 1.1;
  BoundaryOptions o;
  o.F_start_N = 0;
  o.F_end_N = 5000;
  o.tolerance_N = 1.0;
  const std::vector<const TruthPlant*> truths{l.truth};
  const RobustBoundary b = robust_boundary(truths, *l.schedule, l.c.controller, r, o);
  ASSERT_EQ(b.status, BoundaryStatus::found);
  const StabilityBoundary eigen = boundary(l.c, *l.truth);
  EXPECT_LE(b.F_max_robust_N, eigen.F_max_eigen_N);
  EXPECT_TRUE(meets_margins(truths, *l.schedule, b.F_max_robust_N, r));
  std::string why;
  EXPECT_FALSE(meets_margins(truths, *l.schedule, b.F_max_robust_N + o.tolerance_N, r, &why));
  EXPECT_EQ(why, b.failed);
  // Without requirements beyond stability it is F_max_eigen (same tolerance, plain bisection).
  const RobustBoundary plain = robust_boundary(truths, *l.schedule, l.c.controller, MarginRequirements{}, o);
  EXPECT_NEAR(plain.F_max_robust_N, eigen.F_max_eigen_N, 1.0);
}

TEST(LoopMargins, RobustCeilingIsWhereTheFloorReachesThePeak) {
  const Loop l = paper_loop(1.0);
  const double tau = loop_delay_s(1.0, l.truth->step_s), F_cr = l.truth->model->F_cr_N;
  const RobustCeiling c = robust_ceiling(*l.truth, tau, 4.0, 1.001 * F_cr, 3 * F_cr, 0.05 * F_cr, 0.5);
  ASSERT_EQ(c.status, BoundaryStatus::found);
  EXPECT_GE(plant_sensitivity_floor(*l.truth, c.F_N, tau), 4.0);
  EXPECT_LT(plant_sensitivity_floor(*l.truth, c.F_N - 0.5, tau), 4.0);
  EXPECT_GT(c.F_N, 1.5 * F_cr);  // the floor at 1.5 F_cr is 3.4 < 4
}

}  // namespace
}  // namespace buckle::simulate
