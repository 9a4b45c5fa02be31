// Convergence and cross-checks of the ramp simulation (engine/simulate/closed_loop) towards its
// quasi-static limits: the passive beam's F at 0.5 mm towards the static F_adm (engine/model,
// paper §4.2) as the ramp slows, and the ramp F_max towards the frozen-load stability boundary
// F_max_eigen (stability.h) for designs with a sharp boundary.
//
// Oracles: the paper (F_x,0.5 = 2858 N = 0.89 F_cr); F_adm_static (static response, buckling.h);
// the first-order dynamic lag of a slowly loaded damped oscillator, dF = rate d_1 / k_1(F);
// the stability boundary.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "engine/model/buckling.h"
#include "engine/model/modal_analysis.h"
#include "tests/simulate/simulate_test_support.h"

namespace buckle::simulate {
namespace {

using test_support::boundary;
using test_support::controlled_case;
using test_support::paper_model;
using test_support::passive_case;
using test_support::RampCase;
using test_support::run_ramp;
using test_support::truth_plant;

double F_adm_static() {
  static const double F = model::admissible_static_load(paper_model()->fe, model::ImperfectionParameters{}).F_N;
  return F;
}

// The passive ramp from `start` at `rate` with load segments of `segment` N: F at 0.5 mm.
double passive_F(double start, double rate, double segment) {
  RampCase c = passive_case();
  c.load = {start, 2950, rate};
  c.simulation.load_segment_N = segment;
  const RampResult r = run_ramp(c).result;
  EXPECT_EQ(r.status, RampStatus::deflection_limit_reached);
  return r.F_max_N;
}

TEST(Convergence, PassivePaperCase) {
  // Paper §4.2: without control the imperfect beam (F_imp = 2 N at 234 deg, midspan) reaches
  // 0.5 mm at 2858 N = 0.89 F_cr under a "slow ramp to represent a quasi-static loading". A slow
  // ramp here: 100 N/s with 0.1 N load segments (the next test shows both are converged to
  // 0.01 N). It starts from static equilibrium at 2500 N: the ramp is quasi-static there, so the
  // state at 2500 N is the static one up to the dynamic lag (0.02 N at 100 N/s); checked at
  // 1000 N/s, where a start at 0 is cheap: the same F to 1e-3 N. Tolerance 0.1 %, as the README
  // states (the paper prints 4 digits; its integrator and ramp are not given; measured
  // 2859.82 N, +0.064 %).
  const double from_0 = passive_F(0, 1000, 5), from_2500 = passive_F(2500, 1000, 5);
  std::printf("1000 N/s: from 0 N %.4f N, from 2500 N %.4f N\n", from_0, from_2500);
  EXPECT_NEAR(from_2500, from_0, 1e-3);
  const double F = passive_F(2500, 100, 0.1);
  const double F_cr = paper_model()->F_cr_N;
  std::printf("passive F at 0.5 mm (100 N/s) = %.3f N = %.4f F_cr (paper 2858 N = 0.89 F_cr); static %.3f N\n", F,
              F / F_cr, F_adm_static());
  EXPECT_NEAR(F, 2858, 1e-3 * 2858);
  EXPECT_NEAR(F / F_cr, 0.89, 0.005);  // the paper's two digits
}

TEST(Convergence, PassiveApproachesTheStaticLoadAsTheRampSlows) {
  // As the ramp slows, F at 0.5 mm must approach F_adm_static = 2859.80 N (static response of
  // the same model) from above: the deflection lags behind its static value. For a slowly
  // loaded mode with stiffness k_1(F) = omega_1^2 (1 - F / F_cr) and damping d_1 = 2 zeta_1
  // omega_1 (modal damping of mode 1, which the midspan force excites) the lag is
  // tau = d_1 / k_1, i.e. dF = rate d_1 / k_1(F_adm) = 0.22 N at 1000 N/s (first-order in
  // rate; the deflection's curvature in F adds a few % at 1000 N/s). Load segments of 0.1 N
  // (converged: 0.05 N changes F by <= 0.002 N). Asserted: dF > 0, decreasing with the rate, and
  // within 15 % of the estimate at each rate (measured ratios 1.117, 1.014, 1.06).
  const double omega_1 = model::plane_modes_dense(paper_model()->planes[0]).omega_rad_per_s(0);
  const double k_1 = omega_1 * omega_1 * (1 - F_adm_static() / paper_model()->F_cr_N);
  const double d_1 = 2 * paper_model()->fe.parameters.damping.zeta_1 * omega_1;
  double previous = INFINITY;
  for (double rate : {1000.0, 300.0, 100.0}) {
    const double dF = passive_F(2500, rate, 0.1) - F_adm_static();
    const double estimate = rate * d_1 / k_1;
    std::printf("%5.0f N/s: F - F_adm_static = %.4f N, lag estimate %.4f N (ratio %.3f)\n", rate, dF, estimate,
                dF / estimate);
    EXPECT_GT(dF, 0.0);
    EXPECT_LT(dF, previous);
    EXPECT_NEAR(dF, estimate, 0.15 * estimate);
    previous = dF;
  }
}

TEST(Convergence, FrozenLoadSegmentsMatterForSlowPassiveRamps) {
  // The plant's load is frozen per segment at the segment midpoint, so at each segment start the
  // static deflection jumps by (d r / dF) x segment, and the lightly damped mode 1 overshoots
  // each jump by up to its size again. At fast ramps the jumps come faster than mode 1 settles
  // and average out (1000 N/s, 5 N: +0.3 N); at slow ones each jump plays out, so F at 0.5 mm
  // can be up to about one segment low (100 N/s, 5 N segments: measured 2855.5 N, 4.3 N low).
  // It converges as the segment shrinks: 5, 1, 0.1 N give |F - F_adm_static| decreasing, the
  // 5 N error within one segment and the 0.1 N one within 0.05 N (the lag of 0.02 N).
  double previous = INFINITY;
  for (double segment : {5.0, 1.0, 0.1}) {
    const double error = passive_F(2500, 100, segment) - F_adm_static();
    std::printf("100 N/s, %.1f N segments: F - F_adm_static = %+.4f N\n", segment, error);
    EXPECT_LT(std::abs(error), previous);
    EXPECT_LT(std::abs(error), segment);
    previous = std::abs(error);
  }
  EXPECT_LT(previous, 0.05);
}

// ---- ramp versus frozen-load boundary ------------------------------------------------------

control::StateWeights scaled(control::StateWeights q, double f) {
  for (double* w : {&q.q1_y, &q.q1_z, &q.q2_y, &q.q2_z, &q.q1_dot_y, &q.q1_dot_z, &q.q2_dot_y, &q.q2_dot_z,
                    &q.integral_q1_y, &q.integral_q1_z, &q.integral_q2_y, &q.integral_q2_z})
    *w *= f;
  return q;
}

TEST(Convergence, RampAgreesWithTheEigenBoundaryWhereTheBoundaryIsSharp) {
  // A ramp overshoots a stability boundary F_e: the deflection must grow by a factor G after
  // the loop turns unstable, which takes ln G = (1 / rate) integral growth(F) dF, so the
  // overshoot is small only where the growth rate rises steeply above F_e, and shrinks as the
  // ramp slows. Sharp boundaries in this model are static divergences (a real eigenvalue
  // through z = 1): the growth rate rises by ~1 1/s per N above F_e for the controlled designs
  // and ~9 1/s per N for the passive beam (stability_test.cc). Designs:
  //   kind lqr, default Q (no integral action)              F_e 3640 N
  //   kind lqr, Q x 0.01                                    F_e 3582 N
  //   kind lqr, modal basis loaded at F_b = 3000 N          F_e 3865 N
  //   the passive beam                                      F_e = F_cr = 3206 N
  // with criterion "none" (stop at |r_c| > 1 m): without integral action the imperfect beam
  // passes 0.5 mm long before it loses stability (2896 N for the first design), so only then
  // does the ramp measure the stability loss. Rates: 25 N/s for the controlled designs
  // (overshoot ~ rate^0.6: 26 N at 100 N/s, 18 N at 50, 12 N at 25), 100 N/s for the passive
  // beam; ramps start at 3000 N from static equilibrium (far from the 1 m stop; for the passive
  // beam a start at 2500 N gives the same F_max to 0.01 N, measured). Required: ramp and
  // eigen F_max within max(5 N, 0.5 %), and the ramp above (it cannot fail before the loop is
  // unstable). Measured: 3651.98 / 3640.14, 3593.35 / 3582.03, 3878.22 / 3864.75,
  // 3214.70 / 3206.05 N (0.33, 0.32, 0.35, 0.27 %).
  struct Design {
    const char* name;
    RampCase c;
    double rate;
  };
  std::vector<Design> designs;
  auto lqr = [] {
    RampCase c = controlled_case();
    c.controller.kind = control::ControllerKind::lqr;
    c.simulation.criterion = FailureCriterion::none;
    return c;
  };
  designs.push_back({"lqr", lqr(), 25});
  designs.push_back({"lqr, Q x 0.01", lqr(), 25});
  designs.back().c.controller.q = scaled(designs.back().c.controller.q, 0.01);
  designs.push_back({"lqr, basis at 3000 N", lqr(), 25});
  designs.back().c.controller.modal_basis.mode = control::BasisMode::fixed;
  designs.back().c.controller.modal_basis.load_N = 3000;
  designs.push_back({"passive", passive_case(), 100});
  designs.back().c.simulation.criterion = FailureCriterion::none;
  for (Design& d : designs) {
    RampCase eigen = d.c;
    eigen.load = {0, 4500, 1000};
    const StabilityBoundary b = boundary(eigen, truth_plant(eigen));
    RampCase ramp = d.c;
    ramp.load = {3000, 4500, d.rate};
    const RampResult r = run_ramp(ramp).result;
    const double allowed = std::max(5.0, 5e-3 * b.F_max_eigen_N);
    std::printf("%-22s F_max_eigen %.2f N (%s, %.1f Hz), ramp %.0f N/s F_max %.2f N: %+.2f N (%+.3f %%)\n", d.name,
                b.F_max_eigen_N, b.mode.kind().c_str(), b.mode.frequency_Hz, d.rate, r.F_max_N,
                r.F_max_N - b.F_max_eigen_N, 100 * (r.F_max_N - b.F_max_eigen_N) / b.F_max_eigen_N);
    EXPECT_EQ(b.status, BoundaryStatus::found) << d.name;
    EXPECT_EQ(b.mode.frequency_Hz, 0.0) << d.name << ": a divergence";
    EXPECT_NE(r.status, RampStatus::held) << d.name;
    EXPECT_GT(r.F_max_N, b.F_max_eigen_N) << d.name;
    EXPECT_LT(r.F_max_N - b.F_max_eigen_N, allowed) << d.name;
  }
}

TEST(Convergence, DefaultDesignRampOvershootsItsWeakBoundary) {
  // The default design's boundary (3710 N) is the slow 19 Hz integral-loop mode with a growth
  // rate of only ~0.44 1/s per N above it (stability_test.cc), and the beam is held straight, so
  // the unstable mode starts from a tiny amplitude: a ramp runs far into the unstable range
  // before the deflection reaches 0.5 mm. The frozen-load F_max_eigen is therefore the
  // conservative value; the ramp F_max lies above it, by less as the ramp slows (measured:
  // +296 N at 1000 N/s, +216 N at 300 N/s, i.e. ~rate^0.26, from a start at 2500 N, where the
  // controller straightens the beam within 0.1 s).
  RampCase c = controlled_case();
  c.load = {0, 4500, 1000};
  const double F_e = boundary(c, truth_plant(c)).F_max_eigen_N;
  double previous = INFINITY;
  for (double rate : {1000.0, 300.0}) {
    RampCase r = c;
    r.load = {2500, 4500, rate};
    const RampResult ramp = run_ramp(r).result;
    std::printf("%5.0f N/s: ramp F_max %.2f N, F_max_eigen %.2f N: overshoot %+.1f N (%+.2f %%)\n", rate, ramp.F_max_N,
                F_e, ramp.F_max_N - F_e, 100 * (ramp.F_max_N - F_e) / F_e);
    EXPECT_EQ(ramp.status, RampStatus::deflection_limit_reached);
    EXPECT_GT(ramp.F_max_N, F_e + 0.01 * F_e);
    EXPECT_LT(ramp.F_max_N - F_e, previous);
    previous = ramp.F_max_N - F_e;
  }
}

}  // namespace
}  // namespace buckle::simulate
