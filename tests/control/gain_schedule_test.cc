// Tests of the gain schedule and the modal filter (engine/control/gain_schedule.h): the four
// switching rules over the controller laws with quantisation and clamping, recompute against a
// fresh design, the
// strain-space gain G = K blkdiag(T, T, T), the modal filter of eq. (26) and its condition
// number, and the refusals (singular modal filter, failed CARE) as DesignFailure.

#include "engine/control/gain_schedule.h"
#include "engine/control/lqr_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "engine/model/modal_analysis.h"
#include "engine/model/structural_model.h"
#include "tests/control/control_test_support.h"
#include "tests/support/matrix_compare.h"

namespace buckle::control {
namespace {

using Eigen::MatrixXd;
using test_support::paper_plant;

ControllerParameters with_rule(SwitchingRule rule,
                               std::vector<double> loads = {0, 500, 1000, 1500, 2000, 2500, 3000, 3500}) {
  ControllerParameters p;
  p.schedule.rule = rule;
  p.schedule.design_loads_N = std::move(loads);
  return p;
}

// Exact equality of two laws (same code path, deterministic arithmetic).
::testing::AssertionResult laws_equal(const LinearController& a, const LinearController& b) {
  if (control::same_law(a, b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "laws differ: D of plane y by "
                                       << (composed(a.planes[0]).D - composed(b.planes[0]).D).cwiseAbs().maxCoeff();
}

// ---- switch load --------------------------------------------------------------------------

TEST(GainSchedule, SwitchLoadIsQuantisedDownToTheSwitchStep) {
  GainSchedule s(paper_plant(), with_rule(SwitchingRule::below));
  EXPECT_EQ(s.switch_load(1234.9), 1230.0);
  EXPECT_EQ(s.switch_load(1235.0), 1235.0);
  EXPECT_EQ(s.switch_load(0.0), 0.0);
  EXPECT_EQ(s.switch_load(4.99), 0.0);
  EXPECT_EQ(s.switch_load(3499.0), 3495.0);
  EXPECT_EQ(s.switch_load(-3.0), -5.0);
  ControllerParameters p = with_rule(SwitchingRule::below);
  p.schedule.switch_step_N = 20.0;
  GainSchedule coarse(paper_plant(), p);
  EXPECT_EQ(coarse.switch_load(1234.9), 1220.0);
}

// ---- the four rules -----------------------------------------------------------------------

// below: the last design load <= F_s (the first one below that). F = 1234.9 -> F_s = 1230 ->
// the 1000 N gain; F = 1500 exactly -> 1500 N; beyond the last -> the last.
TEST(GainSchedule, BelowUsesTheLastDesignLoadAtOrBelowTheSwitchLoad) {
  GainSchedule s(paper_plant(), with_rule(SwitchingRule::below));
  const auto& pts = s.points();
  EXPECT_TRUE(laws_equal(s.controller(1234.9), pts[2].discrete));
  EXPECT_TRUE(laws_equal(s.controller(1500.0), pts[3].discrete));
  EXPECT_TRUE(laws_equal(s.controller(1499.0), pts[2].discrete));
  EXPECT_TRUE(laws_equal(s.controller(0.0), pts[0].discrete));
  EXPECT_TRUE(laws_equal(s.controller(4000.0), pts[7].discrete));
  // A schedule that starts above zero: below the first design load, the first.
  GainSchedule late(paper_plant(), with_rule(SwitchingRule::below, {500, 1000}));
  EXPECT_TRUE(laws_equal(late.controller(100.0), late.points()[0].discrete));
  EXPECT_TRUE(laws_equal(late.controller(-3.0), late.points()[0].discrete));
}

// nearest: the design load nearest to F_s, and the quantisation decides: with design loads
// {0, 1000, 1503} the midpoint is 1251.5, so F = 1253 (nearer to 1503) has F_s = 1250 (nearer
// to 1000) and must get the 1000 N gain; F = 1256 -> F_s = 1255 -> 1503 N.
TEST(GainSchedule, NearestUsesTheDesignLoadNearestToTheSwitchLoad) {
  GainSchedule s(paper_plant(), with_rule(SwitchingRule::nearest, {0, 1000, 1503}));
  const auto& pts = s.points();
  EXPECT_TRUE(laws_equal(s.controller(1253.0), pts[1].discrete));
  EXPECT_TRUE(laws_equal(s.controller(1256.0), pts[2].discrete));
  EXPECT_TRUE(laws_equal(s.controller(400.0), pts[0].discrete));
  EXPECT_TRUE(laws_equal(s.controller(600.0), pts[1].discrete));
  EXPECT_TRUE(laws_equal(s.controller(9000.0), pts[2].discrete));
  GainSchedule late(paper_plant(), with_rule(SwitchingRule::nearest, {500, 1000}));
  EXPECT_TRUE(laws_equal(late.controller(100.0), late.points()[0].discrete));
}

// loads_before_gain_jumps: checked against the schedule itself. At each returned load the gain
// in force still equals the one a switch step below, and a switch step above it is a different
// design point's; interpolate and recompute have no jumps. Design loads {0, 1000, 1503} with
// 5 N steps: below jumps at 1000 and at 1505 (the first switch load >= 1503), so 995 and 1500;
// nearest at the midpoints 500 (a tie keeps 0 N: last old load 500) and 1251.5 (1250).
TEST(GainSchedule, LoadsBeforeGainJumpsAreTheLastLoadsOnTheOldGain) {
  const std::vector<double> loads = {0, 1000, 1503};
  for (const auto& [rule, expected] : {std::pair{SwitchingRule::below, std::vector<double>{995, 1500}},
                                       std::pair{SwitchingRule::nearest, std::vector<double>{500, 1250}}}) {
    const ControllerParameters p = with_rule(rule, loads);
    const std::vector<double> jumps = loads_before_gain_jumps(p.schedule);
    EXPECT_EQ(jumps, expected);
    GainSchedule s(paper_plant(), p);
    for (const double F : jumps) {
      const LinearController before = s.controller(F);
      EXPECT_TRUE(laws_equal(s.controller(F - p.schedule.switch_step_N), before)) << F;
      EXPECT_FALSE(laws_equal(s.controller(F + p.schedule.switch_step_N), before)) << F;
    }
  }
  EXPECT_TRUE(loads_before_gain_jumps(with_rule(SwitchingRule::interpolate).schedule).empty());
  EXPECT_TRUE(loads_before_gain_jumps(with_rule(SwitchingRule::recompute).schedule).empty());
}

// interpolate: block by block between the laws of the neighbouring design loads at F_s,
// clamped at both ends. F = 1234.9 -> F_s = 1230 -> weight (1230 - 1000) / 500 = 0.46 on the
// 1500 N law. The interpolated law is the law of the interpolated strain-space gain (the gain
// block is -G, the other blocks do not depend on it: lqr_controller.h): composed, to rounding,
// 1e-14 of the largest entry of each matrix. It must differ from the unquantised weight 0.4698 (else the test could not see a
// missing quantisation).
TEST(GainSchedule, InterpolateIsLinearAtTheSwitchLoadAndClampedAtTheEnds) {
  const ControllerParameters p = with_rule(SwitchingRule::interpolate);
  GainSchedule s(paper_plant(), p);
  const auto& pts = s.points();
  const SchedulePoint& a = pts[2];  // 1000 N
  const SchedulePoint& b = pts[3];  // 1500 N
  const double w = (1230.0 - 1000.0) / 500.0;
  const LinearController& got = s.controller(1234.9);
  EXPECT_TRUE(laws_equal(got, interpolate(a.discrete, b.discrete, w)));
  EXPECT_EQ(got.load_N, 1230.0);
  const Gain G = (1.0 - w) * a.strain_gain + w * b.strain_gain;
  for (const TimeDomain domain : {TimeDomain::discrete, TimeDomain::continuous}) {
    const LinearController of_gain = lqr_controller(G, p, domain, 1230.0);
    const LinearController& law = s.controller(1234.9, domain);
    for (int plane = 0; plane < 2; ++plane) {
      const StateSpace x = composed(law.planes[plane]), y = composed(of_gain.planes[plane]);
      EXPECT_TRUE(buckle::test::matrices_near(x.A, y.A, 1e-14));
      EXPECT_TRUE(buckle::test::matrices_near(x.B, y.B, 1e-14));
      EXPECT_TRUE(buckle::test::matrices_near(x.C, y.C, 1e-14));
      EXPECT_TRUE(buckle::test::matrices_near(x.D, y.D, 1e-14));
    }
  }
  const double w_raw = (1234.9 - 1000.0) / 500.0;
  const LinearController unquantised = interpolate(a.discrete, b.discrete, w_raw);
  const auto D = [](const LinearController& c) { return composed(c.planes[0]).D; };
  EXPECT_GT((D(got) - D(unquantised)).cwiseAbs().maxCoeff(), 1e-3 * (D(a.discrete) - D(b.discrete)).cwiseAbs().maxCoeff());
  // At a design load: that design's law (w = 0 of the next interval).
  EXPECT_TRUE(laws_equal(s.controller(1500.0), b.discrete));
  EXPECT_TRUE(laws_equal(s.controller(1500.0, TimeDomain::continuous), b.continuous));
  EXPECT_TRUE(laws_equal(s.controller(3500.0), pts[7].discrete));
  EXPECT_TRUE(laws_equal(s.controller(5000.0), pts[7].discrete));
  GainSchedule late(paper_plant(), with_rule(SwitchingRule::interpolate, {500, 1000}));
  EXPECT_TRUE(laws_equal(late.controller(100.0), late.points()[0].discrete));
  EXPECT_TRUE(laws_equal(late.controller(-3.0), late.points()[0].discrete));
}

// scheduled_law names the ingredients of the law in force (the pair of laws and the weight
// interpolate takes, or one law) for every rule: built, they are controller(F) bit for bit, in
// both domains, at loads between, on and beyond the design loads.
TEST(GainSchedule, ScheduledLawIsTheLawInForce) {
  for (const SwitchingRule rule :
       {SwitchingRule::interpolate, SwitchingRule::nearest, SwitchingRule::below, SwitchingRule::recompute}) {
    GainSchedule s(paper_plant(), with_rule(rule));
    for (const TimeDomain domain : {TimeDomain::discrete, TimeDomain::continuous})
      for (const double F : {-3.0, 0.0, 4.99, 1234.9, 1500.0, 2250.0, 3499.0, 3500.0, 5000.0}) {
        SCOPED_TRACE("rule " + std::to_string(static_cast<int>(rule)) + ", F = " + std::to_string(F));
        const ScheduledLaw law = s.scheduled_law(F, domain);
        ASSERT_NE(law.a, nullptr);
        EXPECT_EQ(law.load_N, s.switch_load(F));
        // interpolate blends two laws from the first design load to below the last (on a
        // design load with w = 0), and takes one beyond them (clamped).
        EXPECT_EQ(law.b != nullptr, rule == SwitchingRule::interpolate && F >= 0 && F < 3500.0);
        const LinearController built = law.b ? interpolate(*law.a, *law.b, law.w) : *law.a;
        EXPECT_TRUE(laws_equal(built, s.controller(F, domain)));
      }
  }
}

// recompute: a fresh design at F_s, bit-identical to design_point(F_s) (deterministic solver),
// cached per switch step, and different from the design at the unquantised load.
TEST(GainSchedule, RecomputeIsAFreshDesignAtTheSwitchLoad) {
  const ControllerParameters p = with_rule(SwitchingRule::recompute);
  GainSchedule s(paper_plant(), p);
  const LinearController& g = s.controller(1234.9);
  EXPECT_TRUE(laws_equal(g, design_point(*paper_plant(), p, 1230.0).discrete));
  const LinearController raw = design_point(*paper_plant(), p, 1234.9).discrete;
  EXPECT_FALSE(laws_equal(g, raw));
  EXPECT_EQ(&s.controller(1232.0), &g) << "same switch step: the cached law";
  EXPECT_TRUE(laws_equal(s.controller(3333.0), design_point(*paper_plant(), p, 3330.0).discrete));
}

// recompute reuses a design point's reduced model when the basis load is the same (unloaded,
// fixed, and the schedule-following basis above its cap) and reduces afresh otherwise; the
// gain is bit-identical to design_point's in every case.
TEST(GainSchedule, RecomputeWithEveryModalBasisIsDesignPoint) {
  ControllerParameters fixed = with_rule(SwitchingRule::recompute), follow = fixed;
  fixed.modal_basis.mode = BasisMode::fixed;
  fixed.modal_basis.load_N = 1500.0;
  follow.modal_basis.mode = BasisMode::schedule;
  follow.modal_basis.cap_fraction = 0.9;  // cap 2885.6 N: 3000 and 3500 N share F_b = cap
  for (const ControllerParameters* p : {&fixed, &follow}) {
    GainSchedule s(paper_plant(), *p);
    for (const double F : {1230.0, 2885.0, 3210.0, 3495.0}) {
      SCOPED_TRACE("basis mode " + std::to_string(static_cast<int>(p->modal_basis.mode)) + ", F = " + std::to_string(F));
      EXPECT_TRUE(laws_equal(s.controller(F), design_point(*paper_plant(), *p, F).discrete));
    }
  }
}

// ---- strain-space gain and modal filter ---------------------------------------------------

// G = K blkdiag(T, T, T) with T = (C_0 Phi)^-1 (gain_schedule.h), so that u = -K x = -G z for
// z = [C~ q; C~ dq; C~ x_i]: checked for every default design point on a fixed state vector;
// rounding of 4 x 4 products and of T (cond 3.2): 1e-13 of the largest term.
TEST(GainSchedule, StrainGainIsTheModalGainThroughTheModalFilter) {
  GainSchedule s(paper_plant(), ControllerParameters{});
  Eigen::Matrix<double, 12, 1> x;
  x << 1e-5, -2e-5, 3e-6, 4e-6, 1e-3, 2e-3, -5e-4, 1e-4, 1e-7, -3e-7, 2e-8, 5e-8;
  for (const SchedulePoint& pt : s.points()) {
    SCOPED_TRACE("F = " + std::to_string(pt.load_N));
    EXPECT_MATRIX_NEAR(MatrixXd(pt.modal_filter * pt.reduced.C_strain), MatrixXd::Identity(4, 4), 0.0, 1e-14);
    MatrixXd blk = MatrixXd::Zero(12, 12);
    for (int b = 0; b < 3; ++b) blk.block(4 * b, 4 * b, 4, 4) = pt.modal_filter;
    EXPECT_MATRIX_NEAR(MatrixXd(pt.strain_gain), MatrixXd(pt.design.K * blk), 1e-14, 0.0);
    Eigen::Matrix<double, 12, 1> z;
    for (int b = 0; b < 3; ++b) z.segment<4>(4 * b) = pt.reduced.C_strain * x.segment<4>(4 * b);
    const Eigen::Vector4d u_modal = -pt.design.K * x, u_strain = -pt.strain_gain * z;
    const double scale = (pt.design.K.cwiseAbs() * x.cwiseAbs()).maxCoeff();
    EXPECT_LT((u_modal - u_strain).cwiseAbs().maxCoeff(), 1e-13 * scale);
  }
}

// Eq. (26): a static deflection made of modes 1 and 2 only, r = Phi q, measured by the FE
// model's gauges y = C_0 r, is recovered by q = (C_0 Phi)^-1 y; rounding times cond 3.2:
// 1e-13 relative. A deflection with a third-mode component is not (the filter is exact only
// on the two-mode subspace), which shows the check can fail.
TEST(GainSchedule, ModalFilterRecoversATwoModeDeflection) {
  const DesignPlant& plant = *paper_plant();
  const ControllerParameters p;
  const SchedulePoint pt = design_point(plant, p, 0.0);
  const ModalBasis basis = compute_modal_basis(plant, 0.0);
  const Eigen::Vector4d q(2e-5, -1.5e-5, 4e-6, 7e-6);
  const Eigen::VectorXd r = basis.Phi * q;
  const Eigen::Vector4d y = plant.fe.C_0 * r;
  const Eigen::Vector4d recovered = pt.modal_filter * y;
  EXPECT_LT((recovered - q).norm(), 1e-13 * q.norm());
  const model::PlaneModes m3 = model::plane_modes(plant.planes[0], 3);
  Eigen::VectorXd third = Eigen::VectorXd::Zero(plant.fe.dofs);
  for (size_t k = 0; k < plant.planes[0].dofs.size(); ++k)
    third(plant.planes[0].dofs[k]) = plant.planes[0].sign[k] * m3.shapes(static_cast<Eigen::Index>(k), 2);
  const Eigen::Vector4d polluted = pt.modal_filter * (plant.fe.C_0 * (r + 1e-5 * third));
  EXPECT_GT((polluted - q).norm(), 1e-3 * q.norm());
}

// cond_2(C_0 Phi) for the paper's gauges (148 and 252 mm): 3.2150616 (the tolerance 1e-6 is
// the quoted precision; it moves only with the model). Independently from the singular values
// of one plane's 2 x 2 block (C_0 Phi is two identical plane blocks), in closed form:
//   s1 s2 = |det|, s1^2 + s2^2 = ||.||_F^2  ->  cond = (S + sqrt(S^2 - 4 D^2)) / (2 |D|),
// to 1e-12 relative (SVD vs closed form, a well-conditioned 2 x 2 problem).
TEST(GainSchedule, ModalFilterConditionNumberOfThePaperGauges) {
  const DesignPlant& plant = *paper_plant();
  const SchedulePoint pt = design_point(plant, ControllerParameters{}, 0.0);
  EXPECT_NEAR(pt.modal_filter_condition, 3.2150616, 1e-6);
  const MatrixXd C = plant.fe.C_0 * compute_modal_basis(plant, 0.0).Phi;
  Eigen::Matrix2d y;
  y << C(0, 0), C(0, 2), C(2, 0), C(2, 2);  // gauges 1, 2 (y strains) x modes 1, 2 (y)
  const double S = y.squaredNorm(), D = std::abs(y.determinant());
  const double closed_form = (S + std::sqrt(S * S - 4 * D * D)) / (2 * D);
  EXPECT_NEAR(pt.modal_filter_condition, closed_form, 1e-12 * closed_form);
  std::cout << "[ info ] cond(C_0 Phi) = " << pt.modal_filter_condition << " (closed form " << closed_form
            << ")\n";
  // design_point reports it at every load (unloaded basis: the same filter everywhere).
  GainSchedule s(paper_plant(), ControllerParameters{});
  for (const SchedulePoint& q : s.points()) EXPECT_EQ(q.modal_filter_condition, pt.modal_filter_condition);
}

// Curvature of mode 2 vanishes at midspan and at two points near the supports (42.0 mm and
// 358.0 mm). Gauges placed symmetrically at those two points see no mode 2 at all: C_0 Phi
// has a zero column pair, and design_point must refuse with DesignFailure naming the gauge
// keys. The point is found exactly: within a cubic Hermite element the curvature is linear in
// x, so one secant step between two positions in the same element lands on the root to
// rounding (mode 2 itself is antisymmetric only to the eigensolver's ~1e-11, so the computed
// C_0 Phi has sv_min / sv_max = 5e-12 there, not 0: gain_schedule.cc refuses below 1e-8). A
// placement 0.1 mm away is accepted, with a large but finite condition number (the refusal
// is not a blanket one).
TEST(GainSchedule, GaugesAtTheCurvatureNodesOfMode2AreRefused) {
  const DesignPlant& paper = *paper_plant();
  const model::FeModel& fe = paper.fe;
  const double l_el = fe.beam_element_length_m, l_b = fe.parameters.beam_length_m;
  const Eigen::MatrixXd Phi = compute_modal_basis(paper, 0.0).Phi;
  auto mode2_strain = [&](double x) {  // eps_y at x per unit q_2y
    model::BeamColumnParameters b;
    b.gauge_1_position_m = x;
    b.gauge_2_position_m = 0.3;
    return (model::assemble_fe_model(b).C_0 * Phi)(0, modal_index(1, model::Plane::y));
  };
  const double xa = 3.2 * l_el, xb = 3.8 * l_el;  // inside element 3 (37.5 .. 50 mm)
  const double ca = mode2_strain(xa), cb = mode2_strain(xb);
  ASSERT_LT(ca * cb, 0.0) << "the root must lie between " << xa << " and " << xb;
  const double x_root = xa - ca * (xb - xa) / (cb - ca);
  EXPECT_LT(std::abs(mode2_strain(x_root)), 1e-12 * std::abs(ca));
  std::cout << "[ info ] curvature node of mode 2 at x = " << x_root * 1e3 << " mm\n";

  model::BeamColumnParameters bad;
  bad.gauge_1_position_m = x_root;
  bad.gauge_2_position_m = l_b - x_root;
  const DesignPlant plant = model::build_structural_model(bad);
  try {
    design_point(plant, ControllerParameters{}, 0.0);
    ADD_FAILURE() << "no DesignFailure";
  } catch (const DesignFailure& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("gauge_1_position_m"), std::string::npos) << m;
    EXPECT_NE(m.find("gauge_2_position_m"), std::string::npos) << m;
    EXPECT_NE(m.find("C_0 Phi is singular"), std::string::npos) << m;
  }
  EXPECT_THROW(GainSchedule(std::make_shared<const DesignPlant>(plant), ControllerParameters{}),
               DesignFailure);

  model::BeamColumnParameters near = bad;
  near.gauge_1_position_m = x_root + 1e-4;
  near.gauge_2_position_m = l_b - x_root - 1e-4;
  const SchedulePoint ok = design_point(model::build_structural_model(near), ControllerParameters{}, 0.0);
  EXPECT_TRUE(std::isfinite(ok.modal_filter_condition));
  EXPECT_GT(ok.modal_filter_condition, 30.0) << "close to singular";
  std::cout << "[ info ] 0.1 mm off the nodes: cond(C_0 Phi) = " << ok.modal_filter_condition << "\n";
}

// A CARE without a stabilising solution surfaces as DesignFailure naming the load and status:
// with every state weight zero the integrators (eigenvalue 0) are undetectable.
TEST(GainSchedule, FailedCareIsADesignFailure) {
  ControllerParameters p;
  p.q = StateWeights{};
  StateWeights& q = p.q;
  q.q1_y = q.q1_z = q.q2_y = q.q2_z = 0;
  q.q1_dot_y = q.q1_dot_z = q.q2_dot_y = q.q2_dot_z = 0;
  q.integral_q1_y = q.integral_q1_z = q.integral_q2_y = q.integral_q2_z = 0;
  try {
    design_point(*paper_plant(), p, 500.0);
    ADD_FAILURE() << "no DesignFailure";
  } catch (const DesignFailure& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("LQR design at F = 500 N failed"), std::string::npos) << m;
    EXPECT_NE(m.find("not_stabilizable"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace buckle::control
