// Tests of engine/simulate/lifted_pieces: the family's lifted maps re-interpolated piece by
// piece at a lower degree, as the ramp loop evaluates them.
//
// Oracles: the family's own interpolant (DiscretePlantFamily::evaluate_lifted), from which the
// pieces may differ by at most their stated bound; lift_plant of a direct expm at the load;
// the pieces' own values in another order of evaluation (bit for bit).

#include "engine/simulate/lifted_pieces.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <vector>

#include "tests/simulate/simulate_test_support.h"

namespace buckle::simulate {
namespace {

using Eigen::MatrixXd;
using test_support::paper_model;

constexpr double kT = 1e-4;
constexpr int kS = 10;

const PlanarPlant& paper_plane() {
  static const PlanarPlant p = build_planar_plant(*paper_model(), model::Plane::y, 0.0);
  return p;
}

// The Monte Carlo study's load interval (0-5000 N), lift 10, default tolerance: 9 nodes.
const DiscretePlantFamily& family() {
  static const DiscretePlantFamily f(paper_plane(), kT, kS, 0.0, 5000.0);
  return f;
}

double max_abs(const MatrixXd& a) { return a.cwiseAbs().maxCoeff(); }

// Largest entry of each lifted map over the family's nodes (the scale its tolerance refers to).
std::pair<double, double> map_scales(const DiscretePlantFamily& f) {
  double top = 0, out = 0;
  for (int j = 0; j < f.nodes(); ++j) top = std::max(top, max_abs(f.node_top(j))), out = std::max(out, max_abs(f.node_out(j)));
  return {top, out};
}

TEST(LiftedPieces, WithinTheirBoundOfTheFamilyAndOfTheDirectMaps) {
  // 640 N pieces (the ramp's: 128 segments of 5 N). At 1001 loads across the interval, piece
  // boundaries and nodes included, the pieces' maps differ from the family's interpolant by at
  // most the piece's error_bound (relative to the largest entry of the map over the nodes, as
  // the family's tolerance is defined; plus 1e-13 for rounding), and that bound is at most
  // min(error_estimate, tolerance - error_estimate) (lifted_pieces.h). Against lift_plant of a
  // direct expm every 250 N: within the family's tolerance plus the pieces' bound, the rounding
  // of the direct lifting allowed as in plant_family_test (S x tolerance at most; measured far
  // below).
  const DiscretePlantFamily& f = family();
  ASSERT_EQ(f.nodes(), 9);
  LiftedPieces pieces(f, 640.0);
  ASSERT_EQ(pieces.pieces(), 8);
  const auto [scale_top, scale_out] = map_scales(f);
  const double budget = std::min(f.error_estimate(), f.tolerance() - f.error_estimate());
  double worst_family = 0, worst_direct = 0, worst_bound = 0;
  int max_degree = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double F = 5.0 * i;
    LiftedPlant a, b;
    pieces.evaluate(F, a);
    f.evaluate_lifted(F, b);
    ASSERT_EQ(a.lift, kS);
    const double e = std::max(max_abs(a.top - b.top) / scale_top, max_abs(a.out - b.out) / scale_out);
    EXPECT_LE(e, pieces.error_bound() + 1e-13) << "F = " << F;
    EXPECT_LE(pieces.error_bound(), budget) << "F = " << F;
    worst_family = std::max(worst_family, e);
    worst_bound = std::max(worst_bound, pieces.error_bound());
    max_degree = std::max(max_degree, pieces.degree());
    if (i % 50 == 0) {
      const DiscretePlant d = discretize_exact(paper_plane(), F, kT);
      const LiftedPlant direct = lift_plant(d.E, d.G, paper_plane().C_out, kS);
      const double ed = std::max(max_abs(a.top - direct.top) / max_abs(direct.top),
                                 max_abs(a.out - direct.out) / max_abs(direct.out));
      EXPECT_LE(ed, kS * f.tolerance()) << "F = " << F;
      worst_direct = std::max(worst_direct, ed);
    }
  }
  std::printf("family error_estimate %.2e; pieces: degree <= %d, bound <= %.2e, vs family %.2e, vs direct %.2e\n",
              f.error_estimate(), max_degree, worst_bound, worst_family, worst_direct);
  // The point of the pieces: a lower degree than the family's 8 (5 axpys per segment, not 9).
  EXPECT_LE(max_degree, 5);
  EXPECT_EQ(pieces.expansions(), 8);  // each piece expanded once on the way up
}

TEST(LiftedPieces, ContinuousAcrossPieceBoundaries) {
  // Both ends of a piece are interpolation points of its interpolant, so at a boundary the
  // piece below (a load one ulp under it) and the piece above (the boundary itself) both give
  // the family's value there, to rounding.
  const DiscretePlantFamily& f = family();
  LiftedPieces pieces(f, 640.0);
  const auto [scale_top, scale_out] = map_scales(f);
  for (int i = 1; i < pieces.pieces(); ++i) {
    const double F = pieces.piece_lo(i);
    ASSERT_EQ(F, pieces.piece_hi(i - 1));
    LiftedPlant below, above, exact;
    pieces.evaluate(std::nextafter(F, 0.0), below);
    pieces.evaluate(F, above);
    f.evaluate_lifted(F, exact);
    EXPECT_LE(max_abs(below.top - above.top) / scale_top, 1e-13) << "F = " << F;
    EXPECT_LE(max_abs(below.out - above.out) / scale_out, 1e-13) << "F = " << F;
    EXPECT_LE(max_abs(above.top - exact.top) / scale_top, 1e-13) << "F = " << F;
  }
}

TEST(LiftedPieces, TheOrderOfEvaluationDoesNotMatter) {
  // The pieces are a fixed grid: a load's maps do not depend on what was evaluated before
  // (determinism of ramps that start anywhere, and of one-pass variants).
  const DiscretePlantFamily& f = family();
  std::vector<double> loads;
  for (int i = 0; i < 60; ++i) loads.push_back(83.0 * i + 0.25);
  std::map<double, LiftedPlant> ascending;
  {
    LiftedPieces pieces(f, 640.0);
    for (double F : loads) pieces.evaluate(F, ascending[F]);
  }
  std::mt19937 rng(7);
  std::shuffle(loads.begin(), loads.end(), rng);
  LiftedPieces pieces(f, 640.0);
  for (double F : loads) {
    LiftedPlant b;
    pieces.evaluate(F, b);
    EXPECT_TRUE(b.top == ascending[F].top) << "F = " << F;
    EXPECT_TRUE(b.out == ascending[F].out) << "F = " << F;
  }
  EXPECT_GT(pieces.expansions(), pieces.pieces());  // the shuffled order re-entered pieces
}

TEST(LiftedPieces, ShorterPiecesNeedLowerDegrees) {
  // The coefficients on a piece fall off with its width (lifted_pieces.h): over the whole
  // interval (one piece) the degree stays near the family's, 80 N pieces need at most 3.
  const DiscretePlantFamily& f = family();
  auto max_degree = [&](double width) {
    LiftedPieces pieces(f, width);
    int d = 0;
    for (int i = 0; i < pieces.pieces(); ++i) {
      LiftedPlant b;
      pieces.evaluate(0.5 * (pieces.piece_lo(i) + pieces.piece_hi(i)), b);
      d = std::max(d, pieces.degree());
    }
    return d;
  };
  const int whole = max_degree(1e6), d640 = max_degree(640), d80 = max_degree(80);
  std::printf("degree: one piece %d, 640 N %d, 80 N %d\n", whole, d640, d80);
  EXPECT_GE(whole, 7);
  EXPECT_LT(d640, whole);
  EXPECT_LE(d80, 3);
  EXPECT_LE(d80, d640);
}

TEST(LiftedPieces, SingleNodeFamilyIsItsNode) {
  // F_lo = F_hi: one node, nothing to interpolate; the node's maps at every load.
  const DiscretePlantFamily f(paper_plane(), kT, kS, 1000.0, 1000.0);
  ASSERT_EQ(f.nodes(), 1);
  LiftedPieces pieces(f, 640.0);
  for (double F : {0.0, 1000.0, 3000.0}) {
    LiftedPlant b;
    pieces.evaluate(F, b);
    EXPECT_TRUE(b.top == f.node_top(0));
    EXPECT_TRUE(b.out == f.node_out(0));
  }
}

TEST(LiftedPieces, RejectsANonPositiveWidth) {
  EXPECT_THROW(LiftedPieces(family(), 0.0), std::invalid_argument);
  EXPECT_THROW(LiftedPieces(family(), -5.0), std::invalid_argument);
  EXPECT_THROW(LiftedPieces(family(), NAN), std::invalid_argument);
}

}  // namespace
}  // namespace buckle::simulate
