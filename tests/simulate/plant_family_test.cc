// Tests of engine/simulate/plant_family: Chebyshev interpolation in F of the exact ZOH maps
// and the lifted block maps of S samples that the ramp loop uses.
//
// Oracles: a direct expm (discretize_exact, itself checked in planar_plant_test.cc) at loads
// that are not nodes; S single steps x <- E x + G w, o = C x written out here; the nodes'
// own maps (bit-for-bit: the barycentric formula must return a node's value unchanged);
// componentwise rounding bounds computed from |E|, |G|, |C|.

#include "engine/simulate/plant_family.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/simulate/simulate_test_support.h"
#include "tests/support/matrix_compare.h"

namespace buckle::simulate {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using test_support::kEps;
using test_support::paper_model;

constexpr double kT = 1e-4;

const PlanarPlant& paper_plane() {
  static const PlanarPlant p = build_planar_plant(*paper_model(), model::Plane::y, 0.0);
  return p;
}

MatrixXd direct_EG(double F) {
  const DiscretePlant d = discretize_exact(paper_plane(), F, kT);
  MatrixXd EG(d.E.rows(), d.E.cols() + 3);
  EG << d.E, d.G;
  return EG;
}

double relative_error(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// ---------------------------------------------------------------------------------------------

TEST(PlantFamily, InterpolationMatchesDirectExpmAcrossTheInterval) {
  // The ramp's family of the paper plant on [0, 4500] N (the default ramp's loads, through
  // F_cr = 3206 N into the unstable range), at the default tolerance 1e-7 and at 1e-10. At 37
  // loads that are not nodes (steps of 125 N, both ends included) the interpolated [E G] must
  // agree with a direct expm to the family's tolerance, relative to max|[E G]| as the
  // tolerance is defined, and the family's error_estimate (the last Chebyshev coefficient,
  // plant_family.h) must bound the error from above, up to the error of the direct expm
  // itself (<= 1e-11, planar_plant_test.cc), allowed twice.
  for (double tolerance : {1e-7, 1e-10}) {
    const DiscretePlantFamily family(paper_plane(), kT, 10, 0.0, 4500.0, tolerance);
    double worst = 0, worst_F = 0, at_lo = 0;
    for (int i = 0; i <= 36; ++i) {
      const double F = 125.0 * i;
      MatrixXd EG;
      family.evaluate(F, EG);
      const double err = relative_error(EG, direct_EG(F));
      if (i == 0) at_lo = err;
      if (err > worst) worst = err, worst_F = F;
    }
    std::printf("tolerance %.0e: %d nodes, error_estimate %.2e, at F_lo %.2e, worst %.2e at %.0f N\n", tolerance,
                family.nodes(), family.error_estimate(), at_lo, worst, worst_F);
    EXPECT_LE(family.error_estimate(), tolerance);
    EXPECT_LE(worst, tolerance);
    EXPECT_LE(worst, family.error_estimate() + 2e-11);
  }
}

TEST(PlantFamily, LiftedInterpolationMatchesLiftedDirectMaps) {
  // The ramp loop uses the interpolated *lifted* maps (E^S, E^i G, C E^i, C E^j G over S = 10
  // samples), each interpolated in F on its own. They must be as accurate as the single-step
  // maps the family checks: against lift_plant(direct expm) at loads that are not nodes, the
  // relative error of `top` (state after S samples) and of `out` (outputs) may exceed the
  // single-step error by the amplification of S products, at most S times (each product
  // adds at most the relative error of one factor); tolerance S x family tolerance.
  const int S = 10;
  const double tolerance = 1e-7;
  const DiscretePlantFamily family(paper_plane(), kT, S, 0.0, 4500.0, tolerance);
  double worst_top = 0, worst_out = 0;
  for (double F : {0.0, 700.0, 1830.0, 2860.0, 3206.0, 3710.0, 4003.0, 4500.0}) {
    LiftedPlant interpolated;
    family.evaluate_lifted(F, interpolated);
    const DiscretePlant d = discretize_exact(paper_plane(), F, kT);
    const LiftedPlant direct = lift_plant(d.E, d.G, paper_plane().discrete_outputs(), S);
    ASSERT_EQ(interpolated.lift, S);
    const double e_top = relative_error(interpolated.top, direct.top);
    const double e_out = relative_error(interpolated.out, direct.out);
    worst_top = std::max(worst_top, e_top), worst_out = std::max(worst_out, e_out);
    EXPECT_LE(e_top, S * tolerance) << "F = " << F;
    EXPECT_LE(e_out, S * tolerance) << "F = " << F;
  }
  std::printf("lifted S = %d: worst rel. error top %.2e, out %.2e (%d nodes)\n", S, worst_top, worst_out,
              family.nodes());
}

TEST(PlantFamily, NodesAreReturnedExactly) {
  // At a node the barycentric formula must not be evaluated (it would divide by F - F_j = 0):
  // the node's own maps come back bit-for-bit, and they are discretize_exact and lift_plant at
  // that load (the same deterministic computation, so == holds).
  const int S = 10;
  const double lo = 0.0, hi = 4500.0;
  const DiscretePlantFamily family(paper_plane(), kT, S, lo, hi);
  // Both ends are nodes, exactly (x_0 = 1 -> F_hi, x_(m-1) = -1 -> F_lo, plant_family.h).
  ASSERT_EQ(family.node_loads().front(), hi);
  ASSERT_EQ(family.node_loads().back(), lo);
  for (double F : family.node_loads()) {
    MatrixXd EG;
    family.evaluate(F, EG);
    EXPECT_TRUE(EG == direct_EG(F)) << "F = " << F;
    LiftedPlant block;
    family.evaluate_lifted(F, block);
    const DiscretePlant d = discretize_exact(paper_plane(), F, kT);
    const LiftedPlant direct = lift_plant(d.E, d.G, paper_plane().discrete_outputs(), S);
    EXPECT_TRUE(block.top == direct.top) << "F = " << F;
    EXPECT_TRUE(block.out == direct.out) << "F = " << F;
    // One ulp away the barycentric formula is evaluated with F - F_j ~ 1e-13: still the node's
    // value to rounding (the formula is stable there, Berrut & Trefethen 2004; 1e-12 relative).
    MatrixXd near;
    family.evaluate(std::nextafter(F, hi + 1), near);
    EXPECT_MATRIX_NEAR(near, EG, 1e-12, 0.0);
  }
}

TEST(PlantFamily, BatchedLiftedEvaluationEqualsOneLoadAtATime) {
  // The ramp loop evaluates four segments per pass over the nodes (closed_loop.cc); each block
  // must be the one-load evaluation bit for bit (that one is checked against direct expm
  // above), whatever the batch holds: a node, loads outside the interval, repeated loads, and
  // batches of 1 to 6. 9 nodes take weighted_sums' nine-term kernel, 17 nodes its fallback.
  for (double tolerance : {1e-7, 1e-10}) {
    const DiscretePlantFamily family(paper_plane(), kT, 10, 0.0, 4500.0, tolerance);
    std::printf("tolerance %.0e: %d nodes\n", tolerance, family.nodes());
    const std::vector<double> loads = {1234.5, family.node_loads()[3], -10.0, 4600.0, 2222.25, 2222.25};
    for (int count = 1; count <= static_cast<int>(loads.size()); ++count) {
      std::vector<LiftedPlant> batch(count);
      family.evaluate_lifted(loads.data(), count, batch.data());
      for (int k = 0; k < count; ++k) {
        LiftedPlant one;
        family.evaluate_lifted(loads[k], one);
        EXPECT_EQ(batch[k].lift, 10);
        EXPECT_TRUE(batch[k].top == one.top) << "count " << count << ", load " << loads[k];
        EXPECT_TRUE(batch[k].out == one.out) << "count " << count << ", load " << loads[k];
      }
    }
  }
}

TEST(PlantFamily, RefinementKeepsTheCoarserNodes) {
  // Second-kind points nest (plant_family.h): the single step reaches 1e-7 with 5 nodes, the
  // lifted maps (S = 10) need the next level, 9 nodes, whose even-numbered nodes are the 5
  // loads (the same doubles: the coarse nodes' maps are reused, not recomputed), and every
  // node is the direct map at its load (checked bit-for-bit above for the whole set).
  const DiscretePlantFamily coarse(paper_plane(), kT, 1, 0.0, 4500.0);
  const DiscretePlantFamily fine(paper_plane(), kT, 10, 0.0, 4500.0);
  ASSERT_EQ(coarse.nodes(), 5);
  ASSERT_EQ(fine.nodes(), 9);
  for (int i = 0; i < coarse.nodes(); ++i) EXPECT_EQ(fine.node_loads()[2 * i], coarse.node_loads()[i]) << i;
  // Strictly decreasing from F_hi to F_lo.
  for (int j = 1; j < fine.nodes(); ++j) EXPECT_LT(fine.node_loads()[j], fine.node_loads()[j - 1]);
}

TEST(PlantFamily, LoadsOutsideTheIntervalAreClamped) {
  // plant_family.h: F is clamped to [F_lo, F_hi] (no extrapolation). Same computation after the
  // clamp, so bit-identical.
  const DiscretePlantFamily family(paper_plane(), kT, 1, 1000.0, 2000.0);
  MatrixXd a, b;
  family.evaluate(500.0, a);
  family.evaluate(1000.0, b);
  EXPECT_TRUE(a == b);
  family.evaluate(2600.0, a);
  family.evaluate(2000.0, b);
  EXPECT_TRUE(a == b);
  // A one-point interval has a single node: the direct map exactly.
  const DiscretePlantFamily point(paper_plane(), kT, 1, 1500.0, 1500.0);
  EXPECT_EQ(point.nodes(), 1);
  point.evaluate(1500.0, a);
  EXPECT_TRUE(a == direct_EG(1500.0));
}

TEST(PlantFamily, TighterToleranceUsesMoreNodes) {
  // Geometric convergence in m (plant_family.h): the single step (S = 1) reaches 1e-7 on
  // [0, 4500] N with the first level (5 nodes), 1e-10 needs more nodes and gets a smaller error
  // estimate.
  const DiscretePlantFamily coarse(paper_plane(), kT, 1, 0.0, 4500.0, 1e-7);
  const DiscretePlantFamily fine(paper_plane(), kT, 1, 0.0, 4500.0, 1e-10);
  std::printf("1e-7: m = %d (%.2e); 1e-10: m = %d (%.2e)\n", coarse.nodes(), coarse.error_estimate(), fine.nodes(),
              fine.error_estimate());
  EXPECT_GT(fine.nodes(), coarse.nodes());
  EXPECT_LT(fine.error_estimate(), coarse.error_estimate());
  EXPECT_LE(fine.error_estimate(), 1e-10);
}

TEST(LiftPlant, ReproducesSingleStepsUpToRounding) {
  // x[k+S] and o[k..k+S-1] from the lifted maps against S explicit steps x <- E x + G w,
  // o = C x, with random x[k] and inputs (3 per sample). Both are sums of the same products in
  // a different association, so they agree to rounding. Normwise rounding bound: step i of the
  // explicit recursion adds an error <= gamma_n (|E| |x_i| + |G| |w_i|) (Higham, Thm 3.5,
  // gamma_n = n eps), which the remaining steps carry through E^(S-1-i); so
  //   |x_S - fl(x_S)|_inf <= gamma_n sum_i |E^(S-1-i)|_inf | |E| |x_i| + |G| |w_i| |_inf,
  // computed here, and the lifted side (E^S by binary powering, E^i G and C E^i by doubling)
  // has an error of the same kind; tolerance twice that bound (outputs: the same with C in
  // front). Loads below and above F_cr; S = 1, 2 and 4 (powers of two: no partial last
  // doubling), 3 and 7 (odd: binary powering with a remainder, a partial last doubling) and 10
  // (the ramp's).
  const PlanarPlant& plant = paper_plane();
  const int n = plant.states;
  const double gamma = n * kEps;
  test_support::Uniform random(20160504);
  for (double F : {1000.0, 3500.0}) {
    const DiscretePlant d = discretize_exact(plant, F, kT);
    const MatrixXd C = plant.C_out.topRows(3);  // the gauges and the midspan
    for (int S : {1, 2, 3, 4, 7, 10}) {
      const LiftedPlant b = lift_plant(d.E, d.G, C, S);
      ASSERT_EQ(b.top.rows(), n);
      ASSERT_EQ(b.top.cols(), n + 3 * S);
      ASSERT_EQ(b.out.rows(), 3 * S);
      ASSERT_EQ(b.out.cols(), n + 3 * S);
      // States of the size the ramp sees (scaled coordinates, ~1e-4), forces ~1 N.
      const VectorXd x0 = 1e-4 * random.matrix(n, 1);
      const VectorXd w = random.matrix(3 * S, 1);
      std::vector<double> power_norm(S + 1);  // |E^k|_inf
      MatrixXd power = MatrixXd::Identity(n, n);
      for (int k = 0; k <= S; ++k) {
        power_norm[k] = power.cwiseAbs().rowwise().sum().maxCoeff();
        power = d.E * power;
      }
      VectorXd x = x0, o(3 * S);
      double bound_x = 0, bound_o = 0;
      for (int i = 0; i < S; ++i) {
        o.segment(3 * i, 3) = C * x;
        const double local = gamma * (d.E.cwiseAbs() * x.cwiseAbs() + d.G.cwiseAbs() * w.segment(3 * i, 3).cwiseAbs())
                                         .maxCoeff();
        bound_x += power_norm[S - 1 - i] * local;
        // outputs after step i carry it through C E^(l-1-i) for l > i: bounded by |C| |E^k|.
        for (int l = i + 1; l < S; ++l)
          bound_o = std::max(bound_o, C.cwiseAbs().rowwise().sum().maxCoeff() * power_norm[l - 1 - i] * local);
        x = d.E * x + d.G * w.segment(3 * i, 3);
      }
      VectorXd xw(n + 3 * S);
      xw << x0, w;
      const VectorXd x_lift = b.top * xw, o_lift = b.out * xw;
      const double err_x = (x_lift - x).cwiseAbs().maxCoeff(), err_o = (o_lift - o).cwiseAbs().maxCoeff();
      // The output of sample 0 is C x0 in both: only its own rounding (gamma |C| |x0|).
      bound_o = std::max(bound_o, gamma * (C.cwiseAbs() * x0.cwiseAbs()).maxCoeff()) * S;
      std::printf("F = %.0f N, S = %2d: |x_lift - x| = %.2e (bound %.2e, |x| %.2e); |o_lift - o| = %.2e (bound %.2e)\n",
                  F, S, err_x, 2 * bound_x, x.cwiseAbs().maxCoeff(), err_o, 2 * bound_o);
      EXPECT_LE(err_x, 2 * bound_x) << "F = " << F << ", S = " << S;
      EXPECT_LE(err_o, 2 * bound_o) << "F = " << F << ", S = " << S;
      // The top-left block is E^S (binary powering) against repeated multiplication: each side
      // has S - 1 products' rounding, gamma_n |E| |E^(k)| per product.
      const MatrixXd repeated = [&] {
        MatrixXd P = MatrixXd::Identity(n, n);
        for (int i = 0; i < S; ++i) P = d.E * P;
        return P;
      }();
      double bound_power = 0;
      for (int k = 1; k < S; ++k) bound_power += gamma * power_norm[1] * power_norm[k] * power_norm[S - 1 - k];
      EXPECT_LE((b.top.leftCols(n) - repeated).cwiseAbs().rowwise().sum().maxCoeff(), 2 * bound_power + 1e-300)
          << "F = " << F << ", S = " << S;
    }
  }
}

}  // namespace
}  // namespace buckle::simulate
