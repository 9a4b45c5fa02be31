// Tests of engine/simulate/closed_loop: the ramp simulation of the imperfect beam-column on the
// full FE truth model, passive and with the sampled integral LQR (paper §4.2, Fig. 3 and 4).
//
// Oracles: a plain step-by-step loop written here from the contract in closed_loop.h (same
// load segments, one exact-ZOH step per sample, no lifting); the exact_direct integrator (one
// expm per segment) for the interpolated family; the static equilibrium of the beam whose gauge
// strains are held at zero (what integral action on strain-based modal coordinates enforces);
// the y/z symmetry of the round beam (linearity: F_max cannot depend on the imperfection
// angle) and the hexagonal symmetry of three stacks at 120 degrees under saturation; the
// paper's Fig. 4a.

#include "engine/simulate/closed_loop.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <numbers>
#include <vector>

#include "engine/control/actuators.h"
#include "engine/numerics/zoh_exponential.h"
#include "engine/simulate/load_segment.h"
#include "tests/simulate/simulate_test_support.h"

namespace buckle::simulate {
namespace {

using test_support::controlled_case;
using test_support::midspan;
using test_support::paper_model;
using test_support::passive_case;
using test_support::RampCase;
using test_support::RampRun;
using test_support::run_ramp;
using test_support::truth_plant;

double F_cr() { return paper_model()->F_cr_N; }

// ---- the step-by-step reference loop -----------------------------------------------------

// closed_loop.h, sample by sample: outputs o = C x of both planes, failure test on |r_c|, the
// controller's command (held over the sample), x <- E(F_seg) x + G(F_seg) (u_A, u_B, f_imp)
// with E, G from discretize_exact at the midpoint load of the segment (a segment is a whole
// number of S-sample blocks); the beam starts at static equilibrium, the controller from the
// constant initial measurement (differentiator at steady state).
struct ReferenceRun {
  RampStatus status = RampStatus::held;
  double F_max_N = 0;
  long long steps = 0;
  std::vector<TraceSample> trace;  // every sample, as the engine emits them with decimation 1
};

ReferenceRun reference_ramp(const RampCase& c, const TruthPlant& truth, control::SampledController* controller) {
  const RampSetup setup = test_support::ramp_setup(c);
  const LoadRamp& ramp = setup.ramp;
  const double T = setup.sample_period_s;
  const int S = truth.lift;
  const long long samples = static_cast<long long>(std::ceil(ramp.duration_s() / T - 1e-9));
  const double block_load = ramp.ramp_rate_N_per_s * T * S;
  const double segment_N =
      segment_load_N(setup.simulation, ramp.ramp_rate_N_per_s, first_mode_frequency_Hz(*truth.model));
  const long long blocks_per_segment = std::max<long long>(1, std::llround(segment_N / block_load));
  const double segment_load = block_load * static_cast<double>(blocks_per_segment);
  const double limit =
      setup.simulation.criterion == FailureCriterion::deflection ? setup.admissible_deflection_m : 1.0;
  const double theta = setup.imperfection.angle_deg * std::numbers::pi / 180.0;
  const double f_imp[2] = {setup.imperfection.force_N * std::cos(theta), setup.imperfection.force_N * std::sin(theta)};
  Eigen::VectorXd x[2];
  for (int p = 0; p < 2; ++p) x[p] = truth.planes[p].static_state(ramp.start_N, f_imp[p]);
  auto outputs = [&](int p) -> Eigen::Vector3d { return truth.planes[p].C_out.topRows(3) * x[p]; };
  // A computation delay d = m + f, by its definition: the command of sample j is held from
  // (j + d) T on; each period is integrated piecewise with the commands actually held in it
  // (the continuous plant's own zero-order hold over each piece), not by the augmented maps.
  const double delay = truth.planes[0].delay_samples;
  const int whole = static_cast<int>(std::floor(delay));
  const double fraction = delay - whole;
  std::vector<Eigen::Vector4d> commands;  // u_0, u_1, ... as computed
  auto command = [&](long long j) -> Eigen::Vector4d {
    return j >= 0 ? commands[static_cast<size_t>(j)] : Eigen::Vector4d::Zero();
  };
  std::map<double, std::array<ZeroOrderHold, 2>> pieces[2];
  if (controller) {
    const Eigen::Vector3d o0 = outputs(0), o1 = outputs(1);
    controller->reset(Eigen::Vector4d(o0(0), o1(0), o0(1), o1(1)), ramp.start_N);
  }
  std::map<double, DiscretePlant> maps[2];
  ReferenceRun run;
  Eigen::Vector4d u = Eigen::Vector4d::Zero();
  double previous_d = 0, previous_F = ramp.start_N;
  for (long long k = 0;; ++k) {
    const long long segment = (k / S) / blocks_per_segment;
    const double F_seg = std::min(ramp.start_N + (static_cast<double>(segment) + 0.5) * segment_load, ramp.end_N);
    const double t = static_cast<double>(k) * T;
    const double F = std::min(ramp.load_at(t), ramp.end_N);
    const Eigen::Vector3d o0 = outputs(0), o1 = outputs(1);
    const Eigen::Vector4d y(o0(0), o1(0), o0(1), o1(1));
    const double d = std::hypot(o0(2), o1(2));
    TraceSample sample;
    sample.t_s = t;
    sample.F_N = F;
    sample.v_c_m = o0(2);
    sample.w_c_m = o1(2);
    sample.strain = y;
    run.steps = k;
    if (!(std::isfinite(d) && y.allFinite())) {
      run.status = RampStatus::failed_nonfinite;
      run.F_max_N = F;
    } else if (d > limit) {
      run.status = RampStatus::deflection_limit_reached;
      run.F_max_N = k == 0 ? F : previous_F + (limit - previous_d) / (d - previous_d) * (F - previous_F);
    } else if (k >= samples) {
      run.status = RampStatus::held;
      run.F_max_N = F;
    } else {
      u = controller ? controller->step(y, F) : Eigen::Vector4d::Zero();
      sample.u_N = u;
      run.trace.push_back(sample);
      commands.push_back(u);
      for (int p = 0; p < 2; ++p) {
        if (delay == 0) {
          auto it = maps[p].find(F_seg);
          if (it == maps[p].end()) it = maps[p].emplace(F_seg, discretize_exact(truth.planes[p], F_seg, T)).first;
          x[p] = it->second.E * x[p] + it->second.G * Eigen::Vector3d(u(p), u(p + 2), f_imp[p]);
          continue;
        }
        auto it = pieces[p].find(F_seg);
        if (it == pieces[p].end()) {
          const Eigen::MatrixXd A = truth.planes[p].system_matrix(F_seg);
          it = pieces[p]
                   .emplace(F_seg, std::array<ZeroOrderHold, 2>{
                                       fraction > 0 ? zero_order_hold(A, truth.planes[p].B, fraction * T) : ZeroOrderHold{},
                                       zero_order_hold(A, truth.planes[p].B, (1.0 - fraction) * T)})
                   .first;
        }
        const Eigen::Vector4d before = command(k - whole - 1), after = command(k - whole);
        if (fraction > 0) x[p] = it->second[0].E * x[p] + it->second[0].G * Eigen::Vector3d(before(p), before(p + 2), f_imp[p]);
        x[p] = it->second[1].E * x[p] + it->second[1].G * Eigen::Vector3d(after(p), after(p + 2), f_imp[p]);
      }
      previous_d = d;
      previous_F = F;
      continue;
    }
    sample.u_N = u;  // the command in force when the ramp stops
    run.trace.push_back(sample);
    return run;
  }
}

TEST(ClosedLoop, LiftedLoopEqualsStepByStepReference) {
  // The engine advances the state once per block of S = 10 samples through the lifted maps and
  // reads the outputs in between from them; the reference takes one step per sample. Same
  // segments, same direct expm per segment (integrator exact_direct), so the two are the same
  // recursion re-associated and agree up to rounding: over K <= 4000 samples with 140-term
  // products the accumulated rounding is <= K n eps ~ 1e-10 relative to the largest value of
  // each signal, also through the unstable growth at the end (errors grow with the signal).
  // Tolerance 1e-9 relative per signal; a loop-logic slip (a command one sample late, a block
  // on the wrong segment's load) changes the traces by >= 1e-5 relative. Three cases:
  //   passive, 2800 -> 2900 N at 1000 N/s: through the 0.5 mm failure (~2860 N);
  //   controlled default with stacks limited to 20 N, 0 -> 100 N: the straightening transient
  //     with the command saturated (unlimited it reaches 28 N by 100 N);
  //   controlled without command low-pass, 0 -> 400 N, 20 N segments: the controlled loop's
  //     failure (structural mode 7 grows at the Nyquist frequency; ~370 N with these segments).
  struct Case {
    const char* name;
    RampCase c;
  };
  std::vector<Case> cases;
  {
    RampCase c = passive_case();
    c.load = {2800, 2900, 1000};
    cases.push_back({"passive", c});
  }
  {
    RampCase c = controlled_case();
    c.load = {0, 100, 1000};
    c.controller.actuator.stack_force_limit_N = 20;
    cases.push_back({"controlled, saturated", c});
  }
  {
    RampCase c = controlled_case();
    c.load = {0, 400, 1000};
    c.controller.command_lowpass_Hz = 0;
    c.simulation.load_segment_N = 20;
    cases.push_back({"controlled, no low-pass", c});
  }
  for (Case& k : cases) {
    SCOPED_TRACE(k.name);
    k.c.simulation.integrator = Integrator::exact_direct;
    k.c.simulation.decimation = 1;
    const TruthPlant& truth = truth_plant(k.c);
    ASSERT_EQ(truth.lift, 10);
    const RampRun engine = run_ramp(k.c, truth, true);
    std::shared_ptr<control::GainSchedule> gains = test_support::schedule(k.c);
    std::unique_ptr<control::SampledController> controller;
    if (gains) controller = std::make_unique<control::SampledController>(k.c.controller, gains);
    const ReferenceRun reference = reference_ramp(k.c, truth, controller.get());
    EXPECT_EQ(engine.result.status, reference.status);
    EXPECT_EQ(engine.result.steps, reference.steps);
    ASSERT_EQ(engine.trace.size(), reference.trace.size());
    double scale_r = 0, scale_u = 0, scale_y = 0;
    for (const TraceSample& s : reference.trace) {
      scale_r = std::max({scale_r, std::abs(s.v_c_m), std::abs(s.w_c_m)});
      scale_u = std::max(scale_u, s.u_N.cwiseAbs().maxCoeff());
      scale_y = std::max(scale_y, s.strain.cwiseAbs().maxCoeff());
    }
    double err_r = 0, err_u = 0, err_y = 0;
    for (size_t i = 0; i < reference.trace.size(); ++i) {
      const TraceSample &a = engine.trace[i], &b = reference.trace[i];
      ASSERT_EQ(a.t_s, b.t_s) << "sample " << i;
      ASSERT_EQ(a.F_N, b.F_N) << "sample " << i;
      err_r = std::max({err_r, std::abs(a.v_c_m - b.v_c_m), std::abs(a.w_c_m - b.w_c_m)});
      err_u = std::max(err_u, (a.u_N - b.u_N).cwiseAbs().maxCoeff());
      err_y = std::max(err_y, (a.strain - b.strain).cwiseAbs().maxCoeff());
    }
    err_r /= scale_r;
    err_y /= scale_y;
    if (scale_u > 0) err_u /= scale_u;
    std::printf("%-36s %5zu samples, %s at %.4f N: rel. differences r_c %.1e, u %.1e, strain %.1e\n", k.name,
                reference.trace.size(), to_string(reference.status), reference.F_max_N, err_r, err_u, err_y);
    EXPECT_LT(err_r, 1e-9);
    EXPECT_LT(err_u, 1e-9);
    EXPECT_LT(err_y, 1e-9);
    EXPECT_NEAR(engine.result.F_max_N, reference.F_max_N, 1e-9 * reference.F_max_N);
    const double limit = k.c.controller.actuator.stack_force_limit_N;
    if (limit > 0) {  // the saturation is active: some stack sits at its limit
      double peak = 0;
      for (const TraceSample& s : engine.trace)
        for (int support = 0; support < 2; ++support)
          peak = std::max(peak, control::stack_forces(s.u_N.segment<2>(2 * support), 0.0).cwiseAbs().maxCoeff());
      EXPECT_NEAR(peak, limit, 1e-9 * limit);
    }
  }
}

TEST(ClosedLoop, InterpolatedFamilyAgreesWithDirectExpm) {
  // integrator = exact (Chebyshev family, plant_family.h) against exact_direct (one expm per
  // load segment), same segments. The family's maps, lifted ones included, are within its
  // tolerance 1e-7 of the direct ones (measured ~1e-10, plant_family_test.cc). Such a relative
  // perturbation of the plant moves the passive quasi-static crossing by ~1e-7 of the load and
  // shifts a stability boundary by (perturbation of the growth rate, <= 1e-7 |ln z| / T ~ 1e-3
  // 1/s) / (d growth / dF ~ 0.4 1/(s N)), i.e. millinewtons; 0.05 % (2 N) is the required
  // agreement, three orders above that. Passive: 2500 -> 2950 N at 1000 N/s (starting in
  // static equilibrium at 2500 N gives the same F at 0.5 mm as starting at 0 to 1e-3 N, since the
  // ramp is quasi-static there; convergence_test.cc). Controlled: 2500 -> 4500 N at 1000 N/s with
  // 25 N segments (a direct expm per segment costs ~15 ms; the comparison needs equal segments,
  // not 5 N ones); the controller straightens the beam within 0.1 s and holds it to ~4015 N.
  for (bool controlled : {false, true}) {
    RampCase c = controlled ? controlled_case() : passive_case();
    c.load = {2500, controlled ? 4500.0 : 2950.0, 1000};
    if (controlled) c.simulation.load_segment_N = 25;
    const RampRun exact = run_ramp(c);
    c.simulation.integrator = Integrator::exact_direct;
    const RampRun direct = run_ramp(c);
    std::printf("%s: F_max exact %.4f N, exact_direct %.4f N (%s)\n", controlled ? "controlled" : "passive",
                exact.result.F_max_N, direct.result.F_max_N, to_string(direct.result.status));
    EXPECT_EQ(exact.result.status, RampStatus::deflection_limit_reached);
    EXPECT_EQ(direct.result.status, RampStatus::deflection_limit_reached);
    EXPECT_NEAR(exact.result.F_max_N, direct.result.F_max_N, 5e-4 * direct.result.F_max_N);
  }
}

TEST(ClosedLoop, SegmentAndInterpolationConvergence) {
  // With exact ZOH there is no time-step error: the step is the controller's sample period, a
  // property of the design, not of the integration. What the simulation approximates is (a) the
  // load frozen per segment (load_segment_N; automatic by default, 5 N at 1000 N/s for this
  // model, load_segment.h; the slow ramps it is made for: load_segment_test.cc) and (b) the
  // interpolation of the exact maps in F (family_tolerance, default 1e-7). The usual
  // convergence check of a time integrator, "F_max changes by less than 0.5 % when the step is
  // halved", therefore becomes: halve the segment (5 -> 2.5 N; at
  // 1000 N/s a segment is a whole number of 1 N blocks, so 2.5 N is realised as 3 N, and a
  // 2 N run is added) and tighten the tolerance (1e-7 -> 1e-10), for the passive beam (F at
  // 0.5 mm) and the default controlled design (ramp F_max), 0 -> 4500 N at 1000 N/s.
  for (bool controlled : {false, true}) {
    RampCase c = controlled ? controlled_case() : passive_case();
    c.load = {0, 4500, 1000};
    const double base = run_ramp(c).result.F_max_N;
    const int base_nodes = truth_plant(c).families[0]->nodes();
    std::vector<std::pair<const char*, double>> variants;
    c.simulation.load_segment_N = 2.5;
    variants.push_back({"segment 2.5 N (3 N)", run_ramp(c).result.F_max_N});
    c.simulation.load_segment_N = 2.0;
    variants.push_back({"segment 2 N", run_ramp(c).result.F_max_N});
    c.simulation.load_segment_N = 5.0;
    c.simulation.family_tolerance = 1e-10;
    variants.push_back({"tolerance 1e-10", run_ramp(c).result.F_max_N});
    std::printf("%s: F_max %.4f N (segment 5 N, tolerance 1e-7: %d nodes; 1e-10: %d nodes)\n",
                controlled ? "controlled" : "passive", base, base_nodes, truth_plant(c).families[0]->nodes());
    for (const auto& [name, F] : variants) {
      std::printf("   %-22s %.4f N (%+.2e relative)\n", name, F, (F - base) / base);
      EXPECT_NEAR(F, base, 5e-3 * base) << name;
    }
  }
}

// ---- the controlled default design (paper Fig. 4a) -----------------------------------------

// The default ramp 0 -> 4500 N at 1000 N/s with the paper's imperfection, controlled, with its
// trace (every 10th sample), run once for the tests below.
const RampRun& default_controlled_run() {
  static const RampRun run = [] {
    RampCase c = controlled_case();
    c.load = {0, 4500, 1000};
    return run_ramp(c, true);
  }();
  return run;
}

// Static equilibrium of one plane with the two gauge strains held at zero by the support forces:
//   (K_e - F K_g) r = b_imp f + B u,   C r = 0   (2N + 2 unknowns r, u_A, u_B).
// The strain rows are scaled by 1e12 (strain per metre ~1e-2 against stiffness ~1e8) so that the
// LU pivots are balanced.
struct ZeroStrainState {
  double r_c = 0;        // midspan deflection [m]
  Eigen::Vector2d u;     // support forces (A, B) [N]
};
ZeroStrainState zero_strain_state(double F, double f) {
  const model::PlaneModel& plane = paper_model()->planes[0];
  const int n = static_cast<int>(plane.M.rows());
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n + 2, n + 2);
  S.topLeftCorner(n, n) = Eigen::MatrixXd(plane.K_e) - F * Eigen::MatrixXd(plane.K_g);
  S.topRightCorner(n, 2) = -plane.B;
  S.bottomLeftCorner(2, n) = 1e12 * plane.C;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 2);
  rhs.head(n) = plane.b_imp * f;
  const Eigen::VectorXd z = S.partialPivLu().solve(rhs);
  return {z(plane.central_lateral), z.tail(2)};
}

TEST(ClosedLoop, ControlledDefaultHoldsTheBeamAboveTheCriticalLoad) {
  // Paper §4.2: the integral LQR holds the imperfect beam to 3360 N = 1.05 F_cr with the
  // deflection staying at zero (Fig. 4a, a 0.5 mm scale). Here: F_max >= 1.05 F_cr in the
  // ramp, and "near zero" = |r_c| below 10 % of the admissible 0.5 mm from t = 0.5 s (after
  // the straightening transient, next test) until 0.98 F_max (the last 2 % are the final
  // growth of the instability).
  const RampRun& run = default_controlled_run();
  const double F_max = run.result.F_max_N;
  double worst = 0, worst_F = 0;
  for (const TraceSample& s : run.trace)
    if (s.t_s >= 0.5 && s.F_N <= 0.98 * F_max && midspan(s) > worst) worst = midspan(s), worst_F = s.F_N;
  std::printf("F_max = %.3f N = %.4f F_cr (%s); max |r_c| from 0.5 s to 0.98 F_max: %.2f um at %.0f N\n", F_max,
              F_max / F_cr(), to_string(run.result.status), 1e6 * worst, worst_F);
  EXPECT_EQ(run.result.status, RampStatus::deflection_limit_reached);
  EXPECT_GE(F_max, 1.05 * F_cr());
  EXPECT_LT(worst, 0.1 * 0.5e-3);
  // Regression pin of the README's headline, F_max = 4006 N = 1.249 F_cr, to the digits stated
  // (`buckle simulate studies/paper_baseline.toml --json` at 7749719: F_max_N =
  // 4006.145947352462; this run, 0 -> 4500 N instead of 5000 N, printed 4006.146 N = 1.2495 F_cr).
  EXPECT_NEAR(F_max, 4006.0, 0.5);
  EXPECT_NEAR(F_max / F_cr(), 1.249, 0.0005);
}

TEST(ClosedLoop, IntegralActionZeroesTheGaugeStrains) {
  // "The active forces ... initially force the beam-column into a straight position" (paper
  // §4.2). What the integral action on the modal coordinates q_m = (C_0 Phi)^-1 y enforces is
  // y -> 0: zero strain at both gauges, not zero deflection. The beam then settles where the
  // support forces hold the gauge strains at zero against F_imp (zero_strain_state above):
  // |r_c| ~17 um on the far side (the gauges do not see the part of the static shape outside
  // modes 1-2). So |r_c| falls from its static value 54.7 um through zero - below 10 % of it
  // within 0.4 s (measured 0.34 s) - and stays near that equilibrium, not near zero; this is
  // "straight" in the paper's sense at the 0.5 mm scale of Fig. 4a (previous test).
  // Checks from t = 1 s (F = 1000 N) to 3900 N:
  //   strains below 3 % of their initial value (an integral loop follows the ramp-growing
  //     disturbance with a constant error; measured 2.1 %);
  //   support forces within 3 % of the zero-strain equilibrium: the residual strain, <= 3 % of
  //     the initial one, takes about that share of the force that cancels the initial strain
  //     (measured 1.0 %);
  //   |r_c| within 10 % of it (the residual strain shows in r_c amplified by the load:
  //     measured 1.4 % at 1000 N, 7 % at 3900 N).
  const RampRun& run = default_controlled_run();
  const double f = 2.0;
  const TraceSample& first = run.trace.front();
  const double r0 = midspan(first), y0 = first.strain.cwiseAbs().maxCoeff();
  const ZeroStrainState at0 = zero_strain_state(0.0, f);
  std::printf("initial |r_c| = %.3f um (static, passive); zero-strain equilibrium at 0 N: r_c = %+.3f um, u = %.2f N\n",
              1e6 * r0, 1e6 * at0.r_c, at0.u(0));
  // Regression pin to 3 digits: the static midspan deflection under F_imp at 0 N, 54.656 um
  // printed by `simulate_tests --gtest_filter=ClosedLoop.IntegralActionZeroesTheGaugeStrains` at
  // 7749719.
  EXPECT_NEAR(r0, 54.7e-6, 0.05e-6);
  double t_below = -1;
  for (const TraceSample& s : run.trace)
    if (midspan(s) < 0.1 * r0) {
      t_below = s.t_s;
      break;
    }
  std::printf("|r_c| below 10 %% of its initial value at t = %.3f s\n", t_below);
  EXPECT_GE(t_below, 0.0);
  EXPECT_LT(t_below, 0.4);
  const double theta = 234.0 * std::numbers::pi / 180.0;
  double worst_y = 0, worst_u = 0, worst_r = 0;
  for (const TraceSample& s : run.trace) {
    if (s.t_s < 1.0 || s.F_N > 3900) continue;
    const ZeroStrainState z = zero_strain_state(s.F_N, f);
    worst_y = std::max(worst_y, s.strain.cwiseAbs().maxCoeff() / y0);
    // The plane responses scale with cos, sin of the imperfection angle (uncoupled, identical).
    const Eigen::Vector4d u_expected(z.u(0) * std::cos(theta), z.u(0) * std::sin(theta), z.u(1) * std::cos(theta),
                                     z.u(1) * std::sin(theta));
    worst_u = std::max(worst_u, (s.u_N - u_expected).cwiseAbs().maxCoeff() / u_expected.cwiseAbs().maxCoeff());
    const double v = z.r_c * std::cos(theta), w = z.r_c * std::sin(theta);
    worst_r = std::max(worst_r, std::hypot(s.v_c_m - v, s.w_c_m - w) / std::abs(z.r_c));
    if (std::abs(s.F_N - 1000) < 0.05 || std::abs(s.F_N - 3900) < 0.05)
      std::printf("F = %4.0f N: r_c = (%+.3f, %+.3f) um, zero-strain (%+.3f, %+.3f) um; u_A,y = %.3f N vs %.3f N\n",
                  s.F_N, 1e6 * s.v_c_m, 1e6 * s.w_c_m, 1e6 * v, 1e6 * w, s.u_N(0), u_expected(0));
  }
  std::printf("from 1 s to 3900 N: strain <= %.2f %% of initial, u within %.2f %%, r_c within %.1f %%\n", 100 * worst_y,
              100 * worst_u, 100 * worst_r);
  EXPECT_LT(worst_y, 0.03);
  EXPECT_LT(worst_u, 0.03);
  EXPECT_LT(worst_r, 0.10);
}

TEST(ClosedLoop, WithoutIntegralActionTheBeamStaysBent) {
  // kind = "lqr" (no integral states, same Q on the modal states): the proportional feedback
  // stiffens the beam slightly but cannot cancel the constant imperfection force, so |r_c| never
  // drops below 95 % of its initial value and grows with F as for the passive beam; the beam
  // reaches 0.5 mm below F_cr (measured 2896 N = 0.90 F_cr, passive 2860 N). Contrast at
  // t = 1 s (1000 N): lqr |r_c| > 4 x that of the integral design (measured 78.9 vs 17.3 um) and
  // gauge strain > 100 x (measured 1.3e-5 vs 3.4e-8).
  RampCase c = controlled_case();
  c.load = {0, 4500, 1000};
  c.controller.kind = control::ControllerKind::lqr;
  const RampRun lqr = run_ramp(c, true);
  const RampRun& integral = default_controlled_run();
  const double r0 = midspan(lqr.trace.front());
  double lowest = INFINITY;
  for (const TraceSample& s : lqr.trace) lowest = std::min(lowest, midspan(s));
  auto at = [](const RampRun& r, double t) -> const TraceSample& {
    for (const TraceSample& s : r.trace)
      if (s.t_s >= t - 1e-9) return s;
    return r.trace.back();
  };
  const TraceSample &a = at(lqr, 1.0), &b = at(integral, 1.0);
  std::printf("lqr: F_max %.2f N = %.3f F_cr; min |r_c| / initial = %.3f; at 1 s |r_c| %.2f vs %.2f um, strain %.2e vs %.2e\n",
              lqr.result.F_max_N, lqr.result.F_max_N / F_cr(), lowest / r0, 1e6 * midspan(a), 1e6 * midspan(b),
              std::abs(a.strain(0)), std::abs(b.strain(0)));
  EXPECT_EQ(lqr.result.status, RampStatus::deflection_limit_reached);
  EXPECT_LT(lqr.result.F_max_N, F_cr());
  EXPECT_GT(lowest, 0.95 * r0);
  EXPECT_GT(midspan(a), 4 * midspan(b));
  EXPECT_GT(std::abs(a.strain(0)), 100 * std::abs(b.strain(0)));
}

// ---- symmetry ------------------------------------------------------------------------------

TEST(ClosedLoop, FMaxDoesNotDependOnTheImperfectionAngle) {
  // The planes of the round beam are uncoupled and identical (planes_identical), the controller
  // acts per plane (its strain gain has no y-z coupling for the symmetric design) and nothing is
  // nonlinear without saturation: the response to F_imp at angle theta is (cos theta, sin theta)
  // times one plane's response, so |r_c| and F_max cannot depend on theta. Only rounding
  // differs: ~eps per sample accumulated over the 4e4 samples (~1e-11 relative in the state),
  // amplified by the linear interpolation of the 0.5 mm crossing (d / (d - d_previous) ~1e2
  // near failure): tolerance 1e-7 relative (measured 1.5e-9).
  std::vector<double> F;
  for (double angle : {0.0, 45.0, 90.0, 234.0}) {
    RampCase c = controlled_case();
    c.load = {0, 4500, 1000};
    c.imperfection.angle_deg = angle;
    F.push_back(run_ramp(c).result.F_max_N);
    std::printf("angle %5.1f deg: F_max = %.9f N\n", angle, F.back());
  }
  for (double x : F) EXPECT_NEAR(x, F.back(), 1e-7 * F.back());
}

TEST(ClosedLoop, StackSaturationMakesFMaxDependOnTheAngle) {
  // With a per-stack force limit L the support force is confined to the hexagon E [-L, L]^3
  // (actuators.h): 2L along the stacks (+-e_i, every 60 deg from the first stack at 0 deg),
  // sqrt(3) L between them (30 deg off). The controller pushes along the imperfection angle, so
  // F_max then depends on it, with the hexagon's symmetry: period 60 deg, mirror at 0 and 30 deg.
  // L = 49.4 N is 60 % of the unlimited peak stack force in the paper case (82.3 N at 234 deg):
  // the stacks saturate while straightening the beam, the integral winds up, the beam is never
  // straightened (|r_c| ~0.3 mm after 0.5 s) and fails a little above the passive 2860 N.
  // Measured: F_max(0) = F_max(60) = 3117.73 N (along a stack, 2L available), F_max(30) =
  // F_max(90) = 3083.09 N (between stacks, sqrt(3) L), paper angle 234 deg (6 deg off a stack
  // direction) 3104.23 N. Asserted: the two symmetries to 1e-7 relative (as in the unlimited
  // case; measured bit-identical), the ordering, and the values to 0.1 % (regression pins:
  // saturation, windup and the instability interact with no closed form; 3117.7273 and
  // 3083.0866 N printed by `simulate_tests
  // --gtest_filter=ClosedLoop.StackSaturationMakesFMaxDependOnTheAngle` at 7749719).
  auto F_max = [](double angle, double limit) {
    RampCase c = controlled_case();
    c.load = {0, 4500, 1000};
    c.imperfection.angle_deg = angle;
    c.controller.actuator.stack_force_limit_N = limit;
    return run_ramp(c, true);
  };
  // The unlimited peak stack force of the paper case, from the trace (before the final growth).
  const RampRun& free = default_controlled_run();
  double peak = 0;
  for (const TraceSample& s : free.trace)
    if (s.F_N <= 0.98 * free.result.F_max_N)
      for (int support = 0; support < 2; ++support)
        peak = std::max(peak, control::stack_forces(s.u_N.segment<2>(2 * support), 0.0).cwiseAbs().maxCoeff());
  const double L = 0.6 * peak;
  std::printf("unlimited peak stack force %.2f N -> limit %.2f N\n", peak, L);
  // Regression pin: 82.28 N printed by this test at 7749719 (the command is named above).
  EXPECT_NEAR(peak, 82.3, 0.1);
  const double F0 = F_max(0, L).result.F_max_N, F30 = F_max(30, L).result.F_max_N;
  const double F60 = F_max(60, L).result.F_max_N, F90 = F_max(90, L).result.F_max_N;
  const double F234 = F_max(234, L).result.F_max_N;
  std::printf("limited: F_max(0) %.4f, (30) %.4f, (60) %.4f, (90) %.4f, (234) %.4f N\n", F0, F30, F60, F90, F234);
  EXPECT_NEAR(F60, F0, 1e-7 * F0);
  EXPECT_NEAR(F90, F30, 1e-7 * F30);
  EXPECT_GT(F0, F234);
  EXPECT_GT(F234, F30);
  EXPECT_NEAR(F0, 3117.73, 1e-3 * 3117.73);
  EXPECT_NEAR(F30, 3083.09, 1e-3 * 3083.09);
  EXPECT_LT(F0, free.result.F_max_N);
}

// ---- determinism ---------------------------------------------------------------------------

TEST(ClosedLoop, SameStudyTwiceGivesBitIdenticalTraces) {
  // Everything built from scratch twice (model, truth plant with its family, gain schedule,
  // controller) and the controlled ramp run to failure with every sample traced: the traces
  // must agree bit-for-bit (docs/ARCHITECTURE.md#tests: determinism).
  auto once = [] {
    RampCase c = controlled_case();
    c.model = test_support::small_model(35);  // a fresh model, not the shared one
    c.load = {0, 4500, 1000};
    c.simulation.decimation = 1;
    const TruthPlant truth = build_truth_plant(c.model, c.T(), c.lift(), {}, c.load.start_N,
                                                             c.load.end_N, c.simulation.family_tolerance, true);
    return run_ramp(c, truth, true);
  };
  const RampRun a = once(), b = once();
  ASSERT_EQ(a.trace.size(), b.trace.size());
  EXPECT_EQ(a.result.F_max_N, b.result.F_max_N);
  EXPECT_EQ(a.result.steps, b.result.steps);
  size_t differing = 0;
  for (size_t i = 0; i < a.trace.size(); ++i) {
    const TraceSample &x = a.trace[i], &y = b.trace[i];
    if (!(x.t_s == y.t_s && x.F_N == y.F_N && x.v_c_m == y.v_c_m && x.w_c_m == y.w_c_m && x.u_N == y.u_N &&
          x.strain == y.strain))
      ++differing;
  }
  std::printf("%zu samples compared, %zu differ\n", a.trace.size(), differing);
  EXPECT_EQ(differing, 0u);
}

// ---- several variants in one pass ----------------------------------------------------------

// Every traced sample of two runs agrees bit for bit.
size_t differing_samples(const std::vector<TraceSample>& a, const std::vector<TraceSample>& b) {
  size_t differing = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    const TraceSample &x = a[i], &y = b[i];
    if (!(x.t_s == y.t_s && x.F_N == y.F_N && x.v_c_m == y.v_c_m && x.w_c_m == y.w_c_m && x.u_N == y.u_N &&
          x.strain == y.strain))
      ++differing;
  }
  return differing;
}

TEST(ClosedLoop, VariantsInOnePassEqualSeparateRuns) {
  // simulate_ramps shares the interpolated segment maps between the variants; each variant
  // must still be exactly its own simulate_ramp (closed_loop.h): result fields and every
  // traced sample bit for bit. Variants that stop at different loads (passive at ~2860 N, the
  // default controller held to the end or failing above F_cr, an over-weighted controller
  // early), in both orders, on the paper model (one family for both planes) and on a model
  // whose planes differ (one family each).
  RampCase base = controlled_case();
  base.load = {0, 4500, 1000};
  base.simulation.decimation = 1;
  model::BeamColumnParameters asymmetric = test_support::paper_parameters();
  asymmetric.support_A.k_r_z *= 1.1;
  asymmetric.support_B.k_l_y *= 0.9;
  for (std::shared_ptr<const model::StructuralModel> m :
       {test_support::paper_model(),
        std::make_shared<const model::StructuralModel>(model::build_structural_model(asymmetric))}) {
    RampCase c = base;
    c.model = m;
    const TruthPlant& truth = truth_plant(c);
    const RampSetup setup = test_support::ramp_setup(c);
    RampCase heavy = c;
    for (double* q : {&heavy.controller.q.q1_y, &heavy.controller.q.q1_z, &heavy.controller.q.q2_y,
                      &heavy.controller.q.q2_z, &heavy.controller.q.integral_q1_y, &heavy.controller.q.integral_q1_z,
                      &heavy.controller.q.integral_q2_y, &heavy.controller.q.integral_q2_z})
      *q *= 100;  // the README's "all Q x 100" row: loses the beam at ~80 N
    const std::vector<control::ControllerParameters> designs = {c.controller, heavy.controller};
    auto controller = [&](int i) {
      return std::make_unique<control::SampledController>(
          designs[i], std::make_shared<control::GainSchedule>(c.model_ptr(), designs[i]));
    };
    // Alone: passive, default, over-weighted.
    std::vector<RampResult> alone;
    std::vector<std::vector<TraceSample>> alone_traces(3);
    for (int v = 0; v < 3; ++v) {
      auto ctl = v == 0 ? nullptr : controller(v - 1);
      alone.push_back(simulate_ramp(truth, ctl.get(), setup,
                                    [&, v](const TraceSample& s) { alone_traces[v].push_back(s); }));
    }
    EXPECT_EQ(alone[0].status, RampStatus::deflection_limit_reached);
    EXPECT_LT(alone[2].F_max_N, 0.5 * alone[0].F_max_N) << "the over-weighted design must stop first";
    EXPECT_GT(alone[1].F_max_N, alone[0].F_max_N);
    for (const std::vector<int>& order : {std::vector<int>{0, 1, 2}, std::vector<int>{2, 1, 0}}) {
      std::vector<std::unique_ptr<control::SampledController>> ctls;
      std::vector<std::vector<TraceSample>> traces(3);
      std::vector<RampVariant> variants;
      for (int v : order) {
        ctls.push_back(v == 0 ? nullptr : controller(v - 1));
        variants.push_back({ctls.back().get(), [&traces, v](const TraceSample& s) { traces[v].push_back(s); }});
      }
      const std::vector<RampResult> together = simulate_ramps(truth, variants, setup);
      ASSERT_EQ(together.size(), 3u);
      for (size_t i = 0; i < order.size(); ++i) {
        const int v = order[i];
        const RampResult &a = alone[v], &b = together[i];
        EXPECT_EQ(a.status, b.status) << "variant " << v;
        EXPECT_EQ(a.F_max_N, b.F_max_N) << "variant " << v;
        EXPECT_EQ(a.steps, b.steps) << "variant " << v;
        EXPECT_EQ(a.t_end_s, b.t_end_s) << "variant " << v;
        EXPECT_EQ(a.max_deflection_m, b.max_deflection_m) << "variant " << v;
        EXPECT_EQ(a.message, b.message) << "variant " << v;
        EXPECT_EQ(differing_samples(alone_traces[v], traces[v]), 0u) << "variant " << v;
        EXPECT_EQ(alone_traces[v].size(), static_cast<size_t>(a.steps) + 1) << "variant " << v;
      }
    }
    std::printf("planes %s: F_adm_passive %.2f N, F_max %.2f N (%s), over-weighted %.2f N\n",
                m->planes_identical ? "identical" : "differ", alone[0].F_max_N, alone[1].F_max_N,
                to_string(alone[1].status), alone[2].F_max_N);
  }
}

// A computation delay (controller.computation_delay_samples) in the ramp: the engine's ramp,
// which carries it as augmented states of the sampled plant (numerics/input_delay.h), against
// the reference above, which integrates each period piecewise with the commands the late hold
// outputs. Integer and fractional delays, over a window around F_cr at 1000 N/s.
TEST(ClosedLoop, ComputationDelayIsTheLateHoldSampleBySample) {
  for (const auto& [delay, buffers] : {std::pair{1.0, 1}, std::pair{0.4, 1}, std::pair{1.5, 2}}) {
    SCOPED_TRACE("delay " + std::to_string(delay));
    RampCase c = controlled_case();
    c.load = {2800, 3300, 1000};
    c.controller.computation_delay_samples = delay;
    const TruthPlant& truth = truth_plant(c);
    ASSERT_EQ(truth.states(0), truth.planes[0].states + 2 * buffers);
    control::SampledController reference_controller(c.controller, test_support::schedule(c));
    const ReferenceRun reference = reference_ramp(c, truth, &reference_controller);
    c.simulation.decimation = 1;
    const RampRun run = run_ramp(c, truth, true);
    ASSERT_EQ(run.trace.size(), reference.trace.size());
    double scale = 0, worst = 0;
    for (size_t k = 0; k < run.trace.size(); ++k) {
      scale = std::max(scale, reference.trace[k].strain.cwiseAbs().maxCoeff());
      worst = std::max(worst, (run.trace[k].strain - reference.trace[k].strain).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(worst, 1e-8 * scale);
    EXPECT_EQ(run.result.status, reference.status);
    EXPECT_NEAR(run.result.F_max_N, reference.F_max_N, 1e-6);
  }
}

// A delay changes the ramp: one sample of delay against none, same case (the reference above
// would pass for a delay the engine ignored only if the reference ignored it too).
TEST(ClosedLoop, OneSampleOfDelayChangesTheTrace) {
  RampCase c = controlled_case();
  c.load = {2800, 3000, 1000};
  c.simulation.decimation = 1;
  const RampRun ideal = run_ramp(c, true);
  c.controller.computation_delay_samples = 1.0;
  const RampRun late = run_ramp(c, true);
  ASSERT_EQ(ideal.trace.size(), late.trace.size());
  // Sample 0's command is computed from the same measurement in both; with the delay it reaches
  // the plant one period later, so the strains of sample 1 differ.
  EXPECT_EQ(ideal.trace[0].strain, late.trace[0].strain);
  EXPECT_EQ(ideal.trace[0].u_N, late.trace[0].u_N);
  EXPECT_NE(ideal.trace[1].strain, late.trace[1].strain);
}

// The peaks a ramp reports: the largest stack force (the commanded support forces distributed
// to the stacks, actuators.h) and stack stroke (e_i . displacement of the extension end, from
// the truth plant's outputs B^T r), checked against the trace: u_N at every sample and the
// extension ends' displacements recomputed from the FE state.
TEST(ClosedLoop, PeakStackForceIsTheLargestStackForceOfTheTrace) {
  RampCase c = controlled_case();
  c.load = {0, 3000, 1000};
  c.simulation.decimation = 1;
  c.simulation.track_stroke = true;
  const RampRun run = run_ramp(c, true);
  double peak = 0;
  for (const TraceSample& s : run.trace)
    for (int support = 0; support < 2; ++support)
      peak = std::max(peak, control::stack_forces(s.u_N.segment<2>(2 * support), 0.0).cwiseAbs().maxCoeff());
  EXPECT_GT(peak, 1.0);
  EXPECT_DOUBLE_EQ(run.result.peak_stack_force_N, peak);
  EXPECT_GT(run.result.peak_stroke_m, 0.0);
  // Tracking the strokes changes nothing else (the lifted maps with two more output rows round
  // differently: the same ramp to rounding), and without it there is no stroke.
  c.simulation.track_stroke = false;
  const RampRun untracked = run_ramp(c, true);
  EXPECT_TRUE(std::isnan(untracked.result.peak_stroke_m));
  EXPECT_NEAR(untracked.result.F_max_N, run.result.F_max_N, 1e-9 * run.result.F_max_N);
  EXPECT_NEAR(untracked.result.peak_stack_force_N, run.result.peak_stack_force_N, 1e-6 * run.result.peak_stack_force_N);
  // The passive beam commands nothing.
  const RampRun passive = run_ramp(passive_case());
  EXPECT_EQ(passive.result.peak_stack_force_N, 0.0);
}

// A stroke limit ends the ramp where a stack's stroke first exceeds it: with half the stroke
// the unlimited run reaches, the ramp stops early with status stroke_limit_reached, its
// reported peak at the limit or just above it (the first sample above).
TEST(ClosedLoop, StrokeLimitEndsTheRamp) {
  RampCase c = controlled_case();
  c.load = {0, 4500, 1000};
  c.simulation.track_stroke = true;
  const RampRun free = run_ramp(c);
  ASSERT_GT(free.result.peak_stroke_m, 0.0);
  c.controller.actuator.stroke_limit_m = 0.5 * free.result.peak_stroke_m;
  const RampRun limited = run_ramp(c);
  EXPECT_EQ(limited.result.status, RampStatus::stroke_limit_reached);
  EXPECT_LT(limited.result.F_max_N, free.result.F_max_N);
  EXPECT_GE(limited.result.peak_stroke_m, c.controller.actuator.stroke_limit_m);
  EXPECT_LT(limited.result.peak_stroke_m, 0.6 * free.result.peak_stroke_m);
}

// Gauge noise and ADC quantisation reach the controller (its input) but not the failure test:
// the same noise key reproduces the ramp bit for bit, another key gives another ramp, and a
// noise-free, ideal ADC leaves the ramp exactly as without the sensor table.
TEST(ClosedLoop, GaugeNoiseIsReproducibleFromItsKey) {
  RampCase c = controlled_case();
  c.load = {2800, 4500, 1000};
  const RampResult ideal = run_ramp(c).result;
  c.controller.sensor.strain_noise_std = 2e-7;
  const TruthPlant& truth = truth_plant(c);
  auto run_with_key = [&](uint64_t key) {
    control::SampledController controller(c.controller, test_support::schedule(c));
    RampSetup setup = test_support::ramp_setup(c);
    setup.noise_key = key;
    return simulate_ramp(truth, &controller, setup);
  };
  const RampResult a = run_with_key(42), b = run_with_key(42), other = run_with_key(43);
  EXPECT_EQ(a.F_max_N, b.F_max_N);
  EXPECT_NE(a.F_max_N, other.F_max_N);
  EXPECT_NE(a.F_max_N, ideal.F_max_N);
  c.controller.sensor.strain_noise_std = 0.0;
  EXPECT_EQ(run_ramp(c).result.F_max_N, ideal.F_max_N);
}

TEST(ClosedLoop, NoVariantsIsNoRun) {
  const RampCase c = controlled_case();
  EXPECT_TRUE(simulate_ramps(truth_plant(c), {}, test_support::ramp_setup(c)).empty());
}

}  // namespace
}  // namespace buckle::simulate
