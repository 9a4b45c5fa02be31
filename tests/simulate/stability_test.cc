// Tests of engine/simulate/stability: the closed loop at frozen loads, its stability boundary
// F_max_eigen and the mode that goes unstable there.
//
// Oracles: F_cr of the truth model (sparse Lanczos, engine/model) for the passive beam and the
// slow real root of its buckling mode just above F_cr (the loaded dense pencil, computed here);
// loop_stability / critical_mode on both sides of the reported boundary; the DC-gain identity
// between the sampled and the continuous loop (zero-order hold and Tustin filters keep the
// static gains, so a divergence through z = 1 happens at the load where the continuous loop
// crosses s = 0); the continuous analysis for a design without spillover; the search with every
// trial decided by the whole spectrum, for the one-eigenvalue shortcut.

#include "engine/simulate/stability.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <utility>

#include "engine/model/modal_analysis.h"
#include "engine/numerics/dense_eigenvalues.h"
#include "tests/simulate/simulate_test_support.h"

namespace buckle::simulate {
namespace {

using test_support::boundary;
using test_support::controlled_case;
using test_support::paper_model;
using test_support::passive_case;
using test_support::RampCase;
using test_support::truth_plant;

constexpr double kTolerance = 0.5;  // bisection tolerance of the boundary [N] (the default)

// The analyses run over the default ramp's loads.
RampCase on_ramp(RampCase c) {
  c.load = {0, 4500, 1000};
  return c;
}

CriticalMode mode_at(const RampCase& c, double F, TimeDomain domain = TimeDomain::discrete) {
  auto gains = test_support::schedule(c);
  return critical_mode(truth_plant(c), gains.get(), c.controller, F, domain);
}

bool stable_at(const RampCase& c, double F, TimeDomain domain = TimeDomain::discrete) {
  auto gains = test_support::schedule(c);
  return loop_stability(truth_plant(c), gains.get(), F, domain).stable;
}

TEST(Stability, PassiveBoundaryIsTheCriticalLoad) {
  // Controller kind none: the loop is the sampled truth plant alone, stable iff
  // K_e - F K_g > 0, so F_max_eigen = F_cr within the bisection tolerance (the bracket
  // [F_max_eigen, F_max_eigen + 0.5 N] holds F_cr). Just above F_cr the buckling mode diverges
  // without oscillating: a real eigenvalue z > 1 (0 Hz), "controlled mode 1". Its rate is the
  // slow root of q'' + d q' + mu q = 0 with mu < 0 the lowest eigenvalue of the loaded pencil
  // (K_e - F K_g, M) (dense, here) and d = 2 zeta_1 omega_1 the modal damping of mode 1
  // (modal damping, unloaded modes; the buckling mode is mode 1 to within a few %, so 10 %).
  const RampCase c = on_ramp(passive_case());
  const StabilityBoundary b = boundary(c, truth_plant(c));
  const double F_cr = paper_model()->F_cr_N;
  std::printf("F_max_eigen = %.3f N, F_cr = %.3f N; %s at %.3f N: %.3g Hz, growth %.3f 1/s (%.0f %% of the energy)\n",
              b.F_max_eigen_N, F_cr, b.mode.kind().c_str(), b.mode.load_N, b.mode.frequency_Hz,
              b.mode.growth_rate_per_s, 100 * b.mode.structural_fraction);
  EXPECT_EQ(b.status, BoundaryStatus::found);
  EXPECT_LE(b.F_max_eigen_N, F_cr);
  EXPECT_GE(b.F_max_eigen_N, F_cr - kTolerance);
  EXPECT_GT(b.mode.load_N, F_cr);
  EXPECT_LE(b.mode.load_N, b.F_max_eigen_N + kTolerance);
  EXPECT_EQ(b.mode.kind(), "controlled mode 1");
  EXPECT_EQ(b.mode.structural_mode, 1);
  EXPECT_GT(b.mode.structural_fraction, 0.9);
  EXPECT_EQ(b.mode.frequency_Hz, 0.0);
  EXPECT_EQ(b.mode.eigenvalue.imag(), 0.0);
  EXPECT_GT(b.mode.growth_rate_per_s, 0.0);
  // The divergence rate 10 N above F_cr against the one-mode closed form.
  const double F = F_cr + 10;
  const model::PlaneModel& plane = paper_model()->planes[0];
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> pencil(
      Eigen::MatrixXd(plane.K_e) - F * Eigen::MatrixXd(plane.K_g), Eigen::MatrixXd(plane.M));
  const double mu = pencil.eigenvalues()(0);
  const double omega_1 = std::sqrt(
      Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(plane.K_e), Eigen::MatrixXd(plane.M))
          .eigenvalues()(0));
  const double d = 2 * 0.015 * omega_1;
  const double expected = 0.5 * (-d + std::sqrt(d * d - 4 * mu));
  const CriticalMode m = mode_at(c, F);
  std::printf("10 N above F_cr: growth %.3f 1/s, one-mode estimate %.3f 1/s (mu = %.1f 1/s^2)\n", m.growth_rate_per_s,
              expected, mu);
  ASSERT_LT(mu, 0.0);
  EXPECT_NEAR(m.growth_rate_per_s, expected, 0.1 * expected);
}

TEST(Stability, DefaultDesignBoundaryIsASlowControlledMode) {
  // The default integral LQR: the first frozen load at which the sampled loop is unstable is
  // 3710 N = 1.157 F_cr (README), where an oscillation of ~19 Hz built from mode 1 and the
  // integral states grows: mode 1 has almost no stiffness left there (F well above F_cr), so
  // what oscillates is the integral loop, far below mode 1's own 200 Hz. Plausibility checks:
  // stable just below (loop_stability and a negative growth rate 5 N below), unstable with a
  // positive, small growth rate just above (a weak instability: below 20 1/s 20 N above;
  // measured 0.35 1/s at +1 N, 8.8 1/s at +20 N), frequency between 10 and 30 Hz, and the
  // eigenvector dominated by structural mode 1 (measured 65 % of its energy).
  const RampCase c = on_ramp(controlled_case());
  const StabilityBoundary b = boundary(c, truth_plant(c));
  const double F_e = b.F_max_eigen_N;
  std::printf("F_max_eigen = %.2f N = %.4f F_cr; %s at %.2f N: %.2f Hz, growth %.3f 1/s, %.0f %% of the energy\n", F_e,
              F_e / paper_model()->F_cr_N, b.mode.kind().c_str(), b.mode.load_N, b.mode.frequency_Hz,
              b.mode.growth_rate_per_s, 100 * b.mode.structural_fraction);
  EXPECT_EQ(b.status, BoundaryStatus::found);
  EXPECT_NEAR(F_e, 3710, 5);  // README table (design regression: the design is the default)
  EXPECT_TRUE(stable_at(c, F_e));
  EXPECT_FALSE(stable_at(c, b.mode.load_N));
  EXPECT_LE(b.mode.load_N - F_e, kTolerance);
  EXPECT_EQ(b.mode.kind(), "controlled mode 1");
  EXPECT_GT(b.mode.structural_fraction, 0.5);
  EXPECT_GT(b.mode.frequency_Hz, 10);
  EXPECT_LT(b.mode.frequency_Hz, 30);
  EXPECT_GT(b.mode.growth_rate_per_s, 0);
  const CriticalMode below = mode_at(c, F_e - 5), above = mode_at(c, F_e + 20);
  std::printf("growth 5 N below %.3f 1/s (%s), 20 N above %.3f 1/s (%s, %.2f Hz)\n", below.growth_rate_per_s,
              below.kind().c_str(), above.growth_rate_per_s, above.kind().c_str(), above.frequency_Hz);
  EXPECT_LT(below.growth_rate_per_s, 0);
  EXPECT_GT(above.growth_rate_per_s, b.mode.growth_rate_per_s);
  EXPECT_LT(above.growth_rate_per_s, 20);
  EXPECT_EQ(above.kind(), "controlled mode 1");
}

// The share of the critical eigenvector's energy in each unloaded mode of the truth plane,
// computed here from Eigen's full eigendecomposition (QR iteration, then back substitution: an
// algorithm independent of critical_mode's inverse iteration) of the balanced loop matrix
// B = D^-1 L D, whose eigenvectors are D^-1 times L's. Balanced, because L's entries span
// ~1e8 (||L||_1 1.5e8 at 3730 N): unbalanced, EigenSolver's vector there has a residual 17x
// that of inverse iteration, and its mode share is off by 1.4e-8 from both inverse iteration
// and a long-double inverse iteration on L (which agree to 1e-12; checked once by hand).
Eigen::VectorXd participation_by_eigensolver(const RampCase& c, double F, int plane) {
  auto gains = test_support::schedule(c);
  const TruthPlant& truth = truth_plant(c);
  int n = 0;
  const Eigen::MatrixXd L = closed_loop_matrix(truth, gains.get(), F, plane, TimeDomain::discrete, n);
  const Eigen::VectorXd D = balancing_scale(L);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(balanced(L, D));
  Eigen::Index k = 0;
  es.eigenvalues().cwiseAbs().maxCoeff(&k);
  const Eigen::VectorXcd Lx = D.cast<std::complex<double>>().cwiseProduct(es.eigenvectors().col(k));
  const Eigen::VectorXcd x = Lx.head(n).cwiseProduct(truth.planes[plane].scale.cast<std::complex<double>>());
  const model::PlaneModel& pm = truth.model->planes[plane];
  const model::PlaneModes modes = model::plane_modes_dense(pm);
  const Eigen::MatrixXcd PhiM = (modes.shapes.transpose() * Eigen::MatrixXd(pm.M)).cast<std::complex<double>>();
  const int dofs = truth.planes[plane].dofs;
  const Eigen::VectorXcd q = PhiM * x.head(dofs), qd = PhiM * x.segment(dofs, dofs);
  Eigen::VectorXd e = (q.cwiseAbs2().array() * modes.omega_rad_per_s.array().square() + qd.cwiseAbs2().array()).matrix();
  return e / e.sum();
}

TEST(Stability, CriticalModeParticipationMatchesTheFullEigendecomposition) {
  // Three kinds of critical eigenvalue: the passive divergence (real, mode 1), the default
  // design's slow oscillation above its boundary (complex, mode 1 with the integral states) and
  // the Nyquist spillover of mode 7 without the command low-pass (complex, near z = -1).
  RampCase no_lowpass = on_ramp(controlled_case());
  no_lowpass.controller.command_lowpass_Hz = 0;
  const struct {
    RampCase c;
    double F;
    int mode;
  } cases[] = {{on_ramp(passive_case()), paper_model()->F_cr_N + 10, 1},
               {on_ramp(controlled_case()), 3730, 1},
               {no_lowpass, 0, 7}};
  for (const auto& k : cases) {
    const CriticalMode m = mode_at(k.c, k.F);
    const Eigen::VectorXd share = participation_by_eigensolver(k.c, k.F, m.plane);
    Eigen::Index j = 0;
    share.maxCoeff(&j);
    std::printf("F = %.1f N: %s, %.12f of the energy (EigenSolver %.12f)\n", k.F, m.kind().c_str(), m.structural_fraction,
                share(j));
    EXPECT_EQ(m.structural_mode, k.mode);
    EXPECT_EQ(m.structural_mode, j + 1);
    EXPECT_NEAR(m.structural_fraction, share(j), 1e-10);  // they agree to ~1e-12
  }
}

TEST(Stability, AParallelScanGivesTheSameBoundaryAsASerialOne) {
  // BoundaryOptions::threads computes several scan spectra at once; the search must take them in
  // load order and stop at the first unstable one, so every number is the serial one, bit for
  // bit. The default design (bracket at 3500-4000 N, the 8th and 9th scan load: a batch of 2
  // and one of 3 both end inside it), the passive beam (bracket 3000-3500 N), and a design
  // unstable at the start (mode 7 without the command low-pass).
  RampCase no_lowpass = on_ramp(controlled_case());
  no_lowpass.controller.command_lowpass_Hz = 0;
  for (const RampCase& c : {on_ramp(controlled_case()), on_ramp(passive_case()), no_lowpass}) {
    const TruthPlant& truth = truth_plant(c);
    StabilityBoundary serial;
    for (int threads : {1, 2, 3}) {
      auto gains = test_support::schedule(c);  // null for the passive beam
      BoundaryOptions o;
      o.F_start_N = c.load.start_N;
      o.F_end_N = c.load.end_N;
      o.threads = threads;
      const StabilityBoundary b = stability_boundary(truth, gains.get(), c.controller, o);
      if (threads == 1) {
        serial = b;
        continue;
      }
      EXPECT_EQ(b.status, serial.status) << threads;
      EXPECT_EQ(b.F_max_eigen_N, serial.F_max_eigen_N) << threads;
      EXPECT_EQ(b.F_crossing_N, serial.F_crossing_N) << threads;
      EXPECT_EQ(b.evaluations, serial.evaluations) << threads;
      EXPECT_EQ(b.narrowing_evaluations, serial.narrowing_evaluations) << threads;
      EXPECT_EQ(b.mode.eigenvalue, serial.mode.eigenvalue) << threads;
      EXPECT_EQ(b.mode.structural_fraction, serial.mode.structural_fraction) << threads;
    }
  }
}

TEST(Stability, FalsePositionFindsTheBisectionBoundaryInFewerEvaluations) {
  // stability.h: the bracket from the scan is narrowed by safeguarded false position on the
  // eigenvalue that crosses; every trial is decided by the whole spectrum, or proven unstable
  // by one eigenvalue outside the unit circle (the shortcut, tested below). Oracle: plain
  // bisection written out here with loop_stability from the 500 N scan bracket that holds the
  // boundary (the default design's loads are multiples of 500 N). Both final
  // brackets hold the boundary, so their stable ends differ by less than the tolerance; the
  // reported crossing lies in the reported bracket. For the default design (an oscillation
  // that crosses the unit circle, modulus changing smoothly) false position must need fewer
  // evaluations than bisection: at most 3 instead of 10 after the scan (measured 3: a bisection,
  // a false-position trial 0.3 N past the boundary, then, by the once-per-search near-root
  // exception to the safeguard, false position again instead of a bisection; 4 without that
  // exception). For the passive beam (a real pair that meets at z ~ 1: flat below F_cr) it falls
  // back to bisection (measured 10, as bisection; 11 for `buckle stability` on 0-5000 N); the
  // safeguard (a step that does not halve the bracket is followed by a bisection, but for that
  // one exception) bounds it by twice the bisections plus one.
  for (const bool controlled : {true, false}) {
    const RampCase c = on_ramp(controlled ? controlled_case() : passive_case());
    auto gains = test_support::schedule(c);
    const StabilityBoundary b = boundary(c, truth_plant(c));
    ASSERT_EQ(b.status, BoundaryStatus::found);
    const double step = 500.0;  // scan step of test_support::boundary (the default)
    double lo = std::floor(b.F_max_eigen_N / step) * step, hi = lo + step;
    ASSERT_TRUE(loop_stability(truth_plant(c), gains.get(), lo).stable);
    ASSERT_FALSE(loop_stability(truth_plant(c), gains.get(), hi).stable);
    int bisections = 0;
    while (hi - lo > kTolerance) {
      const double mid = 0.5 * (lo + hi);
      ++bisections;
      (loop_stability(truth_plant(c), gains.get(), mid).stable ? lo : hi) = mid;
    }
    std::printf("%s: false position %.4f N (crossing %.4f N) in %d evaluations, bisection %.4f N in %d\n",
                controlled ? "controlled" : "passive", b.F_max_eigen_N, b.F_crossing_N, b.narrowing_evaluations, lo,
                bisections);
    if (controlled) {
      EXPECT_LT(b.narrowing_evaluations, bisections);
      EXPECT_LE(b.narrowing_evaluations, 3);
    }
    EXPECT_LE(b.narrowing_evaluations, 2 * bisections + 1);
    EXPECT_LT(std::abs(b.F_max_eigen_N - lo), kTolerance);
    EXPECT_GE(b.F_crossing_N, b.F_max_eigen_N);
    EXPECT_LE(b.F_crossing_N, b.mode.load_N);
    EXPECT_LE(b.mode.load_N - b.F_max_eigen_N, kTolerance);
  }
}

TEST(Stability, OneEigenvalueProvesInstabilityOnlyWhereTheWholeSpectrumDoes) {
  // unstable_eigenvalue_near (the narrowing's shortcut) against loop_stability (the whole
  // spectrum) at loads 0.1 N apart across the boundary, from the prediction the search would
  // have there: the critical eigenvalue just above the boundary. Wherever it claims instability
  // the whole spectrum must agree; from 0.5 N above the boundary on it must find the eigenvalue.
  // Controlled: a complex pair leaving the unit circle; passive: a real eigenvalue through z = 1.
  for (const bool controlled : {true, false}) {
    const RampCase c = on_ramp(controlled ? controlled_case() : passive_case());
    auto gains = test_support::schedule(c);
    const TruthPlant& truth = truth_plant(c);
    const StabilityBoundary b = boundary(c, truth);
    ASSERT_EQ(b.status, BoundaryStatus::found);
    int proofs = 0, unstable = 0;
    double worst_excess = -INFINITY;
    for (double F = b.F_max_eigen_N - 2.0; F <= b.F_max_eigen_N + 2.0; F += 0.1) {
      const std::optional<std::complex<double>> z =
          unstable_eigenvalue_near(truth, gains.get(), F, b.mode.plane, b.mode.eigenvalue);
      const LoopStability whole = loop_stability(truth, gains.get(), F);
      unstable += !whole.stable;
      if (z) {
        ++proofs;
        EXPECT_FALSE(whole.stable) << F;
        // |z| <= the spectral radius, up to the rounding of both computations.
        worst_excess = std::max(worst_excess, std::abs(*z) - whole.radius_or_abscissa);
        EXPECT_GT(std::abs(*z), 1.0) << F;
        if (!controlled) {
          EXPECT_EQ(z->imag(), 0.0) << F;  // real, as the QR algorithm gives it
        }
      }
      if (F >= b.mode.load_N + 0.5) {
        EXPECT_TRUE(z.has_value()) << F;
      }
    }
    std::printf("%s: %d of %d unstable loads proven by one eigenvalue; |z| - spectral radius <= %.2e\n",
                controlled ? "controlled" : "passive", proofs, unstable, worst_excess);
    // A simple eigenvalue: both agree to rounding (measured 9e-12). The passive divergence is a
    // pair that has just met on the real axis, nearly defective: its eigenvalues move by the
    // square root of a backward error (sqrt(1e-16) ~ 1e-8, for the QR algorithm as for the
    // iteration; measured 2.2e-8), which shifts the load at which |z| = 1 by ~1e-10 N here.
    EXPECT_LT(worst_excess, controlled ? 1e-10 : 1e-7);
    EXPECT_GT(proofs, 10);
  }
}

TEST(Stability, TheShortcutKeepsTheBoundaryOfTheWholeSpectrumSearch) {
  // The same search with every trial decided by the whole spectrum (single_eigenvalue_shortcut
  // off): both brackets hold the boundary, so their stable ends agree within the tolerance, and
  // the unstable mode is the same. The default design's search must take the shortcut at least
  // twice (measured: two of its three narrowing trials, the first bisection one of them; the
  // passive beam 4 of 11).
  for (const bool controlled : {true, false}) {
    const RampCase c = on_ramp(controlled ? controlled_case() : passive_case());
    auto gains = test_support::schedule(c);
    const TruthPlant& truth = truth_plant(c);
    BoundaryOptions o;
    o.F_start_N = c.load.start_N;
    o.F_end_N = c.load.end_N;
    const StabilityBoundary with = stability_boundary(truth, gains.get(), c.controller, o);
    o.single_eigenvalue_shortcut = false;
    const StabilityBoundary without = stability_boundary(truth, gains.get(), c.controller, o);
    std::printf("%s: %.4f N with the shortcut (%d of %d narrowing trials by one eigenvalue), %.4f N without\n",
                controlled ? "controlled" : "passive", with.F_max_eigen_N, with.narrowing_by_one_eigenvalue,
                with.narrowing_evaluations, without.F_max_eigen_N);
    EXPECT_EQ(without.narrowing_by_one_eigenvalue, 0);
    EXPECT_LT(std::abs(with.F_max_eigen_N - without.F_max_eigen_N), kTolerance);
    EXPECT_EQ(with.mode.kind(), without.mode.kind());
    EXPECT_NEAR(with.mode.frequency_Hz, without.mode.frequency_Hz, 1e-3 * without.mode.frequency_Hz + 1e-9);
    if (controlled) {
      EXPECT_GE(with.narrowing_by_one_eigenvalue, 2);
    }
  }
}

// Stable iff both planes' loops are, each from its own whole spectrum (the oracle below; it
// does not share the search's choice of which planes to analyse).
bool both_planes_stable(const TruthPlant& truth, control::GainSchedule* gains,
                        double F, int* unstable_plane = nullptr) {
  for (int p = 0; p < 2; ++p) {
    int n = 0;
    const Eigen::MatrixXd L = closed_loop_matrix(truth, gains, F, p, TimeDomain::discrete, n);
    if (dense_eigenvalues(L).cwiseAbs().maxCoeff() >= 1.0) {
      if (unstable_plane) *unstable_plane = p;
      return false;
    }
  }
  return true;
}

TEST(Stability, PlanesThatDifferGiveTheBoundaryOfTheWholeLoop) {
  // Two ways for the planes' loops to differ: (a) the truth model (rotational springs three
  // times as stiff in y, half as stiff in z, controller designed on that model), (b) a
  // symmetric truth with different weights per plane (y at the nominal optimum of optimize_q,
  // z at the defaults, f_c = 186.67 Hz for both): y then holds to ~4045 N and z is lost at
  // ~3711 N, while y is still stable at the scan load 4000 N above z's boundary. The search
  // must analyse both planes in (b) as well (it once looked at the truth only and reported y's
  // boundary), and it decides an unstable trial by the first plane found unstable, so it must
  // not stop at a stable one (at 4000 N plane 0, the first a scan load takes, is stable).
  // Oracle: bisection on both planes' whole spectra from the 500 N scan bracket; both brackets
  // hold the boundary, and the plane reported is the one unstable just above it.
  model::BeamColumnParameters stiffer_y = test_support::paper_parameters();
  stiffer_y.support_A.k_r_y *= 3.0;
  stiffer_y.support_B.k_r_y *= 3.0;
  stiffer_y.support_A.k_r_z *= 0.5;
  stiffer_y.support_B.k_r_z *= 0.5;
  RampCase asymmetric_truth = on_ramp(controlled_case());
  asymmetric_truth.model = std::make_shared<const model::StructuralModel>(model::build_structural_model(stiffer_y));
  ASSERT_FALSE(asymmetric_truth.model->planes_identical);
  RampCase weights = on_ramp(controlled_case());
  weights.controller.q.q1_y = 1.254e12;
  weights.controller.q.q2_y = 1.0337e10;
  weights.controller.q.integral_q1_y = 3.556e17;
  weights.controller.highpass_cutoff_Hz = 186.67;
  for (const RampCase* c : {&asymmetric_truth, &weights}) {
    auto gains = test_support::schedule(*c);
    const TruthPlant& truth = truth_plant(*c);
    const StabilityBoundary b = boundary(*c, truth);
    ASSERT_EQ(b.status, BoundaryStatus::found);
    const double step = 500.0;
    double lo = std::floor(b.F_max_eigen_N / step) * step, hi = lo + step;
    ASSERT_TRUE(both_planes_stable(truth, gains.get(), lo));
    ASSERT_FALSE(both_planes_stable(truth, gains.get(), hi));
    while (hi - lo > kTolerance) {
      const double mid = 0.5 * (lo + hi);
      (both_planes_stable(truth, gains.get(), mid) ? lo : hi) = mid;
    }
    int unstable_plane = -1;
    EXPECT_FALSE(both_planes_stable(truth, gains.get(), b.mode.load_N, &unstable_plane));
    std::printf("%s: search %.4f N (%d evaluations, plane %d), bisection %.4f N, unstable plane there %d\n",
                c == &weights ? "weights" : "truth", b.F_max_eigen_N, b.evaluations, b.mode.plane, lo, unstable_plane);
    EXPECT_LT(std::abs(b.F_max_eigen_N - lo), kTolerance);
    EXPECT_TRUE(both_planes_stable(truth, gains.get(), b.F_max_eigen_N));
    EXPECT_EQ(b.mode.plane, unstable_plane);
    if (c == &weights) {
      EXPECT_EQ(b.mode.plane, 1);
      int n = 0;  // y still stable at the scan load above the boundary
      const Eigen::MatrixXd L0 = closed_loop_matrix(truth, gains.get(), std::floor(b.F_max_eigen_N / step) * step + step, 0, TimeDomain::discrete, n);
      EXPECT_LT(dense_eigenvalues(L0).cwiseAbs().maxCoeff(), 1.0);
    }
  }
}

TEST(Stability, WithoutCommandLowPassModeSevenIsUnstableAtTheNyquistFrequency) {
  // Spillover: without the command low-pass (the paper-literal controller) the sampled loop is
  // unstable already at F = 0 (README table): structural mode 7 (~5 kHz) at the Nyquist
  // frequency of the 10 kHz controller, which the reduced model does not contain. The mode is
  // reported as "higher mode 7" within 5 % of 5 kHz, growing (measured 4865 Hz, 26 1/s).
  RampCase c = on_ramp(controlled_case());
  c.controller.command_lowpass_Hz = 0;
  const StabilityBoundary b = boundary(c, truth_plant(c));
  std::printf("no low-pass: %s at %.1f N; %s, %.1f Hz, growth %.2f 1/s\n", to_string(b.status), b.mode.load_N,
              b.mode.kind().c_str(), b.mode.frequency_Hz, b.mode.growth_rate_per_s);
  EXPECT_EQ(b.status, BoundaryStatus::unstable_at_start);
  EXPECT_EQ(b.mode.kind(), "higher mode 7");
  EXPECT_NEAR(b.mode.frequency_Hz, 0.5 * c.controller.sample_rate_Hz, 0.05 * 0.5 * c.controller.sample_rate_Hz);
  EXPECT_GT(b.mode.growth_rate_per_s, 0);
}

TEST(Stability, ContinuousAnalysisAgreesWhereTheBoundaryIsNotASamplingEffect) {
  // TimeDomain::continuous analyses the analysis form of the loop (continuous plant and
  // filters, no sampling). It must agree with the sampled loop where the boundary has nothing
  // to do with the sample rate, and may differ where it has.
  //
  // (1) Passive beam: no controller, the boundary is K_e - F K_g losing definiteness in both
  //     forms: the same load within the bisection tolerance.
  // (2) kind lqr with f_u = 100 Hz: the boundary is a static divergence (a real eigenvalue
  //     through z = 1, resp. s = 0). The zero-order hold keeps the plant's DC gain, the Tustin
  //     differentiator is 0 and the low-pass 1 at DC like their continuous forms, so the sampled
  //     loop is singular at z = 1 exactly where the continuous one is at s = 0: same load within
  //     the bisection tolerance.
  // (3) The default design with a 2 kHz stack lag: the boundary is the 19 Hz integral-loop
  //     mode; at 19 Hz sampling adds a phase lag of ~pi f T = 0.35 deg (ZOH) and Tustin's
  //     warping is 1e-4, which moves the weakly growing mode's boundary by an estimated ~1 N
  //     (growth change ~ omega x phase x loop share ~0.7 1/s over d growth / dF = 0.44 1/(s N));
  //     tolerance 5 N, one gain-switch step (measured: the same load).
  // (4) The default design as it is (ideal stacks): the continuous loop loses structural mode 7
  //     (~5 kHz) at ~3085 N, far below the sampled loop's 3710 N: the continuous differentiator
  //     keeps its gain omega_c up to any frequency and, through the 300 Hz low-pass, still pushes
  //     the lightly damped mode 7, whereas in the sampled loop mode 7 sits at the Nyquist
  //     frequency where the hold and the discrete filters shape the loop differently. That is a
  //     sampling effect (the lag in (3) removes it): continuous is not the limit of the sampled
  //     loop for modes at or above the Nyquist frequency. Asserted: the continuous boundary is
  //     mode 7 within 5 % of 5 kHz and at least 500 N below the sampled one.
  struct Case {
    const char* name;
    RampCase c;
    double tolerance;
  };
  RampCase lqr = on_ramp(controlled_case());
  lqr.controller.kind = control::ControllerKind::lqr;
  lqr.controller.command_lowpass_Hz = 100;
  RampCase lagged = on_ramp(controlled_case());
  lagged.controller.actuator.bandwidth_Hz = 2000;
  for (const Case& k : {Case{"passive", on_ramp(passive_case()), kTolerance}, Case{"lqr, f_u = 100 Hz", lqr, kTolerance},
                        Case{"default, 2 kHz stacks", lagged, 5.0}}) {
    const TruthPlant& truth = truth_plant(k.c);
    const StabilityBoundary d = boundary(k.c, truth), s = boundary(k.c, truth, TimeDomain::continuous);
    std::printf("%-22s discrete %.2f N (%s, %.1f Hz), continuous %.2f N (%s, %.1f Hz)\n", k.name, d.F_max_eigen_N,
                d.mode.kind().c_str(), d.mode.frequency_Hz, s.F_max_eigen_N, s.mode.kind().c_str(), s.mode.frequency_Hz);
    EXPECT_EQ(d.status, BoundaryStatus::found) << k.name;
    EXPECT_EQ(s.status, BoundaryStatus::found) << k.name;
    EXPECT_NEAR(s.F_max_eigen_N, d.F_max_eigen_N, k.tolerance) << k.name;
    EXPECT_EQ(s.mode.kind(), d.mode.kind()) << k.name;
  }
  const RampCase c = on_ramp(controlled_case());
  const StabilityBoundary d = boundary(c, truth_plant(c)), s = boundary(c, truth_plant(c), TimeDomain::continuous);
  std::printf("default                discrete %.2f N (%s, %.1f Hz), continuous %.2f N (%s, %.1f Hz)\n",
              d.F_max_eigen_N, d.mode.kind().c_str(), d.mode.frequency_Hz, s.F_max_eigen_N, s.mode.kind().c_str(),
              s.mode.frequency_Hz);
  EXPECT_EQ(s.mode.kind(), "higher mode 7");
  EXPECT_NEAR(s.mode.frequency_Hz, 5000, 250);
  EXPECT_LT(s.F_max_eigen_N, d.F_max_eigen_N - 500);
}

// The first unstable load on a uniform grid from `from` in `step` steps (NaN if none up to
// `to`): an independent, brute-force boundary.
double first_unstable_on_grid(const RampCase& c, double from, double to, double step) {
  for (double F = from; F <= to; F += step)
    if (!stable_at(c, F)) return F;
  return NAN;
}

TEST(Stability, WindowsOfInstabilityBetweenGainJumpsAreFound) {
  // Rules `below` and `nearest` hold a constant gain between jumps. Rule `below` holds the
  // gain designed at 3000 N from 3000 to 3500 N; just above F_cr (3206 N) that gain no longer
  // holds the beam, and at 3500 N the next design point restores stability: a window that a
  // scan of the 500 N grid and the design loads alone would miss. The scan visits the last
  // load before every gain jump (loads_before_gain_jumps), so the default boundary lies in the
  // window, within one grid step below the first unstable load of a brute-force 20 N grid.
  const double F_cr = paper_model()->F_cr_N;
  for (const control::SwitchingRule rule : {control::SwitchingRule::below, control::SwitchingRule::nearest}) {
    RampCase c = on_ramp(controlled_case());
    c.controller.schedule.rule = rule;
    const StabilityBoundary b = boundary(c, truth_plant(c));
    const double brute = first_unstable_on_grid(c, 2500, 4000, 20);
    std::printf("rule %d: boundary %.2f N (%s, %.1f Hz), first unstable on the 20 N grid %.0f N\n",
                static_cast<int>(rule), b.F_max_eigen_N, b.mode.kind().c_str(), b.mode.frequency_Hz, brute);
    ASSERT_EQ(b.status, BoundaryStatus::found);
    ASSERT_FALSE(std::isnan(brute));
    EXPECT_LE(b.F_max_eigen_N, brute);
    EXPECT_GT(b.F_max_eigen_N, brute - 20 - kTolerance);
    EXPECT_GT(b.F_max_eigen_N, F_cr);
    EXPECT_EQ(b.mode.kind(), "controlled mode 1");
    if (rule == control::SwitchingRule::below) {
      EXPECT_LT(b.F_max_eigen_N, 3250);
      EXPECT_TRUE(stable_at(c, 3500));  // the window closes at the next design load
    }
  }
}

// ---- the loop matrix against the time-domain loop -----------------------------------------

// The time-domain loop the frozen-load analysis stands for: plane y's plant over one sample
// (frozen_plant: the maps the loop matrix is built from) stepped with the ramp's own sampled
// controller (which steps the schedule's laws), the z gauges reading zero. The controller
// starts as on the ramp, from a constant measurement of the start state x0 (reset). Returns
// the joint state [x; x_c] at the start and after each of `steps` samples.
std::vector<Eigen::VectorXd> step_frozen_loop(const TruthPlant& truth, const std::shared_ptr<control::GainSchedule>& gains,
                                              const control::ControllerParameters& c, double F,
                                              const Eigen::VectorXd& x0, int steps) {
  const FrozenPlant plant = frozen_plant(truth, 0, F, TimeDomain::discrete);
  const Eigen::MatrixXd C = truth.planes[0].C_out.topRows(2);
  control::SampledController controller(c, gains);
  Eigen::VectorXd x = x0;
  Eigen::Vector2d y = C * x;
  controller.reset(Eigen::Vector4d(y(0), 0.0, y(1), 0.0), F);
  auto joint = [&] {
    Eigen::VectorXd z(x.size() + controller.state(0).size());
    z << x, controller.state(0);
    return z;
  };
  std::vector<Eigen::VectorXd> states{joint()};
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector4d u = controller.step(Eigen::Vector4d(y(0), 0.0, y(1), 0.0), F);
    x = plant.A * x + plant.B * Eigen::Vector2d(u(0), u(2));
    y = C * x;
    states.push_back(joint());
  }
  return states;
}

// After k samples the time-domain loop's joint state equals L^k [x0; x_c0], L the loop matrix of
// the analysis (closed_loop_matrix), on a stable load and on one just above the boundary, from
// the static deflection under a unit force at midspan: per block (plant, controller; their
// scales differ by ~1e6) to 1e-10 of the block's largest value over the run (the two orders of
// the same products round apart, and the rounding is carried along).
// The default design over the default ramp's loads, its truth plant, schedule and boundary.
struct DefaultDesign {
  RampCase c = on_ramp(controlled_case());
  const TruthPlant& truth = truth_plant(c);
  std::shared_ptr<control::GainSchedule> gains = test_support::schedule(c);
  StabilityBoundary b = boundary(c, truth);
};

TEST(Stability, LoopMatrixIsTheTimeDomainLoopAtAFrozenLoad) {
  const auto [c, truth, gains, b] = DefaultDesign{};
  ASSERT_EQ(b.status, BoundaryStatus::found);
  for (const double F : {3000.0, b.mode.load_N}) {
    SCOPED_TRACE("F = " + std::to_string(F));
    const Eigen::VectorXd x0 = truth.planes[0].static_state(F, 1.0);
    const int steps = 400;
    const std::vector<Eigen::VectorXd> run = step_frozen_loop(truth, gains, c.controller, F, x0, steps);
    int n = 0;
    const Eigen::MatrixXd L = closed_loop_matrix(truth, gains.get(), F, 0, TimeDomain::discrete, n);
    const int m = static_cast<int>(L.rows()) - n;
    ASSERT_EQ(m, 6);
    Eigen::VectorXd z = run.front();
    double plant_scale = 0, controller_scale = 0;
    for (const Eigen::VectorXd& r : run) {
      plant_scale = std::max(plant_scale, r.head(n).cwiseAbs().maxCoeff());
      controller_scale = std::max(controller_scale, r.tail(m).cwiseAbs().maxCoeff());
    }
    ASSERT_GT(controller_scale, 0.0);
    for (int k = 1; k <= steps; ++k) {
      z = L * z;
      ASSERT_LE((z.head(n) - run[k].head(n)).cwiseAbs().maxCoeff(), 1e-10 * plant_scale) << "k = " << k;
      ASSERT_LE((z.tail(m) - run[k].tail(m)).cwiseAbs().maxCoeff(), 1e-10 * controller_scale) << "k = " << k;
    }
  }
}

// The growth rate the time-domain loop shows just above the boundary is the eigenvalue's:
// the amplitude of the critical mode, a_k = w^T z_k with w the left eigenvector of the loop
// matrix (Eigen's EigenSolver on L^T, nearest the reported eigenvalue), grows as |z|^k. Over
// 0.4 s (4000 samples) ln|a_K / a_0| / (K T) matches ln|z| / T of that eigenvalue to 1e-6
// relative (the other modes' share in a_k through the left vector's rounding; seen: 4e-8), and
// the phase turns by its angle. The reported eigenvalue (b.mode, from inverse iteration) is an
// exact eigenvalue of a matrix within 1e-12 ||B||_1 of the balanced loop B = D^-1 L D
// (stability.h), so to first order |dz| <= kappa 1e-12 ||B||_1 with kappa = |u| |v| / |u^T v|
// the eigenvalue's condition number in B (its left and right vectors), and its growth rate
// ln|z| / T is known to |dz| / T; seen: 9e-6 relative (5e-7 1/s of 0.055 1/s), inside it.
TEST(Stability, TimeDomainGrowthAtTheBoundaryIsTheReportedEigenvalue) {
  const auto [c, truth, gains, b] = DefaultDesign{};
  ASSERT_EQ(b.status, BoundaryStatus::found);
  ASSERT_EQ(b.mode.plane, 0);
  const double F = b.mode.load_N, T = c.T();
  int n = 0;
  const Eigen::MatrixXd L = closed_loop_matrix(truth, gains.get(), F, 0, TimeDomain::discrete, n);
  const Eigen::EigenSolver<Eigen::MatrixXd> left(L.transpose());
  Eigen::Index k = 0;
  (left.eigenvalues().array() - b.mode.eigenvalue).abs().minCoeff(&k);
  ASSERT_LT(std::abs(left.eigenvalues()(k) - b.mode.eigenvalue), 1e-9);
  const Eigen::VectorXcd w = left.eigenvectors().col(k);
  const int steps = 4000;
  const std::vector<Eigen::VectorXd> run =
      step_frozen_loop(truth, gains, c.controller, F, truth.planes[0].static_state(F, 1.0), steps);
  const std::complex<double> a0 = w.transpose() * run.front().cast<std::complex<double>>();
  const std::complex<double> aK = w.transpose() * run.back().cast<std::complex<double>>();
  ASSERT_GT(std::abs(a0), 0.0);
  const double growth = std::log(std::abs(aK / a0)) / (steps * T);
  const std::complex<double> z = left.eigenvalues()(k);
  const double of_spectrum = std::log(std::abs(z)) / T;
  const Eigen::MatrixXd B = balanced(L, balancing_scale(L));
  const Eigen::EigenSolver<Eigen::MatrixXd> right_B(B), left_B(B.transpose());
  Eigen::Index i = 0, j = 0;
  (right_B.eigenvalues().array() - z).abs().minCoeff(&i);
  (left_B.eigenvalues().array() - z).abs().minCoeff(&j);
  const Eigen::VectorXcd v = right_B.eigenvectors().col(i), u = left_B.eigenvectors().col(j);
  const double kappa = u.norm() * v.norm() / std::abs(u.dot(v.conjugate()));
  const double residual_bound = kappa * 1e-12 * B.cwiseAbs().colwise().sum().maxCoeff() / T;
  std::printf("growth rate: time domain %.9f 1/s, spectrum %.9f 1/s, reported %.9f 1/s (bound %.2g, kappa %.3g), %.4f Hz\n",
              growth, of_spectrum, b.mode.growth_rate_per_s, residual_bound, kappa, b.mode.frequency_Hz);
  EXPECT_GT(growth, 0.0);
  EXPECT_NEAR(growth, of_spectrum, 1e-6 * of_spectrum);
  EXPECT_NEAR(b.mode.growth_rate_per_s, growth, residual_bound);
  const double turn = std::arg(aK / a0), expected_turn = std::arg(std::pow(z, steps));
  EXPECT_NEAR(std::remainder(turn - expected_turn, 2 * std::numbers::pi), 0.0, 1e-6);
  EXPECT_NEAR(b.mode.frequency_Hz, std::abs(std::arg(z)) / (2 * std::numbers::pi * T), 1e-6 * b.mode.frequency_Hz);
}


// One sample of computation delay in the frozen-load loop as the truth plant carries it (the
// delayed commands as states of the sampled plant) is the same loop as the ideal plant with
// the delay written into the controller instead: a register p+ = u, u_plant = p after the law.
// Same system, other state order: the same spectrum.
TEST(Stability, OneSampleDelayInThePlantIsADelayRegisterAfterTheLaw) {
  RampCase ideal = on_ramp(controlled_case());
  RampCase late = ideal;
  late.controller.computation_delay_samples = 1.0;
  auto gains = test_support::schedule(ideal);
  for (const double F : {2000.0, 3064.0, 3066.0}) {
    SCOPED_TRACE("F = " + std::to_string(F));
    int n = 0;
    const Eigen::MatrixXd L_late = closed_loop_matrix(truth_plant(late), gains.get(), F, 0, TimeDomain::discrete, n);
    const FrozenPlant f = frozen_plant(truth_plant(ideal), 0, F, TimeDomain::discrete);
    const control::StateSpace law = control::composed(gains->controller(F).planes[0]);
    const Eigen::MatrixXd C = truth_plant(ideal).planes[0].C_out.topRows(2);
    const int np = static_cast<int>(f.A.rows()), m = law.states();
    ASSERT_EQ(n, np + 2);
    // [x; x_c; p]: x+ = E x + G p, x_c+ = A_c x_c + B_c C x, p+ = C_c x_c + D_c C x.
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(np + m + 2, np + m + 2);
    L.topLeftCorner(np, np) = f.A;
    L.block(0, np + m, np, 2) = f.B;
    L.block(np, 0, m, np) = law.B * C;
    L.block(np, np, m, m) = law.A;
    L.block(np + m, 0, 2, np) = law.D * C;
    L.block(np + m, np, 2, m) = law.C;
    ASSERT_EQ(L.rows(), L_late.rows());
    Eigen::VectorXd a = dense_eigenvalues(L).cwiseAbs(), b = dense_eigenvalues(L_late).cwiseAbs();
    std::sort(a.data(), a.data() + a.size());
    std::sort(b.data(), b.data() + b.size());
    EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// The paper's default design with one sample of computation delay loses the beam below F_cr
// through the spillover of higher mode 5 (aliased near 2.6 kHz); the independent
// re-implementation that found it reports 3065 N at 1 sample and 3265 N at 0.9 samples.
TEST(Stability, OneSampleOfDelayLosesTheDefaultDesignBelowTheCriticalLoad) {
  for (const auto& [delay, expected] : {std::pair{1.0, 3065.0}, std::pair{0.9, 3265.0}}) {
    RampCase c = on_ramp(controlled_case());
    c.controller.computation_delay_samples = delay;
    const StabilityBoundary b = boundary(c, truth_plant(c));
    std::printf("delay %.1f samples: F_max_eigen %.2f N, %s at %.1f Hz\n", delay, b.F_max_eigen_N,
                b.mode.kind().c_str(), b.mode.frequency_Hz);
    ASSERT_EQ(b.status, BoundaryStatus::found);
    EXPECT_NEAR(b.F_max_eigen_N, expected, 1.0);
    EXPECT_EQ(b.mode.structural_mode, 5);
  }
}

// The anti-aliasing filter is part of the sampled plant: a filter far above every structural
// mode that matters (order 2 at 200 kHz) leaves the boundary where it is; a low one (order 4 at
// 1 kHz, phase lag at the controlled modes) moves it.
TEST(Stability, AntiAliasingFilterEntersTheLoop) {
  const RampCase ideal = on_ramp(controlled_case());
  const double F_ideal = boundary(ideal, truth_plant(ideal)).F_max_eigen_N;
  RampCase wide = ideal;
  wide.controller.sensor.anti_aliasing_order = 2;
  wide.controller.sensor.anti_aliasing_cutoff_Hz = 2e5;
  EXPECT_EQ(truth_plant(wide).states(0), truth_plant(ideal).states(0) + 4);
  EXPECT_NEAR(boundary(wide, truth_plant(wide)).F_max_eigen_N, F_ideal, 2.0);
  RampCase narrow = ideal;
  narrow.controller.sensor.anti_aliasing_order = 4;
  narrow.controller.sensor.anti_aliasing_cutoff_Hz = 1000.0;
  const StabilityBoundary b = boundary(narrow, truth_plant(narrow));
  std::printf("ideal %.2f N, 200 kHz filter ok, 4th-order 1 kHz filter: %.2f N (%s)\n", F_ideal, b.F_max_eigen_N,
              b.mode.kind().c_str());
  EXPECT_GT(std::abs(b.F_max_eigen_N - F_ideal), 10.0);
}

// The continuous analysis has no finite-dimensional computation delay: refused.
TEST(Stability, ContinuousAnalysisRefusesADelay) {
  RampCase c = on_ramp(controlled_case());
  c.controller.computation_delay_samples = 1.0;
  EXPECT_THROW(frozen_plant(truth_plant(c), 0, 1000.0, TimeDomain::continuous), std::invalid_argument);
}

}  // namespace
}  // namespace buckle::simulate
